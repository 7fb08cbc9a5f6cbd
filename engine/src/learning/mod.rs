//! Learning from demonstration (S0 §II-C): [`thmm`], the time-based left-to-right HMM with
//! GMR prediction. The `thmm` controller and multi-trial scenarios that train it come next
//! in the S0 issue.

pub mod thmm;
