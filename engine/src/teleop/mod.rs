//! S4's shared-control teleoperation (docs/simulation.md §9): an operator's stylus commands a
//! remote arm whose gripper sorts objects into trays; the stylus renders the remote contact
//! forces and, when guidance is on, the guidance of `crate::controllers::guidance`.
//!
//! [`scene`] is the remote world: the table, trays and objects, and the gripper that pushes,
//! grasps, holds and lets go. [`device`] is the master: the stylus and its mapping to the
//! remote workspace. [`trial`] steps the operator, the stylus, the arm and the remote world
//! together for one sorting trial; [`measures`] are S4's measures of one; [`demos`] makes the
//! expert's demonstrations and learns the primitives, which [`file`] saves and loads;
//! [`scenario`] runs a `teleop:` scenario's instance as a trace.

pub mod demos;
pub mod device;
pub mod file;
pub mod measures;
pub mod scenario;
pub mod scene;
pub mod trial;
