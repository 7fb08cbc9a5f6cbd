//! The two plant modes: how the controller's and the human's forces become motion.
//!
//! - [`Admittance`] (S3; docs/algorithms.md §8.3): the end effector tracks the reference velocity
//!   of Y(s) = V_REF/F_T = K_A/(τ_A s + 1), discretised by zero-order hold (exact for a force
//!   held over the tick): v[k] = a v[k−1] + K_A(1 − a) F[k−1], a = e^{−T/τ_A}. Applied per
//!   axis in the horizontal plane; the robot holds height and orientation [DECISION: S3's
//!   motions are planar, and a vertical admittance would let the weight the human carries
//!   drive the robot upward].
//! - [`VirtualAdmittance`] (S0 eq. 1; docs/algorithms.md §1.4): the rendered object follows
//!   M ẍ + D ẋ = u_h + u_r, integrated by semi-implicit Euler
//!   (ẋ ← ẋ + T M⁻¹(u − D ẋ); x ← x + T ẋ), in the horizontal plane.
//! - [`PoseAdmittance`] (S0 §V's 6-D transport): the same law on the object's whole pose in
//!   the planner's weighted coordinates q = (x, y, z, a_r·roll, a_r·pitch, a_r·yaw), so
//!   translation and rotation share M and D: M q̈ + D q̇ = u with u = (F, Aᵀτ / a_r), A the
//!   angles' axes ([`crate::math::rpy_axes`]). In angles that is the rotational admittance
//!   M a_r² θ̈ + D a_r² θ̇ = Aᵀτ [DECISION: S0 gives no rotational parameters; weighting by
//!   a_r is the planner's own metric, so u_plan moves the object as it plans].
//! - [`OperationalPlant`] (S2 eq. 1–2): the end effector is a unit mass in operational space
//!   (S2's perfect dynamic decoupling), its acceleration the controller's command:
//!   ẋ ← ẋ + T u, in three dimensions; the arm's motors realise it with their gravity and load
//!   feedforward (`crate::robots::arm`), which is S2's torque interface with gravity
//!   compensation.
//!
//! ```
//! use dyad_engine::plant::Admittance;
//! // docs/algorithms.md §8.3: a 10 N step from rest reaches 0.105564 m/s after 54 ticks.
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

/// M q̈ + D q̇ = u on a 6-D pose in weighted coordinates, semi-implicit Euler.
#[derive(Clone, Debug)]
pub struct PoseAdmittance {
    mass: f64,
    damping: f64,
    dt: f64,
    /// The weight a_r of the angles (m).
    pub radius: f64,
    /// Pose (x, y, z in m; a_r·roll, a_r·pitch, a_r·yaw in m).
    pub q: [f64; 6],
    /// Its rate.
    pub v: [f64; 6],
}

impl PoseAdmittance {
    /// Mass M (kg), damping D (N·s/m), period T (s), the angles' weight a_r (m), the initial
    /// position and roll/pitch/yaw.
    pub fn new(mass: f64, damping: f64, dt: f64, radius: f64, at: V3, rpy: [f64; 3]) -> PoseAdmittance {
        PoseAdmittance {
            mass,
            damping,
            dt,
            radius,
            q: [at.x, at.y, at.z, radius * rpy[0], radius * rpy[1], radius * rpy[2]],
            v: [0.0; 6],
        }
    }

    /// The period T (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Roll, pitch, yaw (rad).
    pub fn rpy(&self) -> [f64; 3] {
        [
            self.q[3] / self.radius,
            self.q[4] / self.radius,
            self.q[5] / self.radius,
        ]
    }

    /// The generalised force of a force and a world torque about the reference point.
    pub fn generalised(&self, force: V3, torque: V3) -> [f64; 6] {
        let a = crate::math::rpy_axes(self.rpy());
        let r = self.radius;
        [
            force.x,
            force.y,
            force.z,
            a[0].dot(torque) / r,
            a[1].dot(torque) / r,
            a[2].dot(torque) / r,
        ]
    }

