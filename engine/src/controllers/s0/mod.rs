//! S0's controllers (ALGORITHMS.md §1, §2, §8.6): the SNG feedback planner, the tHMM
//! learner, and the three synergies (plan-based initialisation, homotopy blending, MCDM
//! fusion) — conditions a)–e) of S0 §IV.
//!
//! - [`plan`]: the instance's configuration space, its cover (cached) and the plan to the goal.
//! - [`learner`]: the learner's [`learner::Memory`] (carried from trial to trial) and its
//!   per-tick prediction.
//! - [`fusion`]: homotopy and MCDM as pure functions.
//! - [`controller`]: the [`controller::S0`] controller that joins them.

pub mod controller;
pub mod fusion;
pub mod learner;
pub mod plan;

pub use controller::S0;
pub use learner::Memory;
