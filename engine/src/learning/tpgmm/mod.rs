//! S2's task-parameterised Gaussian mixture model (docs/algorithms.md §3): demonstrations
//! ξ_n = [t_n; y_n] seen from P frames {A_j, b_j}, k-means initialisation on the stacked
//! local observations, EM in the log domain (S2 eq. 3), the product of the frames' Gaussians
//! for new frames (S2 eq. 4, [`retrieval`]) and GMR on time (S2 eq. 5), plus the attractor
//! extraction of S2 eq. 2 ([`demo`]) and the versioned model file ([`file`]).
//!
//! Defaults are pbdlib's (`EM_tensorGMM`): EM regularisation 1e-8 I, initialisation
//! regularisation 1e-4 I, stop when the average log-likelihood gains less than 1e-5 after at
//! least 5 iterations, at most 100. k-means is seeded deterministically with the means of K
//! equal time bins [DECISION docs/algorithms.md §3: pbdlib seeds randomly], so a model is a
//! pure function of its demonstrations.

pub mod demo;
pub mod file;
pub mod retrieval;

pub use retrieval::{CovarianceMode, Gmm, Regression};

use super::gaussian::Gaussian;
use nalgebra::{DMatrix, DVector};

/// A frame of reference {A, b}: a local observation is A⁻¹(ξ − b).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The basis A (D × D).
    pub a: DMatrix<f64>,
    /// The origin b (D).
    pub b: DVector<f64>,
}

impl Frame {
    /// S2's frame on an object pose: A = blockdiag(1, R_z(yaw)), b = [0; origin] — time is
    /// untouched, so it is the same in every frame.
    pub fn object(origin: [f64; 3], yaw: f64) -> Frame {
        let (s, c) = yaw.sin_cos();
        let mut a = DMatrix::identity(4, 4);
        a[(1, 1)] = c;
        a[(1, 2)] = -s;
        a[(2, 1)] = s;
        a[(2, 2)] = c;
        Frame {
            a,
            b: DVector::from_vec(vec![0.0, origin[0], origin[1], origin[2]]),
        }
    }

    /// A⁻¹, or the pseudo-inverse when A is singular.
    fn inverse(&self) -> DMatrix<f64> {
        self.a.clone().try_inverse().unwrap_or_else(|| {
            self.a
                .clone()
                .pseudo_inverse(1e-12)
                .unwrap_or_else(|_| DMatrix::zeros(self.a.ncols(), self.a.nrows()))
        })
    }
}

/// One demonstration: its samples ξ_n = [t_n; y_n] and the frames it was shown in (constant
/// over the demonstration, as S2's start and target frames are).
#[derive(Clone, Debug)]
pub struct Demo {
    /// ξ_n, each of dimension D.
    pub data: Vec<DVector<f64>>,
    /// The P frames.
    pub frames: Vec<Frame>,
}

/// Why a model could not be trained.
#[derive(Clone, Debug, PartialEq)]
pub enum TpGmmError {
    /// No demonstrations, or fewer samples than states.
    TooFew {
        /// Samples over all demonstrations.
        samples: usize,
        /// States asked for.
        states: usize,
    },
    /// Demonstrations whose dimensions or frame counts differ.
    Shape(String),
    /// A sample or frame that is not finite.
    NotFinite(String),
}

impl std::fmt::Display for TpGmmError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TpGmmError::TooFew { samples, states } => {
                write!(
                    f,
                    "{samples} samples cannot train {states} states (k-means needs one sample per state)"
                )
            }
            TpGmmError::Shape(s) | TpGmmError::NotFinite(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for TpGmmError {}

/// How a model is fitted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitConfig {
    /// K, the number of components (S2: 5).
    pub states: usize,
    /// EM runs at least this many iterations (pbdlib: 5).
    pub min_iter: usize,
    /// And at most this many (pbdlib: 100).
    pub max_iter: usize,
    /// It stops once the average log-likelihood gains less than this (pbdlib: 1e-5).
    pub tol: f64,
    /// Added to every covariance in the M-step (pbdlib: 1e-8).
    pub reg: f64,
    /// Added to the k-means covariances (pbdlib: 1e-4).
    pub init_reg: f64,
}

