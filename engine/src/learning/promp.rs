//! Probabilistic movement primitives (S4 §III-B; docs/algorithms.md §4): a distribution over
//! weights of normalised Gaussian basis functions of the phase, learned by ridge regression
//! from demonstrations, and conditioned on via points and goals.
//!
//! Layout (the D×KD convention of docs/algorithms.md §4): for D degrees of freedom and K basis
//! functions the weight vector is dof-major, `w = [w_1; …; w_D]` with `w_d ∈ R^K`, and
//! Ψ_z ∈ R^{D×KD} is block diagonal with φ(z)ᵀ in each row block. Nothing here builds Ψ as
//! a dense matrix: every product with it is a product with φ(z) on one K-block, which is what
//! keeps conditioning a 7-joint, K = 10 primitive in tens of microseconds.

use nalgebra::{DMatrix, DVector};

/// The ridge of the per-demonstration regression (movement-primitives' default).
pub const RIDGE: f64 = 1e-12;
/// The weight covariance of a primitive learned from a single demonstration (λ_Σ I).
pub const SINGLE_DEMO_COVARIANCE: f64 = 1e-6;
/// The observation covariance of a via point or goal when none is given (Σ* = 1e-6 I).
pub const VIA_POINT_COVARIANCE: f64 = 1e-6;
/// How much neighbouring basis functions overlap at the midpoint between their centres.
const OVERLAP: f64 = 0.7;

/// K normalised Gaussian basis functions of the phase z ∈ [0, 1] (S4 eq. 3): centres evenly
/// spaced on [0, 1], width h = −1/(8K² ln 0.7).
#[derive(Clone, Debug, PartialEq)]
pub struct Basis {
    centres: Vec<f64>,
    h: f64,
}

impl Basis {
    /// K ≥ 2 functions (one function would be a constant).
    pub fn new(k: usize) -> Basis {
        let k = k.max(2);
        let centres = (0..k).map(|i| i as f64 / (k - 1) as f64).collect();
        let h = -1.0 / (8.0 * (k * k) as f64 * OVERLAP.ln());
        Basis { centres, h }
    }

    /// K.
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// Always false: a basis has at least two functions.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The width h.
    pub fn width(&self) -> f64 {
        self.h
    }

    /// φ(z) into `out` (length K); z is clamped to [0, 1].
    pub fn eval_into(&self, z: f64, out: &mut [f64]) {
        let z = if z.is_nan() { 0.0 } else { z.clamp(0.0, 1.0) };
        // Subtracting the largest exponent before exponentiating keeps the normalisation
        // exact where every raw activation would underflow (it cannot here for z ∈ [0, 1],
        // but it costs nothing).
        let mut top = f64::NEG_INFINITY;
        for (o, c) in out.iter_mut().zip(&self.centres) {
            *o = -(z - c) * (z - c) / (2.0 * self.h);
            top = top.max(*o);
        }
        let mut sum = 0.0;
        for o in out.iter_mut() {
            *o = (*o - top).exp();
            sum += *o;
        }
        for o in out.iter_mut() {
            *o /= sum;
        }
    }

    /// φ(z).
    pub fn eval(&self, z: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.len()];
        self.eval_into(z, &mut out);
        out
    }
}

/// One demonstration: sample times (s, strictly increasing) and the D values at each.
#[derive(Clone, Debug, PartialEq)]
pub struct Demonstration {
    /// Sample times.
    pub t: Vec<f64>,
    /// `q[k]` is the D-vector at `t[k]`.
    pub q: Vec<Vec<f64>>,
}

/// Why demonstrations cannot be learned from.
#[derive(Clone, Debug, PartialEq)]
pub enum ProMpError {
    /// No demonstrations.
    NoDemonstrations,
    /// A demonstration with fewer samples than basis functions, or times that do not increase.
    BadDemonstration {
        /// Which one (0-based).
        index: usize,
        /// What is wrong.
        why: String,
    },
}

impl std::fmt::Display for ProMpError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ProMpError::NoDemonstrations => write!(f, "a ProMP needs at least one demonstration"),
            ProMpError::BadDemonstration { index, why } => write!(f, "demonstration {}: {why}", index + 1),
        }
    }
}

impl std::error::Error for ProMpError {}

/// A ProMP: the basis and the Gaussian over its weights.
#[derive(Clone, Debug, PartialEq)]
pub struct ProMp {
    dofs: usize,
    basis: Basis,
    /// μ_w (KD).
    pub mean: DVector<f64>,
    /// Σ_w (KD × KD).
    pub cov: DMatrix<f64>,
}

