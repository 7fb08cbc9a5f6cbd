//! S0's learner in a control loop (docs/algorithms.md §2): what it keeps from trial to trial
//! ([`Memory`]: the demonstrations and the model trained on them) and what it does in a
//! trial ([`Learner`]: online Viterbi, GMR one look-ahead ahead, u_learn of S0 eq. 3, the
//! certainty γ, and the recording of this trial as the next demonstration).
//!
//! Observations are o = [t, x, y, ẋ, ẏ, f_x, f_y] (d = 2): time since the trial's start, the
//! object position the robot knows, the gripper velocity and the human handle force it
//! measures. Demonstrations are stored at [`DEMO_RATE`] [DECISION: S0 does not give the
//! rate; 25 Hz, a sample every 0.5–1 mm of the path, keeps EM after five trials short] and end where the object
//! last moved faster than 2 % of its top speed (the rest is the dyad waiting at the goal,
//! which would only lengthen the last state). The prediction's time t + Δ is clamped to the
//! longest demonstration [DECISION: GMR's regression term extrapolates linearly in time;
//! past the end of what was demonstrated it moves the predicted position away at the last
//! state's speed, and `dyad run scenarios/maze/mcdm.yaml` without the clamp measured a
//! 177 N pull six seconds after the demonstration ended].

use crate::learning::thmm::{Hmm, HmmError, OnlineViterbi};
use nalgebra::DVector;

/// Rate demonstrations are stored at (Hz).
pub const DEMO_RATE: f64 = 25.0;
/// Covariance regularisation ε_reg (SI units, docs/algorithms.md §2).
pub const REG: f64 = 1e-6;
/// Observation dimension: t, x, y, ẋ, ẏ, f_x, f_y.
pub const DIM: usize = 7;

/// A trained model: the HMM and the state occupancies GMR weighs by.
#[derive(Clone, Debug)]
pub struct Model {
    /// The HMM.
    pub hmm: Hmm,
    /// ρ_i.
    pub rho: Vec<f64>,
    /// The log-likelihood of the demonstrations after the last EM.
    pub log_likelihood: f64,
    /// The longest demonstration's duration (s): GMR is not asked past it.
    pub t_max: f64,
}

/// What the learner carries from one trial to the next.
#[derive(Clone, Debug, Default)]
pub struct Memory {
    /// The demonstrations so far (each at [`DEMO_RATE`]).
    pub demos: Vec<Vec<DVector<f64>>>,
    /// The model trained on them (none before the first).
    pub model: Option<Model>,
}

impl Memory {
    /// Adds a demonstration and re-trains: k-bins then Baum–Welch for the first, Baum–Welch
    /// warm-started from the previous model after that (S0 §II-C).
    pub fn learn(&mut self, demo: Vec<DVector<f64>>, states: usize) -> Result<(), HmmError> {
        if demo.len() < states {
            return Err(HmmError::TooShort {
                samples: demo.len(),
                states,
            });
        }
        self.demos.push(demo);
        let mut hmm = match self.model.take() {
            Some(m) => m.hmm,
            None => Hmm::kbins(&self.demos, states, REG)?,
        };
        let log_likelihood = hmm.fit(&self.demos);
        let rho = hmm.occupancy(&self.demos);
        let t_max = self
            .demos
            .iter()
            .filter_map(|d| d.last().map(|o| o[0]))
            .fold(0.0, f64::max);
        self.model = Some(Model {
            hmm,
            rho,
            log_likelihood,
            t_max,
        });
        Ok(())
    }
}

/// Cuts a recording where the object last moved faster than 2 % of its top speed.
pub fn trim(mut demo: Vec<DVector<f64>>) -> Vec<DVector<f64>> {
    let speed = |o: &DVector<f64>| o[3].hypot(o[4]);
    let top = demo.iter().map(speed).fold(0.0, f64::max);
    if top > 0.0
        && let Some(last) = demo.iter().rposition(|o| speed(o) > 0.02 * top)
    {
        demo.truncate(last + 1);
    }
    demo
}

/// The learner of one trial.
pub struct Learner {
    states: usize,
    lookahead: f64,
    kp: f64,
    kd: f64,
    stride: u64,
    tick: u64,
    recording: Vec<DVector<f64>>,
    viterbi: OnlineViterbi,
    memory: Memory,
    weights: Vec<f64>,
    /// Viterbi state this tick.
    pub state: usize,
    /// Certainty γ this tick (0 without a model).
    pub certainty: f64,
}

/// What the learner says this tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Advice {
    /// u_learn (N), zero without a model.
    pub force: [f64; 2],
    /// γ.
    pub certainty: f64,
    /// Whether a model exists.
    pub trained: bool,
}

impl Learner {
    /// A learner for a trial at control period `dt`, starting from `memory`.
    pub fn new(states: usize, lookahead: f64, kp: f64, kd: f64, dt: f64, memory: Memory) -> Learner {
        Learner {
            states,
            lookahead,
            kp,
            kd,
            stride: ((1.0 / (DEMO_RATE * dt)).round() as u64).max(1),
            tick: 0,
            recording: Vec::new(),
            viterbi: OnlineViterbi::new(),
            memory,
            weights: vec![1.0; DIM],
            state: 0,
            certainty: 0.0,
        }
    }

    /// Whether a model exists.
    pub fn trained(&self) -> bool {
        self.memory.model.is_some()
    }

    /// One control tick: t since the trial's start (s), position (m), velocity (m/s), human
    /// force (N).
    pub fn step(&mut self, t: f64, x: [f64; 2], v: [f64; 2], f: [f64; 2]) -> Advice {
        let o = DVector::from_column_slice(&[t, x[0], x[1], v[0], v[1], f[0], f[1]]);
        let record = self.tick.is_multiple_of(self.stride);
        self.tick += 1;
        let advice = match &self.memory.model {
            None => Advice {
                force: [0.0; 2],
                certainty: 0.0,
                trained: false,
            },
            Some(m) => {
                let q = self.viterbi.push(&m.hmm, &o);
                let y = m.hmm.gmr(&m.rho, (t + self.lookahead).min(m.t_max), &[1, 2, 3, 4]);
                let u = [
                    self.kp * (y[0] - x[0]) + self.kd * (y[2] - v[0]),
                    self.kp * (y[1] - x[1]) + self.kd * (y[3] - v[1]),
                ];
                self.state = q;
                self.certainty = m.hmm.certainty(q, &o, &self.weights);
                Advice {
                    force: u,
                    certainty: self.certainty,
                    trained: true,
                }
            }
        };
        if record {
            self.recording.push(o);
        }
        advice
    }

    /// The end of the trial: this trial becomes a demonstration and the model is re-trained.
    /// A trial too short to train the states leaves the memory as it was.
    pub fn finish(mut self) -> Memory {
        let demo = trim(std::mem::take(&mut self.recording));
        let before = self.memory.clone();
        match self.memory.learn(demo, self.states) {
            Ok(()) => self.memory,
            Err(_) => before,
        }
    }
}
