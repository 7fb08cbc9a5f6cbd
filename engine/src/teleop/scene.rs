//! The remote side of S4's teleoperation: a table, trays and loose objects in a rapier world,
//! and the gripper the arm carries, which pushes objects, grasps them when it is close enough
//! and lets them go (docs/simulation.md §9).
//!
//! - **Bodies.** The table and the trays (a floor plate and four low walls) are fixed; each
//!   object is a dynamic box with its mass. The gripper is a kinematic body placed at the
//!   arm's tool frame every tick: a palm and two fingers that close along the tool's y axis,
//!   so it pushes what it touches and feels it (the contact impulses on it).
//! - **Grasping** is an attempt that can fail: closing the fingers grasps the object whose
//!   centre lies at the grasp point ([`GRASP_DEPTH`] up the fingers) within the stated tolerance — across the jaw within
//!   the opening left beside the object, along the jaw and in height within
//!   [`GraspTolerance::position`], and turned from the jaw by at most
//!   [`GraspTolerance::yaw`] (a box is grasped on either pair of faces). A grasped object is
//!   held by a fixed joint at the relative pose it had when the fingers closed (no snapping),
//!   with contacts between the hand and it disabled. A missed close leaves the fingers shut on
//!   nothing; every close counts.
//! - **Slipping.** The grip holds up to 2·μ·F_grip; when the object's inertial load m(a − g)
//!   (its acceleration low-passed over 10 ms) exceeds that, the joint is removed and the
//!   object falls where physics puts it. Contacts are not part of the load [DECISION: a held
//!   object pressed onto a surface is pushed into the fingers, not out of them; against the
//!   kinematic hand such a press shows as a large F_eff, not as a slip].
//! - **Placing** is read from an object's pose: resting (slower than 1 cm/s), not held, its
//!   centre over a tray's inner floor and its bottom between 1 cm below that floor and the top of
//!   the walls (on the floor, or on an object lying there).
//! - **Contact force** F_eff: the normal contact forces on the hand and on the held object
//!   from everything else (S4 renders 0.0002·F_eff on the stylus, eq. 1). rapier reports the
//!   normal part of a contact pair's impulse; friction is not in the reading [DECISION].

use crate::math::{Pose, Quat, V3};
use rapier3d_f64::prelude::*;

/// A box on the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// Its name.
    pub name: String,
    /// Full edge lengths (m).
    pub size: V3,
    /// Mass (kg).
    pub mass: f64,
    /// Where its centre starts (m).
    pub at: V3,
    /// Its yaw about z (rad).
    pub yaw: f64,
}

/// A tray: an open box standing on the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Tray {
    /// Its name.
    pub name: String,
    /// Centre of its floor's top face (m).
    pub at: V3,
    /// Inner length and width (m) and wall height (m).
    pub size: V3,
}

/// How close the fingers must be for a close to grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspTolerance {
    /// Along the jaw and in height (m).
    pub position: f64,
    /// Between the jaw and the object's faces (rad).
    pub yaw: f64,
}

/// The gripper (S4: Franka Hand).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hand {
    /// The open fingers' gap (m; Franka Hand 0.08).
    pub opening: f64,
    /// Grip force (N; Franka Hand 70 continuous).
    pub grip: f64,
    /// Friction coefficient of the fingertips on an object.
    pub friction: f64,
    /// What it takes to grasp.
    pub tolerance: GraspTolerance,
}

/// Franka Hand: 80 mm stroke and 70 N continuous force (Franka Emika, "Franka Hand" data
/// sheet); rubber fingertips μ = 0.8 [DECISION]; 1.5 cm and 15° to grasp [DECISION].
pub const FRANKA_HAND: Hand = Hand {
    opening: 0.08,
    grip: 70.0,
    friction: 0.8,
    tolerance: GraspTolerance {
        position: 0.015,
        yaw: 0.26,
    },
};

/// The table: a slab whose top is at `top` (m), centred at `centre` (x, y), `size` (x, y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table {
    /// Height of the top (m).
    pub top: f64,
    /// Centre of the top (x, y; m).
    pub centre: [f64; 2],
    /// Length and width (m).
    pub size: [f64; 2],
}

