//! Dyad's scenario language, v1.
//!
//! A scenario file names the world, the object, the partners, what the human intends and
//! when, what is assumed and what the robot must guarantee. This crate reads it and tells the
//! user, precisely, whether it is right.
//!
//! # Brief overview
//! - [`load_file`] / [`load_str`] read YAML ([`load`]), validate it ([`validate`]) and return a
//!   [`Scenario`] in SI units with a source span on every value, or an [`Error`] holding every
//!   [`Diagnostic`] found (file, line, column, what was found, what was expected, a hint).
//! - A scalar may be a distribution ([`Dist`]); the scenario is then a *family*.
//!   [`Scenario::nominal`] and [`Scenario::instantiate`] give a concrete [`Instance`], which
//!   [`Instance::to_yaml`] writes back as a file that loads to the same instance.
//! - Formulas ([`formula`]) are signal temporal logic over the single signal list
//!   ([`signals`]), typed and unit-checked.
//! - [`schema::json_schema`] is the JSON Schema of the format, generated from [`raw`].
//!
//! ```
//! let text = dyad_dsl::DEFAULT_SCENARIO;
//! let loaded = dyad_dsl::load_str("default.yaml", text).unwrap();
//! let inst = loaded.scenario.nominal();
//! let again = dyad_dsl::load_str("again.yaml", &inst.to_yaml()).unwrap();
//! assert_eq!(again.scenario.nominal(), inst);
//! ```
//!
//! Invariant: this crate knows nothing of physics, simulation or property checking.

pub mod controllers;
pub mod diag;
pub mod files;
pub mod formula;
pub mod grasp;
pub mod instance;
pub mod load;
pub mod mesh;
pub mod model;
pub mod nesting;
pub mod params;
pub mod parse;
pub mod raw;
pub mod reference;
pub mod schema;
pub mod signals;
pub mod source;
pub mod spans;
pub mod teleop;
pub mod templates;
pub mod timeline;
pub mod units;
pub mod urdf;
pub mod urdf_file;
pub mod validate;
pub mod values;

pub use diag::{Diagnostic, Error, ErrorKind};
pub use instance::{Instance, Site, Value};
pub use load::{Loaded, load_file, load_str};
pub use model::{Dist, Num, Param, Scenario};

/// The embedded default scenario family: S3's direction conflict (ES2) under the APF
/// condition C2, with the human's timing and grip varied. It is what `dyad check` runs when
/// no file is given.
pub const DEFAULT_SCENARIO: &str = include_str!("default.yaml");
