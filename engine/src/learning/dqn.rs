//! S4's intent engine: a deep Q-network that moves an end-effector position toward the
//! nearest phase of any candidate trajectory in axis-aligned steps (S4 §III-C, eqs. 8–10;
//! docs/algorithms.md §8.5).
//!
//! - **Environment.** The state is the end-effector position s, scaled to [−1, 1] over the
//!   training box; the six actions are steps of δ = 1 cm along ±x, ±y, ±z; the reward of a
//!   step is eq. 8's r = −min_z d(s', FK(Ψ_z μ_w)) over every candidate's phase points, in
//!   units of 10 cm [DECISION: a scale of the reward, which leaves the optimal policy as it
//!   is and keeps Q-values near 1]; an episode ends when s' is within one step δ of a phase
//!   point [DECISION: S4's "reaches one phase"; the oracle's tighter r = 0 box of ±δ/2 per
//!   axis left the greedy policy stepping back and forth beside the path, 90 % agreement
//!   against 97 %] or after [`Config::max_steps`]; episodes start uniformly in the training
//!   box (S4: "randomly distributed in the workspace").
//! - **Learning.** A 3 → 64 → 64 → 6 ReLU network (S4 does not give its size [DECISION]),
//!   ε-greedy from 1 to 0.05 over the first half of the steps, experience replay of the last
//!   20,000 transitions sampled uniformly in minibatches of 64, Q-targets r + γ max_a Q̄(s', a)
//!   from a target network copied every 250 updates (S4 eq. 9's target, eq. 10's mean-squared
//!   loss), Adam (no weight decay) at 10⁻³, γ = 0.9. Trained on candle's CPU tensors
//!   (`candle-core`, `candle-nn`); weights are drawn from the run's own seeded stream, so the
//!   same seed trains the same network.
//! - **Reading an intent.** From s the greedy policy is rolled out for at most N steps (the
//!   guidance threshold) until it is within a step of a phase point: the candidate of the
//!   nearest such point is the intent, the steps taken are r, and its first step gives
//!   s_{t+1}. A rollout that reaches nothing within N
//!   steps names no intent (the guidance would be zero there anyway). Inference runs on the
//!   exported weights in plain arithmetic, not through tensors: a forward pass is a few
//!   thousand multiply-adds.

use crate::controllers::guidance::oracle::{Candidate, Intent, STEP};
use crate::math::V3;
use candle_core::{DType, Device, Tensor, Var};
use candle_nn::{Linear, Module, Optimizer, ParamsAdamW};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The six actions: steps of δ along ±x, ±y, ±z.
pub const ACTIONS: [V3; 6] = [
    V3::new(STEP, 0.0, 0.0),
    V3::new(-STEP, 0.0, 0.0),
    V3::new(0.0, STEP, 0.0),
    V3::new(0.0, -STEP, 0.0),
    V3::new(0.0, 0.0, STEP),
    V3::new(0.0, 0.0, -STEP),
];
/// The reward's unit (m).
const REWARD_UNIT: f64 = 0.1;

/// Training parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Hidden units per layer.
    pub hidden: usize,
    /// Environment steps in all.
    pub steps: usize,
    /// Longest episode.
    pub max_steps: usize,
    /// γ.
    pub gamma: f64,
    /// Adam's learning rate.
    pub learning_rate: f64,
    /// Minibatch size.
    pub batch: usize,
    /// Replay capacity.
    pub replay: usize,
    /// Updates between target-network copies.
    pub target_every: usize,
    /// Steps before learning starts.
    pub warmup: usize,
    /// The seed of the weights, the episodes and the replay.
    pub seed: u64,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            hidden: 64,
            steps: 30_000,
            max_steps: 60,
            gamma: 0.9,
            learning_rate: 1e-3,
            batch: 64,
            replay: 20_000,
            target_every: 250,
            warmup: 1_000,
            seed: 0,
        }
    }
}

/// Why training failed.
#[derive(Debug)]
pub struct DqnError(pub String);

impl std::fmt::Display for DqnError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the intent network: {}", self.0)
    }
}

impl std::error::Error for DqnError {}

impl From<candle_core::Error> for DqnError {
    fn from(e: candle_core::Error) -> Self {
        DqnError(e.to_string())
    }
}

/// A trained network: its weights, and the box its inputs are scaled over.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Network {
    /// Per layer: weights (out × in, row-major) and biases.
    pub layers: Vec<(Vec<f32>, Vec<f32>)>,
    /// Layer widths, input first (3, hidden, hidden, 6).
    pub widths: Vec<usize>,
    /// The training box's centre (m).
    pub centre: [f64; 3],
    /// Its half extents (m).
    pub half: [f64; 3],
}

