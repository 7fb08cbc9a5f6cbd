//! Robot controllers: what the robot adds to the interaction.
//!
//! A controller reads what a real controller could read — the sensors ([`Observation`]: the
//! human handle and wrist F/T readings at the sensor rate, its own gripper state, its
//! estimate of the object position) but never the human's true intent — and returns a force
//! ([`Command`]) that the plant adds to the human force (admittance: F_T = F_H + F; virtual
//! admittance: u_r = F). Scripted `roles:` override the role the controller would choose.
//!
//! Registry (alphabetical): [`apf`] (S3 C2), [`resolver`] (`conflict-resolver`, S3 C3),
//! [`passive`] (S3 C1), [`fusion`] (`sng`, `thmm`, `plan-init`, `homotopy`, `mcdm`: S0 a–e),
//! [`s2`] (`tp-gmm-attractor`, `demonstrator`: S2).
//!
//! A controller may learn: it starts a trial from a [`Memory`] and hands the updated one back
//! at [`Controller::end_trial`], which is how a multi-trial scenario carries the learner from
//! one trial to the next (`crate::session`).

pub mod apf;
pub mod fusion;
pub mod guidance;
pub mod passive;
pub mod resolver;
pub mod s2;

pub use fusion::Memory;

use crate::Resources;
use crate::math::{Quat, V3};
use dyad_dsl::Instance;
use dyad_dsl::controllers::Controller as Spec;
use dyad_dsl::model::Role;
use dyad_trace::Layout;

/// Why a controller cannot run an instance.
#[derive(Clone, Debug, PartialEq)]
pub enum ControllerError {
    /// A target the controller heads for is not defined (the language checks this; an
    /// instance built by hand may not).
    UndefinedTarget {
        /// The field that names it, e.g. `APF target`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A method that moves S0's virtual plant runs on another plant.
    NeedsVirtualPlant {
        /// The method, e.g. ``a 6-D pose plan (`space: pose`)``.
        method: &'static str,
        /// What it does with the plant (`moves`, `simulates`).
        verb: &'static str,
    },
    /// The SNG plan cannot be built.
    Plan(fusion::plan::PlanError),
    /// S0's plan-initialised learner cannot learn from its simulated plan.
    PlanInit(crate::learning::thmm::HmmError),
    /// The conflict resolver's classifier model is unusable.
    Classifier(resolver::forest::ModelError),
    /// The TP-GMM model file is unusable.
    TpGmm(crate::learning::tpgmm::file::ModelError),
    /// A count parameter is not a whole number ≥ 1.
    Count {
        /// The parameter's key.
        key: &'static str,
        /// Its value.
        value: f64,
    },
}

impl std::fmt::Display for ControllerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ControllerError::UndefinedTarget { what, name } => write!(f, "{what} `{name}` is not defined"),
            ControllerError::NeedsVirtualPlant { method, verb } => {
                write!(
                    f,
                    "{method} {verb} S0's virtual plant: set `plant: {{ mode: virtual }}`"
                )
            }
            ControllerError::Plan(e) => write!(f, "{e}"),
            ControllerError::PlanInit(e) => write!(f, "the simulated plan cannot initialise the learner: {e}"),
            ControllerError::Classifier(e) => write!(f, "{e}"),
            ControllerError::TpGmm(e) => write!(f, "{e}"),
            ControllerError::Count { key, value } => write!(
                f,
                "the conflict resolver's {key} must be a whole number ≥ 1, not {value}"
            ),
        }
    }
}

impl std::error::Error for ControllerError {}

impl From<fusion::plan::PlanError> for ControllerError {
    fn from(e: fusion::plan::PlanError) -> Self {
        ControllerError::Plan(e)
    }
}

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
    /// The path the controller plans from the start, for a trace to draw (`/robot/plan`);
    /// `None` unless it plans one.
    fn planned_path(&self) -> Option<std::sync::Arc<crate::resources::PlannedPath>> {
        None
    }
}

/// Builds the controller of an instance, or says why this build cannot. `memory` is what
/// earlier trials taught a learning controller; `assisted: false` (a training trial) runs it
/// only to publish its signals while the robot follows ([`passive::Unassisted`]).
/// `resources` holds the plans and classifiers runs share.
pub fn build(
    inst: &Instance,
    layout: &Layout,
    memory: Memory,
    assisted: bool,
    resources: &Resources,
) -> Result<Box<dyn Controller>, ControllerError> {
    let own = build_own(inst, layout, memory, assisted, resources)?;
    Ok(if assisted {
        own
    } else {
        Box::new(passive::Unassisted(own))
    })
}

fn build_own(
    inst: &Instance,
    layout: &Layout,
    memory: Memory,
    assisted: bool,
    resources: &Resources,
) -> Result<Box<dyn Controller>, ControllerError> {
    match &inst.robot.controller {
        Spec::Passive(_) => Ok(Box::new(passive::Passive)),
        Spec::Apf(p) => Ok(Box::new(apf::Apf::new(inst, p, layout)?)),
        Spec::ConflictResolver(p) => {
            let forest = resolver::model::forest(p, resources).map_err(ControllerError::Classifier)?;
            Ok(Box::new(resolver::ConflictResolver::new(inst, p, forest, layout)?))
        }
        Spec::Sng(p) if p.space == dyad_dsl::controllers::SngSpace::Pose => {
            Ok(Box::new(fusion::pose::PosePlanner::new(inst, p, layout, resources)?))
        }
        Spec::Sng(_) | Spec::Thmm(_) | Spec::PlanInit(_) | Spec::Homotopy(_) | Spec::Mcdm(_) => Ok(Box::new(
            fusion::Fusion::new(inst, layout, memory, assisted, resources)?,
        )),
        Spec::TpGmmAttractor(p) => Ok(Box::new(s2::attractor::TpGmmAttractor::new(inst, p, layout)?)),
        Spec::Demonstrator(p) => Ok(Box::new(s2::demonstrator::Demonstrator::new(inst, p, layout)?)),
    }
}