impl ProMp {
    /// A primitive from a weight distribution (checked for shape by the caller).
    pub fn from_weights(dofs: usize, basis: Basis, mean: DVector<f64>, cov: DMatrix<f64>) -> ProMp {
        ProMp { dofs, basis, mean, cov }
    }

    /// Learn from demonstrations of `dofs` values each: every demonstration's phase is its own
    /// time normalised to [0, 1]; weights by ridge regression (λ = [`RIDGE`]); μ_w their mean
    /// and Σ_w their unbiased covariance (λ_Σ I with one demonstration).
    pub fn learn(demos: &[Demonstration], dofs: usize, k: usize) -> Result<ProMp, ProMpError> {
        if demos.is_empty() {
            return Err(ProMpError::NoDemonstrations);
        }
        let basis = Basis::new(k);
        let k = basis.len();
        let kd = k * dofs;
        let mut weights = Vec::with_capacity(demos.len());
        for (index, d) in demos.iter().enumerate() {
            let bad = |why: String| ProMpError::BadDemonstration { index, why };
            if d.t.len() != d.q.len() {
                return Err(bad(format!("{} times but {} samples", d.t.len(), d.q.len())));
            }
            if d.t.len() < k {
                return Err(bad(format!(
                    "{} samples, fewer than the {k} basis functions",
                    d.t.len()
                )));
            }
            if d.t.iter().any(|t| !t.is_finite()) || d.t.windows(2).any(|w| w[1] <= w[0]) {
                return Err(bad("sample times must be finite and strictly increasing".into()));
            }
            if let Some(j) =
                d.q.iter()
                    .position(|q| q.len() != dofs || q.iter().any(|v| !v.is_finite()))
            {
                return Err(bad(format!("sample {} is not {dofs} finite values", j + 1)));
            }
            let (t0, t1) = (d.t[0], d.t[d.t.len() - 1]);
            // Φ (n × K) is shared by the D degrees of freedom (Ψ is block diagonal), so the
            // ridge regression splits into D regressions on one K × K system.
            let n = d.t.len();
            let mut phi = DMatrix::zeros(n, k);
            let mut row = vec![0.0; k];
            for (i, t) in d.t.iter().enumerate() {
                basis.eval_into((t - t0) / (t1 - t0), &mut row);
                for j in 0..k {
                    phi[(i, j)] = row[j];
                }
            }
            let gram = phi.tr_mul(&phi) + DMatrix::identity(k, k) * RIDGE;
            let solve = solver(&gram);
            let mut w = DVector::zeros(kd);
            for dof in 0..dofs {
                let y = DVector::from_iterator(n, d.q.iter().map(|q| q[dof]));
                let wd = &solve * phi.tr_mul(&y);
                w.rows_mut(dof * k, k).copy_from(&wd);
            }
            weights.push(w);
        }
        let nd = weights.len() as f64;
        let mean = weights.iter().fold(DVector::zeros(kd), |a, w| a + w) / nd;
        let cov = if weights.len() == 1 {
            DMatrix::identity(kd, kd) * SINGLE_DEMO_COVARIANCE
        } else {
            let mut c = DMatrix::zeros(kd, kd);
            for w in &weights {
                let e = w - &mean;
                c += &e * e.transpose();
            }
            c / (nd - 1.0)
        };
        Ok(ProMp { dofs, basis, mean, cov })
    }

    /// D.
    pub fn dofs(&self) -> usize {
        self.dofs
    }

    /// The basis.
    pub fn basis(&self) -> &Basis {
        &self.basis
    }

    /// The mean Ψ_z μ_w at phase z, into `out` (length D).
    pub fn mean_into(&self, z: f64, phi: &mut [f64], out: &mut [f64]) {
        let k = self.basis.len();
        self.basis.eval_into(z, phi);
        for (d, o) in out.iter_mut().enumerate() {
            *o = (0..k).map(|j| phi[j] * self.mean[d * k + j]).sum();
        }
    }

    /// The mean at phase z.
    pub fn mean_at(&self, z: f64) -> Vec<f64> {
        let mut phi = vec![0.0; self.basis.len()];
        let mut out = vec![0.0; self.dofs];
        self.mean_into(z, &mut phi, &mut out);
        out
    }

    /// The covariance Ψ_z Σ_w Ψ_zᵀ (D × D) at phase z.
    pub fn cov_at(&self, z: f64) -> DMatrix<f64> {
        let phi = DVector::from_vec(self.basis.eval(z));
        let sp = self.cov_times_psi_t(&phi);
        self.psi_times(&phi, &sp)
    }

