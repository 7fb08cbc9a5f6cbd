//! Learning from demonstration: [`thmm`], S0's time-based left-to-right HMM with GMR
//! prediction; [`tpgmm`], S2's task-parameterised GMM with GMR on time and the attractor
//! extraction of S2 eq. 2; [`gaussian`], the log-domain Gaussian both use.

pub mod gaussian;
pub mod thmm;
pub mod tpgmm;
