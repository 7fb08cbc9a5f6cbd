//! The primitives file: a scene's learned ProMPs, one per object and per tray, so a scenario
//! can name them instead of demonstrating again (docs/simulation.md §9).
//!
//! Format (version [`FORMAT`]): the checksummed header of `crate::learning::framing`
//! (`DYADPROMP <version> <sha256>`), then a JSON body ([`PrimitivesFile`]). Numbers are
//! written by serde_json's shortest round-trip form, so a loaded primitive is bit-identical
//! to the learned one. Reading checks everything the guidance relies on: the checksum, the
//! shape (2 to [`MAX_BASIS`] basis functions, 1 to [`MAX_DOFS`] joints, a mean of K·D and a
//! K·D × K·D covariance for each), finite numbers, symmetric positive semi-definite
//! covariances, names that are unique.

use super::trial::Primitives;
use crate::learning::framing;
use crate::learning::promp::{Basis, ProMp};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The header's first word.
pub const MAGIC: &str = "DYADPROMP";
/// The format version this build reads and writes.
pub const FORMAT: u32 = 1;
/// Most basis functions per joint.
pub const MAX_BASIS: usize = 50;
/// Most joints.
pub const MAX_DOFS: usize = 12;
/// Most primitives of each kind.
pub const MAX_TARGETS: usize = 64;

/// One primitive.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimitiveEntry {
    /// The object's or tray's name in the scenario.
    pub name: String,
    /// Demonstrations it was learned from.
    pub demonstrations: usize,
    /// μ_w (K·D, dof-major).
    pub mean: Vec<f64>,
    /// Σ_w row by row.
    pub cov: Vec<Vec<f64>>,
}

/// What a primitives file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimitivesFile {
    /// The dyad version that learned them.
    pub dyad: String,
    /// The arm whose joints they move.
    pub robot: String,
    /// K.
    pub basis: usize,
    /// D.
    pub dofs: usize,
    /// The demonstrator's seed.
    pub seed: u64,
    /// Reaches, by object.
    pub objects: Vec<PrimitiveEntry>,
    /// Carries, by tray.
    pub trays: Vec<PrimitiveEntry>,
}

/// Why a primitives file is unusable.
#[derive(Clone, Debug, PartialEq)]
pub struct PrimitivesError(pub String);

impl std::fmt::Display for PrimitivesError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the primitives {}", self.0)
    }
}

impl std::error::Error for PrimitivesError {}

fn bad<T>(s: impl Into<String>) -> Result<T, PrimitivesError> {
    Err(PrimitivesError(s.into()))
}

fn entry(name: &str, demonstrations: usize, p: &ProMp) -> PrimitiveEntry {
    let n = p.cov.nrows();
    PrimitiveEntry {
        name: name.to_string(),
        demonstrations,
        mean: p.mean.iter().copied().collect(),
        cov: (0..n).map(|r| (0..n).map(|c| p.cov[(r, c)]).collect()).collect(),
    }
}