    /// Σ_w Ψᵀ (KD × D): column d is Σ_w's K columns of block d times φ.
    fn cov_times_psi_t(&self, phi: &DVector<f64>) -> DMatrix<f64> {
        let k = self.basis.len();
        let mut out = DMatrix::zeros(self.cov.nrows(), self.dofs);
        for d in 0..self.dofs {
            let col = self.cov.columns(d * k, k) * phi;
            out.set_column(d, &col);
        }
        out
    }

    /// Ψ M for M with KD rows (D × M's columns): row block d of M times φᵀ.
    fn psi_times(&self, phi: &DVector<f64>, m: &DMatrix<f64>) -> DMatrix<f64> {
        let k = self.basis.len();
        let mut out = DMatrix::zeros(self.dofs, m.ncols());
        for d in 0..self.dofs {
            let row = phi.transpose() * m.rows(d * k, k);
            out.set_row(d, &row);
        }
        out
    }

    /// The primitive conditioned on passing through `q` (D values) at phase `z` with
    /// observation covariance `sigma` (D × D; [`VIA_POINT_COVARIANCE`]·I when `None`):
    /// L = Σ_w Ψᵀ(Σ* + Ψ Σ_w Ψᵀ)⁻¹, μ_w* = μ_w + L(q − Ψ μ_w), Σ_w* = Σ_w − L Ψ Σ_w. A singular
    /// D × D system is inverted by its pseudo-inverse.
    pub fn condition(&self, z: f64, q: &[f64], sigma: Option<&DMatrix<f64>>) -> ProMp {
        let mut out = self.clone();
        out.condition_in_place(z, q, sigma);
        out
    }

    /// [`ProMp::condition`] on `self`. Several via points are applied one after another
    /// (the same as conditioning on them stacked).
    pub fn condition_in_place(&mut self, z: f64, q: &[f64], sigma: Option<&DMatrix<f64>>) {
        let phi = DVector::from_vec(self.basis.eval(z));
        let sp = self.cov_times_psi_t(&phi); // Σ_w Ψᵀ, KD × D; Ψ Σ_w = spᵀ (Σ_w symmetric)
        let mut s = self.psi_times(&phi, &sp);
        match sigma {
            Some(m) if m.nrows() == self.dofs && m.ncols() == self.dofs => s += m,
            _ => {
                for d in 0..self.dofs {
                    s[(d, d)] += VIA_POINT_COVARIANCE;
                }
            }
        }
        let inv = solver(&s);
        let l = &sp * inv; // KD × D
        let mut mean_q = vec![0.0; self.dofs];
        let mut scratch = vec![0.0; self.basis.len()];
        self.mean_into(z, &mut scratch, &mut mean_q);
        let innovation = DVector::from_iterator(self.dofs, q.iter().zip(&mean_q).map(|(a, b)| a - b));
        self.mean += &l * innovation;
        self.cov -= &l * sp.transpose();
        // Keep Σ_w exactly symmetric: the subtraction's rounding would otherwise make it
        // drift from symmetry over many via points.
        let n = self.cov.nrows();
        for i in 0..n {
            for j in 0..i {
                let v = 0.5 * (self.cov[(i, j)] + self.cov[(j, i)]);
                self.cov[(i, j)] = v;
                self.cov[(j, i)] = v;
            }
        }
    }
}

