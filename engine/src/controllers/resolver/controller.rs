//! `conflict-resolver`: S3 condition C3, the pieces of this module joined (S3 Figure 2).
//!
//! Per control tick (1 kHz) the APF force toward the current target is scaled by the role
//! machine's `s`; per F/T sample (the sensor rate, 125 Hz in S3) the controller
//! 1. pushes the human force angle into the settling estimator ([`Estimator`]);
//! 2. while proactive, computes the 30 haptic features of the human handle and robot wrist
//!    wrenches (torques moved to the object origin through the grasp offsets; axes of the
//!    object's initial frame, which the Cartesian gripper keeps [DECISION]), classifies them
//!    with the forest and feeds the voting buffer — the classifier is inactive while the
//!    robot follows (S3 Figure 9, "None"), and the buffer starts empty each time the robot
//!    becomes proactive;
//! 3. steps the role machine ([`roles::step`], the function `dyad check --model` explores)
//!    with the buffer's emission, whether the estimate is settled *and* its ray meets the
//!    virtual workspace circle, and whether the object is still (|V| < 2 % of the largest
//!    speed seen so far in the run [DECISION: S3 gives 0.02·v_max without saying which
//!    maximum]);
//! 4. on becoming proactive, fixes the target where the settled direction's ray from the
//!    object leaves the circle of radius R_ws around the robot base, and the APF's start
//!    point Q_S at the object (the start ramp of S3 eq. 2 restarts with every new target).
//!
//! While fading after a conflict the force keeps pointing at the dropped target and falls
//! linearly to 0. Scripted `roles:` override the machine's role: a scripted follower pulls
//! with s = 0, a scripted proactive robot with s = 1 toward its estimate, if it has one.

use super::estimate::{Estimator, on_circle};
use super::features::{at_origin, features};
use super::forest::Forest;
use super::roles::{self, RoleInputs, RoleParams, RoleState, Vote};
use super::voting::VotingBuffer;
use crate::controllers::apf::hybrid_apf;
use crate::controllers::{Command, Controller, ControllerError, Observation};
use crate::math::{V3, v3};
use crate::sensors::SampleHold;
use dyad_dsl::Instance;
use dyad_dsl::controllers::ResolverParams;
use dyad_dsl::model::{Role, values};
use dyad_trace::Layout;
use std::sync::Arc;

/// Fraction of the top speed below which the object counts as still (docs/algorithms.md §8.2).
pub const STILL_FRACTION: f64 = 0.02;

/// The C3 controller.
#[derive(Clone, Debug)]
pub struct ConflictResolver {
    forest: Arc<Forest>,
    params: RoleParams,
    state: RoleState,
    estimator: Estimator,
    voting: VotingBuffer,
    xi: f64,
    d_t: f64,
    d_s: f64,
    radius: f64,
    /// The workspace circle's centre: the robot's base unless the scenario names one.
    base: V3,
    r_human: [f64; 3],
    r_robot: [f64; 3],
    period: u64,
    tick: u64,
    target: V3,
    start: V3,
    vmax: f64,
    prediction: u32,
    settled: bool,
    force: V3,
    scale: f64,
    cols: (Option<usize>, Option<usize>, Option<usize>),
}

fn vote(label: u32) -> Vote {
    match label {
        2 => Vote::Direction,
        3 => Vote::Parking,
        _ => Vote::Harmony,
    }
}

fn label(v: Vote) -> u32 {
    match v {
        Vote::Harmony => 1,
        Vote::Direction => 2,
        Vote::Parking => 3,
    }
}

fn count(n: f64, key: &'static str) -> Result<usize, ControllerError> {
    if n.is_finite() && n >= 1.0 && n.fract() == 0.0 && n <= 1e6 {
        Ok(n as usize)
    } else {
        Err(ControllerError::Count { key, value: n })
    }
}

