//! S4's measures of a sorting trial (S4 §IV; docs/algorithms.md §8.7).
//!
//! - **time**: the first time every object rests in a tray (s); the trial's length when that
//!   never happens;
//! - **sorted**: objects resting in a tray of their colour at the end;
//! - **attempts**: closes of the gripper;
//! - **energy** E = Σ_t τ(t)ᵀ q̇(t) Δt of the remote arm (J) — S4 writes the sum without Δt
//!   while calling it "integrating power" [DECISION: with Δt]; signed, as S4 writes it, so
//!   the work of lifting is returned by lowering;
//! - **path length** Σ |p_{k+1} − p_k| of the tool's grasp point (m);
//! - **smoothness**: SPARC of each joint's speed |q̇_j|, averaged over the joints
//!   (docs/algorithms.md §6), over the trial up to `time`.

use super::trial::TrialRun;
use crate::math::V3;
use crate::metrics::sparc::mean_joint_sparc;

/// A trial's measures.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Measures {
    /// Completion time (s).
    pub time: f64,
    /// Whether every object was placed.
    pub completed: bool,
    /// Correctly sorted objects.
    pub sorted: u32,
    /// Grasping attempts.
    pub attempts: u32,
    /// E (J).
    pub energy: f64,
    /// Tool path length (m).
    pub path_length: f64,
    /// Mean joint SPARC (≤ 0; closer to 0 is smoother).
    pub sparc: f64,
    /// With an intent network: the fraction of the ticks where it could be told from the
    /// oracle (away from trajectory overlaps) on which it named the oracle's candidate; NaN
    /// without one.
    pub agreement: f64,
}

/// The measures of `run`.
pub fn measures(run: &TrialRun) -> Measures {
    let s = &run.samples;
    let n_items = run.places.len();
    let ticks = Ticks {
        len: s.len(),
        dt: if s.len() > 1 { s[1].t - s[0].t } else { 0.0 },
        joints: s.first().map_or(0, |x| x.qd.len()),
        placed: &|k| s[k].placed,
        tool: &|k| s[k].tool,
        power: &|k| s[k].tau.iter().zip(&s[k].qd).map(|(t, v)| t * v).sum(),
        speed: &|k, j| s[k].qd[j].abs(),
    };
    let sorted = run.sorted.iter().filter(|b| **b).count() as u32;
    let compared: Vec<bool> = s.iter().filter_map(|x| x.oracle).collect();
    Measures {
        agreement: fraction(compared.iter().filter(|a| **a).count(), compared.len()),
        ..compute(&ticks, n_items, sorted, run.attempts)
    }
}

fn fraction(a: usize, n: usize) -> f64 {
    if n == 0 { f64::NAN } else { a as f64 / n as f64 }
}

/// The measures of a teleoperation trace (`dyad run`'s metrics): its columns
/// `remote.placed`, `remote.sorted`, `remote.attempts`, `remote.tool.*` and the arm's
/// `robot.joints.{qd,tau}.jK`; `n_items` objects in the scene.
pub fn from_trace(trace: &dyad_trace::Trace, n_items: usize) -> Measures {
    let col = |name: &str| trace.column(name).unwrap_or(&[]);
    let n = trace.len();
    let joints = (1..)
        .take_while(|j| trace.column(&format!("robot.joints.qd.j{j}")).is_some())
        .count();
    let qd: Vec<&[f64]> = (1..=joints).map(|j| col(&format!("robot.joints.qd.j{j}"))).collect();
    let tau: Vec<&[f64]> = (1..=joints).map(|j| col(&format!("robot.joints.tau.j{j}"))).collect();
    let (placed, sorted, attempts) = (col("remote.placed"), col("remote.sorted"), col("remote.attempts"));
    let (x, y, z) = (col("remote.tool.x"), col("remote.tool.y"), col("remote.tool.z"));
    let complete = placed.len() == n
        && x.len() == n
        && y.len() == n
        && z.len() == n
        && qd.iter().chain(&tau).all(|c| c.len() == n);
    if !complete || n == 0 {
        return compute(
            &Ticks {
                len: 0,
                dt: trace.dt,
                joints: 0,
                placed: &|_| 0,
                tool: &|_| V3::ZERO,
                power: &|_| 0.0,
                speed: &|_, _| 0.0,
            },
            n_items,
            0,
            0,
        );
    }
    let ticks = Ticks {
        len: n,
        dt: trace.dt,
        joints,
        placed: &|k| placed[k].round().max(0.0) as usize,
        tool: &|k| V3::new(x[k], y[k], z[k]),
        power: &|k| (0..joints).map(|j| tau[j][k] * qd[j][k]).sum(),
        speed: &|k, j| qd[j][k].abs(),
    };
    let last = |c: &[f64]| c.last().map_or(0, |v| v.round().max(0.0) as u32);
    let (compared, agrees) = (col("guidance.compared"), col("guidance.agrees"));
    let count = |c: &[f64]| c.iter().filter(|v| **v == 1.0).count();
    Measures {
        agreement: fraction(count(agrees), count(compared)),
        ..compute(&ticks, n_items, last(sorted), last(attempts))
    }
}