/// Everything the remote world is built from.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The table.
    pub table: Table,
    /// The objects, in order.
    pub items: Vec<Item>,
    /// The trays, in order.
    pub trays: Vec<Tray>,
    /// The gripper.
    pub hand: Hand,
    /// Gravity (m/s²).
    pub gravity: V3,
}

/// Finger geometry (m): each finger a box this thick across the jaw, this wide along it and
/// this long down from the palm; the palm a slab above them.
const FINGER_THICKNESS: f64 = 0.01;
const FINGER_WIDTH: f64 = 0.02;
const FINGER_LENGTH: f64 = 0.05;
const PALM: V3 = V3::new(0.04, 0.2, 0.03);
/// How far up from the fingertips the grasp point lies (m): where a grasped object's centre
/// sits between the fingers [DECISION: a quarter of the finger length, so that fingertips
/// aimed at a 4 cm cube's centre stay clear of the table].
pub const GRASP_DEPTH: f64 = FINGER_LENGTH / 4.0;

/// The grasp point of a tool frame (at the fingertips, z toward them).
pub fn grasp_point(tool: Pose) -> V3 {
    tool.translation - tool.rotation * V3::Z * GRASP_DEPTH
}

/// Tray walls (m).
const WALL: f64 = 0.01;
/// Table slab thickness (m).
const TABLE_THICKNESS: f64 = 0.05;
/// Time constant of the held object's acceleration filter for slipping (s) [DECISION].
const SLIP_FILTER: f64 = 0.01;
/// Resting speed below which a placed object counts as placed (m/s).
pub(crate) const RESTING: f64 = 0.01;
/// How far above a tray's floor a placed object's bottom may be (m).
const ON_FLOOR: f64 = 0.01;

/// Where an object is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// Not held, not in a tray.
    Loose,
    /// Held by the gripper.
    Held,
    /// Resting in tray k.
    InTray(usize),
}

/// The result of closing the fingers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Close {
    /// Object k is held.
    Grasped(usize),
    /// Nothing between the fingers within the tolerance.
    Missed,
    /// The fingers were already closed.
    AlreadyClosed,
}

/// The remote world.
pub struct Remote {
    /// rapier's bundle.
    pub physics: PhysicsWorld,
    layout: Layout,
    items: Vec<(RigidBodyHandle, ColliderHandle)>,
    hand: RigidBodyHandle,
    hand_colliders: Vec<ColliderHandle>,
    fingers: [ColliderHandle; 2],
    closed: bool,
    held: Option<(usize, ImpulseJointHandle)>,
    /// Previous velocity of the held object (for its acceleration).
    held_velocity: V3,
    /// Its low-passed acceleration.
    held_accel: V3,
    attempts: u32,
    slips: u32,
    contact: V3,
}

impl Remote {
    /// The world at rest with the hand open at `tool` (the arm's tool frame: z along the
    /// fingers, toward the fingertips; y the jaw's closing axis).
    pub fn new(layout: Layout, tool: Pose, dt: f64) -> Remote {
        let mut physics = PhysicsWorld::new();
        physics.gravity = layout.gravity;
        physics.integration_parameters.dt = dt;
        physics.integration_parameters.length_unit = 0.1;
        let t = layout.table;
        physics.insert_collider(
            ColliderBuilder::cuboid(t.size[0] / 2.0, t.size[1] / 2.0, TABLE_THICKNESS / 2.0)
                .translation(V3::new(t.centre[0], t.centre[1], t.top - TABLE_THICKNESS / 2.0))
                .friction(0.5),
            None,
        );
        for tray in &layout.trays {
            for (centre, half) in tray_parts(tray) {
                physics.insert_collider(
                    ColliderBuilder::cuboid(half.x, half.y, half.z)
                        .translation(centre)
                        .friction(0.5),
                    None,
                );
            }
        }
        let items = layout
            .items
            .iter()
            .map(|it| {
                let body = RigidBodyBuilder::dynamic()
                    .pose(Pose::from_parts(it.at, Quat::from_rotation_z(it.yaw)))
                    .can_sleep(false)
                    .build();
                let collider = ColliderBuilder::cuboid(it.size.x / 2.0, it.size.y / 2.0, it.size.z / 2.0)
                    .mass(it.mass)
                    .friction(0.5);
                physics.insert(body, collider)
            })
            .collect();
        let hand = physics.insert_body(RigidBodyBuilder::kinematic_position_based().pose(tool).build());
        let palm = physics.insert_collider(
            ColliderBuilder::cuboid(PALM.x / 2.0, PALM.y / 2.0, PALM.z / 2.0)
                .translation(V3::new(0.0, 0.0, -FINGER_LENGTH - PALM.z / 2.0))
                .friction(0.5),
            Some(hand),
        );
        let finger = |side: f64, gap: f64, physics: &mut PhysicsWorld| {
            physics.insert_collider(
                ColliderBuilder::cuboid(FINGER_WIDTH / 2.0, FINGER_THICKNESS / 2.0, FINGER_LENGTH / 2.0)
                    .translation(finger_offset(side, gap))
                    .friction(layout.hand.friction),
                Some(hand),
            )
        };
        let f0 = finger(-1.0, layout.hand.opening, &mut physics);
        let f1 = finger(1.0, layout.hand.opening, &mut physics);
        Remote {
            physics,
            items,
            hand,
            hand_colliders: vec![palm, f0, f1],
            fingers: [f0, f1],
            closed: false,
            held: None,
            held_velocity: V3::ZERO,
            held_accel: V3::ZERO,
            attempts: 0,
            slips: 0,
            contact: V3::ZERO,
            layout,
        }
    }

