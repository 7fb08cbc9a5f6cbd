//! Signal temporal logic over columnar traces: robustness, horizons.

pub mod robustness;
pub mod window;

/// The horizon is the language's (validation needs it); the monitor uses it from there.
pub use dyad_dsl::formula::horizon;
pub use robustness::{Columns, MonitorError, robustness};
