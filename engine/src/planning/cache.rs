//! The SNG cover cached on disk, keyed by everything it depends on, so repeated runs of a
//! scenario (exploration runs thousands) do not rebuild the map (S0 §II-B: the cover is
//! built once per map).
//!
//! The key material is a text the caller builds from the environment (obstacles and their
//! poses), the configuration space (kind, sampling box, metric weight), α, Pc and the seed;
//! the file is `DIR/sng-<sha256 of the key>.json` and stores the key text too, so a hash
//! collision or a stale file is detected and rebuilt, never trusted. Centres and radii are
//! written with serde_json's round-trip float format, so a loaded cover is bit-identical to
//! the built one (determinism: a cached and an uncached run give the same trace). Files are
//! written to a temporary name and renamed.

use super::sng::{Ball, SngError};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// Version of the cache format and of the cover algorithm; part of every key.
pub const VERSION: &str = "dyad-sng-cover/1";

/// Whether the cover came from the cache.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Loaded from this file.
    Cache,
    /// Built now (and stored, if the folder was writable).
    Built,
}

/// The file of a key in `dir`.
pub fn path(dir: &Path, key: &str) -> PathBuf {
    let h: String = Sha256::digest(format!("{VERSION}\n{key}").as_bytes())
        .iter()
        .take(16)
        .map(|b| format!("{b:02x}"))
        .collect();
    dir.join(format!("sng-{h}.json"))
}

fn load(file: &Path, key: &str) -> Option<Vec<Ball>> {
    let text = std::fs::read_to_string(file).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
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

fn store(file: &Path, key: &str, balls: &[Ball]) -> std::io::Result<()> {
    if let Some(d) = file.parent() {
        std::fs::create_dir_all(d)?;
    }
    let rows: Vec<Vec<f64>> = balls
        .iter()
        .map(|b| b.c.iter().copied().chain([b.r]).collect())
        .collect();
    let text = serde_json::json!({"version": VERSION, "key": key, "balls": rows}).to_string();
    let tmp = file.with_extension("json.tmp");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, file)
}

/// The cover for `key`: from `dir` when a valid file is there, else built by `build` and
/// stored (a folder that cannot be written only costs the rebuild next time).
pub fn cover(
    dir: &Path,
    key: &str,
    build: impl FnOnce() -> Result<Vec<Ball>, SngError>,
) -> Result<(Vec<Ball>, Source), SngError> {
    let file = path(dir, key);
    if let Some(balls) = load(&file, key) {
        return Ok((balls, Source::Cache));
    }
    let balls = build()?;
    let _ = store(&file, key, &balls);
    Ok((balls, Source::Built))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::sng;
    use rand::SeedableRng;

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

    #[test]
    fn built_once_then_loaded_bit_for_bit() {
        let dir = std::env::temp_dir().join("dyad-sng-cache-test");
        let _ = std::fs::remove_dir_all(&dir);
        let calls = std::cell::Cell::new(0);
        let counted = |seed| {
            calls.set(calls.get() + 1);
            build(seed)
        };
        let (a, s1) = cover(&dir, "disc seed 1", || counted(1)).unwrap();
        let (b, s2) = cover(&dir, "disc seed 1", || counted(1)).unwrap();
        assert_eq!((s1, s2, calls.get()), (Source::Built, Source::Cache, 1));
        assert_eq!(a, b, "the loaded cover equals the built one exactly");
        // Another key is another file.
        let (_, s3) = cover(&dir, "disc seed 2", || counted(2)).unwrap();
        assert_eq!((s3, calls.get()), (Source::Built, 2));
        // A damaged file, or one whose key text differs, is rebuilt, not trusted.
        let f = path(&dir, "disc seed 1");
        std::fs::write(
            &f,
            "{\"version\": \"dyad-sng-cover/1\", \"key\": \"disc seed 1\", \"balls\": [[1, 2]",
        )
        .unwrap();
        let (c, s4) = cover(&dir, "disc seed 1", || counted(1)).unwrap();
        assert_eq!((s4, calls.get()), (Source::Built, 3));
        assert_eq!(c, a);
        let text = std::fs::read_to_string(&f).unwrap().replace("disc seed 1", "other");
        std::fs::write(&f, text).unwrap();
        assert_eq!(cover(&dir, "disc seed 1", || counted(1)).unwrap().1, Source::Built);
    }
}
