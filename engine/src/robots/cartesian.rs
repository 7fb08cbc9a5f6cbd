//! The `cartesian` robot: a gripper body with velocity, acceleration and workspace limits.
//!
//! It tracks the commanded velocity exactly unless a limit binds: the speed is capped at
//! `limits.velocity`, the change of velocity per tick at `limits.acceleration`·T, and the
//! gripper stays inside the sphere of radius `limits.workspace` around the base (the
//! outward velocity is removed at the boundary). Its wrist turns at the commanded angular
//! velocity without limits (a 6-D plan's orientation; the DSL has no angular limits yet).

use super::Robot;
use crate::math::{Quat, V3};

/// A Cartesian gripper.
#[derive(Clone, Debug)]
pub struct Cartesian {
    pos: V3,
    vel: V3,
    base: V3,
    max_vel: f64,
    max_acc: f64,
    reach: f64,
    limited: bool,
    rot: Quat,
    angvel: V3,
}

impl Cartesian {
    /// A gripper at `pos`, at rest, with its base at `base`.
    pub fn new(pos: V3, base: V3, max_vel: f64, max_acc: f64, reach: f64) -> Cartesian {
        Cartesian {
            pos,
            vel: V3::ZERO,
            base,
            max_vel,
            max_acc,
            reach,
            limited: false,
            rot: Quat::IDENTITY,
            angvel: V3::ZERO,
        }
    }
}

impl Robot for Cartesian {
    fn ee(&self) -> (V3, V3) {
        (self.pos, self.vel)
    }

    fn track(&mut self, v_ref: V3, dt: f64) {
        self.limited = false;
        let mut v = v_ref;
        let speed = v.length();
        if speed > self.max_vel {
            v *= self.max_vel / speed;
            self.limited = true;
        }
        let dv = v - self.vel;
        let max_dv = self.max_acc * dt;
        if dv.length() > max_dv {
            v = self.vel + dv * (max_dv / dv.length());
            self.limited = true;
        }
        let mut next = self.pos + v * dt;
        let r = next - self.base;
        if r.length() > self.reach {
            let n = r / r.length();
            next = self.base + n * self.reach;
            let out = v.dot(n);
            if out > 0.0 {
                v -= n * out;
            }
            self.limited = true;
        }
        self.pos = next;
        self.vel = v;
    }

    fn wrist(&self) -> (Quat, V3) {
        (self.rot, self.angvel)
    }

    fn turn(&mut self, omega: V3, dt: f64) {
        self.rot = (Quat::from_scaled_axis(omega * dt) * self.rot).normalize();
        self.angvel = omega;
    }

    fn stall(&mut self, pos: V3, vel: V3) {
        self.pos = pos;
        self.vel = vel;
        self.limited = true;
    }

    fn limited(&self) -> bool {
        self.limited
    }

    fn margin(&self) -> f64 {
        let speed = 1.0 - self.vel.length() / self.max_vel;
        let reach = 1.0 - (self.pos - self.base).length() / self.reach;
        speed.min(reach).clamp(0.0, 1.0)
    }
}
