//! SNG covers kept between processes, keyed by everything they depend on, so repeated runs
//! of a scenario (exploration runs thousands) do not rebuild the map (S0 §II-B: the cover is
//! built once per map).
//!
//! The key material is a text the caller builds from the environment (obstacles and their
//! poses), the configuration space (kind, sampling box, metric weight), α, Pc and the seed;
//! a cover is stored under [`name`] (`sng-<sha256 of the key>.json`) as a text that holds
//! the key too, so a hash collision or a stale entry is detected and rebuilt, never trusted.
//! Centres and radii are written with serde_json's round-trip float format, so a loaded cover
//! is bit-identical to the built one (determinism: a cached and an uncached run give the
//! same trace).
//!
//! The engine does no file IO: where covers are kept is the caller's [`CoverStore`] (the
//! command line's keeps them in a folder), handed to the run in its
//! [`crate::Resources`].

use super::sng::{Ball, SngError};
use sha2::{Digest, Sha256};

/// Version of the cache format and of the cover algorithm; part of every key.
pub const VERSION: &str = "dyad-sng-cover/1";

/// Whether the cover came from the store.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Loaded from the store (or from the run's resources).
    Cache,
    /// Built now (and stored, if there is a store).
    Built,
}

/// Where covers are kept between processes: named entries of text. A store that cannot
/// write only costs the rebuild next time; one that returns damaged or stale text is
/// detected ([`decode`]) and the cover rebuilt.
pub trait CoverStore: Send + Sync {
    /// The text stored under `name`, if any.
    fn load(&self, name: &str) -> Option<String>;
    /// Stores `text` under `name`.
    fn store(&self, name: &str, text: &str);
}

/// The entry name of a key: `sng-<first 16 bytes of its SHA-256, hex>.json`.
pub fn name(key: &str) -> String {
    let h: String = Sha256::digest(format!("{VERSION}\n{key}").as_bytes())
        .iter()
        .take(16)
        .map(|b| format!("{b:02x}"))
        .collect();
    format!("sng-{h}.json")
}

/// The cover an entry's text holds for `key`, or `None` when the text is damaged, of
/// another version, or of another key.
pub fn decode(text: &str, key: &str) -> Option<Vec<Ball>> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    if v["version"] != VERSION || v["key"] != key {
        return None;
    }
    v["balls"]
        .as_array()?
        .iter()
        .map(|b| {
            let xs: Vec<f64> = b.as_array()?.iter().map(|x| x.as_f64()).collect::<Option<_>>()?;
            let (r, c) = xs.split_last()?;
            (r.is_finite() && *r > 0.0 && c.iter().all(|x| x.is_finite())).then(|| Ball { c: c.to_vec(), r: *r })
        })
        .collect()
}

/// The text of an entry holding `balls` for `key`.
pub fn encode(key: &str, balls: &[Ball]) -> String {
    let rows: Vec<Vec<f64>> = balls
        .iter()
        .map(|b| b.c.iter().copied().chain([b.r]).collect())
        .collect();
    serde_json::json!({"version": VERSION, "key": key, "balls": rows}).to_string()
}

