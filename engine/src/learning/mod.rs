//! Learning from demonstration: [`thmm`], S0's time-based left-to-right HMM with GMR
//! prediction; [`tpgmm`], S2's task-parameterised GMM with GMR on time and the attractor
//! extraction of S2 eq. 2; [`promp`], S4's probabilistic movement primitives; [`gaussian`],
//! the log-domain Gaussian the first two use; [`framing`], the checksummed header every
//! model file shares.

pub mod dqn;
pub mod framing;
pub mod gaussian;
pub mod promp;
pub mod thmm;
pub mod tpgmm;
