//! The time-based left-to-right HMM of S0 (docs/algorithms.md §2): Gaussian emissions over
//! observations o_t = [t, x, ẋ, f], k-bins initialisation, scaled forward–backward,
//! Baum–Welch over all stored demonstrations (warm-started), Viterbi (batch and online), GMR
//! on time for the short-term prediction, and the certainty γ the homotopy fusion uses.
//!
//! Densities are evaluated in the log domain through a Cholesky factor (nalgebra), and so
//! is the forward–backward pass, so an observation far from every state (or best explained
//! by a state the chain cannot reach yet) neither underflows nor overflows.

pub use super::gaussian::Gaussian;
use nalgebra::{DMatrix, DVector};

/// Why a model could not be made or trained.
#[derive(Clone, Debug, PartialEq)]
pub enum HmmError {
    /// A demonstration has fewer samples than the model has states.
    TooShort {
        /// Its samples.
        samples: usize,
        /// The states.
        states: usize,
    },
    /// No demonstration, or observations of different lengths.
    Shape(String),
}

impl std::fmt::Display for HmmError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HmmError::TooShort { samples, states } => write!(
                f,
                "a demonstration of {samples} samples cannot train {states} states (k-bins needs one sample per state)"
            ),
            HmmError::Shape(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for HmmError {}

/// A left-to-right HMM.
#[derive(Clone, Debug)]
pub struct Hmm {
    /// Initial distribution (e_1 for left-to-right).
    pub pi: DVector<f64>,
    /// Transitions.
    pub a: DMatrix<f64>,
    /// Emissions.
    pub states: Vec<Gaussian>,
    /// Covariance regularisation ε_reg.
    pub reg: f64,
}

/// What one Baum–Welch pass saw.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Total log-likelihood of the demonstrations before the update.
    pub log_likelihood: f64,
}

struct Posteriors {
    gamma: Vec<DVector<f64>>,
    xi_sum: DMatrix<f64>,
    log_likelihood: f64,
}

impl Hmm {
    /// A model from its parameters.
    pub fn new(pi: DVector<f64>, a: DMatrix<f64>, states: Vec<Gaussian>, reg: f64) -> Hmm {
        Hmm { pi, a, states, reg }
    }

    /// Number of states.
    pub fn n(&self) -> usize {
        self.states.len()
    }

    /// k-bins initialisation of an `n`-state left-to-right model (docs/algorithms.md §2).
    pub fn kbins(demos: &[Vec<DVector<f64>>], n: usize, reg: f64) -> Result<Hmm, HmmError> {
        let d = demos
            .first()
            .and_then(|o| o.first())
            .map(|o| o.len())
            .ok_or_else(|| HmmError::Shape("no demonstration".into()))?;
        if let Some(o) = demos.iter().find(|o| o.len() < n) {
            return Err(HmmError::TooShort {
                samples: o.len(),
                states: n,
            });
        }
        if demos.iter().flatten().any(|o| o.len() != d) {
            return Err(HmmError::Shape("observations of different lengths".into()));
        }
        let mut bins: Vec<Vec<&DVector<f64>>> = vec![Vec::new(); n];
        for o in demos {
            for (t, x) in o.iter().enumerate() {
                bins[(t * n / o.len()).min(n - 1)].push(x);
            }
        }
        let states = bins
            .iter()
            .map(|b| {
                let m = b.iter().fold(DVector::zeros(d), |acc, x| acc + *x) / b.len() as f64;
                let mut s = DMatrix::zeros(d, d);
                for x in b {
                    let e = *x - &m;
                    s += &e * e.transpose();
                }
                s /= b.len() as f64;
                s += DMatrix::identity(d, d) * reg;
                Gaussian::new(m, s, reg)
            })
            .collect();
        let mean_len = demos.iter().map(|o| o.len()).sum::<usize>() as f64 / demos.len() as f64;
        let stay = (1.0 - n as f64 / mean_len).clamp(0.0, 1.0);
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n {
            if i + 1 < n {
                a[(i, i)] = stay;
                a[(i, i + 1)] = 1.0 - stay;
            } else {
                a[(i, i)] = 1.0;
            }
        }
        let mut pi = DVector::zeros(n);
        pi[0] = 1.0;
        Ok(Hmm { pi, a, states, reg })
    }

