//! Minimum-jerk point-to-point reference (Flash & Hogan 1985).
//!
//! p(τ) = p0 + (p1 − p0)(10τ³ − 15τ⁴ + 6τ⁵), τ = (t − t0)/T ∈ [0, 1]; zero velocity and
//! acceleration at both ends.
//!
//! ```
//! use dyad_engine::humans::MinJerk;
//! use dyad_engine::math::V3;
//! let m = MinJerk::new(V3::ZERO, V3::new(1.0, 0.0, 0.0), 0.0, 2.0);
//! let (p, v) = m.at(1.0);
//! assert!((p.x - 0.5).abs() < 1e-12);          // halfway at half time
//! assert!((v.x - 1.875 / 2.0).abs() < 1e-12);  // peak speed 1.875 · distance / T
//! ```

use crate::math::V3;

/// A minimum-jerk segment.
#[derive(Clone, Copy, Debug)]
pub struct MinJerk {
    from: V3,
    to: V3,
    t0: f64,
    duration: f64,
}

impl MinJerk {
    /// From `from` at `t0` to `to` in `duration` seconds (> 0).
    pub fn new(from: V3, to: V3, t0: f64, duration: f64) -> MinJerk {
        MinJerk {
            from,
            to,
            t0,
            duration: duration.max(1e-6),
        }
    }

    /// Standing still at `p`.
    pub fn hold(p: V3, t0: f64) -> MinJerk {
        MinJerk::new(p, p, t0, 1.0)
    }

    /// Position and velocity at time `t`.
    pub fn at(&self, t: f64) -> (V3, V3) {
        let tau = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        let ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / self.duration;
        let d = self.to - self.from;
        (self.from + d * s, d * ds)
    }

    /// The end point.
    pub fn end(&self) -> V3 {
        self.to
    }
}
