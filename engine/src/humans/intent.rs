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
//!
//! `person` runs the same timeline with the mechanisms of docs/human-models.md (`Person`):
//! per-trial via-point offsets and movement-time factor, ex-Gaussian dead times,
//! signal-dependent noise, insisting and parking, a task-dependent grip, and the offset its
//! adaptation carries from earlier trials. `intent-driven` draws nothing of these, so its runs
//! keep their bytes.

use super::adapt::{Adaptation, PathRecorder};
use super::impedance::Grip;
use super::insist::Effort;
use super::variability::{reaction_time, time_factor, via_offset};
use super::{MinJerk, OrnsteinUhlenbeck, SignalDependent};
use crate::coupling::BodyState;
use crate::math::{Quat, V3, v3};
use dyad_dsl::Instance;
use dyad_dsl::formula::Compiled;
use dyad_dsl::model::{Action, Adapt, HumanModel, Trigger, values};
use dyad_trace::Layout;
use rand_chacha::ChaCha8Rng;

/// Within this distance (m) of a `park:` goal the object counts as parked (S3's measures'
/// tolerance, docs/algorithms.md §8.7).
pub const PARK_TOLERANCE: f64 = crate::metrics::GOAL_TOLERANCE;

#[derive(Clone, Debug)]
enum When {
    At(f64),
    After(f64),
    Cond(Compiled),
}

#[derive(Clone, Copy, Debug)]
enum Act {
    Goto { label: u32, at: V3, park: bool },
    Release,
    Hold,
    Squeeze(f64),
}

/// What `person` adds to the timeline's execution (docs/human-models.md).
#[derive(Clone, Debug)]
struct Person {
    sdn: SignalDependent,
    effort: Effort,
    stall_speed: f64,
    park_dwell: f64,
    /// The active goal (after its dead time) and whether it is a park.
    active: Option<(V3, bool)>,
    parked_since: Option<f64>,
    stopped: bool,
    grip: Grip,
    sigma: f64,
    tau: f64,
    time_factor: f64,
    /// Draws of this trial after its start (reaction times).
    rng: ChaCha8Rng,
    adaptation: Adaptation,
    law: Adapt,
    recorder: PathRecorder,
    last_force: f64,
}

/// The human partner of a run: `intent-driven`, or `person` when its `Person` state is present.
#[derive(Clone, Debug)]
pub struct Human {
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
    /// How hard it presses the object toward its reference point (N).
    squeeze: f64,
    person: Option<Box<Person>>,
}

/// What the human does this tick.
#[derive(Clone, Copy, Debug, Default)]
pub struct HumanOutput {
    /// Force at the hand (N).
    pub force: V3,
    /// Hand position (m).
    pub hand: V3,
}