    /// The layout it was built from.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Object k's pose.
    pub fn item_pose(&self, k: usize) -> Pose {
        *self.physics.bodies[self.items[k].0].position()
    }

    /// Object k's velocity (m/s).
    pub fn item_velocity(&self, k: usize) -> V3 {
        self.physics.bodies[self.items[k].0].linvel()
    }

    /// The hand's tool frame now.
    pub fn tool(&self) -> Pose {
        *self.physics.bodies[self.hand].position()
    }

    /// Whether the fingers are closed.
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// The held object.
    pub fn held(&self) -> Option<usize> {
        self.held.map(|(k, _)| k)
    }

    /// Closes so far: grasping attempts (S4's measure).
    pub fn attempts(&self) -> u32 {
        self.attempts
    }

    /// Objects that slipped out of the grip.
    pub fn slips(&self) -> u32 {
        self.slips
    }

    /// F_eff: the normal contact force on the hand and the held object from everything else
    /// during the last step (N, world).
    pub fn contact_force(&self) -> V3 {
        self.contact
    }

    /// Puts object k, at rest and keeping its yaw, with its centre at `at` (the experimenter
    /// moving it, S4 §IV); a held object is not taken from the gripper (`false`).
    pub fn move_item(&mut self, k: usize, at: V3) -> bool {
        if self.held() == Some(k) {
            return false;
        }
        let it = &self.layout.items[k];
        if let Some(b) = self.physics.bodies.get_mut(self.items[k].0) {
            b.set_position(Pose::from_parts(at, Quat::from_rotation_z(it.yaw)), true);
            b.set_linvel(V3::ZERO, true);
            b.set_angvel(V3::ZERO, true);
        }
        true
    }

    /// Where object k is.
    pub fn place(&self, k: usize) -> Place {
        if self.held() == Some(k) {
            return Place::Held;
        }
        let it = &self.layout.items[k];
        let pose = self.item_pose(k);
        if self.item_velocity(k).length() > RESTING {
            return Place::Loose;
        }
        // The lowest point of the box as it lies (any orientation).
        let half = it.size / 2.0;
        let r = pose.rotation;
        let depth = (r * V3::X).z.abs() * half.x + (r * V3::Y).z.abs() * half.y + (r * V3::Z).z.abs() * half.z;
        let bottom = pose.translation.z - depth;
        for (i, tray) in self.layout.trays.iter().enumerate() {
            let d = pose.translation - tray.at;
            let rise = bottom - tray.at.z;
            if d.x.abs() <= tray.size.x / 2.0
                && d.y.abs() <= tray.size.y / 2.0
                && rise >= -ON_FLOOR
                && rise <= tray.size.z
            {
                return Place::InTray(i);
            }
        }
        Place::Loose
    }