impl PrimitivesFile {
    /// The file of `prims`, named by the scene's objects and trays, with the demonstrations
    /// each was learned from.
    pub fn new(
        robot: &str,
        seed: u64,
        prims: &Primitives,
        names: (&[String], &[String]),
        demos: (&[usize], &[usize]),
    ) -> PrimitivesFile {
        let first = prims.objects.first().or(prims.trays.first());
        PrimitivesFile {
            dyad: env!("CARGO_PKG_VERSION").to_string(),
            robot: robot.to_string(),
            basis: first.map_or(0, |p| p.basis().len()),
            dofs: first.map_or(0, |p| p.dofs()),
            seed,
            objects: prims
                .objects
                .iter()
                .enumerate()
                .map(|(i, p)| entry(&names.0[i], demos.0[i], p))
                .collect(),
            trays: prims
                .trays
                .iter()
                .enumerate()
                .map(|(i, p)| entry(&names.1[i], demos.1[i], p))
                .collect(),
        }
    }

    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        framing::frame(MAGIC, FORMAT, &serde_json::to_vec_pretty(self).unwrap_or_default())
    }

    /// Reads and checks a primitives file's bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<PrimitivesFile, PrimitivesError> {
        let body =
            framing::unframe(bytes, MAGIC, FORMAT, "primitives file", "dyad train promp").map_err(PrimitivesError)?;
        let f: PrimitivesFile =
            serde_json::from_slice(body).map_err(|e| PrimitivesError(format!("file is not valid: {e}")))?;
        f.check()?;
        Ok(f)
    }

    fn check(&self) -> Result<(), PrimitivesError> {
        if !(2..=MAX_BASIS).contains(&self.basis) || !(1..=MAX_DOFS).contains(&self.dofs) {
            return bad(format!(
                "file has {} basis functions and {} joints; 2 to {MAX_BASIS} and 1 to {MAX_DOFS} are allowed",
                self.basis, self.dofs
            ));
        }
        if self.objects.len() > MAX_TARGETS || self.trays.len() > MAX_TARGETS {
            return bad(format!("file has more than {MAX_TARGETS} objects or trays"));
        }
        let kd = self.basis * self.dofs;
        let mut names = std::collections::BTreeSet::new();
        for (kind, list) in [("object", &self.objects), ("tray", &self.trays)] {
            for e in list {
                if e.name.is_empty() || !names.insert((kind, e.name.as_str())) {
                    return bad(format!("file names {kind} `{}` twice (or not at all)", e.name));
                }
                let what = format!("of {kind} `{}`", e.name);
                if e.mean.len() != kd || e.cov.len() != kd || e.cov.iter().any(|r| r.len() != kd) {
                    return bad(format!(
                        "{what} is not {kd}-dimensional ({} basis functions × {} joints)",
                        self.basis, self.dofs
                    ));
                }
                if e.mean.iter().chain(e.cov.iter().flatten()).any(|v| !v.is_finite()) {
                    return bad(format!("{what} has a number that is not finite"));
                }
                let m = DMatrix::from_fn(kd, kd, |r, c| e.cov[r][c]);
                let scale = m.abs().max().max(f64::MIN_POSITIVE);
                if (&m - m.transpose()).abs().max() > 1e-9 * scale {
                    return bad(format!("{what} has a covariance that is not symmetric"));
                }
                let least = m.symmetric_eigen().eigenvalues.min();
                if least < -1e-9 * scale {
                    return bad(format!(
                        "{what} has a covariance with a negative eigenvalue ({least:e})"
                    ));
                }
            }
        }
        Ok(())
    }

    /// The primitives it holds, for a scene with these objects and trays (by name, in the
    /// scene's order).
    pub fn primitives(&self, objects: &[String], trays: &[String]) -> Result<Primitives, PrimitivesError> {
        let pick = |kind: &str, list: &[PrimitiveEntry], want: &[String]| -> Result<Vec<ProMp>, PrimitivesError> {
            want.iter()
                .map(|name| {
                    let Some(e) = list.iter().find(|e| &e.name == name) else {
                        return bad(format!(
                            "file has no primitive for {kind} `{name}`: learn them for this scene"
                        ));
                    };
                    let kd = self.basis * self.dofs;
                    Ok(ProMp::from_weights(
                        self.dofs,
                        Basis::new(self.basis),
                        DVector::from_column_slice(&e.mean),
                        DMatrix::from_fn(kd, kd, |r, c| e.cov[r][c]),
                    ))
                })
                .collect()
        };
        Ok(Primitives {
            objects: pick("object", &self.objects, objects)?,
            trays: pick("tray", &self.trays, trays)?,
        })
    }
}

/// The header word of an intent-networks file.
pub const INTENT_MAGIC: &str = "DYADINTENT";
/// Its format version.
pub const INTENT_FORMAT: u32 = 1;

/// What an intent-networks file holds: S4's DQN for a scene, one network over the objects'
/// reaches and one over the trays' carries (`dyad train intent-dqn`), with the names of the
/// candidates each was trained on and its agreement with the exact oracle on held-out
/// positions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntentFile {
    /// The dyad version that trained them.
    pub dyad: String,
    /// The objects, in the scene's order.
    pub objects: Vec<String>,
    /// The trays, in the scene's order.
    pub trays: Vec<String>,
    /// Over the objects' reaches.
    pub reach: crate::learning::dqn::Network,
    /// Over the trays' carries.
    pub carry: crate::learning::dqn::Network,
    /// Agreement with the oracle on held-out positions away from overlaps: reach, carry.
    pub agreement: [f64; 2],
}

