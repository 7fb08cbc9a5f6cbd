//! Dyad: scenario-based testing of physical human-robot interaction.
//!
//! This crate is the `dyad` command line and a thin facade over the member crates; it owns
//! no logic of its own (ARCHITECTURE.md). [`dsl`] reads and validates scenario files.
//!
//! ```
//! let loaded = dyad::dsl::load_str("default.yaml", dyad::dsl::DEFAULT_SCENARIO).unwrap();
//! assert_eq!(loaded.scenario.id, "default-es2-apf");
//! ```

pub use dyad_dsl as dsl;

pub mod cli;
