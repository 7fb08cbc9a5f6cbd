//! Integration tests of the scenario language: one binary, one module per feature.

mod bad_inputs;
mod families;
mod formulas;
mod fuzz;
mod includes;
mod params;
mod quantities;
mod roundtrip;
mod schema;
mod teleop;
mod urdf;
mod util;