    fn log_b(&self, o: &DVector<f64>) -> DVector<f64> {
        DVector::from_iterator(self.n(), self.states.iter().map(|g| g.log_pdf(o)))
    }

    /// Forward–backward of one sequence in the log domain (log-sum-exp at every step): the
    /// state that explains an observation best may be one the left-to-right chain cannot be
    /// in yet, and a scaled linear-domain pass then overflows its backward variables
    /// (β/ĉ with ĉ ≈ 0), which the shipped maze hit after a plan-initialised demonstration.
    fn posteriors(&self, obs: &[DVector<f64>]) -> Posteriors {
        let (n, tn) = (self.n(), obs.len());
        let log_a = self.a.map(|x| x.ln());
        // Zeros of A stay zero, so each state has few predecessors and successors (two in a
        // left-to-right chain): the sums run over those only.
        let preds: Vec<Vec<usize>> = (0..n)
            .map(|j| (0..n).filter(|&i| self.a[(i, j)] > 0.0).collect())
            .collect();
        let succs: Vec<Vec<usize>> = (0..n)
            .map(|i| (0..n).filter(|&j| self.a[(i, j)] > 0.0).collect())
            .collect();
        fn lse(xs: impl Iterator<Item = f64> + Clone) -> f64 {
            let m = xs.clone().fold(f64::NEG_INFINITY, f64::max);
            if m == f64::NEG_INFINITY {
                return m;
            }
            m + xs.map(|x| (x - m).exp()).sum::<f64>().ln()
        }
        let lbs: Vec<DVector<f64>> = obs.iter().map(|o| self.log_b(o)).collect();
        // Normalised log α̂_t (log-sum-exp over states = 0) and the normalisers c_t.
        let mut la: Vec<DVector<f64>> = Vec::with_capacity(tn);
        let mut c = Vec::with_capacity(tn);
        for t in 0..tn {
            let v = DVector::from_iterator(
                n,
                (0..n).map(|j| {
                    let prior = if t == 0 {
                        self.pi[j].ln()
                    } else {
                        lse(preds[j].iter().map(|&i| la[t - 1][i] + log_a[(i, j)]))
                    };
                    prior + lbs[t][j]
                }),
            );
            let ct = lse(v.iter().copied());
            la.push(v.map(|x| x - ct));
            c.push(ct);
        }
        let log_likelihood = c.iter().sum();
        let mut lbeta = vec![DVector::zeros(n); tn];
        for t in (0..tn.saturating_sub(1)).rev() {
            lbeta[t] = DVector::from_iterator(
                n,
                (0..n).map(|i| {
                    lse(succs[i]
                        .iter()
                        .map(|&j| log_a[(i, j)] + lbs[t + 1][j] + lbeta[t + 1][j]))
                        - c[t + 1]
                }),
            );
        }
        let gamma: Vec<DVector<f64>> = (0..tn).map(|t| (&la[t] + &lbeta[t]).map(|x| x.exp())).collect();
        let mut xi_sum = DMatrix::zeros(n, n);
        for t in 0..tn.saturating_sub(1) {
            for i in 0..n {
                if la[t][i] == f64::NEG_INFINITY {
                    continue;
                }
                for &j in &succs[i] {
                    let l = la[t][i] + log_a[(i, j)] + lbs[t + 1][j] + lbeta[t + 1][j] - c[t + 1];
                    if l > f64::NEG_INFINITY {
                        xi_sum[(i, j)] += l.exp();
                    }
                }
            }
        }
        Posteriors {
            gamma,
            xi_sum,
            log_likelihood,
        }
    }

    /// log P(O | λ).
    pub fn log_likelihood(&self, obs: &[DVector<f64>]) -> f64 {
        self.posteriors(obs).log_likelihood
    }

