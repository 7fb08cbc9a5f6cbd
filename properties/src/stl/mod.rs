//! Signal temporal logic over columnar traces: robustness, horizons.

pub mod horizon;
pub mod robustness;
pub mod window;

pub use horizon::horizon;
pub use robustness::{Columns, MonitorError, robustness};