    /// Whether object k's centre lies over some tray's inner floor (wherever it rests).
    pub fn over_tray(&self, k: usize) -> bool {
        let p = self.item_pose(k).translation;
        self.layout.trays.iter().any(|tray| {
            let d = p - tray.at;
            d.x.abs() <= tray.size.x / 2.0 && d.y.abs() <= tray.size.y / 2.0
        })
    }

    /// Closes the fingers: an attempt that grasps the object within the tolerance, if any.
    pub fn close(&mut self) -> Close {
        if self.closed {
            return Close::AlreadyClosed;
        }
        self.closed = true;
        self.attempts += 1;
        let tool = self.tool();
        let jaw = tool.rotation * V3::Y;
        let along = tool.rotation * V3::X;
        let down = tool.rotation * V3::Z;
        let centre = grasp_point(tool);
        let tol = self.layout.hand.tolerance;
        let mut best: Option<(usize, f64, f64)> = None;
        for (k, it) in self.layout.items.iter().enumerate() {
            let pose = self.item_pose(k);
            let d = pose.translation - centre;
            // The object's width across the jaw: the extent of its faces that face the jaw.
            let ax = pose.rotation * V3::X;
            let turn = ax.dot(along).atan2(ax.dot(jaw)); // angle of the object's x from the jaw
            // Faces at 0 or 90° from the jaw are grasped; the residual is the misalignment.
            let quarter = std::f64::consts::FRAC_PI_2;
            let k_quarters = (turn / quarter).round();
            let misalign = (turn - k_quarters * quarter).abs();
            let across_size = if (k_quarters as i64).rem_euclid(2) == 0 {
                it.size.x
            } else {
                it.size.y
            };
            let slack = (self.layout.hand.opening - across_size) / 2.0;
            let (across, length, height) = (d.dot(jaw).abs(), d.dot(along).abs(), d.dot(down).abs());
            if slack >= 0.0
                && across <= slack
                && length <= tol.position
                && height <= tol.position
                && misalign <= tol.yaw
            {
                let score = length + height + across;
                if best.is_none_or(|(_, s, _)| score < s) {
                    best = Some((k, score, across_size));
                }
            }
        }
        let Some((k, _, width)) = best else {
            self.set_fingers(0.0);
            return Close::Missed;
        };
        let body = self.items[k].0;
        let rel = tool.inverse() * self.item_pose(k);
        let joint = FixedJointBuilder::new()
            .local_frame1(rel)
            .local_frame2(Pose::IDENTITY)
            .contacts_enabled(false);
        let h = self.physics.insert_impulse_joint(self.hand, body, joint);
        self.set_fingers(width);
        self.held = Some((k, h));
        self.held_velocity = self.item_velocity(k);
        self.held_accel = V3::ZERO;
        Close::Grasped(k)
    }

    /// Opens the fingers, letting go of a held object.
    pub fn open(&mut self) {
        if let Some((_, h)) = self.held.take() {
            self.physics.remove_impulse_joint(h);
        }
        self.closed = false;
        self.set_fingers(self.layout.hand.opening);
    }

    fn set_fingers(&mut self, gap: f64) {
        for (c, side) in self.fingers.iter().zip([-1.0, 1.0]) {
            if let Some(col) = self.physics.colliders.get_mut(*c) {
                col.set_position_wrt_parent(Pose::from_translation(finger_offset(side, gap)));
            }
        }
    }

    /// One step with the hand moving to `tool` by the end of it.
    pub fn step(&mut self, tool: Pose) {
        self.physics.bodies[self.hand].set_next_kinematic_position(tool);
        self.physics.step();
        let dt = self.physics.integration_parameters.dt;
        // F_eff: the contact forces on the hand's colliders and the held object's.
        let mut ours: Vec<ColliderHandle> = self.hand_colliders.clone();
        if let Some((k, _)) = self.held {
            ours.push(self.items[k].1);
        }
        let mut force = V3::ZERO;
        for pair in self.physics.contact_pairs() {
            let (a, b) = (ours.contains(&pair.collider1), ours.contains(&pair.collider2));
            if a == b {
                continue; // neither ours, or between our own bodies
            }
            // The normal points from collider 1 to collider 2: the impulse pushes 2 away from 1.
            let on_second = pair.total_impulse() / dt;
            force += if b { on_second } else { -on_second };
        }
        self.contact = force;
        // Slipping: the grip must hold the object's inertial load m(a − g), its acceleration
        // low-passed over SLIP_FILTER (one tick's velocity jump when the fingers close is not a
        // load).
        if let Some((k, h)) = self.held {
            let v = self.item_velocity(k);
            let a = (v - self.held_velocity) / dt;
            self.held_velocity = v;
            let w = 1.0 - (-dt / SLIP_FILTER).exp();
            self.held_accel += (a - self.held_accel) * w;
            let m = self.layout.items[k].mass;
            let needed = (self.held_accel - self.layout.gravity) * m;
            let capacity = 2.0 * self.layout.hand.friction * self.layout.hand.grip;
            if needed.length() > capacity {
                self.physics.remove_impulse_joint(h);
                self.held = None;
                self.slips += 1;
            }
        }
    }
}

