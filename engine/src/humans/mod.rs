//! Human partner models.
//!
//! A human model turns the scenario's intent timeline into a wrench at the human grasp:
//! `intent-driven` (v1's spring-like partner) and `person` (docs/human-models.md), both
//! [`Human`]; `person`'s mechanisms each have their module. [`operator`] is S4's
//! teleoperator, who holds a stylus instead of an object.

mod adapt;
mod impedance;
mod insist;
mod intent;
pub(crate) mod minjerk;
mod noise;
pub mod operator;
mod variability;

pub use adapt::{Adaptation, BIN_S, PATH_S, PathRecorder};
pub use impedance::{Grip, MAX_STIFFNESS_FACTOR};
pub use insist::Effort;
pub use intent::{Human, PARK_TOLERANCE};
pub use minjerk::MinJerk;
pub use noise::{OrnsteinUhlenbeck, SignalDependent};
pub use variability::{MIN_REACTION_S, ex_gaussian, reaction_time, time_factor, via_offset};

/// Why the human of an instance cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum HumanError {
    /// An intent entry heads for a target the instance does not define (the language
    /// checks this; an instance built by hand may not).
    UndefinedTarget(String),
    /// A `when:` condition reads a column the run does not publish.
    MissingColumn(String),
    /// A `when:` condition uses a temporal operator (only state formulas are checked at one
    /// instant; the language refuses them).
    Temporal,
}

impl std::fmt::Display for HumanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HumanError::UndefinedTarget(t) => write!(f, "undefined target `{t}`"),
            HumanError::MissingColumn(c) => write!(f, "the run publishes no column `{c}`"),
            HumanError::Temporal => f.write_str("a temporal operator cannot be checked at one instant"),
        }
    }
}

impl std::error::Error for HumanError {}
