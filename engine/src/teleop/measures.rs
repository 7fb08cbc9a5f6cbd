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
}

/// The measures of `run`.
pub fn measures(run: &TrialRun) -> Measures {
    let s = &run.samples;
    let n_items = run.places.len();
    let end = s.iter().position(|x| x.placed == n_items && n_items > 0);
    let last = end.unwrap_or(s.len().saturating_sub(1));
    let dt = if s.len() > 1 { s[1].t - s[0].t } else { 0.0 };
    let window = &s[..=last.min(s.len().saturating_sub(1))];
    let energy = window
        .iter()
        .map(|x| x.tau.iter().zip(&x.qd).map(|(t, v)| t * v).sum::<f64>() * dt)
        .sum();
    let path_length = window.windows(2).map(|w| (w[1].tool - w[0].tool).length()).sum();
    let joints = window.first().map_or(0, |x| x.qd.len());
    let speeds: Vec<Vec<f64>> = (0..joints)
        .map(|j| window.iter().map(|x| x.qd[j].abs()).collect())
        .collect();
    let sparc = if dt > 0.0 {
        mean_joint_sparc(&speeds, 1.0 / dt)
    } else {
        f64::NAN
    };
    Measures {
        time: window.last().map_or(0.0, |x| x.t),
        completed: end.is_some(),
        sorted: run.sorted.iter().filter(|b| **b).count() as u32,
        attempts: run.attempts,
        energy,
        path_length,
        sparc,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::guidance::Phase;
    use crate::math::V3;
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