impl Default for FitConfig {
    fn default() -> FitConfig {
        FitConfig {
            states: 5,
            min_iter: 5,
            max_iter: 100,
            tol: 1e-5,
            reg: 1e-8,
            init_reg: 1e-4,
        }
    }
}

/// A task-parameterised GMM: K components, each with a mean and covariance per frame.
#[derive(Clone, Debug, PartialEq)]
pub struct TpGmm {
    /// π_i.
    pub priors: Vec<f64>,
    /// μ_i^{(j)}, indexed `[i][j]`.
    pub mu: Vec<Vec<DVector<f64>>>,
    /// Σ_i^{(j)}, indexed `[i][j]`.
    pub sigma: Vec<Vec<DMatrix<f64>>>,
}

/// A fitted model and how the fit went.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The model.
    pub model: TpGmm,
    /// The average log-likelihood at each EM iteration (of the parameters that iteration
    /// started from, as pbdlib records it).
    pub log_likelihood: Vec<f64>,
    /// Lloyd iterations of the initialisation.
    pub kmeans_iterations: usize,
}

impl TpGmm {
    /// K.
    pub fn states(&self) -> usize {
        self.priors.len()
    }

    /// P.
    pub fn frames(&self) -> usize {
        self.mu.first().map_or(0, Vec::len)
    }

    /// D.
    pub fn dim(&self) -> usize {
        self.mu.first().and_then(|m| m.first()).map_or(0, |v| v.len())
    }
}

/// The local observations X_n^{(j)} of every sample, indexed `[n][j]`.
pub fn local_observations(demos: &[Demo]) -> Result<Vec<Vec<DVector<f64>>>, TpGmmError> {
    let first = demos.first().ok_or(TpGmmError::TooFew { samples: 0, states: 1 })?;
    let p = first.frames.len();
    let d = first.data.first().map_or(0, |x| x.len());
    if p == 0 || d == 0 {
        return Err(TpGmmError::Shape(
            "a demonstration needs at least one frame and one sample".into(),
        ));
    }
    let mut out = Vec::new();
    for (k, demo) in demos.iter().enumerate() {
        if demo.frames.len() != p {
            return Err(TpGmmError::Shape(format!(
                "demonstration {} has {} frames, the first has {p}",
                k + 1,
                demo.frames.len()
            )));
        }
        let mut inv = Vec::with_capacity(p);
        for (j, f) in demo.frames.iter().enumerate() {
            if f.a.shape() != (d, d) || f.b.len() != d {
                return Err(TpGmmError::Shape(format!(
                    "demonstration {}: frame {} is not {d}-dimensional",
                    k + 1,
                    j + 1
                )));
            }
            if f.a.iter().chain(f.b.iter()).any(|v| !v.is_finite()) {
                return Err(TpGmmError::NotFinite(format!(
                    "demonstration {}: frame {} is not finite",
                    k + 1,
                    j + 1
                )));
            }
            inv.push(f.inverse());
        }
        for (n, xi) in demo.data.iter().enumerate() {
            if xi.len() != d {
                return Err(TpGmmError::Shape(format!(
                    "demonstration {}: sample {} has {} values, not {d}",
                    k + 1,
                    n + 1,
                    xi.len()
                )));
            }
            if xi.iter().any(|v| !v.is_finite()) {
                return Err(TpGmmError::NotFinite(format!(
                    "demonstration {}: sample {} is not finite",
                    k + 1,
                    n + 1
                )));
            }
            out.push(demo.frames.iter().zip(&inv).map(|(f, ai)| ai * (xi - &f.b)).collect());
        }
    }
    Ok(out)
}

