//! The pieces of S3's conflict resolver (C3), each a small deterministic module with
//! docs/algorithms.md's sanity numbers as tests:
//! - [`roles`]: the role machine (follower / proactive, fade, re-arm), model-checked by
//!   `dyad check --model`;
//! - [`features`]: the 30 haptic interaction features of a human/robot wrench pair (§5);
//! - [`voting`]: the voting buffer over raw classifier predictions (§8.4);
//! - [`estimate`]: the human's target from the settling direction of their force (§8.2).
//!
//! - [`forest`]: the random-forest classifier (smartcore-grown, flat copy, model files);
//! - [`model`]: the shipped model and user model files, loaded once per process;
//! - [`train`]: the training experiment TS1–TS16 that produces the model;
//! - [`controller`]: [`ConflictResolver`], the `conflict-resolver` controller joining them.

pub mod controller;
pub mod estimate;
pub mod features;
pub mod forest;
pub mod model;
pub mod roles;
pub mod train;
pub mod voting;

pub use controller::ConflictResolver;
