//! Robot controllers: what the robot adds to the interaction.
//!
//! A controller reads what a real controller could read — the sensors ([`Observation`]: the
//! human handle and wrist F/T readings at the sensor rate, its own gripper state, its
//! estimate of the object position) but never the human's true intent — and returns a force
//! ([`Command`]) that the plant adds to the human force (admittance: F_T = F_H + F; virtual
//! admittance: u_r = F). Scripted `roles:` override the role the controller would choose.
//!
//! Registry (alphabetical): [`apf`] (S3 C2), [`resolver`] (`conflict-resolver`, S3 C3),
//! [`passive`] (S3 C1), [`s0`] (`sng`, `thmm`, `plan-init`, `homotopy`, `mcdm`: S0 a–e).
//!
//! A controller may learn: it starts a trial from a [`Memory`] and hands the updated one back
//! at [`Controller::end_trial`], which is how a multi-trial scenario carries the learner from
//! one trial to the next (`crate::session`).

pub mod apf;
pub mod passive;
pub mod resolver;
pub mod s0;

pub use s0::Memory;

use crate::math::{Quat, V3};
use dyad_dsl::Instance;
use dyad_dsl::controllers::Controller as Spec;
use dyad_dsl::model::Role;
use dyad_trace::Layout;

/// What the controller may read this tick.
#[derive(Clone, Copy, Debug)]
pub struct Observation {
    /// Time (s).
    pub t: f64,
    /// Control period (s).
    pub dt: f64,
    /// Human handle F/T reading: force (N), torque (N·m).
    pub human: [f64; 6],
    /// Robot wrist F/T reading.
    pub wrist: [f64; 6],
    /// Gripper position (m).
    pub ee_pos: V3,
    /// Gripper velocity (m/s).
    pub ee_vel: V3,
    /// The object position as the robot knows it (gripper minus grasp offset).
    pub object: V3,
    /// The object's orientation as the robot holds it (its starting one turned with the
    /// wrist).
    pub object_rot: Quat,
    /// The wrist's angular velocity (rad/s).
    pub ee_angvel: V3,
    /// The role scripted for now, if any.
    pub scripted: Option<Role>,
}

/// What the controller asks for this tick.
#[derive(Clone, Copy, Debug)]
pub struct Command {
    /// Force added to the plant input (N).
    pub force: V3,
    /// Torque about the object's reference point added to a 6-D plant's input (N·m; zero
    /// for the planar plants, which ignore it).
    pub torque: V3,
    /// The robot's role.
    pub role: Role,
    /// Whether it pulls toward a target.
    pub has_target: bool,
    /// That target (m), or zero.
    pub target: V3,
    /// Classifier label index (`none` = 0).
    pub prediction: u32,
}

/// A robot controller.
pub trait Controller {
    /// One control tick.
    fn step(&mut self, obs: &Observation) -> Command;
    /// Writes the controller's own signals (`robot.<controller>.*`) into the row.
    fn publish(&self, row: &mut [f64]);
    /// The end of a trial: what the controller learned, for the next one (nothing, unless it
    /// learns).
    fn end_trial(&mut self) -> Memory {
        Memory::default()
    }
}

/// Builds the controller of an instance, or says why this build cannot. `memory` is what
/// earlier trials taught a learning controller; `assisted: false` (a training trial) runs it
/// only to publish its signals while the robot follows ([`passive::Unassisted`]).
pub fn build(inst: &Instance, layout: &Layout, memory: Memory, assisted: bool) -> Result<Box<dyn Controller>, String> {
    let own = build_own(inst, layout, memory, assisted)?;
    Ok(if assisted {
        own
    } else {
        Box::new(passive::Unassisted(own))
    })
}

fn build_own(inst: &Instance, layout: &Layout, memory: Memory, assisted: bool) -> Result<Box<dyn Controller>, String> {
    match &inst.robot.controller {
        Spec::Passive => Ok(Box::new(passive::Passive)),
        Spec::Apf(p) => Ok(Box::new(apf::Apf::new(inst, p, layout)?)),
        Spec::ConflictResolver(p) => {
            let forest = match &p.model {
                None => resolver::model::builtin(),
                Some(path) => resolver::model::load(std::path::Path::new(path)),
            }
            .map_err(|e| e.0)?;
            Ok(Box::new(resolver::ConflictResolver::new(inst, p, forest, layout)?))
        }
        Spec::Sng(p) if p.space == dyad_dsl::controllers::SngSpace::Pose => {
            Ok(Box::new(s0::pose::PosePlanner::new(inst, p, layout)?))
        }
        Spec::Sng(_) | Spec::Thmm(_) | Spec::PlanInit(_) | Spec::Homotopy(_) | Spec::Mcdm(_) => {
            Ok(Box::new(s0::S0::new(inst, layout, memory, assisted)?))
        }
    }
}
