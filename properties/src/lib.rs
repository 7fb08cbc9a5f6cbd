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
//!
//! ```
//! // A trace with the default scenario's columns, the object resting at the start.
//! let loaded = dyad_dsl::load_str("d.yaml", dyad_dsl::DEFAULT_SCENARIO).unwrap();
//! let inst = loaded.scenario.nominal();
//! let layout = dyad_trace::Layout::for_instance(&inst);
//! let mut trace = dyad_trace::Trace::new(layout.clone(), 0.001, 3);
//! for _ in 0..3 {
//!     trace.push(&vec![0.0; layout.width()]);
//! }
//! let report = dyad_properties::check(&inst, &trace).unwrap();
//! assert_eq!(report.properties.len(), inst.properties.len());
//! ```
//!
//! Invariant: this crate reads columns and knows nothing of the simulation: its dependency
//! tree is the scenario language and the columnar trace (`dyad-trace`), no rapier, no
//! parry, no nalgebra. Running instances and judging them is `dyad-explore`'s business.

pub mod csv;
pub mod stl;
pub mod verdict;

pub use verdict::{Outcome, Report, Verdict, check};
