//! S4's intent-aware haptic guidance (eq. 1 and 11; docs/algorithms.md §8.5): the force the
//! stylus renders toward the trajectory the operator is believed to intend, which the
//! operator can break by not following it.
//!
//! Each tick, with the remote end effector at s_t and the intent engine's answer (the
//! intended candidate, r steps of δ from its nearest phase point, the next point s_{t+1}):
//!
//! - F = k·max(N − r, 0)·(s_{t+1} − s_t), k = 9 (S4), N = 20 **[DECISION: S4 gives no N]**;
//! - **break**: after a continuous 0.3 s in which the operator's velocity has a non-positive
//!   projection on s_{t+1} − s_t, F = 0 at once and that candidate is suppressed until the
//!   intent engine names a different one **[DECISION: S4 says "doesn't move toward the guided
//!   trajectory"; the break zeroes the force without the offset ramp, because it is the
//!   operator's own release and must take effect within the break time]**;
//! - **smoothing**: after guidance starts (or turns to a new candidate) F is multiplied by
//!   1 − e^{−(t − t_on)/τ_g}; after it stops for any other reason than a break (the intent is
//!   lost, the raw force vanishes) the last force decays as e^{−(t − t_off)/τ_g}, τ_g = 0.1 s
//!   **[DECISION]**;
//! - **feedback** (S4 eq. 1): the stylus renders F when it is non-zero, otherwise the remote
//!   contact force scaled by 0.0002 ([`feedback`]).
//!
//! [`oracle`] is the exact intent optimum the DQN is tested against.

pub mod oracle;

use crate::math::V3;
use oracle::Intent;

/// S4's gain k (N per metre of step per remaining step).
pub const GAIN: f64 = 9.0;
/// The step threshold N beyond which no guidance is given.
pub const STEP_THRESHOLD: u32 = 20;
/// The break time (s).
pub const BREAK_TIME: f64 = 0.3;
/// The onset/offset time constant τ_g (s).
pub const SMOOTHING: f64 = 0.1;
/// The contact-force scale of S4 eq. 1 (F_contact = 0.0002·F_eff).
pub const CONTACT_SCALE: f64 = 0.0002;
/// Below this magnitude (N) a decaying offset is taken as finished and the force is zero.
const OFFSET_FLOOR: f64 = 1e-6;

/// F = k·max(N − r, 0)·(s_{t+1} − s_t).
pub fn guidance_force(k: f64, n: u32, r: u32, step: V3) -> V3 {
    step * (k * n.saturating_sub(r) as f64)
}

/// S4 eq. 1: the guidance when there is any, otherwise the scaled contact force.
pub fn feedback(guidance: V3, contact: V3) -> V3 {
    if guidance == V3::ZERO {
        contact * CONTACT_SCALE
    } else {
        guidance
    }
}

/// The guidance's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// k.
    pub gain: f64,
    /// N.
    pub threshold: u32,
    /// The break time (s).
    pub break_time: f64,
    /// τ_g (s).
    pub smoothing: f64,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            gain: GAIN,
            threshold: STEP_THRESHOLD,
            break_time: BREAK_TIME,
            smoothing: SMOOTHING,
        }
    }
}

/// Why the guidance is what it is this tick (published as an enum signal).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// No intent, or too far from every trajectory (r ≥ N): no force.
    Idle,
    /// Guiding (the force may still be ramping up).
    Guiding,
    /// A stop other than a break: the last force decaying.
    Releasing,
    /// Broken by the operator: no force, the candidate suppressed.
    Broken,
}

/// The guidance state machine.
#[derive(Clone, Debug)]
pub struct Guidance {
    params: Params,
    phase: Phase,
    /// The candidate being guided to (or whose guidance was broken).
    target: Option<usize>,
    /// The suppressed candidate.
    suppressed: Option<usize>,
    t_on: f64,
    t_off: f64,
    /// The force when the release began.
    released: V3,
    /// When the operator's velocity stopped projecting positively on the step (s).
    resisting_since: Option<f64>,
    force: V3,
}

