//! Feedback motion planning (S0 §II-B): [`sng`], the sampling-based neighborhood graph, on
//! the free-space distance oracles of [`cspace`] (parry queries on a scenario's obstacles).
//!
//! [`cache`] keeps built covers on disk. The 6-D pose oracle and the `sng` controller that uses the plan
//! are the next steps of the S0 issue.

pub mod cache;
pub mod cspace;
pub mod sng;
