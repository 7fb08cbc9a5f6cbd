//! A multivariate Gaussian evaluated in the log domain through its Cholesky factor — the
//! emission of S0's tHMM and the component of S2's TP-GMM.

use nalgebra::{DMatrix, DVector};

/// Largest dimension whose Mahalanobis distance is computed without allocating.
const MAX_STACK_DIM: usize = 32;

/// A Gaussian: mean, covariance and its Cholesky factor.
#[derive(Clone, Debug)]
pub struct Gaussian {
    /// Mean.
    pub mu: DVector<f64>,
    /// Covariance.
    pub sigma: DMatrix<f64>,
    pub(crate) chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    log_norm: f64,
}

impl Gaussian {
    /// A Gaussian; a covariance that is not positive definite gets `10·reg·I` added until it is.
    pub fn new(mu: DVector<f64>, sigma: DMatrix<f64>, reg: f64) -> Gaussian {
        let d = mu.len();
        let mut s = sigma;
        let mut add = reg.max(1e-12) * 10.0;
        let chol = loop {
            if let Some(c) = s.clone().cholesky() {
                break c;
            }
            s += DMatrix::identity(d, d) * add;
            add *= 10.0;
        };
        let log_det: f64 = 2.0 * chol.l_dirty().diagonal().iter().map(|x| x.ln()).sum::<f64>();
        let log_norm = -0.5 * (d as f64 * (2.0 * std::f64::consts::PI).ln() + log_det);
        Gaussian {
            mu,
            sigma: s,
            chol,
            log_norm,
        }
    }

    /// Squared Mahalanobis distance of `o`.
    pub fn mahalanobis2(&self, o: &DVector<f64>) -> f64 {
        let d = o.len();
        if d > MAX_STACK_DIM {
            let e = o - &self.mu;
            return e.dot(&self.chol.solve(&e));
        }
        // eᵀΣ⁻¹e = |L⁻¹e|², by forward substitution on the Cholesky factor in a stack
        // buffer: this runs for every state at every tick and every EM sample.
        let l = self.chol.l_dirty();
        let mut y = [0.0f64; MAX_STACK_DIM];
        let mut sum = 0.0;
        for i in 0..d {
            let mut v = o[i] - self.mu[i];
            for k in 0..i {
                v -= l[(i, k)] * y[k];
            }
            v /= l[(i, i)];
            y[i] = v;
            sum += v * v;
        }
        sum
    }

    /// log N(o | μ, Σ).
    pub fn log_pdf(&self, o: &DVector<f64>) -> f64 {
        self.log_norm - 0.5 * self.mahalanobis2(o)
    }
}
