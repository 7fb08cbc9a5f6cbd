//! Feedback motion planning (S0 §II-B): [`sng`], the sampling-based neighborhood graph.
//!
//! The planner works in any dimension on a free-space distance oracle; building that oracle
//! from a scenario's obstacles (parry distance queries) and the `sng` controller that uses
//! the plan are the next steps of the S0 issue.

pub mod sng;