/// Fits a model: k-means on the stacked frames, then EM.
pub fn fit(demos: &[Demo], cfg: &FitConfig) -> Result<Fit, TpGmmError> {
    let x = local_observations(demos)?;
    if x.len() < cfg.states || cfg.states == 0 {
        return Err(TpGmmError::TooFew {
            samples: x.len(),
            states: cfg.states,
        });
    }
    let (init, kmeans_iterations) = kmeans_init(&x, cfg.states, cfg.init_reg);
    let (model, log_likelihood) = em(init, &x, cfg);
    Ok(Fit {
        model,
        log_likelihood,
        kmeans_iterations,
    })
}

/// The stacked observation Z_n = [X_n^{(1)}; …; X_n^{(P)}].
fn stacked(xn: &[DVector<f64>]) -> DVector<f64> {
    DVector::from_iterator(
        xn.iter().map(|v| v.len()).sum(),
        xn.iter().flat_map(|v| v.iter().copied()),
    )
}

/// Lloyd k-means on the stacked observations, seeded with the means of K equal time bins
/// (time is the first coordinate, the same in every frame); stops when no assignment
/// changes, at most 100 iterations. Returns the model (π = cluster fractions, each frame's
/// block of the cluster mean and of its covariance + `reg` I; a cluster of one sample gets
/// `reg` I alone) and the iterations run.
pub fn kmeans_init(x: &[Vec<DVector<f64>>], k: usize, reg: f64) -> (TpGmm, usize) {
    let z: Vec<DVector<f64>> = x.iter().map(|xn| stacked(xn)).collect();
    let dz = z[0].len();
    let t: Vec<f64> = x.iter().map(|xn| xn[0][0]).collect();
    let (lo, hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let width = (hi - lo).max(f64::MIN_POSITIVE);
    let bin = |v: f64| (((v - lo) / width * k as f64) as usize).min(k - 1);
    let mut centres = vec![DVector::zeros(dz); k];
    let mut counts = vec![0usize; k];
    for (zn, &tn) in z.iter().zip(&t) {
        let b = bin(tn);
        centres[b] += zn;
        counts[b] += 1;
    }
    for (c, &n) in centres.iter_mut().zip(&counts) {
        if n > 0 {
            *c /= n as f64;
        }
    }
    reseed_empty(&z, &mut centres, &counts, &vec![0; z.len()]);
    let mut assign = vec![usize::MAX; z.len()];
    let mut iterations = 0;
    for _ in 0..100 {
        iterations += 1;
        let mut changed = false;
        for (n, zn) in z.iter().enumerate() {
            let best = (0..k)
                .min_by(|&a, &b| {
                    (zn - &centres[a])
                        .norm_squared()
                        .total_cmp(&(zn - &centres[b]).norm_squared())
                })
                .unwrap_or(0);
            if assign[n] != best {
                assign[n] = best;
                changed = true;
            }
        }
        let mut sums = vec![DVector::zeros(dz); k];
        let mut counts = vec![0usize; k];
        for (zn, &a) in z.iter().zip(&assign) {
            sums[a] += zn;
            counts[a] += 1;
        }
        for i in 0..k {
            if counts[i] > 0 {
                centres[i] = &sums[i] / counts[i] as f64;
            }
        }
        if counts.contains(&0) {
            reseed_empty(&z, &mut centres, &counts, &assign);
            changed = true;
        }
        if !changed {
            break;
        }
    }
    let p = x[0].len();
    let n = z.len();
    let mut model = TpGmm {
        priors: vec![0.0; k],
        mu: vec![Vec::with_capacity(p); k],
        sigma: vec![Vec::with_capacity(p); k],
    };
    for i in 0..k {
        let members: Vec<usize> = (0..n).filter(|&m| assign[m] == i).collect();
        model.priors[i] = members.len() as f64 / n as f64;
        for j in 0..p {
            let d = x[0][j].len();
            let mut mu = DVector::zeros(d);
            for &m in &members {
                mu += &x[m][j];
            }
            let mut sigma = DMatrix::identity(d, d) * reg;
            if !members.is_empty() {
                mu /= members.len() as f64;
            }
            if members.len() > 1 {
                let mut s = DMatrix::zeros(d, d);
                for &m in &members {
                    let e = &x[m][j] - &mu;
                    s += &e * e.transpose();
                }
                sigma += s / members.len() as f64;
            }
            model.mu[i].push(mu);
            model.sigma[i].push(sigma);
        }
    }
    (model, iterations)
}

/// An empty cluster takes the sample farthest from its own centre (docs/algorithms.md §3).
fn reseed_empty(z: &[DVector<f64>], centres: &mut [DVector<f64>], counts: &[usize], assign: &[usize]) {
    let mut taken = Vec::new();
    for i in 0..centres.len() {
        if counts[i] > 0 {
            continue;
        }
        let far = (0..z.len()).filter(|m| !taken.contains(m)).max_by(|&a, &b| {
            let da = (&z[a] - &centres[assign[a].min(centres.len() - 1)]).norm_squared();
            let db = (&z[b] - &centres[assign[b].min(centres.len() - 1)]).norm_squared();
            da.total_cmp(&db)
        });
        if let Some(m) = far {
            centres[i] = z[m].clone();
            taken.push(m);
        }
    }
}

/// log Σ exp.
pub(crate) fn log_sum_exp(v: &[f64]) -> f64 {
    let top = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return top;
    }
    top + v.iter().map(|x| (x - top).exp()).sum::<f64>().ln()
}