impl Network {
    fn input(&self, s: V3) -> [f32; 3] {
        std::array::from_fn(|a| ((s[a] - self.centre[a]) / self.half[a]) as f32)
    }

    /// Q(s, ·).
    pub fn q(&self, s: V3) -> [f64; 6] {
        let mut x: Vec<f32> = self.input(s).to_vec();
        for (l, (w, b)) in self.layers.iter().enumerate() {
            let n_in = self.widths[l];
            let mut y = b.clone();
            for (o, yo) in y.iter_mut().enumerate() {
                let row = &w[o * n_in..(o + 1) * n_in];
                *yo += row.iter().zip(&x).map(|(a, b)| a * b).sum::<f32>();
            }
            if l + 1 < self.layers.len() {
                for v in &mut y {
                    *v = v.max(0.0);
                }
            }
            x = y;
        }
        std::array::from_fn(|a| x.get(a).copied().unwrap_or(f32::NEG_INFINITY) as f64)
    }

    /// The greedy action at s (ties keep the first).
    pub fn act(&self, s: V3) -> usize {
        let q = self.q(s);
        (0..6).fold(0, |best, a| if q[a] > q[best] { a } else { best })
    }

    /// The intent read by a greedy rollout of at most `limit` steps (docs/algorithms.md §8.5).
    pub fn intent(&self, candidates: &[Candidate], s: V3, excluded: Option<usize>, limit: u32) -> Option<Intent> {
        let allowed: Vec<&Candidate> = candidates.iter().filter(|c| Some(c.id) != excluded).collect();
        // The nearest phase point within a step of p, over the allowed candidates.
        let reached = |p: V3| {
            let mut best: Option<(&Candidate, usize, f64)> = None;
            for c in &allowed {
                for (i, q) in c.path.iter().enumerate() {
                    let d = (*q - p).length_squared();
                    if d <= STEP * STEP && best.is_none_or(|(_, _, b)| d < b) {
                        best = Some((c, i, d));
                    }
                }
            }
            best.map(|(c, i, _)| (c, i))
        };
        let mut p = s;
        let mut first = None;
        for steps in 0..=limit {
            if let Some((c, phase)) = reached(p) {
                let next = match first {
                    Some(n) => n,
                    // Already there: follow the path one phase on.
                    None => c.path[(phase + 1).min(c.path.len() - 1)],
                };
                return Some(Intent {
                    id: c.id,
                    phase,
                    distance: (c.path[phase] - s).length(),
                    steps,
                    next,
                });
            }
            let a = self.act(p);
            p += ACTIONS[a];
            first.get_or_insert(p);
        }
        None
    }
}

/// Whether a position has reached a phase point: within one step δ of it.
fn arrived(p: V3, s: V3) -> bool {
    (p - s).length_squared() <= STEP * STEP
}

/// The header word of a network file.
pub const MAGIC: &str = "DYADDQN";
/// Its format version.
pub const FORMAT: u32 = 1;
/// The widest layer a network file may hold.
pub const MAX_WIDTH: usize = 1024;

impl Network {
    /// The network file's bytes: the checksummed framing of `crate::learning::framing` and
    /// the weights as JSON (shortest round-trip numbers: a loaded network is bit-identical).
    pub fn to_bytes(&self) -> Vec<u8> {
        crate::learning::framing::frame(MAGIC, FORMAT, &serde_json::to_vec(self).unwrap_or_default())
    }

    /// Reads and checks a network file: the checksum, widths 3 → … → 6 of at most
    /// [`MAX_WIDTH`], weight and bias counts that match them, finite numbers, a box with
    /// positive half extents.
    pub fn from_bytes(bytes: &[u8]) -> Result<Network, DqnError> {
        let body = crate::learning::framing::unframe(bytes, MAGIC, FORMAT, "intent network", "dyad train intent-dqn")
            .map_err(DqnError)?;
        let n: Network = serde_json::from_slice(body).map_err(|e| DqnError(format!("file is not valid: {e}")))?;
        n.check()?;
        Ok(n)
    }

