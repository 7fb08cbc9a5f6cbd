//! The robot's grasp: an explicit compliant wrist coupling, which is what the F/T sensor reads.
//!
//! The end effector holds the object through a 6-DoF spring–damper between the gripper frame
//! and the object's grasp point (docs/simulation.md §3: a real
//! wrist sensor reads such a spring): force F = K (x_ee − x_g) + D (v_ee − v_g) at the grasp point, torque
//! τ = −K_r θ − D_r (ω − ω_w) holding the object at its initial orientation turned with the
//! wrist (rotation W, angular velocity ω_w; the identity for a robot that never turns). The wrench is computed from
//! the object's and gripper's motion — never from the controller's command — and a real
//! wrist sensor is exactly such a stiff spring.
//!
//! Stiffness [DECISION]: natural frequency ω = 100 rad/s relative to the object, ζ = 0.7
//! (K = m ω², so the object sags g/ω² ≈ 1 mm under its weight), lowered when a long lever
//! arm would make the explicit update stiff: ω·T·√(max(1, m r²/I_min)) ≤ 0.4. The rotational
//! spring uses the object's largest inertia about the grasp point, J = I_max + m r², with the
//! same frequency rule. The run starts in equilibrium: the gripper sits g m/K above the grasp
//! and the held orientation is offset so the spring already carries the weight's moment about
//! the grasp (a robot controller that knows its payload does the same).
//! The coupling force is capped at the robot's force limit (`limits.force`), and the gripper is
//! held back once the spring alone would exceed it ([`Coupling::stall`]): a position-
//! controlled arm that cannot push harder stops.

use crate::math::{Quat, V3};

/// The grasp spring.
#[derive(Clone, Debug)]
pub struct Coupling {
    k: f64,
    d: f64,
    kr: f64,
    dr: f64,
    /// Grasp point in the object frame (m).
    pub grasp: V3,
    hold: Quat,
    /// Largest force the robot can apply (N).
    pub max_force: f64,
}

/// Largest natural frequency of the coupling (rad/s).
pub const OMEGA: f64 = 100.0;
/// Damping ratio of the coupling.
pub const ZETA: f64 = 0.7;

/// The object's rigid-body state at one tick.
#[derive(Clone, Copy, Debug)]
pub struct BodyState {
    /// Origin position (m).
    pub pos: V3,
    /// Orientation.
    pub rot: Quat,
    /// Centre of mass (m, world).
    pub com: V3,
    /// Linear velocity of the centre of mass (m/s).
    pub linvel: V3,
    /// Angular velocity (rad/s).
    pub angvel: V3,
}

impl BodyState {
    /// Velocity of a world point attached to the body.
    pub fn point_velocity(&self, p: V3) -> V3 {
        self.linvel + self.angvel.cross(p - self.com)
    }
}

/// Mass and principal inertias of the held object.
#[derive(Clone, Copy, Debug)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Smallest principal inertia (kg·m²).
    pub i_min: f64,
    /// Largest principal inertia (kg·m²).
    pub i_max: f64,
}

/// The robot's wrench on the object: force at the grasp point and torque about it (world).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force (N).
    pub force: V3,
    /// Torque about the grasp point (N·m).
    pub torque: V3,
}

impl Coupling {
    /// A coupling for a payload held at `grasp` (object frame, relative to the centre of
    /// mass) with initial orientation `rot`, under `gravity`.
    pub fn new(payload: Payload, grasp: V3, rot: Quat, gravity: V3, dt: f64, max_force: f64) -> Coupling {
        let Payload { mass, i_min, i_max } = payload;
        let i_min = i_min.max(1e-12);
        let lever = (mass * grasp.length_squared() / i_min).max(1.0).sqrt();
        let omega = OMEGA.min(0.4 / (dt * lever));
        let k = mass * omega * omega;
        let d = 2.0 * ZETA * mass * omega;
        let j = i_max + mass * grasp.length_squared();
        let omega_r = OMEGA.min(0.4 / (dt * (j / i_min).sqrt()));
        let kr = j * omega_r * omega_r;
        // The weight's moment about the grasp, r × m g with r from the grasp to the centre of
        // mass, must be cancelled by the spring at the start.
        let r = -(rot * grasp);
        let needed = -r.cross(gravity * mass);
        let hold = Quat::from_scaled_axis(needed / kr) * rot;
        Coupling {
            k,
            d,
            kr,
            dr: 2.0 * ZETA * j * omega_r,
            grasp,
            hold,
            max_force,
        }
    }

    /// The orientation the wrist holds the object at: its initial one turned by `wrist`.
    pub fn held(&self, wrist: Quat) -> Quat {
        wrist * self.hold
    }

    /// Stiffness (N/m).
    pub fn stiffness(&self) -> f64 {
        self.k
    }

    /// World position of the grasp point for an object pose.
    pub fn grasp_point(&self, obj_pos: V3, obj_rot: Quat) -> V3 {
        obj_pos + obj_rot * self.grasp
    }

    /// The wrench for a gripper state (position, velocity, wrist rotation and angular
    /// velocity) and an object state.
    pub fn wrench(&self, ee: V3, ee_vel: V3, wrist: (Quat, V3), body: &BodyState) -> Wrench {
        let g = self.grasp_point(body.pos, body.rot);
        let vg = body.point_velocity(g);
        let (obj_rot, angvel) = (body.rot, body.angvel);
        let mut force = (ee - g) * self.k + (ee_vel - vg) * self.d;
        let n = force.length();
        if n > self.max_force {
            force *= self.max_force / n;
        }
        let err = obj_rot * (wrist.0 * self.hold).inverse();
        let theta = err.to_scaled_axis();
        let torque = -theta * self.kr - (angvel - wrist.1) * self.dr;
        Wrench { force, torque }
    }

    /// Where the gripper must be held so the spring force stays within the robot's force
    /// limit, or `None` when it already does.
    pub fn stall(&self, ee: V3, obj_pos: V3, obj_rot: Quat) -> Option<V3> {
        let g = self.grasp_point(obj_pos, obj_rot);
        let stretch = ee - g;
        let f = stretch.length() * self.k;
        if f > self.max_force {
            Some(g + stretch * (self.max_force / f))
        } else {
            None
        }
    }
}
