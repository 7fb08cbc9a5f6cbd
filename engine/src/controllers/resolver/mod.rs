//! The pieces of S3's conflict resolver (C3), each a small deterministic module with
//! ALGORITHMS.md's sanity numbers as tests:
//! - [`roles`]: the role machine (follower / proactive, fade, re-arm), model-checked by
//!   `dyad check --model`;
//! - [`features`]: the 30 haptic interaction features of a human/robot wrench pair (§5);
//! - [`voting`]: the voting buffer over raw classifier predictions (§8.4);
//! - [`estimate`]: the human's target from the settling direction of their force (§8.2).
//!
//! The controller that joins them with the random-forest classifier is not in this build
//! yet: `kind: conflict-resolver` is refused with a clear error until it lands.

pub mod estimate;
pub mod features;
pub mod roles;
pub mod voting;
