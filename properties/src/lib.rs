//! Dyad's property checker: every assumption and property of a scenario, checked on every
//! run, with a margin that says how close the robot came to breaking it.
//!
//! # Brief overview
//! - [`stl::robustness`] computes ρ(φ, k) at every sample of a trace with RTAMT's
//!   discrete-time offline semantics, in time linear in the trace whatever the windows.
//! - [`stl::horizon`] is a formula's static look-ahead.
//! - [`verdict::check`] evaluates an instance's assumptions, then its properties, into
//!   [`Verdict`]s (holds, robustness, the time of the tightest margin or first violation,
//!   the signal values there, whether a window was cut by the end of the run, and for
//!   `response_latency` the measured latency) and a [`Report`] whose outcome is
//!   holds / violated / discarded.
//! - [`csv`] reads recorded data for `dyad monitor`.
//! - [`explore`] hunts through a scenario family for counterexamples (sweep, proptest
//!   random, robustness-guided search), shrinks them and writes them as files.
//!
//! ```
//! let loaded = dyad_dsl::load_str("d.yaml", dyad_dsl::DEFAULT_SCENARIO).unwrap();
//! let inst = loaded.scenario.nominal();
//! let run = dyad_engine::Sim::new(&inst).unwrap().run();
//! let report = dyad_properties::check(&inst, &run.trace).unwrap();
//! assert_eq!(report.properties.len(), inst.properties.len());
//! ```
//!
//! Invariant: this crate reads traces; it reaches the engine only through "run this
//! instance" ([`explore::Runner`]) and never looks inside the simulation.

pub mod csv;
pub mod explore;
pub mod model;
pub mod stl;
pub mod verdict;

pub use verdict::{Outcome, Report, Verdict, check};