impl Guidance {
    /// Idle guidance.
    pub fn new(params: Params) -> Guidance {
        Guidance {
            params,
            phase: Phase::Idle,
            target: None,
            suppressed: None,
            t_on: 0.0,
            t_off: 0.0,
            released: V3::ZERO,
            resisting_since: None,
            force: V3::ZERO,
        }
    }

    /// The candidate the intent engine must not name while a break holds.
    pub fn suppressed(&self) -> Option<usize> {
        self.suppressed
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The last force (N).
    pub fn force(&self) -> V3 {
        self.force
    }

    /// The candidate being guided to.
    pub fn target(&self) -> Option<usize> {
        self.target
    }

    /// One tick at time `t`: `s` the remote end effector, `operator_velocity` the operator's
    /// (mapped) velocity, `intent` the engine's answer with the suppressed candidate
    /// excluded ([`Guidance::suppressed`]) — or `None` — and `unsuppressed` its answer
    /// without the exclusion, which lifts a break once it names another candidate.
    pub fn step(
        &mut self,
        t: f64,
        s: V3,
        operator_velocity: V3,
        intent: Option<Intent>,
        unsuppressed: Option<usize>,
    ) -> V3 {
        if let Some(id) = self.suppressed
            && unsuppressed.is_some_and(|u| u != id)
        {
            self.suppressed = None;
        }
        let raw = match intent {
            Some(i) if Some(i.id) != self.suppressed => {
                guidance_force(self.params.gain, self.params.threshold, i.steps, i.next - s)
            }
            _ => V3::ZERO,
        };
        let id = intent.map(|i| i.id);
        if raw != V3::ZERO {
            let step = intent.map(|i| i.next - s).unwrap_or(V3::ZERO);
            if self.phase != Phase::Guiding || self.target != id {
                self.phase = Phase::Guiding;
                self.target = id;
                self.t_on = t;
                self.resisting_since = None;
            }
            if operator_velocity.dot(step) <= 0.0 {
                let since = *self.resisting_since.get_or_insert(t);
                if t - since >= self.params.break_time - 1e-12 {
                    self.phase = Phase::Broken;
                    self.suppressed = id;
                    self.resisting_since = None;
                    self.force = V3::ZERO;
                    return self.force;
                }
            } else {
                self.resisting_since = None;
            }
            let ramp = 1.0 - (-(t - self.t_on) / self.params.smoothing).exp();
            self.force = raw * ramp;
            return self.force;
        }
        match self.phase {
            Phase::Guiding => {
                self.phase = Phase::Releasing;
                self.t_off = t;
                self.released = self.force;
            }
            Phase::Broken if self.suppressed.is_none() => self.phase = Phase::Idle,
            _ => {}
        }
        self.resisting_since = None;
        self.force = match self.phase {
            Phase::Releasing => {
                let f = self.released * (-(t - self.t_off) / self.params.smoothing).exp();
                if f.length() < OFFSET_FLOOR {
                    self.phase = Phase::Idle;
                    self.target = None;
                    V3::ZERO
                } else {
                    f
                }
            }
            _ => V3::ZERO,
        };
        self.force
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/algorithms.md §8.5's sanity example.
    #[test]
    fn the_force_law_matches_the_sanity_example() {
        let f = guidance_force(9.0, 10, 4, V3::new(0.01, 0.0, 0.0));
        assert!((f - V3::new(0.54, 0.0, 0.0)).length() < 1e-12);
        assert_eq!(guidance_force(9.0, 10, 10, V3::X), V3::ZERO);
        assert_eq!(guidance_force(9.0, 10, 14, V3::X), V3::ZERO);
        assert_eq!(feedback(V3::ZERO, V3::new(100.0, 0.0, 0.0)), V3::new(0.02, 0.0, 0.0));
        assert_eq!(feedback(V3::X, V3::new(100.0, 0.0, 0.0)), V3::X);
    }

    fn intent(id: usize, steps: u32, next: V3) -> Option<Intent> {
        Some(Intent {
            id,
            phase: 0,
            distance: steps as f64 * 0.01,
            steps,
            next,
        })
    }

    #[test]
    fn onset_ramps_with_the_time_constant() {
        let mut g = Guidance::new(Params::default());
        let s = V3::ZERO;
        let step = V3::new(0.01, 0.0, 0.0);
        let v = V3::new(0.1, 0.0, 0.0);
        assert_eq!(g.step(0.0, s, v, intent(1, 4, step), Some(1)), V3::ZERO);
        let f = g.step(0.1, s, v, intent(1, 4, step), Some(1));
        // 9 × 16 × 0.01 × (1 − e^{−1}).
        assert!((f.x - 1.44 * (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{f}");
        assert_eq!(g.phase(), Phase::Guiding);
    }

    #[test]
    fn resisting_for_the_break_time_zeroes_the_force_and_suppresses_the_target() {
        let mut g = Guidance::new(Params::default());
        let step = V3::new(0.01, 0.0, 0.0);
        let away = V3::new(-0.1, 0.0, 0.0);
        let dt = 0.001;
        let mut broke_at = None;
        for i in 0..1000 {
            let t = i as f64 * dt;
            let f = g.step(t, V3::ZERO, away, intent(3, 2, step), Some(3));
            if g.phase() == Phase::Broken {
                assert_eq!(f, V3::ZERO);
                broke_at.get_or_insert(t);
            }
        }
        let broke_at = broke_at.expect("the guidance broke");
        assert!((broke_at - 0.3).abs() < dt + 1e-9, "{broke_at}");
        assert_eq!(g.suppressed(), Some(3));
        // The engine, told to skip 3, names 5: guidance to 5 starts; 3 stays suppressed until
        // the unrestricted answer differs from it.
        g.step(1.0, V3::ZERO, V3::X, intent(5, 2, step), Some(3));
        assert_eq!(
            (g.phase(), g.target(), g.suppressed()),
            (Phase::Guiding, Some(5), Some(3))
        );
        g.step(1.001, V3::ZERO, V3::X, intent(5, 2, step), Some(5));
        assert_eq!(g.suppressed(), None);
    }

    #[test]
    fn moving_along_the_step_never_breaks() {
        let mut g = Guidance::new(Params::default());
        let step = V3::new(0.0, 0.01, 0.0);
        for i in 0..2000 {
            g.step(
                i as f64 * 0.001,
                V3::ZERO,
                V3::new(0.0, 0.05, 0.0),
                intent(0, 1, step),
                Some(0),
            );
        }
        assert_eq!(g.phase(), Phase::Guiding);
        // After 20 τ_g the ramp is 1 − e^{−20}: the full k·(N − r)·δ.
        assert!((g.force().y - 9.0 * 19.0 * 0.01).abs() < 1e-8);
    }

    #[test]
    fn losing_the_intent_releases_with_the_time_constant() {
        let mut g = Guidance::new(Params::default());
        let step = V3::new(0.01, 0.0, 0.0);
        for i in 0..1000 {
            g.step(i as f64 * 0.001, V3::ZERO, V3::X, intent(0, 0, step), Some(0));
        }
        let f0 = g.force();
        g.step(1.0, V3::ZERO, V3::X, None, None);
        assert_eq!(g.phase(), Phase::Releasing);
        assert!((g.force() - f0).length() < 1e-12);
        let f = g.step(1.1, V3::ZERO, V3::X, None, None);
        assert!((f.x - f0.x * (-1.0f64).exp()).abs() < 1e-12);
        g.step(3.0, V3::ZERO, V3::X, None, None);
        assert_eq!((g.phase(), g.force()), (Phase::Idle, V3::ZERO));
    }
}