    /// One Baum–Welch update over all demonstrations (π stays e_1, zeros of A stay zero; a
    /// state with almost no occupancy keeps its parameters).
    pub fn baum_welch_step(&mut self, demos: &[Vec<DVector<f64>>]) -> Step {
        let (n, d) = (self.n(), self.states[0].mu.len());
        let mut xi = DMatrix::zeros(n, n);
        let mut occ_from = DVector::zeros(n); // Σ_{t<T} γ_t(i)
        let mut occ = DVector::zeros(n);
        let mut first = vec![DVector::zeros(d); n];
        let mut ll = 0.0;
        let posts: Vec<Posteriors> = demos.iter().map(|o| self.posteriors(o)).collect();
        for (o, p) in demos.iter().zip(&posts) {
            ll += p.log_likelihood;
            xi += &p.xi_sum;
            for (t, g) in p.gamma.iter().enumerate() {
                if t + 1 < o.len() {
                    occ_from += g;
                }
                occ += g;
                for i in 0..n {
                    first[i] += &o[t] * g[i];
                }
            }
        }
        for i in 0..n {
            if occ_from[i] > 1e-12 {
                for j in 0..n {
                    self.a[(i, j)] = xi[(i, j)] / occ_from[i];
                }
            }
            if occ[i] > 1e-12 {
                let mu = &first[i] / occ[i];
                let mut s = DMatrix::zeros(d, d);
                for (o, p) in demos.iter().zip(&posts) {
                    for (t, g) in p.gamma.iter().enumerate() {
                        let e = &o[t] - &mu;
                        s.ger(g[i], &e, &e, 1.0);
                    }
                }
                s /= occ[i];
                s += DMatrix::identity(d, d) * self.reg;
                self.states[i] = Gaussian::new(mu, s, self.reg);
            }
        }
        Step { log_likelihood: ll }
    }

    /// Baum–Welch to convergence: gain < 1e-4 after ≥ 5 iterations, or 100 iterations.
    /// Returns the final log-likelihood.
    pub fn fit(&mut self, demos: &[Vec<DVector<f64>>]) -> f64 {
        let mut last = f64::NEG_INFINITY;
        for it in 0..100 {
            let ll = self.baum_welch_step(demos).log_likelihood;
            if it >= 5 && ll - last < 1e-4 {
                break;
            }
            last = ll;
        }
        demos.iter().map(|o| self.log_likelihood(o)).sum()
    }

    /// The most likely state sequence and its log probability (ties: the smaller state).
    pub fn viterbi(&self, obs: &[DVector<f64>]) -> (Vec<usize>, f64) {
        let n = self.n();
        let log_a = self.a.map(|x| x.ln());
        let mut delta = self.pi.map(|x| x.ln()) + self.log_b(&obs[0]);
        let mut back: Vec<Vec<usize>> = Vec::new();
        for o in &obs[1..] {
            let lb = self.log_b(o);
            let mut next = DVector::from_element(n, f64::NEG_INFINITY);
            let mut arg = vec![0; n];
            for j in 0..n {
                for i in 0..n {
                    let v = delta[i] + log_a[(i, j)];
                    if v > next[j] {
                        next[j] = v;
                        arg[j] = i;
                    }
                }
                next[j] += lb[j];
            }
            back.push(arg);
            delta = next;
        }
        let mut q = (0..n).fold(0, |b, j| if delta[j] > delta[b] { j } else { b });
        let best = delta[q];
        let mut path = vec![q];
        for arg in back.iter().rev() {
            q = arg[q];
            path.push(q);
        }
        path.reverse();
        (path, best)
    }

    /// State occupancy ρ_i of demonstrations (what GMR weighs states by).
    pub fn occupancy(&self, demos: &[Vec<DVector<f64>>]) -> Vec<f64> {
        let mut occ = DVector::zeros(self.n());
        for o in demos {
            for g in self.posteriors(o).gamma {
                occ += g;
            }
        }
        let total = occ.sum();
        occ.iter().map(|x| x / total).collect()
    }

    /// GMR on the first coordinate (time): E[o_out | t = t_q] for the output coordinates
    /// `out`, states weighted by `rho` (log-sum-exp, so a query past the demonstrations falls
    /// onto the nearest state).
    pub fn gmr(&self, rho: &[f64], t_q: f64, out: &[usize]) -> DVector<f64> {
        let logs: Vec<f64> = self
            .states
            .iter()
            .zip(rho)
            .map(|(g, r)| {
                let (m, v) = (g.mu[0], g.sigma[(0, 0)]);
                r.ln() - 0.5 * ((2.0 * std::f64::consts::PI * v).ln() + (t_q - m) * (t_q - m) / v)
            })
            .collect();
        let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let w: Vec<f64> = logs.iter().map(|l| (l - top).exp()).collect();
        let total: f64 = w.iter().sum();
        let mut y = DVector::zeros(out.len());
        for (g, wi) in self.states.iter().zip(&w) {
            let h = wi / total;
            for (k, o) in out.iter().enumerate() {
                y[k] += h * (g.mu[*o] + g.sigma[(*o, 0)] / g.sigma[(0, 0)] * (t_q - g.mu[0]));
            }
        }
        y
    }

