//! Ornstein–Uhlenbeck force noise, seeded.
//!
//! dn = −n/τ dt + σ √(2/τ) dW, discretised exactly: n ← n e^{−T/τ} + σ √(1 − e^{−2T/τ}) ξ,
//! so the stationary standard deviation is σ for any step.

use crate::math::V3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// A 3-axis OU process.
#[derive(Clone, Debug)]
pub struct OrnsteinUhlenbeck {
    state: V3,
    decay: f64,
    kick: f64,
}

impl OrnsteinUhlenbeck {
    /// Stationary standard deviation `sigma`, correlation time `tau`, step `dt`.
    pub fn new(sigma: f64, tau: f64, dt: f64) -> OrnsteinUhlenbeck {
        let decay = (-dt / tau).exp();
        OrnsteinUhlenbeck {
            state: V3::ZERO,
            decay,
            kick: sigma * (1.0 - decay * decay).sqrt(),
        }
    }

    /// Advances one step and returns the noise.
    pub fn step(&mut self, rng: &mut ChaCha8Rng) -> V3 {
        let xi = V3::new(
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        );
        self.state = self.state * self.decay + xi * self.kick;
        self.state
    }
}
