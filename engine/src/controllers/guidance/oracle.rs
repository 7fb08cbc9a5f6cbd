//! The exact intent optimum of docs/algorithms.md §8.5: the operator intends the candidate
//! trajectory whose nearest phase point is closest to the end effector (S4's reward eq. 8,
//! r = −min_z d(s, FK(Ψ_z μ_w)), maximised), and the guidance step is one axis-aligned step
//! of δ toward that point, or one phase step along the trajectory once there.
//!
//! This is what S4's DQN learns to approximate; Dyad uses it as the DQN's test oracle and as
//! the intent engine before a model is trained.

use crate::math::V3;

/// The step size δ of the axis-aligned actions (m).
pub const STEP: f64 = 0.01;
/// Phase samples per trajectory: z = i/100, i = 0..=100, so one sample is Δz = 0.01
/// [DECISION: docs/algorithms.md §8.5 says "100 phase samples" and Δz = 0.01; 101 samples
/// include both ends and make the next phase point one sample on].
pub const PHASE_SAMPLES: usize = 101;

/// One candidate: an object or tray the operator may be heading for, with the end-effector
/// path of its (conditioned) ProMP mean at the phase samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Which target this is (an index the caller keeps: object or tray number).
    pub id: usize,
    /// FK(Ψ_z μ_w) at z = i/(len − 1).
    pub path: Vec<V3>,
}

impl Candidate {
    /// A candidate whose path runs straight from `from` to `to` at the phase samples (a
    /// reach without a primitive: what tests and benchmarks search).
    pub fn straight(id: usize, from: V3, to: V3) -> Candidate {
        let n = PHASE_SAMPLES;
        Candidate {
            id,
            path: (0..n)
                .map(|i| from + (to - from) * (i as f64 / (n - 1) as f64))
                .collect(),
        }
    }
}

/// The oracle's answer for one end-effector position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intent {
    /// The intended candidate's id.
    pub id: usize,
    /// Index of the nearest phase point on its path.
    pub phase: usize,
    /// Distance to that point (m): −reward.
    pub distance: f64,
    /// r: axis-aligned steps of δ from s to the nearest phase point.
    pub steps: u32,
    /// s_{t+1}: where the next step leads.
    pub next: V3,
}

/// The nearest phase point of `path` to `s`: (index, distance); ties keep the earlier phase.
pub fn nearest_phase(path: &[V3], s: V3) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in path.iter().enumerate() {
        let d = (*p - s).length_squared();
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((i, d));
        }
    }
    best.map(|(i, d)| (i, d.sqrt()))
}

/// r = Σ_axes round(|p_a − s_a| / δ).
pub fn steps_to(p: V3, s: V3) -> u32 {
    let d = (p - s).abs() / STEP;
    (d.x.round() + d.y.round() + d.z.round()) as u32
}

/// The intended candidate for an end effector at `s`, skipping the ids in `excluded` (a
/// suppressed target); `None` when no candidate has a path. Ties between candidates keep
/// the earlier one.
pub fn intent(candidates: &[Candidate], s: V3, excluded: Option<usize>) -> Option<Intent> {
    let mut best: Option<(usize, usize, f64)> = None;
    for (c, cand) in candidates.iter().enumerate() {
        if Some(cand.id) == excluded {
            continue;
        }
        if let Some((i, d)) = nearest_phase(&cand.path, s)
            && best.is_none_or(|(_, _, b)| d < b)
        {
            best = Some((c, i, d));
        }
    }
    let (c, phase, distance) = best?;
    let path = &candidates[c].path;
    let target = path[phase];
    let steps = steps_to(target, s);
    let next = if steps == 0 {
        // On the trajectory: follow its mean one phase step on (the end stays put).
        path[(phase + 1).min(path.len() - 1)]
    } else {
        // One step of δ along the axis with the largest remaining component, toward it.
        let e = target - s;
        let a = e.abs();
        let axis = if a.x >= a.y && a.x >= a.z {
            V3::X * e.x.signum()
        } else if a.y >= a.z {
            V3::Y * e.y.signum()
        } else {
            V3::Z * e.z.signum()
        };
        s + axis * STEP
    };
    Some(Intent {
        id: candidates[c].id,
        phase,
        distance,
        steps,
        next,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_trajectory_is_intended_and_the_step_counts_are_manhattan() {
        let a = Candidate::straight(7, V3::new(0.0, 0.0, 0.0), V3::new(1.0, 0.0, 0.0));
        let b = Candidate::straight(9, V3::new(0.0, 0.5, 0.0), V3::new(1.0, 0.5, 0.0));
        // 3 cm above and 2 cm beside a's point at x = 0.4.
        let s = V3::new(0.4, 0.02, 0.03);
        let i = intent(&[a.clone(), b.clone()], s, None).unwrap();
        assert_eq!((i.id, i.phase, i.steps), (7, 40, 5));
        assert!((i.distance - (0.02f64.powi(2) + 0.03f64.powi(2)).sqrt()).abs() < 1e-12);
        // The largest remaining component is −z.
        assert!((i.next - V3::new(0.4, 0.02, 0.02)).length() < 1e-12);
        // Suppressing a leaves b.
        assert_eq!(intent(&[a, b], s, Some(7)).unwrap().id, 9);
    }

    #[test]
    fn on_the_trajectory_the_step_follows_the_phase() {
        let a = Candidate::straight(0, V3::ZERO, V3::new(1.0, 0.0, 0.0));
        let i = intent(std::slice::from_ref(&a), V3::new(0.501, 0.0, 0.002), None).unwrap();
        assert_eq!((i.phase, i.steps), (50, 0));
        assert!((i.next - V3::new(0.51, 0.0, 0.0)).length() < 1e-12);
        // At the end there is nowhere further: the step is zero.
        let end = intent(&[a], V3::new(1.0, 0.0, 0.0), None).unwrap();
        assert_eq!(end.next, V3::new(1.0, 0.0, 0.0));
        assert!(intent(&[], V3::ZERO, None).is_none());
    }
}