/// A finger's offset in the tool frame for a jaw gap `gap`.
fn finger_offset(side: f64, gap: f64) -> V3 {
    V3::new(0.0, side * (gap / 2.0 + FINGER_THICKNESS / 2.0), -FINGER_LENGTH / 2.0)
}

/// A tray's floor and four walls: (centre, half extents).
fn tray_parts(tray: &Tray) -> Vec<(V3, V3)> {
    let (l, w, h) = (tray.size.x, tray.size.y, tray.size.z);
    let c = tray.at;
    vec![
        (
            c - V3::Z * (WALL / 2.0),
            V3::new(l / 2.0 + WALL, w / 2.0 + WALL, WALL / 2.0),
        ),
        (
            c + V3::new(l / 2.0 + WALL / 2.0, 0.0, h / 2.0),
            V3::new(WALL / 2.0, w / 2.0 + WALL, h / 2.0),
        ),
        (
            c + V3::new(-l / 2.0 - WALL / 2.0, 0.0, h / 2.0),
            V3::new(WALL / 2.0, w / 2.0 + WALL, h / 2.0),
        ),
        (
            c + V3::new(0.0, w / 2.0 + WALL / 2.0, h / 2.0),
            V3::new(l / 2.0, WALL / 2.0, h / 2.0),
        ),
        (
            c + V3::new(0.0, -w / 2.0 - WALL / 2.0, h / 2.0),
            V3::new(l / 2.0, WALL / 2.0, h / 2.0),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.001;

    fn layout() -> Layout {
        Layout {
            table: Table {
                top: 0.0,
                centre: [0.5, 0.0],
                size: [1.0, 1.2],
            },
            items: vec![Item {
                name: "red".into(),
                size: V3::new(0.04, 0.04, 0.04),
                mass: 0.1,
                at: V3::new(0.5, 0.0, 0.02),
                yaw: 0.0,
            }],
            trays: vec![Tray {
                name: "left".into(),
                at: V3::new(0.5, 0.3, 0.01),
                size: V3::new(0.15, 0.15, 0.04),
            }],
            hand: FRANKA_HAND,
            gravity: V3::new(0.0, 0.0, -9.81),
        }
    }

    /// The tool frame pointing down (z toward the table), the jaw along world y.
    fn down_at(p: V3) -> Pose {
        Pose::from_parts(p, Quat::from_rotation_x(std::f64::consts::PI))
    }

    /// The tool frame (at the fingertips, pointing down) that puts the grasp point at `p`.
    fn grasping(p: V3) -> Pose {
        down_at(p - V3::Z * GRASP_DEPTH)
    }

    #[test]
    fn a_resting_object_stays_put_and_is_loose() {
        let mut r = Remote::new(layout(), down_at(V3::new(0.2, 0.0, 0.4)), DT);
        for _ in 0..500 {
            r.step(down_at(V3::new(0.2, 0.0, 0.4)));
        }
        let p = r.item_pose(0).translation;
        assert!((p - V3::new(0.5, 0.0, 0.02)).length() < 1e-3, "{p}");
        assert_eq!(r.place(0), Place::Loose);
        assert_eq!(r.contact_force(), V3::ZERO);
    }

    #[test]
    fn a_close_at_the_object_grasps_it_and_lifting_carries_it_to_a_tray() {
        let mut r = Remote::new(layout(), grasping(V3::new(0.5, 0.0, 0.03)), DT);
        for _ in 0..50 {
            r.step(grasping(V3::new(0.5, 0.0, 0.03)));
        }
        assert_eq!(r.close(), Close::Grasped(0));
        assert_eq!(r.close(), Close::AlreadyClosed);
        // Lift 10 cm, carry over the tray, lower, let go.
        let path = |s: f64| {
            let a = V3::new(0.5, 0.0, 0.03);
            let up = V3::new(0.5, 0.0, 0.13);
            let over = V3::new(0.5, 0.3, 0.13);
            let down = V3::new(0.5, 0.3, 0.045);
            if s < 1.0 {
                a.lerp(up, s)
            } else if s < 2.0 {
                up.lerp(over, s - 1.0)
            } else {
                over.lerp(down, (s - 2.0).min(1.0))
            }
        };
        for i in 0..3000 {
            r.step(grasping(path(i as f64 / 1000.0)));
        }
        assert_eq!(r.place(0), Place::Held);
        let held_at = r.item_pose(0).translation;
        // Held 1 cm below the grasp point, as it was grasped.
        assert!((held_at - V3::new(0.5, 0.3, 0.035)).length() < 2e-3, "{held_at}");
        r.open();
        for _ in 0..1000 {
            r.step(grasping(V3::new(0.5, 0.3, 0.2)));
        }
        assert_eq!(r.place(0), Place::InTray(0), "{}", r.item_pose(0).translation);
        assert_eq!((r.attempts(), r.slips()), (1, 0));
    }

    #[test]
    fn a_close_beyond_the_tolerance_misses_and_counts() {
        // 2 cm along the jaw's length: beyond the 1.5 cm tolerance.
        let mut r = Remote::new(layout(), grasping(V3::new(0.52, 0.0, 0.03)), DT);
        r.step(grasping(V3::new(0.52, 0.0, 0.03)));
        assert_eq!(r.close(), Close::Missed);
        r.open();
        // 1 cm along the jaw and 1.5 cm across it (the jaw leaves 2 cm each side): grasped.
        let at = V3::new(0.51, 0.015, 0.03);
        r.step(grasping(at));
        assert_eq!(r.close(), Close::Grasped(0));
        assert_eq!(r.attempts(), 2);
        // Turned 30° from the jaw: missed.
        let mut l = layout();
        l.items[0].yaw = 30f64.to_radians();
        let mut r = Remote::new(l, grasping(V3::new(0.5, 0.0, 0.03)), DT);
        r.step(grasping(V3::new(0.5, 0.0, 0.03)));
        assert_eq!(r.close(), Close::Missed);
    }

    #[test]
    fn pushing_an_object_is_felt_as_a_contact_force_against_the_push() {
        // The fingers, closed, sweep through the object's place along +x.
        let mut r = Remote::new(layout(), grasping(V3::new(0.40, 0.0, 0.025)), DT);
        r.close();
        let mut felt = V3::ZERO;
        for i in 0..400 {
            let x = 0.40 + 0.2 * (i as f64 / 400.0);
            r.step(grasping(V3::new(x, 0.0, 0.025)));
            if r.contact_force().length() > felt.length() {
                felt = r.contact_force();
            }
        }
        assert!(felt.x < -0.05, "{felt}");
        assert!(r.item_pose(0).translation.x > 0.52, "{}", r.item_pose(0).translation);
    }

    #[test]
    fn a_grip_weaker_than_the_load_slips() {
        let mut l = layout();
        l.hand.grip = 0.4; // 2 × 0.8 × 0.4 = 0.64 N < 0.981 N of weight
        let mut r = Remote::new(l, grasping(V3::new(0.5, 0.0, 0.03)), DT);
        r.step(grasping(V3::new(0.5, 0.0, 0.03)));
        assert_eq!(r.close(), Close::Grasped(0));
        for i in 0..500 {
            r.step(grasping(V3::new(0.5, 0.0, 0.03 + 0.1 * (i as f64 / 500.0))));
        }
        assert_eq!((r.held(), r.slips()), (None, 1));
        // It fell back to the table.
        for _ in 0..500 {
            r.step(grasping(V3::new(0.5, 0.0, 0.2)));
        }
        assert!(r.item_pose(0).translation.z < 0.03);
    }
}
