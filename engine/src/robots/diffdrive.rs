//! The `telepresence` robot: a differential-drive base, kinematic, carrying the grasp on a
//! handle ahead of its wheel axle.
//!
//! A differential drive cannot move sideways, but a point at a distance `d` ahead of the
//! axle can move in any planar direction: with the axle midpoint at (x, y), heading θ,
//! forward speed v and turn rate ω, the handle moves at
//!
//! ```text
//! ṗ = [cos θ  −d sin θ] [v]        [v]   [ cos θ      sin θ  ]
//!     [sin θ   d cos θ] [ω]   so   [ω] = [−sin θ / d  cos θ / d] ṗ
//! ```
//!
//! (the near-identity linearisation of the unicycle; Siegwart, Nourbakhsh and Scaramuzza,
//! *Introduction to Autonomous Mobile Robots*, 2nd ed., §3.6). The base turns as the path
//! demands; that heading is not commanded, so a base that turns twists whatever its handle
//! holds: the wrist is the base's yaw. The wheels' rim speeds v ∓ ω b/2 are limited to
//! [`MAX_WHEEL_SPEED`] (both scaled together, so the handle keeps its direction) and their
//! change per tick to [`MAX_WHEEL_ACCELERATION`]·T. The handle's height is fixed (the mast
//! is set to the grasp's height when the run starts, within [`MAST`]): a vertical command
//! binds a limit and the grasp's spring carries the load. Each tick integrates the unicycle
//! exactly along its arc.
//!
//! The body is kinematic: loads do not move it, as on a real base whose motors hold their
//! speed. Its footprint and mast (a cylinder) are measured against the obstacles for
//! `robot.clearance`. [deviation, docs/simulation.md §4: not a `kinematic_velocity_based`
//! rapier body: nothing in the world would act on that body (the robot is measured, not
//! collided, like the arms' links), so the unicycle is integrated here, exactly, instead of
//! by rapier's first-order step.]
//!
//! [DECISION] S1 names no robot model or parameters. These are of the class S1 has in mind
//! (a human-height telepresence base): track width 0.40 m; 1.0 m/s top rim speed, the
//! forward speed S1 §2.2 reports participants preferred (Mimnaugh et al.); 1.0 m/s² per
//! wheel; handle 0.30 m ahead of the axle; body a 0.25 m-radius cylinder from 0.02 m (the
//! wheels' clearance) to 1.40 m.

use super::Robot;
use crate::math::{Pose, Quat, V3};
use rapier3d_f64::parry::shape::{Cylinder, Shape};

/// Distance between the wheels (m).
pub const TRACK: f64 = 0.40;
/// Top rim speed of a wheel (m/s).
pub const MAX_WHEEL_SPEED: f64 = 1.0;
/// Top rate of change of a wheel's rim speed (m/s²).
pub const MAX_WHEEL_ACCELERATION: f64 = 1.0;
/// The handle's distance ahead of the axle (m).
pub const HANDLE: f64 = 0.30;
/// The heights the mast can set the handle to (m above the floor, z = 0).
pub const MAST: (f64, f64) = (0.40, 1.30);
/// The body: radius (m) and its bottom and top above the floor (m).
pub const BODY: (f64, f64, f64) = (0.25, 0.02, 1.40);
/// A vertical or angular command below these is noise, not a request the base refuses
/// (m/s, rad/s).
const IGNORED: (f64, f64) = (1e-3, 1e-3);

/// A differential-drive base.
#[derive(Clone, Debug)]
pub struct DiffDrive {
    x: f64,
    y: f64,
    heading: f64,
    heading0: f64,
    height: f64,
    /// Rim speeds of the left and right wheel (m/s).
    wheels: [f64; 2],
    limited: bool,
    body: Cylinder,
}

impl DiffDrive {
    /// A base at rest whose handle is at `handle`, facing away from `base` (its axle lies
    /// on the line from `base` to the handle, [`HANDLE`] behind it). `base` only gives the
    /// direction; it must not be straight below or above the handle.
    pub fn new(handle: V3, base: V3) -> Result<DiffDrive, super::RobotError> {
        let (dx, dy) = (handle.x - base.x, handle.y - base.y);
        if dx.hypot(dy) < 1e-6 {
            return Err(super::RobotError::BaseUnderGrasp {
                at: [handle.x, handle.y],
            });
        }
        if !(MAST.0..=MAST.1).contains(&handle.z) {
            return Err(super::RobotError::HandleHeight {
                range: MAST,
                height: handle.z,
            });
        }
        let heading = dy.atan2(dx);
        Ok(DiffDrive {
            x: handle.x - HANDLE * heading.cos(),
            y: handle.y - HANDLE * heading.sin(),
            heading,
            heading0: heading,
            height: handle.z,
            wheels: [0.0; 2],
            limited: false,
            body: Cylinder::new(0.5 * (BODY.2 - BODY.1), BODY.0),
        })
    }