    /// Checks a network read from a file: widths 3 → … → 6 of at most [`MAX_WIDTH`], weight
    /// and bias counts that match them, finite numbers, a box with positive half extents.
    pub fn check(&self) -> Result<(), DqnError> {
        let n = self;
        let w = &n.widths;
        if w.len() < 2 || w[0] != 3 || w[w.len() - 1] != 6 || w.iter().any(|x| *x == 0 || *x > MAX_WIDTH) {
            return Err(DqnError(format!(
                "file has layer widths {w:?}; 3 inputs, 6 outputs and at most {MAX_WIDTH} units are allowed"
            )));
        }
        if n.layers.len() != w.len() - 1 {
            return Err(DqnError(format!(
                "file has {} layers for {} widths",
                n.layers.len(),
                w.len()
            )));
        }
        for (l, (wt, b)) in n.layers.iter().enumerate() {
            if wt.len() != w[l] * w[l + 1] || b.len() != w[l + 1] {
                return Err(DqnError(format!(
                    "file's layer {} does not have {} × {} weights and {} biases",
                    l + 1,
                    w[l + 1],
                    w[l],
                    w[l + 1]
                )));
            }
            if wt.iter().chain(b).any(|v| !v.is_finite()) {
                return Err(DqnError(format!(
                    "file's layer {} has a number that is not finite",
                    l + 1
                )));
            }
        }
        if n.centre.iter().chain(&n.half).any(|v| !v.is_finite()) || n.half.iter().any(|h| *h <= 0.0) {
            return Err(DqnError(
                "file's input box is not finite with positive half extents".into(),
            ));
        }
        Ok(())
    }
}

/// How often `net` names the oracle's candidate (docs/algorithms.md §8.5) at `samples`
/// held-out positions drawn uniformly in the box `lo`–`hi` from the stream `seed`, kept where
/// the nearest trajectory is at least 1 cm nearer than the second (away from overlaps) and
/// within N = 20 steps: (agreeing, compared). Gives up after 100 draws per sample (a box
/// with no such position compares fewer).
pub fn agreement(net: &Network, cands: &[Candidate], lo: V3, hi: V3, samples: usize, seed: u64) -> (usize, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut agree, mut total) = (0, 0);
    let span = |a: f64, b: f64| if b > a { (a, b) } else { (a, a + 1e-9) };
    let (x, y, z) = (span(lo.x, hi.x), span(lo.y, hi.y), span(lo.z, hi.z));
    for _ in 0..samples.saturating_mul(100) {
        if total >= samples || cands.len() < 2 {
            break;
        }
        let s = V3::new(
            rng.random_range(x.0..x.1),
            rng.random_range(y.0..y.1),
            rng.random_range(z.0..z.1),
        );
        let mut d: Vec<f64> = cands
            .iter()
            .map(|c| c.path.iter().map(|p| (*p - s).length()).fold(f64::INFINITY, f64::min))
            .collect();
        d.sort_by(f64::total_cmp);
        let Some(o) = crate::controllers::guidance::oracle::intent(cands, s, None) else {
            continue;
        };
        if d[1] - d[0] < 0.01 || o.steps > 20 {
            continue;
        }
        total += 1;
        if net.intent(cands, s, None, 20).is_some_and(|n| n.id == o.id) {
            agree += 1;
        }
    }
    (agree, total)
}

/// The reward of arriving at `s` and whether the episode ends there.
fn reward(candidates: &[Candidate], s: V3) -> (f64, bool) {
    let mut best = f64::INFINITY;
    let mut done = false;
    for c in candidates {
        for p in &c.path {
            best = best.min((*p - s).length());
            done |= arrived(*p, s);
        }
    }
    (-best / REWARD_UNIT, done)
}

/// What training measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Training {
    /// Episodes run.
    pub episodes: usize,
    /// Episodes that reached a phase point.
    pub reached: usize,
    /// Mean loss over the last tenth of the updates.
    pub final_loss: f64,
}

fn layer(rng: &mut ChaCha8Rng, n_in: usize, n_out: usize, dev: &Device) -> Result<(Var, Var), DqnError> {
    // He-uniform, as for ReLU layers.
    let bound = (6.0 / n_in as f64).sqrt();
    let w: Vec<f32> = (0..n_in * n_out)
        .map(|_| rng.random_range(-bound..bound) as f32)
        .collect();
    let w = Var::from_tensor(&Tensor::from_vec(w, (n_out, n_in), dev)?)?;
    let b = Var::from_tensor(&Tensor::zeros(n_out, DType::F32, dev)?)?;
    Ok((w, b))
}

/// A remembered step: scaled s, the action, the reward, scaled s', 1 if it ended there.
type Transition = ([f32; 3], u32, f32, [f32; 3], f32);

struct Net {
    vars: Vec<(Var, Var)>,
}