/// EM from `init` (S2 eq. 3) in the log domain: per iteration an E-step with the current
/// parameters (its average log-likelihood recorded), then the M-step. pbdlib's stopping rule.
pub fn em(init: TpGmm, x: &[Vec<DVector<f64>>], cfg: &FitConfig) -> (TpGmm, Vec<f64>) {
    let mut model = init;
    let k = model.states();
    let p = model.frames();
    let n = x.len();
    let mut history = Vec::new();
    let mut log_gamma = vec![vec![0.0; k]; n];
    for iter in 0..cfg.max_iter {
        // E-step.
        let comps: Vec<Vec<Gaussian>> = (0..k)
            .map(|i| {
                (0..p)
                    .map(|j| Gaussian::new(model.mu[i][j].clone(), model.sigma[i][j].clone(), cfg.reg))
                    .collect()
            })
            .collect();
        let mut ll = 0.0;
        for (xn, lg) in x.iter().zip(log_gamma.iter_mut()) {
            for i in 0..k {
                lg[i] = model.priors[i].ln() + (0..p).map(|j| comps[i][j].log_pdf(&xn[j])).sum::<f64>();
            }
            let z = log_sum_exp(lg);
            ll += z;
            for v in lg.iter_mut() {
                *v -= z;
            }
        }
        ll /= n as f64;
        history.push(ll);
        // M-step.
        for i in 0..k {
            let g: Vec<f64> = log_gamma.iter().map(|lg| lg[i].exp()).collect();
            let total: f64 = g.iter().sum::<f64>().max(f64::MIN_POSITIVE);
            model.priors[i] = total / n as f64;
            for j in 0..p {
                let d = x[0][j].len();
                let mut mu = DVector::zeros(d);
                for (xn, gn) in x.iter().zip(&g) {
                    mu.axpy(*gn, &xn[j], 1.0);
                }
                mu /= total;
                let mut s = DMatrix::identity(d, d) * cfg.reg;
                for (xn, gn) in x.iter().zip(&g) {
                    let e = &xn[j] - &mu;
                    s.ger(*gn / total, &e, &e, 1.0);
                }
                model.mu[i][j] = mu;
                model.sigma[i][j] = s;
            }
        }
        if iter + 1 >= cfg.min_iter
            && history.len() >= 2
            && history[history.len() - 1] - history[history.len() - 2] < cfg.tol
        {
            break;
        }
    }
    (model, history)
}
