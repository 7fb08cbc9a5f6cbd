//! Robot models: what moves the gripper when the plant asks for a velocity.
//!
//! The loop talks to a robot only through [`Robot`]: ask it to track a gripper velocity for
//! one tick, read the gripper back, tell it when the grasp spring has hit its force limit.
//! Articulated models (joint chains, IK, torque limits) implement the same trait.

pub mod arm;
mod cartesian;
pub mod diffdrive;
pub mod dual;
pub mod urdf;

pub use arm::Arm;
pub use cartesian::Cartesian;
pub use diffdrive::DiffDrive;
pub use dual::DualArm;

use crate::math::{Pose, Quat, V3};
use rapier3d_f64::parry::bounding_volume::Aabb;
use rapier3d_f64::parry::shape::Shape;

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
}
