//! Planning–learning fusion, S0's controllers (docs/algorithms.md §1, §2, §8.6): the SNG feedback planner, the tHMM
//! learner, and the three synergies (plan-based initialisation, homotopy blending, MCDM
//! fusion) — conditions a)–e) of S0 §IV.
//!
//! - [`plan`]: the instance's configuration space, its cover (cached) and the plan to the goal.
//! - [`learner`]: the learner's [`learner::Memory`] (carried from trial to trial) and its
//!   per-tick prediction.
//! - [`arbitration`]: homotopy and MCDM as pure functions.
//! - [`controller`]: the [`controller::Fusion`] controller that joins them.
//! - [`pose`]: `sng` with `space: pose`, the 6-D plan of S0 §V.

pub mod arbitration;
pub mod controller;
pub mod learner;
pub mod plan;
pub mod pose;

pub use controller::Fusion;
pub use learner::Memory;

/// Whether the instance's controller plans the object's 6-D pose (`sng` with
/// `space: pose`), which moves the 6-D virtual plant.
pub fn plans_pose(inst: &dyad_dsl::Instance) -> bool {
    matches!(&inst.robot.controller, dyad_dsl::controllers::Controller::Sng(p) if p.space == dyad_dsl::controllers::SngSpace::Pose)
}
