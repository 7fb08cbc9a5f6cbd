//! Feedback motion planning (S0 §II-B): [`sng`], the sampling-based neighborhood graph, on
//! the free-space distance oracles of [`cspace`] (parry queries on a scenario's obstacles).
//!
//! [`cache`] keeps built covers on disk. The controllers that use a plan are in
//! `crate::controllers::s0`; the 6-D pose oracle (S0's door passage) is not built yet.

pub mod cache;
pub mod cspace;
pub mod sng;