    /// The certainty γ = exp(−½ d²) of observation `o` in state `q`, d² the Mahalanobis
    /// distance with input weights `w` (docs/algorithms.md §2 [RECONSTRUCTED]).
    pub fn certainty(&self, q: usize, o: &DVector<f64>, w: &[f64]) -> f64 {
        let g = &self.states[q];
        let sw = DVector::from_iterator(o.len(), w.iter().map(|x| x.sqrt()));
        let e = (o - &g.mu).component_mul(&sw);
        let d2 = e.dot(&g.chol.solve(&e));
        (-0.5 * d2).exp()
    }
}

/// Online Viterbi: the current most likely state after each observation, without
/// back-tracking (S0 runs it every control tick).
#[derive(Clone, Debug)]
pub struct OnlineViterbi {
    delta: Option<DVector<f64>>,
}

impl Default for OnlineViterbi {
    fn default() -> Self {
        Self::new()
    }
}

impl OnlineViterbi {
    /// Before the first observation.
    pub fn new() -> OnlineViterbi {
        OnlineViterbi { delta: None }
    }

    /// Adds an observation; returns the current state (ties: the smaller).
    pub fn push(&mut self, hmm: &Hmm, o: &DVector<f64>) -> usize {
        let lb = hmm.log_b(o);
        let n = hmm.n();
        let next = match &self.delta {
            None => hmm.pi.map(|x| x.ln()) + lb,
            Some(d) => DVector::from_iterator(
                n,
                (0..n).map(|j| {
                    (0..n)
                        .map(|i| d[i] + hmm.a[(i, j)].ln())
                        .fold(f64::NEG_INFINITY, f64::max)
                        + lb[j]
                }),
            ),
        };
        let q = (0..n).fold(0, |b, j| if next[j] > next[b] { j } else { b });
        self.delta = Some(next);
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g1(mu: f64, var: f64) -> Gaussian {
        Gaussian::new(DVector::from_element(1, mu), DMatrix::from_element(1, 1, var), 0.0)
    }

    fn seq(xs: &[f64]) -> Vec<DVector<f64>> {
        xs.iter().map(|x| DVector::from_element(1, *x)).collect()
    }

    // docs/algorithms.md §2's sanity numbers (hmmlearn and numpy).
    #[test]
    fn likelihood_and_viterbi() {
        let hmm = Hmm::new(
            DVector::from_vec(vec![1.0, 0.0]),
            DMatrix::from_row_slice(2, 2, &[0.9, 0.1, 0.0, 1.0]),
            vec![g1(0.0, 1.0), g1(5.0, 1.0)],
            0.0,
        );
        let o = seq(&[0.1, -0.3, 4.8, 5.2, 5.1]);
        assert!(
            (hmm.log_likelihood(&o) - -7.097628).abs() < 1e-6,
            "{}",
            hmm.log_likelihood(&o)
        );
        let (path, lp) = hmm.viterbi(&o);
        assert_eq!(path, vec![0, 0, 1, 1, 1]);
        assert!((lp - -7.097638).abs() < 1e-6, "{lp}");
        let mut online = OnlineViterbi::new();
        let states: Vec<usize> = o.iter().map(|x| online.push(&hmm, x)).collect();
        assert_eq!(states, vec![0, 0, 1, 1, 1]);
    }

    #[test]
    fn one_baum_welch_step() {
        let mut hmm = Hmm::new(
            DVector::from_vec(vec![1.0, 0.0]),
            DMatrix::from_row_slice(2, 2, &[0.5, 0.5, 0.0, 1.0]),
            vec![g1(0.0, 1.0), g1(4.0, 1.0)],
            0.0,
        );
        let demos = vec![seq(&[0.0, 0.2, 4.9, 5.1]), seq(&[-0.1, 0.1, 0.0, 5.0, 5.2])];
        let s = hmm.baum_welch_step(&demos);
        assert!((s.log_likelihood - -13.994012).abs() < 1e-6, "{}", s.log_likelihood);
        let near = |a: f64, b: f64| assert!((a - b).abs() < 1e-6, "{a} vs {b}");
        near(hmm.a[(0, 0)], 0.599828);
        near(hmm.a[(0, 1)], 0.400172);
        assert_eq!(hmm.a[(1, 0)], 0.0, "left-to-right zeros stay zero");
        near(hmm.states[0].mu[0], 0.039965);
        near(hmm.states[1].mu[0], 5.047346);
        near(hmm.states[0].sigma[(0, 0)], 0.010433);
        near(hmm.states[1].sigma[(0, 0)], 0.025530);
    }

    #[test]
    fn certainty_of_the_worked_example() {
        let mu = DVector::from_vec(vec![1.0, 0.5, 0.0, 2.0]);
        let sigma = DMatrix::from_diagonal(&DVector::from_vec(vec![0.04, 0.01, 0.0025, 1.0]));
        let hmm = Hmm::new(
            DVector::from_element(1, 1.0),
            DMatrix::identity(1, 1),
            vec![Gaussian::new(mu, sigma, 0.0)],
            0.0,
        );
        let o = DVector::from_vec(vec![1.1, 0.45, 0.05, 3.0]);
        assert!((hmm.states[0].mahalanobis2(&o) - 2.5).abs() < 1e-12);
        assert!((hmm.certainty(0, &o, &[1.0; 4]) - 0.286505).abs() < 1e-6);
    }

    #[test]
    fn gmr_between_two_symmetric_states() {
        // At t = 1 both states are equally likely; each predicts μ_x + Σ_xt/Σ_tt (t − μ_t):
        // 1 + 0.5·1 = 1.5 and 3 + (−0.5)(−1) = 3.5, so the blend is 2.5 (by hand).
        let s0 = Gaussian::new(
            DVector::from_vec(vec![0.0, 1.0]),
            DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.5, 1.0]),
            0.0,
        );
        let s1 = Gaussian::new(
            DVector::from_vec(vec![2.0, 3.0]),
            DMatrix::from_row_slice(2, 2, &[1.0, -0.5, -0.5, 1.0]),
            0.0,
        );
        let hmm = Hmm::new(
            DVector::from_vec(vec![1.0, 0.0]),
            DMatrix::identity(2, 2),
            vec![s0, s1],
            0.0,
        );
        let y = hmm.gmr(&[0.5, 0.5], 1.0, &[1]);
        assert!((y[0] - 2.5).abs() < 1e-12, "{y}");
        // Far past the demonstrations it falls onto the last state's regression.
        let y = hmm.gmr(&[0.5, 0.5], 50.0, &[1]);
        assert!((y[0] - (3.0 - 0.5 * 48.0)).abs() < 1e-9, "{y}");
    }

    #[test]
    fn kbins_then_fit_recovers_two_phases() {
        // Two demonstrations of [t, x]: x ≈ 0 for the first half, ≈ 1 for the second.
        let demo = |n: usize, off: f64| -> Vec<DVector<f64>> {
            (0..n)
                .map(|k| {
                    let t = k as f64 / n as f64;
                    DVector::from_vec(vec![t, if t < 0.5 { off } else { 1.0 + off }])
                })
                .collect()
        };
        let demos = vec![demo(40, 0.01), demo(50, -0.01)];
        let mut hmm = Hmm::kbins(&demos, 2, 1e-6).unwrap();
        let before: f64 = demos.iter().map(|o| hmm.log_likelihood(o)).sum();
        let after = hmm.fit(&demos);
        assert!(
            after >= before - 1e-9,
            "Baum–Welch never lowers the likelihood: {before} → {after}"
        );
        assert!(hmm.states[0].mu[1].abs() < 0.05 && (hmm.states[1].mu[1] - 1.0).abs() < 0.05);
        assert_eq!(
            Hmm::kbins(&[demo(3, 0.0)], 5, 1e-6).unwrap_err(),
            HmmError::TooShort { samples: 3, states: 5 }
        );
    }
}
