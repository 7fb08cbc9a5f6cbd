//! `demonstrator`: S2 §V-A's teacher, simulated. In S2 the gravity-compensated robot is
//! guided kinesthetically by a teacher while carrying the load with the partner; here the
//! teacher's hand is a spring–damper on a minimum-jerk path of the end effector from where it
//! holds the load at the start frame to where it would hold it at the target frame (the grasp
//! carried with the frames' yaw), lifted by `lift`·sin(πs) at mid-way, plus the teacher's press
//! `squeeze` along the grasp's inward direction and the share of the load's weight it feels
//! when it takes hold [DECISION: a teacher holds the load up as well as guiding it]. The robot
//! is the unit mass S2 models: ẍ = F_teacher − F_e.

use super::{frame, inward, load_force};
use crate::controllers::{Command, Controller, ControllerError, Observation};
use crate::humans::minjerk::MinJerk;
use crate::math::{V3, quat_from_rpy};
use dyad_dsl::Instance;
use dyad_dsl::controllers::DemonstratorParams;
use dyad_dsl::model::Role;
use dyad_trace::Layout;

/// The simulated teacher.
pub struct Demonstrator {
    start: super::TaskFrame,
    target: super::TaskFrame,
    delay: f64,
    duration: f64,
    squeeze: f64,
    lift: f64,
    k: f64,
    d: f64,
    inward: V3,
    /// Set on the first tick: the path and the weight share held.
    path: Option<(MinJerk, V3)>,
    load: f64,
    col: Option<usize>,
}

impl Demonstrator {
    /// The teacher of an instance.
    pub fn new(inst: &Instance, p: &DemonstratorParams, layout: &Layout) -> Result<Demonstrator, ControllerError> {
        Ok(Demonstrator {
            start: frame(inst, "start frame", p.start.as_ref(), &p.start_yaw)?,
            target: frame(inst, "target frame", Some(&p.target), &p.target_yaw)?,
            delay: p.delay.value(),
            duration: p.duration.value(),
            squeeze: p.squeeze.value(),
            lift: p.lift.value(),
            k: p.stiffness.value(),
            d: p.damping.value(),
            inward: inward(inst),
            path: None,
            load: 0.0,
            col: layout.get("robot.load_force"),
        })
    }
}

impl Controller for Demonstrator {
    fn step(&mut self, obs: &Observation) -> Command {
        let fe = V3::new(obs.wrist[0], obs.wrist[1], obs.wrist[2]);
        let (start, target) = (self.start, self.target);
        let (delay, duration) = (self.delay, self.duration);
        let (path, carried) = self.path.get_or_insert_with(|| {
            // Where the end effector holds the load at the target: its offset from the start
            // frame's origin, turned by the change of yaw.
            let turn = quat_from_rpy([0.0, 0.0, target.yaw - start.yaw]);
            let end = target.origin + turn * (obs.ee_pos - start.origin);
            (MinJerk::new(obs.ee_pos, end, delay, duration), fe)
        });
        let (p, v) = path.at(obs.t);
        let s = ((obs.t - delay) / duration).clamp(0.0, 1.0);
        let (sin, cos) = (std::f64::consts::PI * s).sin_cos();
        let ds = if obs.t > delay && obs.t < delay + duration {
            1.0 / duration
        } else {
            0.0
        };
        let p = p + V3::Z * (self.lift * sin);
        let v = v + V3::Z * (self.lift * std::f64::consts::PI * cos * ds);
        let press = obs.object_rot * self.inward * self.squeeze;
        let teacher = (p - obs.ee_pos) * self.k + (v - obs.ee_vel) * self.d + press + *carried;
        self.load = load_force(obs, self.inward);
        Command {
            force: teacher - fe,
            torque: V3::ZERO,
            role: obs.scripted.unwrap_or(Role::Proactive),
            has_target: true,
            target: target.origin,
            prediction: 0,
        }
    }

    fn publish(&self, row: &mut [f64]) {
        if let Some(l) = self.col {
            row[l] = self.load;
        }
    }
}