impl Net {
    fn forward(&self, x: &Tensor) -> Result<Tensor, DqnError> {
        let mut h = x.clone();
        for (i, (w, b)) in self.vars.iter().enumerate() {
            h = Linear::new(w.as_tensor().clone(), Some(b.as_tensor().clone())).forward(&h)?;
            if i + 1 < self.vars.len() {
                h = h.relu()?;
            }
        }
        Ok(h)
    }

    fn copy_from(&self, other: &Net) -> Result<(), DqnError> {
        for ((w, b), (ow, ob)) in self.vars.iter().zip(&other.vars) {
            w.set(ow.as_tensor())?;
            b.set(ob.as_tensor())?;
        }
        Ok(())
    }

    fn export(&self, widths: Vec<usize>, centre: V3, half: V3) -> Result<Network, DqnError> {
        let mut layers = Vec::new();
        for (w, b) in &self.vars {
            layers.push((
                w.as_tensor().flatten_all()?.to_vec1::<f32>()?,
                b.as_tensor().to_vec1::<f32>()?,
            ));
        }
        Ok(Network {
            layers,
            widths,
            centre: centre.to_array(),
            half: half.to_array(),
        })
    }
}

/// Trains the intent network on `candidates` over the box `lo`..`hi` (m).
pub fn train(candidates: &[Candidate], lo: V3, hi: V3, cfg: &Config) -> Result<(Network, Training), DqnError> {
    if candidates.iter().all(|c| c.path.is_empty()) {
        return Err(DqnError("there are no candidate trajectories to learn".into()));
    }
    let dev = Device::Cpu;
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let widths = vec![3, cfg.hidden, cfg.hidden, 6];
    let make = |rng: &mut ChaCha8Rng| -> Result<Net, DqnError> {
        let vars = (0..3)
            .map(|l| layer(rng, widths[l], widths[l + 1], &dev))
            .collect::<Result<_, _>>()?;
        Ok(Net { vars })
    };
    let online = make(&mut rng)?;
    let target = make(&mut rng)?;
    target.copy_from(&online)?;
    let params = ParamsAdamW {
        lr: cfg.learning_rate,
        weight_decay: 0.0,
        ..ParamsAdamW::default()
    };
    let all: Vec<Var> = online.vars.iter().flat_map(|(w, b)| [w.clone(), b.clone()]).collect();
    let mut opt = candle_nn::AdamW::new(all, params)?;
    let centre = (lo + hi) / 2.0;
    let half = ((hi - lo) / 2.0).max(V3::splat(1e-3));
    let scale = |s: V3| -> [f32; 3] { std::array::from_fn(|a| ((s[a] - centre[a]) / half[a]) as f32) };
    // Replay: (s, a, r, s', done).
    let mut replay: Vec<Transition> = Vec::with_capacity(cfg.replay);
    let mut next_slot = 0;
    let mut s = V3::new(
        rng.random_range(lo.x..=hi.x),
        rng.random_range(lo.y..=hi.y),
        rng.random_range(lo.z..=hi.z),
    );
    let (mut episodes, mut reached, mut length) = (1, 0, 0);
    let mut losses = Vec::new();
    let mut updates = 0;
    let mut snapshot = online.export(widths.clone(), centre, half)?;
    for step in 0..cfg.steps {
        let eps = (1.0 - step as f64 / (cfg.steps as f64 / 2.0)).max(0.05);
        if step % 50 == 0 {
            snapshot = online.export(widths.clone(), centre, half)?;
        }
        let a = if rng.random::<f64>() < eps {
            rng.random_range(0..6)
        } else {
            snapshot.act(s)
        };
        let s2 = (s + ACTIONS[a]).clamp(lo, hi);
        let (r, done) = reward(candidates, s2);
        let t = (scale(s), a as u32, r as f32, scale(s2), if done { 1.0 } else { 0.0 });
        if replay.len() < cfg.replay {
            replay.push(t);
        } else {
            replay[next_slot] = t;
            next_slot = (next_slot + 1) % cfg.replay;
        }
        length += 1;
        s = s2;
        if done || length >= cfg.max_steps {
            reached += usize::from(done);
            episodes += 1;
            length = 0;
            s = V3::new(
                rng.random_range(lo.x..=hi.x),
                rng.random_range(lo.y..=hi.y),
                rng.random_range(lo.z..=hi.z),
            );
        }
        if step < cfg.warmup || replay.len() < cfg.batch {
            continue;
        }
        let picks: Vec<usize> = (0..cfg.batch).map(|_| rng.random_range(0..replay.len())).collect();
        let flat = |f: &dyn Fn(usize) -> [f32; 3]| -> Vec<f32> { picks.iter().flat_map(|&i| f(i)).collect() };
        let xs = Tensor::from_vec(flat(&|i| replay[i].0), (cfg.batch, 3), &dev)?;
        let xs2 = Tensor::from_vec(flat(&|i| replay[i].3), (cfg.batch, 3), &dev)?;
        let acts = Tensor::from_vec(
            picks.iter().map(|&i| replay[i].1).collect::<Vec<u32>>(),
            (cfg.batch, 1),
            &dev,
        )?;
        let rs = Tensor::from_vec(
            picks.iter().map(|&i| replay[i].2).collect::<Vec<f32>>(),
            cfg.batch,
            &dev,
        )?;
        let dones = Tensor::from_vec(
            picks.iter().map(|&i| replay[i].4).collect::<Vec<f32>>(),
            cfg.batch,
            &dev,
        )?;
        let q_next = target.forward(&xs2)?.max(1)?.detach();
        let y = (rs + ((1.0 - dones)? * q_next)?.affine(cfg.gamma, 0.0)?)?;
        let q = online.forward(&xs)?.gather(&acts, 1)?.squeeze(1)?;
        let loss = (q - y)?.sqr()?.mean_all()?;
        opt.backward_step(&loss)?;
        updates += 1;
        if updates % cfg.target_every == 0 {
            target.copy_from(&online)?;
        }
        if step >= cfg.steps - cfg.steps / 10 {
            losses.push(loss.to_scalar::<f32>()? as f64);
        }
    }
    let final_loss = if losses.is_empty() {
        f64::NAN
    } else {
        losses.iter().sum::<f64>() / losses.len() as f64
    };
    Ok((
        online.export(widths, centre, half)?,
        Training {
            episodes,
            reached,
            final_loss,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four reaches from a common start fanning out to objects 10 cm apart, as in S4's scene.
    fn fan() -> Vec<Candidate> {
        let start = V3::new(0.5, 0.0, 0.25);
        (0..4)
            .map(|k| {
                Candidate::straight(
                    k,
                    start,
                    V3::new(0.45 + 0.1 * (k / 2) as f64, -0.05 + 0.1 * (k % 2) as f64, 0.02),
                )
            })
            .collect()
    }

    #[test]
    fn the_trained_network_agrees_with_the_oracle_away_from_overlaps() {
        let cands = fan();
        let (lo, hi) = (V3::new(0.3, -0.2, 0.0), V3::new(0.7, 0.2, 0.3));
        let cfg = Config {
            steps: 30_000,
            seed: 3,
            ..Config::default()
        };
        let (net, stats) = train(&cands, lo, hi, &cfg).unwrap();
        assert!(stats.reached > stats.episodes / 2, "{stats:?}");
        let (agree, total) = agreement(&net, &cands, lo, hi, 300, 999);
        let rate = agree as f64 / total as f64;
        assert!(
            rate >= 0.95,
            "agreement {rate:.3} ({agree}/{total}); training {stats:?}"
        );
    }

    #[test]
    fn a_network_file_round_trips_and_a_bad_one_is_refused() {
        let cands = fan();
        let cfg = Config {
            steps: 300,
            warmup: 100,
            seed: 1,
            ..Config::default()
        };
        let (net, _) = train(&cands, V3::new(0.3, -0.2, 0.0), V3::new(0.7, 0.2, 0.3), &cfg).unwrap();
        let bytes = net.to_bytes();
        assert_eq!(Network::from_bytes(&bytes).unwrap(), net);
        let mut damaged = bytes.clone();
        let n = damaged.len();
        damaged[n - 5] ^= 1;
        assert!(Network::from_bytes(&damaged).unwrap_err().0.contains("damaged"));
        let mut short = net.clone();
        short.layers[1].1.pop();
        assert!(
            Network::from_bytes(&short.to_bytes())
                .unwrap_err()
                .0
                .contains("layer 2")
        );
        let mut flat = net.clone();
        flat.half[2] = 0.0;
        assert!(Network::from_bytes(&flat.to_bytes()).is_err());
    }

    #[test]
    fn the_same_seed_trains_the_same_network() {
        let cands = fan();
        let cfg = Config {
            steps: 1_500,
            warmup: 200,
            seed: 5,
            ..Config::default()
        };
        let (lo, hi) = (V3::new(0.3, -0.2, 0.0), V3::new(0.7, 0.2, 0.3));
        let (a, _) = train(&cands, lo, hi, &cfg).unwrap();
        let (b, _) = train(&cands, lo, hi, &cfg).unwrap();
        assert_eq!(a, b);
    }
}