/// A trial's ticks, however they are held.
struct Ticks<'a> {
    len: usize,
    dt: f64,
    joints: usize,
    placed: &'a dyn Fn(usize) -> usize,
    tool: &'a dyn Fn(usize) -> V3,
    power: &'a dyn Fn(usize) -> f64,
    speed: &'a dyn Fn(usize, usize) -> f64,
}

fn compute(s: &Ticks, n_items: usize, sorted: u32, attempts: u32) -> Measures {
    let end = (0..s.len).position(|k| (s.placed)(k) == n_items && n_items > 0);
    let last = end.unwrap_or(s.len.saturating_sub(1));
    let window = if s.len == 0 { 0 } else { last.min(s.len - 1) + 1 };
    let energy = (0..window).map(|k| (s.power)(k) * s.dt).sum();
    let path_length = (1..window).map(|k| ((s.tool)(k) - (s.tool)(k - 1)).length()).sum();
    let speeds: Vec<Vec<f64>> = (0..s.joints)
        .map(|j| (0..window).map(|k| (s.speed)(k, j)).collect())
        .collect();
    let sparc = if s.dt > 0.0 && window > 0 {
        mean_joint_sparc(&speeds, 1.0 / s.dt)
    } else {
        f64::NAN
    };
    Measures {
        time: window.saturating_sub(1) as f64 * s.dt,
        completed: end.is_some(),
        sorted,
        attempts,
        energy,
        path_length,
        sparc,
        agreement: f64::NAN,
    }
}

impl Measures {
    /// By name, as `dyad run` prints metrics (completed as 0/1).
    pub fn by_name(&self) -> std::collections::BTreeMap<String, f64> {
        [
            ("time", self.time),
            ("completed", f64::from(u8::from(self.completed))),
            ("sorted", f64::from(self.sorted)),
            ("attempts", f64::from(self.attempts)),
            ("energy", self.energy),
            ("path_length", self.path_length),
            ("sparc", self.sparc),
            ("intent_agreement", self.agreement),
        ]
        .into_iter()
        // Without an intent network there is no agreement to print.
        .filter(|(_, v)| !v.is_nan())
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::guidance::Phase;
    use crate::teleop::scene::Place;
    use crate::teleop::trial::Sample;

    fn sample(t: f64, tool: V3, tau: f64, qd: f64, placed: usize) -> Sample {
        Sample {
            t,
            stylus: (V3::ZERO, V3::ZERO),
            hand: V3::ZERO,
            feedback: V3::ZERO,
            guidance: V3::ZERO,
            phase: Phase::Idle,
            intent: None,
            goal: None,
            tool,
            contact: V3::ZERO,
            q: vec![0.0; 2],
            qd: vec![qd, -qd],
            tau: vec![tau, tau / 2.0],
            items: vec![],
            held: None,
            attempts: 0,
            placed,
            changed: false,
            rendered: V3::ZERO,
            sorted: 0,
            dropped: 0,
            table_clearance: 1.0,
            oracle: None,
        }
    }

    #[test]
    fn the_measures_match_closed_forms() {
        // 2 s at 1 kHz: the tool moves 0.1 m/s along x; joint 1 does work at τ·q̇ = 2 N·m ×
        // 0.5 rad/s, joint 2 takes back half of it (1 N·m × −0.5 rad/s); the one object is
        // placed at 1.5 s.
        let samples: Vec<Sample> = (0..=2000)
            .map(|k| {
                let t = k as f64 * 0.001;
                sample(t, V3::new(0.1 * t, 0.0, 0.0), 2.0, 0.5, usize::from(t >= 1.5))
            })
            .collect();
        let run = TrialRun {
            samples,
            finished: Some(1.5),
            places: vec![Place::InTray(0)],
            sorted: vec![true],
            attempts: 3,
            slips: 0,
        };
        let m = measures(&run);
        assert!((m.time - 1.5).abs() < 1e-12);
        assert!(m.completed);
        assert_eq!((m.sorted, m.attempts), (1, 3));
        // Σ over the 1501 samples of t ≤ 1.5 s of (1 − 0.5) W × 1 ms.
        assert!((m.energy - 1501.0 * 0.5 * 0.001).abs() < 1e-12, "{}", m.energy);
        // 0.15 m in 1.5 s.
        assert!((m.path_length - 0.15).abs() < 1e-9, "{}", m.path_length);
        // A constant speed's SPARC: 1501 ones at 1 kHz, the same for both joints.
        let ones = crate::metrics::sparc::sparc(&[0.5; 1501], 1000.0);
        assert!((m.sparc - ones).abs() < 1e-12);
    }
}
