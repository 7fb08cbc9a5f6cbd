//! The master device: a haptic stylus (S4: 3D Systems Touch X) held by the operator, and its
//! mapping to the remote arm's workspace.
//!
//! The stylus tip is a point mass m with viscous friction b inside a box workspace:
//! m ẍ = F_hand + F_rendered − b ẋ, by semi-implicit Euler; at a wall the position is held and
//! the outward velocity removed. The device renders the commanded feedback up to its peak
//! force, scaled down along its direction (a device cannot push harder than its motors).
//! The mapping is remote = offset + scale·x (the stylus frame aligned with the remote world as
//! the operator sees it on the screen [DECISION: S4 does not give its mapping]).

use crate::math::V3;

/// A haptic device.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Device {
    /// Workspace edge lengths (m), centred on the stylus's home.
    pub workspace: V3,
    /// Apparent mass at the tip (kg).
    pub mass: f64,
    /// Viscous friction (N·s/m).
    pub damping: f64,
    /// The peak force it renders (N).
    pub max_force: f64,
}

/// 3D Systems Touch X: a 160 (width) × 120 (height) × 120 (depth) mm workspace and 7.9 N peak
/// force (the manufacturer's specification), here in the remote world's axes (x the depth
/// away from the operator, y the width, z the height); apparent mass 45 g at the tip (the
/// Touch family's published figure) and 0.5 N·s/m of friction [DECISION: no published
/// damping].
pub const TOUCH_X: Device = Device {
    workspace: V3::new(0.12, 0.16, 0.12),
    mass: 0.045,
    damping: 0.5,
    max_force: 7.9,
};

/// remote = offset + scale·stylus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mapping {
    /// Metres of remote motion per metre of stylus motion.
    pub scale: f64,
    /// Where the stylus's home maps to (m, world).
    pub offset: V3,
}

impl Mapping {
    /// The remote point of a stylus position.
    pub fn to_remote(&self, x: V3) -> V3 {
        self.offset + x * self.scale
    }

    /// The stylus position of a remote point.
    pub fn to_stylus(&self, p: V3) -> V3 {
        (p - self.offset) / self.scale
    }
}

/// The stylus's state.
#[derive(Clone, Debug)]
pub struct Stylus {
    device: Device,
    /// Tip position relative to home (m).
    pub x: V3,
    /// Tip velocity (m/s).
    pub v: V3,
    rendered: V3,
    saturated: bool,
}

impl Stylus {
    /// At rest at `x` (clamped into the workspace).
    pub fn new(device: Device, x: V3) -> Stylus {
        let half = device.workspace / 2.0;
        Stylus {
            device,
            x: x.clamp(-half, half),
            v: V3::ZERO,
            rendered: V3::ZERO,
            saturated: false,
        }
    }

    /// The device.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// What the motors rendered on the last step (N).
    pub fn rendered(&self) -> V3 {
        self.rendered
    }

    /// Whether the last command exceeded the peak force.
    pub fn saturated(&self) -> bool {
        self.saturated
    }

    /// One step: the operator's hand pushes with `hand` and the motors are commanded
    /// `command` (N).
    pub fn step(&mut self, hand: V3, command: V3, dt: f64) {
        let m = command.length();
        self.saturated = m > self.device.max_force;
        self.rendered = if self.saturated {
            command * (self.device.max_force / m)
        } else {
            command
        };
        let f = hand + self.rendered - self.v * self.device.damping;
        self.v += f * (dt / self.device.mass);
        self.x += self.v * dt;
        let half = self.device.workspace / 2.0;
        for a in 0..3 {
            if self.x[a] > half[a] {
                self.x[a] = half[a];
                self.v[a] = self.v[a].min(0.0);
            } else if self.x[a] < -half[a] {
                self.x[a] = -half[a];
                self.v[a] = self.v[a].max(0.0);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_push_reaches_the_terminal_velocity_of_the_friction() {
        // m v' = F − b v: v(t) = F/b (1 − e^{−bt/m}); 0.05 N on Touch X: 0.1 m/s, τ = 0.09 s.
        let mut s = Stylus::new(TOUCH_X, V3::new(0.0, -0.07, 0.0));
        let dt = 1e-4;
        for _ in 0..900 {
            s.step(V3::new(0.0, 0.05, 0.0), V3::ZERO, dt);
        }
        let expect = 0.1 * (1.0 - (-0.09f64 * 0.5 / 0.045).exp());
        assert!((s.v.y - expect).abs() < 2e-4, "{} vs {expect}", s.v.y);
    }

    #[test]
    fn the_walls_hold_and_the_motors_saturate() {
        let mut s = Stylus::new(TOUCH_X, V3::ZERO);
        for _ in 0..2000 {
            s.step(V3::new(0.0, 0.0, 1.0), V3::ZERO, 1e-3);
        }
        assert_eq!(s.x.z, 0.06);
        assert!(s.v.z <= 0.0);
        s.step(V3::ZERO, V3::new(0.0, 10.0, 0.0), 1e-3);
        assert!(s.saturated());
        assert!((s.rendered().length() - 7.9).abs() < 1e-12);
    }

    #[test]
    fn the_mapping_round_trips() {
        let m = Mapping {
            scale: 4.0,
            offset: V3::new(0.5, 0.0, 0.2),
        };
        let p = m.to_remote(V3::new(0.01, -0.02, 0.03));
        assert!((p - V3::new(0.54, -0.08, 0.32)).length() < 1e-12);
        assert!((m.to_stylus(p) - V3::new(0.01, -0.02, 0.03)).length() < 1e-12);
    }
}
