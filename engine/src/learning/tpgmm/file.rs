//! The TP-GMM model file (`dyad train tp-gmm` writes it; a `tp-gmm-attractor` controller
//! names it and the instance carries its bytes, like a classifier's).
//!
//! Format (version [`FORMAT`]): one header line `DYADTPGMM <version> <sha256>\n`, then the
//! JSON body ([`ModelFile`]) whose SHA-256 (lowercase hex) the header states. Numbers are
//! written by serde_json's shortest round-trip form, so a loaded model is bit-identical to
//! the trained one. Reading checks everything the controller relies on: the checksum, the
//! shape (K ≥ 1 components, P = 2 frames of dimension D = 4), finite numbers, priors that
//! sum to one, symmetric positive-definite covariances.

use super::TpGmm;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The header's first word.
pub const MAGIC: &str = "DYADTPGMM";
/// The file format version this build reads and writes.
pub const FORMAT: u32 = 1;
/// Most components a model file may hold.
pub const MAX_STATES: usize = 100;

/// A demonstration the model was trained on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DemoInfo {
    /// Its file name.
    pub name: String,
    /// SHA-256 of the file.
    pub sha256: String,
    /// Samples learned from (after resampling).
    pub samples: usize,
}

/// What a model file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// The dyad version that trained it.
    pub dyad: String,
    /// The frames' names, in order (S2: start, target).
    pub frames: Vec<String>,
    /// K^P used to extract the attractor (N/m per unit mass).
    pub stiffness: f64,
    /// K^V (N·s/m per unit mass).
    pub damping: f64,
    /// The demonstrations' mean duration (s): the reproduction's time axis.
    pub duration: f64,
    /// What it learned from.
    pub demos: Vec<DemoInfo>,
    /// The average log-likelihood per EM iteration.
    pub log_likelihood: Vec<f64>,
    /// π_i.
    pub priors: Vec<f64>,
    /// μ_i^{(j)}: `[i][j][d]`.
    pub mu: Vec<Vec<Vec<f64>>>,
    /// Σ_i^{(j)} row by row: `[i][j][row][col]`.
    pub sigma: Vec<Vec<Vec<Vec<f64>>>>,
}

/// Why a model file is unusable.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError(pub String);

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the TP-GMM model {}", self.0)
    }
}

impl std::error::Error for ModelError {}

fn bad<T>(s: impl Into<String>) -> Result<T, ModelError> {
    Err(ModelError(s.into()))
}

impl ModelFile {
    /// The file's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let body = serde_json::to_vec_pretty(self).unwrap_or_default();
        crate::learning::framing::frame(MAGIC, FORMAT, &body)
    }

    /// Reads and checks a model file's bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<ModelFile, ModelError> {
        let body = crate::learning::framing::unframe(bytes, MAGIC, FORMAT, "TP-GMM model", "dyad train tp-gmm")
            .map_err(ModelError)?;
        let m: ModelFile = serde_json::from_slice(body).map_err(|e| ModelError(format!("file is not valid: {e}")))?;
        m.check()?;
        Ok(m)
    }

    fn check(&self) -> Result<(), ModelError> {
        let k = self.priors.len();
        if k == 0 || k > MAX_STATES {
            return bad(format!("has {k} components; 1 to {MAX_STATES} are allowed"));
        }
        if self.frames.len() != 2 || self.mu.len() != k || self.sigma.len() != k {
            return bad("must have two frames (start, target) and a mean and covariance per component and frame");
        }
        let finite = |v: f64, what: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                bad(format!("has a {what} that is not finite"))
            }
        };
        finite(self.stiffness, "stiffness")?;
        finite(self.damping, "damping")?;
        if self.stiffness <= 0.0 || self.damping < 0.0 || !(self.duration > 0.0 && self.duration.is_finite()) {
            return bad("needs a positive stiffness and duration and a damping ≥ 0");
        }
        for p in &self.priors {
            finite(*p, "prior")?;
            if *p < 0.0 {
                return bad("has a negative prior");
            }
        }
        let total: f64 = self.priors.iter().sum();
        if (total - 1.0).abs() > 1e-6 {
            return bad(format!("has priors summing to {total}, not 1"));
        }
        for i in 0..k {
            if self.mu[i].len() != 2 || self.sigma[i].len() != 2 {
                return bad(format!("component {} does not have two frames", i + 1));
            }
            for j in 0..2 {
                let mu = &self.mu[i][j];
                let s = &self.sigma[i][j];
                if mu.len() != 4 || s.len() != 4 || s.iter().any(|r| r.len() != 4) {
                    return bad(format!(
                        "component {} frame {} is not 4-dimensional (t, x, y, z)",
                        i + 1,
                        j + 1
                    ));
                }
                for v in mu.iter().chain(s.iter().flatten()) {
                    finite(*v, "mean or covariance entry")?;
                }
                let m = DMatrix::from_fn(4, 4, |r, c| s[r][c]);
                if (&m - m.transpose()).abs().max() > 1e-9 * m.abs().max().max(1.0) || m.cholesky().is_none() {
                    return bad(format!(
                        "component {} frame {} has a covariance that is not symmetric positive definite",
                        i + 1,
                        j + 1
                    ));
                }
            }
        }
        Ok(())
    }

    /// The model it holds.
    pub fn model(&self) -> TpGmm {
        TpGmm {
            priors: self.priors.clone(),
            mu: self
                .mu
                .iter()
                .map(|per| per.iter().map(|v| DVector::from_column_slice(v)).collect())
                .collect(),
            sigma: self
                .sigma
                .iter()
                .map(|per| {
                    per.iter()
                        .map(|s| DMatrix::from_fn(s.len(), s.len(), |r, c| s[r][c]))
                        .collect()
                })
                .collect(),
        }
    }

    /// Writes a model's parameters into the file's form.
    pub fn set_model(&mut self, m: &TpGmm) {
        self.priors = m.priors.clone();
        self.mu =
            m.mu.iter()
                .map(|per| per.iter().map(|v| v.iter().copied().collect()).collect())
                .collect();
        self.sigma = m
            .sigma
            .iter()
            .map(|per| {
                per.iter()
                    .map(|s| {
                        (0..s.nrows())
                            .map(|r| (0..s.ncols()).map(|c| s[(r, c)]).collect())
                            .collect()
                    })
                    .collect()
            })
            .collect();
    }
}
