//! Retrieval for new frames: the product of the frames' linearly transformed Gaussians
//! (S2 eq. 4) gives an ordinary GMM, and GMR on its first coordinate (time) gives the
//! attractor's distribution at t (S2 eq. 5).
//!
//! The activations h_i and the conditional means use the product components (μ_{n,i},
//! Σ_{n,i}) [DECISION docs/algorithms.md §3: S2 writes the frame-free μ_i^t, Σ_i^t; with
//! time untouched by every frame the product's time mean is the same, and pbdlib uses the
//! product]. The output covariance is S2's Σ̂ = Σ h_i² Σ_i^{y|t} by default
//! ([`CovarianceMode::Seed`]) or the mixture's moment-matched covariance
//! ([`CovarianceMode::Exact`]).

use super::{Frame, TpGmm};
use nalgebra::{DMatrix, DVector};

/// How GMR's output covariance is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CovarianceMode {
    /// S2 eq. 5: Σ̂ = Σ_i h_i² Σ_i^{y|t}.
    #[default]
    Seed,
    /// Moment matching: Σ̂ = Σ_i h_i (Σ_i^{y|t} + μ̂_i μ̂_iᵀ) − μ̂ μ̂ᵀ.
    Exact,
}

/// A Gaussian mixture in the global frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Gmm {
    /// π_i.
    pub priors: Vec<f64>,
    /// μ_i.
    pub mu: Vec<DVector<f64>>,
    /// Σ_i.
    pub sigma: Vec<DMatrix<f64>>,
}

/// The inverse of a symmetric matrix through its Cholesky factor, 1e-8 I added (and grown)
/// until it is positive definite (docs/algorithms.md §3's edge case).
fn spd_inverse(m: &DMatrix<f64>) -> DMatrix<f64> {
    let d = m.nrows();
    let mut add = 0.0;
    loop {
        let s = m + DMatrix::identity(d, d) * add;
        if let Some(c) = s.cholesky() {
            return c.inverse();
        }
        add = if add == 0.0 { 1e-8 } else { add * 10.0 };
    }
}

impl TpGmm {
    /// The GMM for the frames `frames` (one per model frame): per component, the product of
    /// N(A_j μ_i^{(j)} + b_j, A_j Σ_i^{(j)} A_jᵀ) over j.
    pub fn product(&self, frames: &[Frame]) -> Gmm {
        let mut out = Gmm {
            priors: self.priors.clone(),
            mu: Vec::with_capacity(self.states()),
            sigma: Vec::with_capacity(self.states()),
        };
        let d = self.dim();
        for i in 0..self.states() {
            let mut lambda = DMatrix::zeros(d, d);
            let mut eta = DVector::zeros(d);
            for (j, f) in frames.iter().enumerate() {
                let s = &f.a * &self.sigma[i][j] * f.a.transpose();
                let inv = spd_inverse(&s);
                eta += &inv * (&f.a * &self.mu[i][j] + &f.b);
                lambda += inv;
            }
            let sigma = spd_inverse(&lambda);
            out.mu.push(&sigma * eta);
            out.sigma.push(sigma);
        }
        out
    }
}

/// One component's regression on time, precomputed.
#[derive(Clone, Debug)]
struct Part {
    log_prior: f64,
    mu_t: f64,
    var_t: f64,
    /// μ^y.
    mu_y: DVector<f64>,
    /// Σ^{yt} / Σ^t.
    gain: DVector<f64>,
    /// Σ^{y|t} = Σ^y − Σ^{yt} Σ^{ty} / Σ^t.
    cov: DMatrix<f64>,
}

/// GMR on the first coordinate of a [`Gmm`], precomputed once so a query costs K
/// exponentials and writes into the caller's buffers.
#[derive(Clone, Debug)]
pub struct Regression {
    parts: Vec<Part>,
    h: Vec<f64>,
    scratch: DVector<f64>,
}

impl Gmm {
    /// The regression of y (coordinates 1..D) on t (coordinate 0).
    pub fn regression(&self) -> Regression {
        let d = self.mu.first().map_or(1, |m| m.len());
        let parts: Vec<Part> = self
            .priors
            .iter()
            .zip(&self.mu)
            .zip(&self.sigma)
            .map(|((p, mu), s)| {
                let var_t = s[(0, 0)].max(f64::MIN_POSITIVE);
                let syt = s.view((1, 0), (d - 1, 1)).column(0).into_owned();
                let gain = &syt / var_t;
                let cov = s.view((1, 1), (d - 1, d - 1)).into_owned() - &gain * syt.transpose();
                Part {
                    log_prior: p.ln(),
                    mu_t: mu[0],
                    var_t,
                    mu_y: mu.rows(1, d - 1).into_owned(),
                    gain,
                    cov,
                }
            })
            .collect();
        Regression {
            h: vec![0.0; parts.len()],
            scratch: DVector::zeros(d - 1),
            parts,
        }
    }
}

impl Regression {
    /// The output dimension D − 1.
    pub fn dim(&self) -> usize {
        self.scratch.len()
    }

    /// The activations h_i of the last query.
    pub fn activations(&self) -> &[f64] {
        &self.h
    }

    /// E[y | t] into `mean` and its covariance into `cov` (log-sum-exp activations, so a
    /// query far past the demonstrations falls onto the nearest component).
    pub fn predict(&mut self, t: f64, mode: CovarianceMode, mean: &mut DVector<f64>, cov: &mut DMatrix<f64>) {
        let mut top = f64::NEG_INFINITY;
        for (h, p) in self.h.iter_mut().zip(&self.parts) {
            let e = t - p.mu_t;
            *h = p.log_prior - 0.5 * ((2.0 * std::f64::consts::PI * p.var_t).ln() + e * e / p.var_t);
            top = top.max(*h);
        }
        let mut total = 0.0;
        for h in &mut self.h {
            *h = (*h - top).exp();
            total += *h;
        }
        mean.fill(0.0);
        cov.fill(0.0);
        for (h, p) in self.h.iter_mut().zip(&self.parts) {
            *h /= total;
            // μ̂_i = μ^y + gain (t − μ^t).
            self.scratch.copy_from(&p.mu_y);
            self.scratch.axpy(t - p.mu_t, &p.gain, 1.0);
            mean.axpy(*h, &self.scratch, 1.0);
            let w = match mode {
                CovarianceMode::Seed => *h * *h,
                CovarianceMode::Exact => *h,
            };
            for (c, s) in cov.iter_mut().zip(p.cov.iter()) {
                *c += w * s;
            }
            if mode == CovarianceMode::Exact {
                cov.ger(*h, &self.scratch, &self.scratch, 1.0);
            }
        }
        if mode == CovarianceMode::Exact {
            cov.ger(-1.0, mean, mean, 1.0);
        }
    }
}
