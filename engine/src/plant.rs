//! The two plant modes: how the controller's and the human's forces become motion.
//!
//! - [`Admittance`] (S3; ALGORITHMS.md §8.3): the end effector tracks the reference velocity
//!   of Y(s) = V_REF/F_T = K_A/(τ_A s + 1), discretised by zero-order hold (exact for a force
//!   held over the tick): v[k] = a v[k−1] + K_A(1 − a) F[k−1], a = e^{−T/τ_A}. Applied per
//!   axis in the horizontal plane; the robot holds height and orientation [DECISION: S3's
//!   motions are planar, and a vertical admittance would let the weight the human carries
//!   drive the robot upward].
//! - [`VirtualAdmittance`] (S0 eq. 1; ALGORITHMS.md §1.4): the rendered object follows
//!   M ẍ + D ẋ = u_h + u_r, integrated by semi-implicit Euler
//!   (ẋ ← ẋ + T M⁻¹(u − D ẋ); x ← x + T ẋ), in the horizontal plane.
//!
//! ```
//! use dyad_engine::plant::Admittance;
//! // ALGORITHMS.md §8.3: a 10 N step from rest reaches 0.105564 m/s after 54 ticks.
//! let mut y = Admittance::new(0.0167, 0.054, 1e-3);
//! let mut v = 0.0;
//! for _ in 0..54 { v = y.step([10.0, 0.0, 0.0])[0]; }
//! assert!((v - 0.105564).abs() < 1e-6);
//! ```

use crate::math::V3;

/// Y(s) = K_A/(τ_A s + 1) per horizontal axis, zero-order hold.
#[derive(Clone, Debug)]
pub struct Admittance {
    a: f64,
    b: f64,
    v: [f64; 2],
}

impl Admittance {
    /// Gain K_A ((m/s)/N), time constant τ_A (s), period T (s).
    pub fn new(gain: f64, tau: f64, dt: f64) -> Admittance {
        let a = (-dt / tau).exp();
        Admittance {
            a,
            b: gain * (1.0 - a),
            v: [0.0; 2],
        }
    }

    /// The discrete pole a = e^{−T/τ_A}.
    pub fn pole(&self) -> f64 {
        self.a
    }

    /// The input gain K_A(1 − a).
    pub fn input_gain(&self) -> f64 {
        self.b
    }

    /// Takes this tick's total force F_T[k], held over the tick, and returns
    /// v[k+1] = a v[k] + K_A(1 − a) F_T[k].
    pub fn step(&mut self, force: [f64; 3]) -> [f64; 3] {
        for i in 0..2 {
            self.v[i] = self.a * self.v[i] + self.b * force[i];
        }
        [self.v[0], self.v[1], 0.0]
    }

    /// Resets the filter state to a velocity (after the robot stalls).
    pub fn reset(&mut self, v: V3) {
        self.v = [v.x, v.y];
    }
}

/// M ẍ + D ẋ = u, semi-implicit Euler, horizontal plane.
#[derive(Clone, Debug)]
pub struct VirtualAdmittance {
    mass: f64,
    damping: f64,
    dt: f64,
    /// Position (m).
    pub x: [f64; 2],
    /// Velocity (m/s).
    pub v: [f64; 2],
}

impl VirtualAdmittance {
    /// Mass M (kg), damping D (N·s/m), period T (s), initial position.
    pub fn new(mass: f64, damping: f64, dt: f64, x0: [f64; 2]) -> VirtualAdmittance {
        VirtualAdmittance {
            mass,
            damping,
            dt,
            x: x0,
            v: [0.0; 2],
        }
    }

    /// One tick with total force u (N); returns the new position and velocity.
    pub fn step(&mut self, u: [f64; 3]) -> ([f64; 2], [f64; 2]) {
        for i in 0..2 {
            self.v[i] += self.dt / self.mass * (u[i] - self.damping * self.v[i]);
            self.x[i] += self.dt * self.v[i];
        }
        (self.x, self.v)
    }

    /// Moves the rendered state (after the robot stalls against an obstacle).
    pub fn reset(&mut self, x: [f64; 2], v: [f64; 2]) {
        self.x = x;
        self.v = v;
    }
}

/// Exact position of the discrete update of [`VirtualAdmittance`] after `k` ticks of a
/// constant force from rest at 0 (one axis): with c = 1 − T D/M, v_k = (F/D)(1 − c^k) and
/// x_k = T Σ_{j=1..k} v_j = (T F/D)(k − c(1 − c^k)/(1 − c)).
pub fn virtual_discrete_position(mass: f64, damping: f64, dt: f64, force: f64, k: u32) -> f64 {
    let c = 1.0 - dt * damping / mass;
    let ck = c.powi(k as i32);
    dt * force / damping * (k as f64 - c * (1.0 - ck) / (1.0 - c))
}

/// Closed-form position of M ẍ + D ẋ = F from rest at 0:
/// x(t) = (F/D)(t − (M/D)(1 − e^{−D t/M})).
pub fn virtual_exact_position(mass: f64, damping: f64, force: f64, t: f64) -> f64 {
    let tau = mass / damping;
    force / damping * (t - tau * (1.0 - (-t / tau).exp()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn admittance_coefficients_and_step_response_match_algorithms_8_3() {
        let mut y = Admittance::new(0.0167, 0.054, 1e-3);
        assert!((y.pole() - 0.981652).abs() < 1e-6);
        assert!((y.input_gain() - 3.064133e-4).abs() < 1e-10);
        let mut v = Vec::new();
        for _ in 0..1000 {
            v.push(y.step([10.0, 0.0, 0.0])[0]);
        }
        assert!((v[0] - 0.003064).abs() < 1e-6);
        assert!((v[53] - 0.105564).abs() < 1e-6);
        assert!((v[999] - 0.167000).abs() < 1e-6);
    }

    #[test]
    fn virtual_admittance_follows_its_discrete_solution_and_the_ode() {
        // S0: M = 100 kg, D = 400 N s/m; a constant 20 N push for 10 s at 1 kHz.
        let (m, d, dt, f) = (100.0, 400.0, 1e-3, 20.0);
        let mut p = VirtualAdmittance::new(m, d, dt, [0.0, 0.0]);
        let mut x = 0.0;
        for k in 1..=10_000u32 {
            x = p.step([f, 0.0, 0.0]).0[0];
            let exact_discrete = virtual_discrete_position(m, d, dt, f, k);
            assert!((x - exact_discrete).abs() < 1e-9, "tick {k}: {x} vs {exact_discrete}");
        }
        let ode = virtual_exact_position(m, d, f, 10.0);
        // Semi-implicit Euler lags the ODE by about v·T/2 plus the transient's O(T) error:
        // here 0.05 % of the 0.4875 m travelled, well inside the 0.5 % bound.
        assert!(((x - ode) / ode).abs() < 5e-3, "{x} vs {ode}");
        assert!(((x - ode) / ode).abs() > 0.0);
    }
}
