//! Dyad's simulator: a rigid object carried by a human and a robot through a cluttered world.
//!
//! # Brief overview
//! [`Sim::new`] builds the world of an [`Instance`](dyad_dsl::Instance): a rapier3d-f64
//! [`world::World`] (z-up gravity, fixed obstacles, the object as a dynamic body), the robot
//! model ([`robots`]), its plant ([`plant`]: S3's admittance filter or S0's virtual
//! admittance), the controller under test ([`controllers`]), the human partner ([`humans`])
//! and the sensors ([`sensors`]). [`Sim::run`] steps it at the scenario's fixed rate and
//! returns a columnar [`dyad_trace::Trace`] of every signal (`dyad_dsl::signals`) plus how the run
//! ended ([`RunEnd`]); [`metrics`] computes the seed papers' measures from a trace.
//!
//! A run is a pure function of the instance and the build: fixed step, seeded ChaCha per
//! partner, no hash-map iteration feeding the world, rapier's `enhanced-determinism`.
//!
//! ```
//! let loaded = dyad_dsl::load_str("d.yaml", dyad_dsl::DEFAULT_SCENARIO).unwrap();
//! let inst = loaded.scenario.nominal();
//! let run = dyad_engine::Sim::new(&inst, &dyad_engine::Resources::new()).unwrap().run();
//! assert!(run.end.is_completed());
//! assert_eq!(run.trace.len() as u64, inst.ticks() + 1);
//! ```
//!
//! Invariant: the engine never names a property. It publishes signals and the derived
//! columns (`dist(…)`, `clearance(…)`) the instance's formulas use; checking them is
//! `dyad-properties`' business.

pub mod controllers;
pub mod coupling;
pub mod humans;
pub mod learning;
pub mod math;
pub mod metrics;
pub mod planning;
pub mod plant;
pub mod record;
mod resources;
pub mod robots;
pub mod sensors;
pub mod session;
mod sim;
pub mod teleop;
pub mod world;

pub use planning::cache::CoverStore;
pub use resources::{PlannedPath, Resources};
pub use sim::{RunEnd, RunResult, SetupError, SetupReason, Sim, Trial, preflight};