    /// Forward speed (m/s) and turn rate (rad/s) from the wheels.
    fn unicycle(&self) -> (f64, f64) {
        let [l, r] = self.wheels;
        (0.5 * (l + r), (r - l) / TRACK)
    }

    /// The axle midpoint (m) and heading (rad, from +x).
    pub fn pose(&self) -> (f64, f64, f64) {
        (self.x, self.y, self.heading)
    }
}

impl Robot for DiffDrive {
    fn base(&self) -> Option<(f64, f64, f64)> {
        Some(self.pose())
    }

    fn ee(&self) -> (V3, V3) {
        let (s, c) = self.heading.sin_cos();
        let (v, w) = self.unicycle();
        (
            V3::new(self.x + HANDLE * c, self.y + HANDLE * s, self.height),
            V3::new(v * c - HANDLE * w * s, v * s + HANDLE * w * c, 0.0),
        )
    }

    fn track(&mut self, v_ref: V3, dt: f64) {
        let mut limited = v_ref.z.abs() > IGNORED.0;
        let (s, c) = self.heading.sin_cos();
        let v = c * v_ref.x + s * v_ref.y;
        let w = (-s * v_ref.x + c * v_ref.y) / HANDLE;
        let mut want = [v - 0.5 * TRACK * w, v + 0.5 * TRACK * w];
        let top = want[0].abs().max(want[1].abs());
        if top > MAX_WHEEL_SPEED {
            want = want.map(|u| u * MAX_WHEEL_SPEED / top);
            limited = true;
        }
        let change = (want[0] - self.wheels[0]).abs().max((want[1] - self.wheels[1]).abs());
        let max_change = MAX_WHEEL_ACCELERATION * dt;
        if change > max_change {
            let k = max_change / change;
            want = [0, 1].map(|i| self.wheels[i] + k * (want[i] - self.wheels[i]));
            limited = true;
        }
        self.wheels = want;
        let (v, w) = self.unicycle();
        // Exact integration along the arc of radius v/ω (a straight line when ω = 0).
        let turn = w * dt;
        if turn.abs() > 1e-12 {
            let next = self.heading + turn;
            self.x += v / w * (next.sin() - self.heading.sin());
            self.y -= v / w * (next.cos() - self.heading.cos());
            self.heading = next;
        } else {
            self.x += v * dt * self.heading.cos();
            self.y += v * dt * self.heading.sin();
        }
        self.limited = limited;
    }

    fn wrist(&self) -> (Quat, V3) {
        let (_, w) = self.unicycle();
        (
            Quat::from_rotation_z(self.heading - self.heading0),
            V3::new(0.0, 0.0, w),
        )
    }

    fn turn(&mut self, omega: V3, _dt: f64) {
        // The heading is the path's, not the controller's: a wrist command binds.
        if omega.length() > IGNORED.1 {
            self.limited = true;
        }
    }

    fn stall(&mut self, pos: V3, vel: V3) {
        // The grasp spring is at its force limit: the handle goes where the object holds it
        // (the base keeps its heading), moving as the object does.
        let (s, c) = self.heading.sin_cos();
        self.x = pos.x - HANDLE * c;
        self.y = pos.y - HANDLE * s;
        let v = c * vel.x + s * vel.y;
        let w = (-s * vel.x + c * vel.y) / HANDLE;
        self.wheels = [v - 0.5 * TRACK * w, v + 0.5 * TRACK * w].map(|u| u.clamp(-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED));
        self.limited = true;
    }

    fn limited(&self) -> bool {
        self.limited
    }

    fn margin(&self) -> f64 {
        let top = self.wheels[0].abs().max(self.wheels[1].abs());
        (1.0 - top / MAX_WHEEL_SPEED).clamp(0.0, 1.0)
    }