/// The inverse of a symmetric positive semi-definite system: its Cholesky inverse, or the
/// pseudo-inverse when it is singular (docs/algorithms.md §4).
fn solver(a: &DMatrix<f64>) -> DMatrix<f64> {
    if let Some(c) = a.clone().cholesky() {
        let inv = c.inverse();
        if inv.iter().all(|v| v.is_finite()) {
            return inv;
        }
    }
    a.clone()
        .pseudo_inverse(1e-12 * a.norm().max(f64::MIN_POSITIVE))
        .unwrap_or_else(|_| DMatrix::zeros(a.nrows(), a.ncols()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/algorithms.md §4's sanity example: D = 1, K = 5, t = linspace(0, 1, 101),
    /// demonstrations (1 + 0.1 n) sin(π t), n = 0..4 (numbers from movement-primitives 0.9.1).
    fn sine_demos() -> Vec<Demonstration> {
        let t: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
        (0..5)
            .map(|n| Demonstration {
                t: t.clone(),
                q: t.iter()
                    .map(|t| vec![(1.0 + 0.1 * n as f64) * (std::f64::consts::PI * t).sin()])
                    .collect(),
            })
            .collect()
    }

    fn close(a: &[f64], b: &[f64], tol: f64) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < tol, "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn the_basis_matches_movement_primitives() {
        assert!((Basis::new(10).width() - 0.0035046).abs() < 1e-7);
        assert!((Basis::new(5).width() - 0.0140184).abs() < 1e-7);
        close(
            &Basis::new(5).eval(0.5),
            &[0.000110, 0.088534, 0.822711, 0.088534, 0.000110],
            1e-6,
        );
        let s: f64 = Basis::new(7).eval(0.37).iter().sum();
        assert!((s - 1.0).abs() < 1e-15);
    }

    #[test]
    fn learning_matches_the_sanity_example() {
        let demos = sine_demos();
        let one = ProMp::learn(&demos[..1], 1, 5).unwrap();
        close(
            one.mean.as_slice(),
            &[-0.024468, 0.760162, 1.069783, 0.760162, -0.024468],
            1e-6,
        );
        let p = ProMp::learn(&demos, 1, 5).unwrap();
        close(
            p.mean.as_slice(),
            &[-0.029361, 0.912194, 1.283740, 0.912194, -0.029361],
            1e-6,
        );
        // Σ_w is rank one: the demonstrations are scaled copies of one shape.
        let eig = p.cov.clone().symmetric_eigen().eigenvalues;
        let mut e: Vec<f64> = eig.iter().copied().collect();
        e.sort_by(|a, b| b.total_cmp(a));
        assert!((e[0] - 0.057533).abs() < 1e-6, "{e:?}");
        assert!(e[1].abs() < 1e-9, "{e:?}");
        let zs = [0.0, 0.25, 0.5, 0.75, 1.0];
        let mean: Vec<f64> = zs.iter().map(|&z| p.mean_at(z)[0]).collect();
        close(&mean, &[0.062265, 0.861723, 1.217661, 0.861723, 0.062265], 1e-6);
        let var: Vec<f64> = zs.iter().map(|&z| p.cov_at(z)[(0, 0)]).collect();
        close(&var, &[6.731e-5, 0.0128918, 0.0257413, 0.0128918, 6.731e-5], 1e-7);
    }

    #[test]
    fn conditioning_matches_the_sanity_example() {
        let p = ProMp::learn(&sine_demos(), 1, 5).unwrap();
        let c = p.condition(0.5, &[2.0], None);
        let zs = [0.0, 0.25, 0.5, 0.75, 1.0];
        let mean: Vec<f64> = zs.iter().map(|&z| c.mean_at(z)[0]).collect();
        close(&mean, &[0.102269, 1.415353, 1.999970, 1.415353, 0.102269], 1e-6);
        assert!((c.cov_at(0.5)[(0, 0)] - 1.0e-6).abs() < 1e-9);
    }

    #[test]
    fn conditioning_one_dof_leaves_an_uncorrelated_dof_alone() {
        // Two dofs learned from independent variations: conditioning dof 0 moves dof 0's mean
        // through the point and leaves dof 1's (whose weights do not covary with dof 0's).
        let t: Vec<f64> = (0..=50).map(|i| i as f64 / 50.0).collect();
        let demos: Vec<Demonstration> = (0..4)
            .map(|n| {
                let (a, b) = ([0.0, 0.2, 0.0, 0.2][n], [0.0, 0.0, 0.3, 0.3][n]);
                Demonstration {
                    t: t.clone(),
                    q: t.iter().map(|t| vec![a + t, b - t]).collect(),
                }
            })
            .collect();
        let p = ProMp::learn(&demos, 2, 6).unwrap();
        let c = p.condition(
            1.0,
            &[1.5, 0.0],
            Some(&DMatrix::from_diagonal(&DVector::from_vec(vec![1e-6, 1e6]))),
        );
        assert!((c.mean_at(1.0)[0] - 1.5).abs() < 1e-3, "{:?}", c.mean_at(1.0));
        assert!((c.mean_at(0.3)[1] - p.mean_at(0.3)[1]).abs() < 1e-3);
    }

    #[test]
    fn bad_demonstrations_are_refused() {
        assert_eq!(ProMp::learn(&[], 1, 5), Err(ProMpError::NoDemonstrations));
        let short = Demonstration {
            t: vec![0.0, 1.0],
            q: vec![vec![0.0], vec![1.0]],
        };
        assert!(matches!(
            ProMp::learn(&[short], 1, 5),
            Err(ProMpError::BadDemonstration { index: 0, .. })
        ));
        let back = Demonstration {
            t: vec![0.0, 0.5, 0.4, 0.8, 1.0],
            q: vec![vec![0.0]; 5],
        };
        assert!(ProMp::learn(&[back], 1, 5).is_err());
        let nan = Demonstration {
            t: vec![0.0, 0.2, 0.4, 0.8, 1.0],
            q: vec![vec![f64::NAN]; 5],
        };
        assert!(ProMp::learn(&[nan], 1, 5).is_err());
    }
}
