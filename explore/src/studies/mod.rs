//! The seed papers' evaluation studies in simulation, over simulated subjects:
//! [`conflict`] is S3's (conditions C1–C3 × scenarios ES1–ES3), [`maze`] is S0's (conditions
//! a–e over repeated trials). `dyad report` prints them.

pub mod conflict;
pub mod maze;
