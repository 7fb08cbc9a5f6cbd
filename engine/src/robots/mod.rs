//! Robot models: what moves the gripper when the plant asks for a velocity.
//!
//! The loop talks to a robot only through [`Robot`]: ask it to track a gripper velocity for
//! one tick, read the gripper back, tell it when the grasp spring has hit its force limit.
//! Articulated models (joint chains, IK, torque limits) implement the same trait.

pub mod arm;
mod cartesian;
pub mod diffdrive;
pub mod dual;
pub mod hull;
mod kinematics;
mod multibody;
pub mod urdf;

pub use arm::Arm;
pub use cartesian::Cartesian;
pub use diffdrive::DiffDrive;
pub use dual::DualArm;

use crate::math::{Pose, Quat, V3};
use rapier3d_f64::parry::bounding_volume::Aabb;
use rapier3d_f64::parry::shape::Shape;

/// Why a robot cannot be set up for a run: each names the user's own robot, link or joint.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum RobotError {
    /// The URDF does not give a chain this build simulates.
    Urdf(urdf::UrdfError),
    /// The end-effector link cannot reach where the grasp starts.
    Unreachable {
        /// The robot.
        robot: String,
        /// Its end-effector link.
        ee_link: String,
        /// Where it must be, in its base frame (m).
        target: [f64; 3],
        /// How close inverse kinematics came (m).
        miss: f64,
    },
    /// A chain with no joints to move.
    NoJoints(String),
    /// A home configuration of another length than the chain's joints.
    Home {
        /// The robot.
        robot: String,
        /// Its movable joints.
        joints: usize,
        /// The home's length.
        home: usize,
    },
    /// A joint that closes a loop in the multibody.
    Loop(String),
    /// Not every joint of a model made it into the multibody.
    Incomplete {
        /// The model.
        robot: String,
        /// Joints in the multibody.
        linked: usize,
        /// Joints of the model.
        joints: usize,
    },
    /// The telepresence base's axle direction is undefined: `robot.base` is straight below
    /// or above the grasp.
    BaseUnderGrasp {
        /// The grasp's position in the plane (m).
        at: [f64; 2],
    },
    /// The telepresence base's handle cannot reach the grasp's height.
    HandleHeight {
        /// The handle's range above the floor (m).
        range: (f64, f64),
        /// The grasp's height (m).
        height: f64,
    },
}

impl std::fmt::Display for RobotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RobotError::Urdf(e) => write!(f, "{e}"),
            RobotError::Unreachable {
                robot,
                ee_link,
                target: [x, y, z],
                miss,
            } => write!(
                f,
                "{robot} cannot put its end-effector link `{ee_link}` at ({x:.3}, {y:.3}, {z:.3}) m from its base with its home \
                 orientation (closest {miss:.3} m away): move the robot's base or the grasp"
            ),
            RobotError::NoJoints(r) => write!(f, "{r} has no joints"),
            RobotError::Home { robot, joints, home } => {
                write!(f, "{robot} has {joints} joints but its home configuration has {home}")
            }
            RobotError::Loop(j) => write!(f, "joint `{j}` closes a loop"),
            RobotError::Incomplete { robot, linked, joints } => {
                write!(f, "{robot}: {linked} of its {joints} joints are in the multibody")
            }
            RobotError::BaseUnderGrasp { at: [x, y] } => write!(
                f,
                "the telepresence base faces from `robot.base` toward the grasp, but both are at \
                 ({x:.3}, {y:.3}) m in the plane: put the base behind the grasp"
            ),
            RobotError::HandleHeight {
                range: (lo, hi),
                height,
            } => write!(
                f,
                "the telepresence base's handle reaches {lo:.2}–{hi:.2} m above the floor, but the \
                 grasp starts at {height:.3} m: move the object or the grasp"
            ),
        }
    }
}

impl std::error::Error for RobotError {}

impl From<urdf::UrdfError> for RobotError {
    fn from(e: urdf::UrdfError) -> Self {
        RobotError::Urdf(e)
    }
}

/// What `robot.clearance` asks of the world: `to_obstacles(shape, pose, aabb, below)` gives
/// min(below, the shape's clearance at its world pose), `aabb` a world box that contains the
/// shape (the robot's, transformed from one computed once: a hull's exact box costs a pass
/// over all its vertices every tick).
pub type ToObstacles<'a> = dyn Fn(&dyn Shape, &Pose, &Aabb, f64) -> f64 + 'a;

/// The names of a model's movable joints in the order of `robot.joints.*.jK` (empty for a
/// model without joints or one whose description does not load).
pub fn joint_names(model: &dyad_dsl::model::RobotModel) -> Vec<String> {
    if let dyad_dsl::model::RobotModel::Arm(name) = model
        && *name == dual::MODEL
    {
        return dual::joint_names();
    }
    urdf::Chain::for_model(model)
        .and_then(Result::ok)
        .map(|c| c.movable().map(|j| j.name.clone()).collect())
        .unwrap_or_default()
}

/// A robot as the simulation loop sees it.
pub trait Robot {
    /// Gripper position (m) and velocity (m/s), world frame.
    fn ee(&self) -> (V3, V3);
    /// Advances one tick toward the commanded gripper velocity, within the robot's limits.
    fn track(&mut self, v_ref: V3, dt: f64);
    /// The wrist's rotation from its starting orientation and its angular velocity (rad/s,
    /// world).
    fn wrist(&self) -> (Quat, V3);
    /// Turns the wrist at angular velocity `omega` (rad/s, world) for one tick.
    fn turn(&mut self, omega: V3, dt: f64);
    /// The grasp spring reached the force limit: the gripper is held at `pos`, moving with
    /// the object at `vel`.
    fn stall(&mut self, pos: V3, vel: V3);
    /// Whether a velocity, acceleration, workspace or force limit acted on the last tick.
    fn limited(&self) -> bool;
    /// The wrench the grasp puts on the gripper during the next tick (N, N·m, world). A
    /// kinematic gripper is not moved by it.
    fn load(&mut self, _force: V3, _torque: V3) {}
    /// `robot.limits.margin`: the smallest distance to a limit as a fraction of it (1 far,
    /// 0 at the limit).
    fn margin(&self) -> f64;
    /// The joints of an articulated robot (`robot.joints.*`).
    fn joints(&self) -> Option<&arm::Joints> {
        None
    }
    /// `robot.clearance`: the smallest clearance over the robot's link collision shapes
    /// ([`ToObstacles`]); `+inf` for a robot without links.
    fn clearance(&self, _to_obstacles: &ToObstacles) -> f64 {
        f64::INFINITY
    }
    /// `robot.base.*` of a robot that drives on the floor: its axle's midpoint (m) and its
    /// heading (rad, from +x).
    fn base(&self) -> Option<(f64, f64, f64)> {
        None
    }
}