    /// One tick with generalised force u; returns the reference point's velocity (m/s) and
    /// the angular velocity (rad/s, world) the robot is to track.
    pub fn step(&mut self, u: [f64; 6]) -> (V3, V3) {
        for i in 0..6 {
            self.v[i] += self.dt / self.mass * (u[i] - self.damping * self.v[i]);
            self.q[i] += self.dt * self.v[i];
        }
        self.velocities()
    }

    /// The reference point's velocity and the world angular velocity of the current rate.
    pub fn velocities(&self) -> (V3, V3) {
        let a = crate::math::rpy_axes(self.rpy());
        let r = self.radius;
        let w = a[0] * (self.v[3] / r) + a[1] * (self.v[4] / r) + a[2] * (self.v[5] / r);
        (V3::new(self.v[0], self.v[1], self.v[2]), w)
    }

    /// Sets the rate from a measured velocity and angular velocity (after the robot stalls).
    pub fn reset_rate(&mut self, vel: V3, angvel: V3) {
        let r = self.radius;
        self.v[..3].copy_from_slice(&[vel.x, vel.y, vel.z]);
        if let Some(rate) = crate::math::rates_for(crate::math::rpy_axes(self.rpy()), angvel) {
            self.v[3] = r * rate[0];
            self.v[4] = r * rate[1];
            self.v[5] = r * rate[2];
        }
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
    fn the_angles_axes_give_the_angular_velocity_and_the_torque_back() {
        // ω from finite differences of R(rpy) against Σ a_i θ'_i; τ back from its generalised
        // forces.
        use crate::math::{quat_from_rpy, rpy_axes, torque_for};
        let rpy = [0.4, -0.3, 1.1];
        let rate = [0.2, -0.5, 0.3];
        let h = 1e-6;
        let next = [rpy[0] + h * rate[0], rpy[1] + h * rate[1], rpy[2] + h * rate[2]];
        let d = quat_from_rpy(next) * quat_from_rpy(rpy).inverse();
        let w_fd = d.to_scaled_axis() / h;
        let a = rpy_axes(rpy);
        let w = a[0] * rate[0] + a[1] * rate[1] + a[2] * rate[2];
        assert!((w - w_fd).length() < 1e-6, "{w:?} vs {w_fd:?}");
        let tau = V3::new(1.0, -2.0, 0.5);
        let g = [a[0].dot(tau), a[1].dot(tau), a[2].dot(tau)];
        assert!((torque_for(a, g).unwrap() - tau).length() < 1e-12);
        // And the plant's rate reset inverts its velocities.
        let mut p = PoseAdmittance::new(100.0, 400.0, 1e-3, 0.5, V3::ZERO, rpy);
        p.reset_rate(V3::new(0.1, 0.0, 0.0), w);
        let (_, w2) = p.velocities();
        assert!((w2 - w).length() < 1e-12);
    }

    #[test]
    fn pose_admittance_is_the_virtual_admittance_on_every_coordinate() {
        // A constant generalised force on each coordinate follows the discrete closed form.
        let (m, d, dt) = (100.0, 400.0, 1e-3);
        let mut p = PoseAdmittance::new(m, d, dt, 0.5, V3::ZERO, [0.0; 3]);
        let u = [20.0, -10.0, 5.0, 2.0, -1.0, 3.0];
        for _ in 0..1000 {
            p.step(u);
        }
        for (i, ui) in u.iter().enumerate() {
            let x = virtual_discrete_position(m, d, dt, *ui, 1000);
            assert!((p.q[i] - x).abs() < 1e-12, "coordinate {i}: {} vs {x}", p.q[i]);
        }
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

/// S2's unit mass: ẋ ← ẋ + T u (the command u is an acceleration, m/s²).
#[derive(Clone, Debug)]
pub struct OperationalPlant {
    dt: f64,
    v: V3,
}

impl OperationalPlant {
    /// Period T (s), at rest.
    pub fn new(dt: f64) -> OperationalPlant {
        OperationalPlant { dt, v: V3::ZERO }
    }

    /// One tick with acceleration `u`; returns the velocity the end effector tracks.
    pub fn step(&mut self, u: V3) -> V3 {
        self.v += u * self.dt;
        self.v
    }

    /// Resets the velocity (after the robot stalls).
    pub fn reset(&mut self, v: V3) {
        self.v = v;
    }
}