impl ConflictResolver {
    /// The controller of an instance, with its classifier.
    pub fn new(
        inst: &Instance,
        p: &ResolverParams,
        forest: Arc<Forest>,
        layout: &Layout,
    ) -> Result<Self, ControllerError> {
        let sensor_hz = inst.robot.sensor_rate.value();
        let window = count(p.vote_window.value(), "vote_window")?;
        let hop = count(p.vote_hop.value(), "vote_hop")?;
        Ok(ConflictResolver {
            forest,
            params: RoleParams::at_rate(p.fade.value(), sensor_hz),
            state: RoleState::START,
            estimator: Estimator::new(
                count(p.window.value(), "window")?,
                p.settle_threshold.value(),
                p.force_gate.value(),
            ),
            voting: VotingBuffer::new(window, hop),
            xi: p.gain.value(),
            d_t: p.catchment.value(),
            d_s: p.start_ramp.value(),
            radius: p.workspace_radius.value(),
            base: v3(values(p.workspace_centre.as_ref().unwrap_or(&inst.robot.base))),
            r_human: values(&inst.human.grasp.point),
            r_robot: values(&inst.robot.grasp.point),
            period: SampleHold::period_for(sensor_hz, inst.rate.value()),
            tick: 0,
            target: V3::ZERO,
            start: V3::ZERO,
            vmax: 0.0,
            prediction: 0,
            settled: false,
            force: V3::ZERO,
            scale: 0.0,
            cols: (
                layout.get("robot.apf.force.x"),
                layout.get("robot.apf.scale"),
                layout.get("robot.resolver.settled"),
            ),
        })
    }

    /// The target the settled direction points at, if it is settled and its ray meets the
    /// workspace circle.
    fn candidate(&self, object: V3) -> Option<V3> {
        let theta = self.estimator.settled()?;
        let q = object - self.base;
        let p = on_circle([q.x, q.y], theta, self.radius)?;
        Some(V3::new(self.base.x + p[0], self.base.y + p[1], object.z))
    }

    /// One F/T sample: estimator, classifier, voting, role machine.
    fn sample(&mut self, obs: &Observation) {
        self.estimator.push(obs.human[0], obs.human[1]);
        let emitted = if self.state.role == Role::Proactive {
            let x = features(at_origin(obs.human, self.r_human), at_origin(obs.wrist, self.r_robot));
            self.voting.push(vote(self.forest.predict(&x)))
        } else {
            None
        };
        let candidate = self.candidate(obs.object);
        self.settled = candidate.is_some();
        let speed = obs.ee_vel.x.hypot(obs.ee_vel.y);
        let inputs = RoleInputs {
            vote: emitted,
            settled: self.settled,
            still: speed <= STILL_FRACTION * self.vmax,
        };
        let was = self.state.role;
        let (next, clear) = roles::step(self.state, inputs, self.params);
        if clear {
            self.estimator.clear();
        }
        if next.role != was {
            self.voting.clear();
        }
        if was == Role::Follower
            && next.role == Role::Proactive
            && let Some(t) = candidate
        {
            self.target = t;
            self.start = obs.object;
        }
        self.state = next;
        self.prediction = match (self.state.role, self.voting.held()) {
            (Role::Proactive, Some(v)) => label(v),
            _ => 0,
        };
    }
}

impl Controller for ConflictResolver {
    fn step(&mut self, obs: &Observation) -> Command {
        self.vmax = self.vmax.max(obs.ee_vel.x.hypot(obs.ee_vel.y));
        if self.tick.is_multiple_of(self.period) {
            self.sample(obs);
        }
        self.tick += 1;
        let pulls = self.state.has_target || self.state.fade_left > 0;
        self.scale = match obs.scripted {
            Some(Role::Follower) => 0.0,
            Some(Role::Proactive) if self.state.has_target => 1.0,
            _ => roles::scale(&self.state, self.params),
        };
        self.force = if pulls && self.scale > 0.0 {
            hybrid_apf(obs.object, self.start, self.target, self.xi, self.d_t, self.d_s) * self.scale
        } else {
            V3::ZERO
        };
        Command {
            force: self.force,
            torque: V3::ZERO,
            role: obs.scripted.unwrap_or(self.state.role),
            has_target: self.state.has_target,
            target: if self.state.has_target { self.target } else { V3::ZERO },
            prediction: self.prediction,
        }
    }

    fn publish(&self, row: &mut [f64]) {
        let (f, s, settled) = self.cols;
        if let Some(f) = f {
            row[f] = self.force.x;
            row[f + 1] = self.force.y;
            row[f + 2] = self.force.z;
        }
        if let Some(s) = s {
            row[s] = self.scale;
        }
        if let Some(c) = settled {
            row[c] = self.settled as u8 as f64;
        }
    }
}