impl IntentFile {
    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        framing::frame(
            INTENT_MAGIC,
            INTENT_FORMAT,
            &serde_json::to_vec(self).unwrap_or_default(),
        )
    }

    /// Reads and checks an intent-networks file (the framing's checksum, both networks).
    pub fn from_bytes(bytes: &[u8]) -> Result<IntentFile, String> {
        let body = framing::unframe(
            bytes,
            INTENT_MAGIC,
            INTENT_FORMAT,
            "intent networks file",
            "dyad train intent-dqn",
        )
        .map_err(|e| format!("the intent networks {e}"))?;
        let f: IntentFile =
            serde_json::from_slice(body).map_err(|e| format!("the intent networks file is not valid: {e}"))?;
        for n in [&f.reach, &f.carry] {
            n.check().map_err(|e| e.to_string())?;
        }
        Ok(f)
    }

    /// The networks, for a scene with these objects and trays (by name, in order).
    pub fn networks(&self, objects: &[String], trays: &[String]) -> Result<super::trial::Networks, String> {
        if self.objects != objects || self.trays != trays {
            return Err(format!(
                "intent networks were trained on objects {:?} and trays {:?}, the scene has {objects:?} and {trays:?}: train them for this scene",
                self.objects, self.trays
            ));
        }
        Ok(super::trial::Networks {
            reach: self.reach.clone(),
            carry: self.carry.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learning::promp::Demonstration;

    fn prims() -> Primitives {
        let t: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
        let demos = |a: f64| -> Vec<Demonstration> {
            (0..3)
                .map(|n| Demonstration {
                    t: t.clone(),
                    q: t.iter()
                        .map(|t| vec![a * t + 0.01 * n as f64, (a + 0.3 * n as f64) * t * t])
                        .collect(),
                })
                .collect()
        };
        Primitives {
            objects: vec![
                ProMp::learn(&demos(0.4), 2, 5).unwrap(),
                ProMp::learn(&demos(0.7), 2, 5).unwrap(),
            ],
            trays: vec![ProMp::learn(&demos(-0.2), 2, 5).unwrap()],
        }
    }

    fn file() -> PrimitivesFile {
        let names = (vec!["red".to_string(), "blue".to_string()], vec!["left".to_string()]);
        PrimitivesFile::new("panda", 7, &prims(), (&names.0, &names.1), (&[3, 3], &[3]))
    }

    #[test]
    fn a_file_round_trips_bit_for_bit() {
        let f = file();
        let back = PrimitivesFile::from_bytes(&f.to_bytes()).unwrap();
        assert_eq!(back, f);
        let p = back
            .primitives(&["blue".into(), "red".into()], &["left".into()])
            .unwrap();
        assert_eq!(p.objects[0].mean, prims().objects[1].mean);
        assert_eq!(p.objects[1].cov, prims().objects[0].cov);
        assert!(
            back.primitives(&["green".into()], &[])
                .unwrap_err()
                .0
                .contains("`green`")
        );
    }

    #[test]
    fn a_damaged_or_inconsistent_file_is_refused() {
        let mut bytes = file().to_bytes();
        let n = bytes.len();
        bytes[n - 10] ^= 1;
        assert!(PrimitivesFile::from_bytes(&bytes).unwrap_err().0.contains("damaged"));
        assert!(
            PrimitivesFile::from_bytes(b"DYADTPGMM 1 00\n{}")
                .unwrap_err()
                .0
                .contains("DYADPROMP")
        );
        let mut f = file();
        f.objects[0].cov[0][1] += 1.0;
        assert!(
            PrimitivesFile::from_bytes(&f.to_bytes())
                .unwrap_err()
                .0
                .contains("not symmetric")
        );
        let mut f = file();
        f.objects[1].mean[3] = f64::NAN;
        // serde_json writes NaN as null, which does not read back as a number.
        assert!(PrimitivesFile::from_bytes(&f.to_bytes()).is_err());
        let mut f = file();
        f.trays[0].mean.pop();
        assert!(
            PrimitivesFile::from_bytes(&f.to_bytes())
                .unwrap_err()
                .0
                .contains("10-dimensional")
        );
        let mut f = file();
        f.objects[1].name = "red".into();
        assert!(
            PrimitivesFile::from_bytes(&f.to_bytes())
                .unwrap_err()
                .0
                .contains("twice")
        );
        let mut f = file();
        for r in 0..10 {
            f.objects[0].cov[r][r] -= 1.0;
        }
        assert!(
            PrimitivesFile::from_bytes(&f.to_bytes())
                .unwrap_err()
                .0
                .contains("negative eigenvalue")
        );
    }
}