/// The cover for `key`: from `store` when a valid entry is there and `sound` accepts it,
/// else built by `build` and stored.
///
/// A stored cover is a file anyone may have written: well-formed JSON with the right key
/// and every radius tripled once turned a maze run from "holds" into "violated". So the
/// caller's `sound` re-checks what makes a cover a cover — every ball of the space's
/// dimension and no larger than the clearance at its centre, and at least one ball — and a
/// cover that fails is rebuilt, never used.
pub fn cover(
    store: Option<&dyn CoverStore>,
    key: &str,
    build: impl FnOnce() -> Result<Vec<Ball>, SngError>,
    sound: &dyn Fn(&[Ball]) -> bool,
) -> Result<(Vec<Ball>, Source), SngError> {
    let entry = name(key);
    if let Some(balls) = store
        .and_then(|s| s.load(&entry))
        .and_then(|t| decode(&t, key))
        .filter(|b| !b.is_empty() && sound(b))
    {
        return Ok((balls, Source::Cache));
    }
    let balls = build()?;
    if let Some(s) = store {
        s.store(&entry, &encode(key, &balls));
    }
    Ok((balls, Source::Built))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::sng;
    use rand::SeedableRng;
    use std::collections::BTreeMap;
    use std::sync::Mutex;

    fn build(seed: u64) -> Result<Vec<Ball>, SngError> {
        let dist = |q: &[f64]| {
            let d = ((q[0] - 5.0).powi(2) + (q[1] - 5.0).powi(2)).sqrt() - 1.0;
            d.min(q[0]).min(q[1]).min(10.0 - q[0]).min(10.0 - q[1])
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        sng::cover(
            &dist,
            &[0.0, 0.0],
            &[10.0, 10.0],
            0.95,
            0.95,
            crate::planning::sng::Radius::ANY,
            &mut rng,
        )
    }

    #[derive(Default)]
    struct Memory(Mutex<BTreeMap<String, String>>);

    impl CoverStore for Memory {
        fn load(&self, name: &str) -> Option<String> {
            self.0.lock().unwrap().get(name).cloned()
        }
        fn store(&self, name: &str, text: &str) {
            self.0.lock().unwrap().insert(name.to_string(), text.to_string());
        }
    }

    #[test]
    fn built_once_then_loaded_bit_for_bit() {
        let store = Memory::default();
        let calls = std::cell::Cell::new(0);
        let sound = |_: &[Ball]| true;
        let counted = |seed| {
            calls.set(calls.get() + 1);
            build(seed)
        };
        let (a, s1) = cover(Some(&store), "disc seed 1", || counted(1), &sound).unwrap();
        let (b, s2) = cover(Some(&store), "disc seed 1", || counted(1), &sound).unwrap();
        assert_eq!((s1, s2, calls.get()), (Source::Built, Source::Cache, 1));
        assert_eq!(a, b, "the loaded cover equals the built one exactly");
        // Another key is another entry.
        let (_, s3) = cover(Some(&store), "disc seed 2", || counted(2), &sound).unwrap();
        assert_eq!((s3, calls.get()), (Source::Built, 2));
        // A damaged entry, or one whose key text differs, is rebuilt, not trusted.
        let n = name("disc seed 1");
        store.store(
            &n,
            "{\"version\": \"dyad-sng-cover/1\", \"key\": \"disc seed 1\", \"balls\": [[1, 2]",
        );
        let (c, s4) = cover(Some(&store), "disc seed 1", || counted(1), &sound).unwrap();
        assert_eq!((s4, calls.get()), (Source::Built, 3));
        assert_eq!(c, a);
        let text = store.load(&n).unwrap().replace("disc seed 1", "other");
        store.store(&n, &text);
        assert_eq!(
            cover(Some(&store), "disc seed 1", || counted(1), &sound).unwrap().1,
            Source::Built
        );
        // Without a store, every call builds.
        assert_eq!(
            cover(None, "disc seed 1", || counted(1), &sound).unwrap().1,
            Source::Built
        );
        assert_eq!(calls.get(), 5);
    }

    #[test]
    fn a_well_formed_cover_that_is_not_sound_is_rebuilt() {
        // The disc's clearance, as `build` uses it: a stored ball larger than it, or a cover
        // of no balls, or balls of another dimension, is rebuilt.
        let dist = |q: &[f64]| {
            let d = ((q[0] - 5.0).powi(2) + (q[1] - 5.0).powi(2)).sqrt() - 1.0;
            d.min(q[0]).min(q[1]).min(10.0 - q[0]).min(10.0 - q[1])
        };
        let sound = |balls: &[Ball]| balls.iter().all(|b| b.c.len() == 2 && b.r > 0.0 && b.r <= dist(&b.c));
        let store = Memory::default();
        let (good, _) = cover(Some(&store), "disc", || build(1), &sound).unwrap();
        assert!(sound(&good), "a built cover is sound");
        let n = name("disc");
        let tripled: Vec<Ball> = good
            .iter()
            .map(|b| Ball {
                c: b.c.clone(),
                r: 3.0 * b.r,
            })
            .collect();
        let flat: Vec<Ball> = good
            .iter()
            .map(|b| Ball {
                c: vec![b.c[0]],
                r: b.r,
            })
            .collect();
        for forged in [tripled, Vec::new(), flat] {
            store.store(&n, &encode("disc", &forged));
            let (again, source) = cover(Some(&store), "disc", || build(1), &sound).unwrap();
            assert_eq!((source, &again), (Source::Built, &good));
        }
    }
}