impl Human {
    /// The human of an instance (conditions compiled against the run's layout). `draws` is
    /// the trial's own stream for what a `person` draws (unused by `intent-driven`), and
    /// `adaptation` what the trials before taught it.
    pub fn new(
        inst: &Instance,
        layout: &Layout,
        dt: f64,
        mut draws: ChaCha8Rng,
        adaptation: Adaptation,
    ) -> Result<Human, super::HumanError> {
        let h = &inst.human;
        let mut entries = timeline(&h.intent, inst, layout)?;
        if h.model == HumanModel::Person && !h.routes.is_empty() {
            // Every route is compiled, so a bad one is refused whichever a trial draws; the
            // draw comes first from the trial's stream (docs/human-models.md §1).
            let mut routes = Vec::with_capacity(h.routes.len());
            for r in &h.routes {
                routes.push((r.p.value(), timeline(&r.intent, inst, layout)?));
            }
            let u: f64 = rand::Rng::random(&mut draws);
            let mut acc = 0.0;
            for (p, route) in routes {
                acc += p;
                if u < acc {
                    entries = route;
                    break;
                }
            }
        }
        let person = match h.model {
            HumanModel::IntentDriven => None,
            HumanModel::Person => {
                let v = &h.variability;
                // Via points: every goal followed by another goal or park moves, drawn in
                // timeline order.
                let n = entries.len();
                for i in 0..n {
                    let later = entries[i + 1..].iter().any(|(_, a)| matches!(a, Act::Goto { .. }));
                    if let (Act::Goto { at, park: false, .. }, true) = (&mut entries[i].1, later) {
                        let o = via_offset(&mut draws, v.via.value());
                        *at = V3::new(at.x + o[0], at.y + o[1], at.z);
                    }
                }
                // The last goal of the timeline is where the person ends the trial: it parks
                // there like at a `park:` goal (docs/human-models.md §3).
                if let Some((_, Act::Goto { park, .. })) =
                    entries.iter_mut().rev().find(|(_, a)| matches!(a, Act::Goto { .. }))
                {
                    *park = true;
                }
                let factor = time_factor(&mut draws, v.time.value());
                let ins = &h.insist;
                Some(Box::new(Person {
                    sdn: SignalDependent::new(h.noise.per_force.value(), h.noise.time_constant.value(), dt),
                    effort: Effort::new(ins.rate.value(), ins.relax.value(), h.max_force.value(), dt),
                    stall_speed: ins.stall_speed.value(),
                    park_dwell: ins.park_dwell.value(),
                    active: None,
                    parked_since: None,
                    stopped: false,
                    grip: Grip::new(h.stiffness.value(), h.damping.value(), &h.impedance, dt),
                    sigma: h.reaction.sigma.value(),
                    tau: h.reaction.tau.value(),
                    time_factor: factor,
                    rng: draws,
                    adaptation,
                    law: h.adapt.clone(),
                    recorder: PathRecorder::new(inst.duration.value()),
                    last_force: 0.0,
                }))
            }
        };
        let start = v3(values(&inst.object.at));
        let nodes = entries
            .iter()
            .map(|(w, _)| match w {
                When::Cond(c) => c.nodes().len(),
                _ => 0,
            })
            .max()
            .unwrap_or(0);
        Ok(Human {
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
            squeeze: h.squeeze.value(),
            person,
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
            let delay = match &mut self.person {
                None => self.delay,
                Some(p) => reaction_time(&mut p.rng, self.delay, p.sigma, p.tau),
            };
            self.pending.push((t + delay, *act));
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
                let factor = self.person.as_ref().map_or(1.0, |p| p.time_factor);
                match act {
                    Act::Goto { at, .. } => {
                        let d = (at - pos).length();
                        let duration = (d / self.speed).max(0.3);
                        let duration = if self.person.is_some() {
                            duration * factor
                        } else {
                            duration
                        };
                        self.reference = MinJerk::new(pos, at, t, duration);
                    }
                    Act::Hold => self.reference = MinJerk::hold(pos, t),
                    Act::Release => self.grasping = false,
                    Act::Squeeze(f) => self.squeeze = f,
                }
                if let Some(p) = &mut self.person {
                    p.react(&act);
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
        // The press toward the object's reference point (S2's partners squeeze the load).
        let inward = rot * -self.grasp;
        let press = (self.squeeze > 0.0 && inward.length() > 0.0).then(|| inward * (self.squeeze / inward.length()));
        let (r, rv) = self.reference.at(t);
        let Some(p) = self.person.as_deref_mut() else {
            let r_hand = r + self.hold * self.grasp;
            let v_hand = body.point_velocity(hand);
            let mut f = (r_hand - hand) * self.stiffness + (rv - v_hand) * self.damping;
            // Added only when pressing, so a run without a squeeze keeps its bytes.
            if let Some(press) = press {
                f += press;
            }
            f += noise;
            let n = f.length();
            if n > self.max_force {
                f *= self.max_force / n;
            }
            return HumanOutput { force: f, hand };
        };
        let (o, ov) = p.adaptation.offset(t);
        let r = r + V3::new(o[0], o[1], 0.0);
        let rv = rv + V3::new(ov[0], ov[1], 0.0);
        p.recorder.record(t, [r.x, r.y], [pos.x, pos.y]);
        if p.stopped {
            // The noise streams advance every tick, so a pause does not shift them.
            let _ = p.sdn.step(rng, 0.0);
            return HumanOutput { force: V3::ZERO, hand };
        }
        let r_hand = r + self.hold * self.grasp;
        let v_hand = body.point_velocity(hand);
        let (k, d) = p.grip.step((rv - v_hand).length(), p.last_force);
        let mut cmd = (r_hand - hand) * k + (rv - v_hand) * d;
        if let Some((goal, park)) = p.active {
            let to_goal = V3::new(goal.x - pos.x, goal.y - pos.y, 0.0);
            let dist = to_goal.length();
            let toward = if dist > 0.0 {
                body.linvel.dot(to_goal) / dist
            } else {
                0.0
            };
            p.effort.step(dist > PARK_TOLERANCE && toward < p.stall_speed);
            if dist > 0.0 {
                // Full effort outside the parking tolerance, tapering to zero at the goal, so
                // a person who arrives pushing does not chatter around the point.
                cmd += to_goal * (p.effort.level() / dist.max(PARK_TOLERANCE));
            }
            if park && (goal - pos).length() <= PARK_TOLERANCE {
                let since = *p.parked_since.get_or_insert(t);
                if t - since >= p.park_dwell - 1e-12 {
                    p.stopped = true;
                    p.effort.reset();
                }
            } else {
                p.parked_since = None;
            }
        }
        if let Some(press) = press {
            cmd += press;
        }
        let mut f = cmd + noise + p.sdn.step(rng, cmd.length());
        let n = f.length();
        if n > self.max_force {
            f *= self.max_force / n;
        }
        p.last_force = f.length();
        if p.stopped {
            p.last_force = 0.0;
            return HumanOutput { force: V3::ZERO, hand };
        }
        HumanOutput { force: f, hand }
    }

    /// What the person has adapted after this trial (`intent-driven`: nothing).
    pub fn adaptation_after(&self) -> Adaptation {
        match &self.person {
            None => Adaptation::default(),
            Some(p) => p.adaptation.after(&p.law, &p.recorder.errors()),
        }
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

/// A timeline's entries compiled against the run's layout.
fn timeline(
    list: &[dyad_dsl::model::IntentEntry],
    inst: &Instance,
    layout: &Layout,
) -> Result<Vec<(When, Act)>, super::HumanError> {
    let targets = &inst.environment.targets;
    let mut entries = Vec::with_capacity(list.len());
    for e in list {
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
        let goto = |name: &str, park: bool| {
            let i = targets
                .iter()
                .position(|t| t.name == name)
                .ok_or_else(|| super::HumanError::UndefinedTarget(name.to_string()))?;
            Ok::<Act, super::HumanError>(Act::Goto {
                label: i as u32 + 1,
                at: v3(values(&targets[i].at)),
                park,
            })
        };
        let act = match &e.action {
            Action::Goal(n) => goto(n.value(), false)?,
            Action::Park(n) => goto(n.value(), true)?,
            Action::Release => Act::Release,
            Action::Hold => Act::Hold,
            Action::Squeeze(f) => Act::Squeeze(f.value()),
        };
        entries.push((when, act));
    }
    Ok(entries)
}

impl Person {
    /// A reaction took effect.
    fn react(&mut self, act: &Act) {
        if let Act::Squeeze(_) = act {
            // Pressing harder or softer is not a new intention: the goal and any parking
            // stand.
            return;
        }
        self.stopped = false;
        self.parked_since = None;
        match act {
            Act::Goto { at, park, .. } => self.active = Some((*at, *park)),
            Act::Hold | Act::Release => {
                self.active = None;
                self.effort.reset();
            }
            Act::Squeeze(_) => {}
        }
    }
}