    fn clearance(&self, to_obstacles: &super::ToObstacles) -> f64 {
        // parry's cylinder stands along y: a quarter turn about x stands it on the floor.
        let at = Pose::from_parts(
            V3::new(self.x, self.y, 0.5 * (BODY.1 + BODY.2)),
            Quat::from_rotation_x(std::f64::consts::FRAC_PI_2),
        );
        to_obstacles(&self.body, &at, &self.body.compute_aabb(&at), f64::INFINITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1e-3;

    fn base() -> DiffDrive {
        // Handle at (1, 0, 0.9), base behind it along −x: heading 0, axle at (0.7, 0).
        DiffDrive::new(V3::new(1.0, 0.0, 0.9), V3::new(0.0, 0.0, 0.0)).unwrap()
    }

    #[test]
    fn starts_behind_the_handle_facing_it() {
        let b = DiffDrive::new(V3::new(1.0, 1.0, 0.9), V3::new(1.0, 0.0, 0.0)).unwrap();
        let (x, y, h) = b.pose();
        assert!((x - 1.0).abs() < 1e-12 && (y - (1.0 - HANDLE)).abs() < 1e-12);
        assert!((h - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(b.ee().0, V3::new(1.0, 1.0, 0.9));
    }

    #[test]
    fn the_handle_moves_sideways() {
        // A sideways handle velocity u (y, heading 0) is v = 0, ω = u/d: the base turns in
        // place and the handle swings on a circle of radius d about the axle.
        let mut b = base();
        let u = 0.05;
        for _ in 0..20_000 {
            b.track(V3::new(0.0, u, 0.0), DT);
        }
        let (x, y, heading) = b.pose();
        let (p, v) = b.ee();
        assert!(((p - V3::new(x, y, 0.9)).length() - HANDLE).abs() < 1e-12);
        // The base has turned toward the handle's path (it trails like a trailer).
        assert!(heading > 1.0, "{heading}");
        // After the start the handle follows the command (below every limit), up to the
        // heading's change within one tick (ω·T·u ≈ 1e-5 m/s).
        assert!((v - V3::new(0.0, u, 0.0)).length() < 1e-5, "{v:?}");
        assert!(!b.limited());
    }

    #[test]
    fn straight_ahead_is_the_unicycle_at_the_commanded_speed() {
        let mut b = base();
        // Accelerate to 0.5 m/s (within 1 m/s² per wheel: 0.5 s), then 1.5 s more.
        let mut t = 0.0;
        while t < 2.0 - 1e-9 {
            b.track(V3::new(0.5, 0.0, 0.0), DT);
            t += DT;
        }
        let (x, y, h) = b.pose();
        // Closed form: ramp 0.5 s at 1 m/s² covers 0.125 m (+ the first tick's lag), then
        // 1.5 s at 0.5 m/s covers 0.75 m.
        assert!((x - (0.7 + 0.125 + 0.75)).abs() < 1e-3, "{x}");
        assert_eq!((y, h), (0.0, 0.0));
    }

    #[test]
    fn arc_integration_is_exact() {
        // Constant wheels (left 0.2, right 0.4 m/s): v = 0.3 m/s, ω = 0.5 rad/s, an arc of
        // radius 0.6 m about (0.7, 0.6). After 2 s: heading 1 rad.
        let mut b = base();
        b.wheels = [0.2, 0.4];
        let (v, w) = b.unicycle();
        assert!((v - 0.3).abs() < 1e-15 && (w - 0.5).abs() < 1e-15);
        // Command exactly the handle velocity the wheels give, so they stay put.
        for _ in 0..2000 {
            let (_, hv) = b.ee();
            b.track(hv, DT);
        }
        let (x, y, h) = b.pose();
        assert!((h - 1.0).abs() < 1e-9, "{h}");
        assert!((x - (0.7 + 0.6 * 1f64.sin())).abs() < 1e-9, "{x}");
        assert!((y - (0.6 - 0.6 * 1f64.cos())).abs() < 1e-9, "{y}");
        let (q, av) = b.wrist();
        assert!((q.to_scaled_axis() - V3::new(0.0, 0.0, 1.0)).length() < 1e-9);
        assert!((av.z - 0.5).abs() < 1e-9);
    }

    #[test]
    fn wheel_speed_and_vertical_commands_bind() {
        let mut b = base();
        for _ in 0..3000 {
            b.track(V3::new(3.0, 0.0, 0.0), DT);
        }
        assert!(b.limited());
        assert!((b.ee().1.x - MAX_WHEEL_SPEED).abs() < 1e-12);
        assert_eq!(b.margin(), 0.0);
        let mut b = base();
        b.track(V3::new(0.0, 0.0, 0.1), DT);
        assert!(b.limited());
        assert_eq!(b.ee().1, V3::ZERO);
    }

    #[test]
    fn refuses_a_grasp_the_mast_cannot_reach() {
        let e = DiffDrive::new(V3::new(1.0, 0.0, 0.1), V3::ZERO).unwrap_err();
        assert!(e.to_string().contains("0.100 m"), "{e}");
        assert!(DiffDrive::new(V3::new(0.0, 0.0, 0.9), V3::ZERO).is_err());
    }
}
