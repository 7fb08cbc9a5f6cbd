//! The `intent-driven` human: executes the intent timeline with a grip impedance.
//!
//! Timeline semantics: entries fire in file order, each after the previous one has fired —
//! `at: T` once the simulation time reaches T, `after: D` D seconds after the previous entry
//! fired, `when: C` on the first tick C holds (robustness > 0). A firing publishes the new
//! `human.goal` at once; the force reacts after the dead time `reaction_delay`, when the human
//! plans a minimum-jerk move of the object from where it is to the goal at mean speed
//! `speed` (`park` is the same motion, labelled as parking; `hold` plans to stay; `release`
//! lets go). `human.intent_changed` is 1 on the tick an entry after the first fires (the
//! first entry sets the initial intent; it changes nothing).
//!
//! Force at the human grasp: F = K (r_hand − x_hand) + D (ṙ_hand − ẋ_hand) + n, saturated at
//! `max_force` (norm), with n Ornstein–Uhlenbeck noise seeded from the instance. The hand
//! reference r_hand is the object reference plus the grasp offset in the object's initial
//! orientation. The model applies no torque [DECISION: S3's subjects translate the object;
//! `human.torque` is published as 0].

use super::{MinJerk, OrnsteinUhlenbeck};
use crate::coupling::BodyState;
use crate::math::{Quat, V3, v3};
use dyad_dsl::Instance;
use dyad_dsl::formula::Compiled;
use dyad_dsl::model::{Action, Trigger, values};
use dyad_trace::Layout;
use rand_chacha::ChaCha8Rng;

#[derive(Clone, Debug)]
enum When {
    At(f64),
    After(f64),
    Cond(Compiled),
}

#[derive(Clone, Copy, Debug)]
enum Act {
    Goto { label: u32, at: V3 },
    Release,
    Hold,
}

/// The intent-driven human.
#[derive(Clone, Debug)]
pub struct IntentDriven {
    entries: Vec<(When, Act)>,
    next: usize,
    last_fired: f64,
    /// Reactions waiting for the dead time: (time, action). Pre-sized to the timeline.
    pending: Vec<(f64, Act)>,
    /// One value per node of the largest `when:` condition, reused every tick.
    scratch: Vec<f64>,
    reference: MinJerk,
    goal: u32,
    changed: bool,
    grasping: bool,
    stiffness: f64,
    damping: f64,
    delay: f64,
    max_force: f64,
    speed: f64,
    noise: OrnsteinUhlenbeck,
    grasp: V3,
    hold: Quat,
}

/// What the human does this tick.
#[derive(Clone, Copy, Debug, Default)]
pub struct HumanOutput {
    /// Force at the hand (N).
    pub force: V3,
    /// Hand position (m).
    pub hand: V3,
}

impl IntentDriven {
    /// The human of an instance (conditions compiled against the run's layout).
    pub fn new(inst: &Instance, layout: &Layout, dt: f64) -> Result<IntentDriven, super::HumanError> {
        let h = &inst.human;
        let targets = &inst.environment.targets;
        let mut entries = Vec::new();
        for e in &h.intent {
            let when = match &e.trigger {
                Trigger::At(t) => When::At(t.value()),
                Trigger::After(d) => When::After(d.value()),
                Trigger::When { formula, .. } => {
                    let c = Compiled::new(formula, &|n| layout.get(n)).map_err(super::HumanError::MissingColumn)?;
                    if c.is_temporal() {
                        return Err(super::HumanError::Temporal);
                    }
                    When::Cond(c)
                }
            };
            let goto = |name: &str| {
                let i = targets
                    .iter()
                    .position(|t| t.name == name)
                    .ok_or_else(|| super::HumanError::UndefinedTarget(name.to_string()))?;
                Ok::<Act, super::HumanError>(Act::Goto {
                    label: i as u32 + 1,
                    at: v3(values(&targets[i].at)),
                })
            };
            let act = match &e.action {
                Action::Goal(n) | Action::Park(n) => goto(n.value())?,
                Action::Release => Act::Release,
                Action::Hold => Act::Hold,
            };
            entries.push((when, act));
        }
        let start = v3(values(&inst.object.at));
        let nodes = entries
            .iter()
            .map(|(w, _)| match w {
                When::Cond(c) => c.nodes().len(),
                _ => 0,
            })
            .max()
            .unwrap_or(0);
        Ok(IntentDriven {
            pending: Vec::with_capacity(entries.len()),
            scratch: Vec::with_capacity(nodes),
            entries,
            next: 0,
            last_fired: 0.0,
            reference: MinJerk::hold(start, 0.0),
            goal: 0,
            changed: false,
            grasping: true,
            stiffness: h.stiffness.value(),
            damping: h.damping.value(),
            delay: h.reaction_delay.value(),
            max_force: h.max_force.value(),
            speed: h.speed.value(),
            noise: OrnsteinUhlenbeck::new(h.noise.force.value(), h.noise.time_constant.value(), dt),
            grasp: v3(values(&h.grasp.point)),
            hold: crate::math::quat_from_rpy(values(&inst.object.rotation)),
        })
    }

    /// Fires the timeline entries due at time `t` given this tick's signal row.
    pub fn update_intent(&mut self, t: f64, row: &[f64]) {
        self.changed = false;
        while let Some((when, act)) = self.entries.get(self.next) {
            let due = match when {
                When::At(at) => t >= *at - 1e-12,
                When::After(d) => t >= self.last_fired + d - 1e-12,
                When::Cond(c) => c.eval_row(row, &mut self.scratch) > 0.0,
            };
            if !due {
                break;
            }
            if self.next > 0 {
                self.changed = true;
            }
            if let Act::Goto { label, .. } = act {
                self.goal = *label;
            }
            self.pending.push((t + self.delay, *act));
            self.last_fired = t;
            self.next += 1;
        }
    }

    /// The human's force this tick for the object state (pose, centre of mass, velocities).
    pub fn act(&mut self, t: f64, body: &BodyState, rng: &mut ChaCha8Rng) -> HumanOutput {
        let (pos, rot) = (body.pos, body.rot);
        let mut i = 0;
        while i < self.pending.len() {
            if self.pending[i].0 <= t + 1e-12 {
                let (_, act) = self.pending.remove(i);
                match act {
                    Act::Goto { at, .. } => {
                        let d = (at - pos).length();
                        self.reference = MinJerk::new(pos, at, t, (d / self.speed).max(0.3));
                    }
                    Act::Hold => self.reference = MinJerk::hold(pos, t),
                    Act::Release => self.grasping = false,
                }
            } else {
                i += 1;
            }
        }
        let hand = pos + rot * self.grasp;
        let noise = self.noise.step(rng);
        if !self.grasping {
            return HumanOutput { force: V3::ZERO, hand };
        }
        let (r, rv) = self.reference.at(t);
        let r_hand = r + self.hold * self.grasp;
        let v_hand = body.point_velocity(hand);
        let mut f = (r_hand - hand) * self.stiffness + (rv - v_hand) * self.damping + noise;
        let n = f.length();
        if n > self.max_force {
            f *= self.max_force / n;
        }
        HumanOutput { force: f, hand }
    }

    /// Label index of `human.goal` (0 = none yet).
    pub fn goal(&self) -> u32 {
        self.goal
    }

    /// Whether an entry after the first fired this tick.
    pub fn intent_changed(&self) -> bool {
        self.changed
    }

    /// Whether the human holds the object.
    pub fn grasping(&self) -> bool {
        self.grasping
    }

    /// Grasp point in the object frame.
    pub fn grasp(&self) -> V3 {
        self.grasp
    }
}
