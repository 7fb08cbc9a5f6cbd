//! Feedback motion planning (S0 §II-B): [`sng`], the sampling-based neighborhood graph, on
//! the free-space distance oracles of [`cspace`] (parry queries on a scenario's obstacles).
//!
//! [`cache`] keeps built covers on disk; [`index`] is the multi-level grid that answers the
//! cover's, the graph's and k(x)'s spatial questions. The controllers that use a plan are in
//! `crate::controllers::s0`.

pub mod cache;
pub mod cspace;
pub mod index;
pub mod sng;
