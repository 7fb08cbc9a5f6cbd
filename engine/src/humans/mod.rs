//! Human partner models.
//!
//! A human model turns the scenario's intent timeline into a wrench at the human grasp.
//! `intent-driven` ([`IntentDriven`]) is the one model of v1.

mod intent;
mod minjerk;
mod noise;

pub use intent::IntentDriven;
pub use minjerk::MinJerk;
pub use noise::OrnsteinUhlenbeck;
