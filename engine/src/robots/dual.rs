//! `mobile-2x7`: S0's 6-D platform — an omnidirectional base (planar x, y, yaw) carrying two
//! 7-DoF arms that hold one object together.
//!
//! The robot is one branching rapier multibody (docs/simulation.md §4: a fixed world anchor,
//! prismatic x, prismatic y, revolute z, the chassis, then the two arms), in its own world
//! as [`super::Arm`]'s is. Both hands hold a **grasp bar**, a light body fixed to the left
//! flange in the multibody and to the right flange by an impulse joint: that joint closes
//! the loop the two arms make through the object. The bar's midpoint is the robot's grasp,
//! where the object's coupling (`coupling.rs`) pulls.
//!
//! Each tick:
//!
//! 1. **Cartesian loop on the bar**, as the single arm's on its flange (the same gains and
//!    lag limit): a reference pose of the bar integrates the commanded velocity and wrist
//!    turns. Each hand's reference is its place on the reference bar, and its twist is the
//!    bar's carried to the hand (v + ω × r) plus its own position and orientation feedback.
//! 2. **Weighted damped least squares on the stacked 12 × 17 Jacobian** of both hands (the
//!    base's three columns shared): q̇ = W⁻¹Jᵀ(J W⁻¹Jᵀ + λ²I)⁻¹ẋ, the base's turning costing
//!    [`BASE_WEIGHTS`] (so it drives rather than spins to carry the hands sideways), and in
//!    the 5-dimensional null space each arm drawn back to its starting posture
//!    ([`POSTURE_GAIN`]), so that the base, not the arms, takes up a long motion (a plain
//!    minimum-norm solve let the base's heading wander and walked an elbow into its limit).
//!    Velocity limits scale all joints together, position limits stop a joint at them.
//! 3. **Motors** as the arm's: τ = M(q)(q̇_ref − q̇)/T_v + gravity + load, clamped at the
//!    rated torque; M(q) of the tree by composite bodies, each link moved only by its own
//!    branch's joints and the base's. The grasp's wrench (and the bar's weight) is shared
//!    half and half by the hands — in the feedforward and where it is applied, on each hand
//!    at the bar's midpoint — so the loop joint carries only the hands' disagreement.
//!    (Applied to the bar, which the multibody hangs on the left flange, the load first
//!    reached the right arm through the iterative loop joint: its 12 N·m wrist spun up past
//!    its velocity limit on the first tick.)
//!
//! The bar is the two hands' grippers (1.4 kg each, [`GRIPPER_MASS`]): with a 0.1 kg bar the
//! coupling's explicit rotational damping drove the light wrist unstable within 10 ms.
//! The hands' internal force (the two arms squeezing or pulling the bar) is not regulated:
//! both hands track consistent references, and what tracking error remains is carried by
//! the loop joint. The F/T reading (`robot.wrench`) is the grasp coupling's wrench at the
//! bar's midpoint, both hands together: S0's two JR3 sensors would each read their hand's
//! share plus their gripper's weight and inertia (not modelled: no per-hand signal).
//! `robot.limits.margin` and `robot.joints.*` cover all 17 joints (base x,
//! y, yaw, left J1–J7, right J1–J7); `robot.clearance` measures the chassis and each arm's
//! links beyond its first joint.

use super::arm::{Joints, MAX_LAG, ORIENTATION_GAIN, POSITION_GAIN, VELOCITY_TIME};
use super::kinematics::{
    Dof, add_load, clamp_torques, dls, frames, jacobian, joint_axes, limit_margin, movable_dofs, rot_error, solve_ik,
    to_pose, within_joint_limits,
};
use super::multibody::{
    LinkShape, chain_joint, composite_dynamics, link_body, parry_shape, read_joints, shapes_clearance, z_axis_pose,
};
use super::urdf::{Chain, JointKind};
use super::{Robot, ToObstacles};
use crate::math::{Pose, Quat, V3};
use nalgebra::{DMatrix, DVector};
use rapier3d_f64::prelude::*;

/// The built-in model's name and end-effector links.
pub const MODEL: &str = "mobile-2x7";
/// The end-effector links of the two arms.
pub const HANDS: [&str; 2] = ["left_flange", "right_flange"];
/// The mass of each hand's gripper (kg): S0's platform carries Schunk PG70 two-finger
/// grippers (1.4 kg each, Schunk's data sheet) on JR3 sensors. The grasp bar is the two
/// grippers: what makes it a body with the inertia of two hands, not a point.
pub const GRIPPER_MASS: f64 = 1.4;
/// Each gripper's edge as a solid cube (m), for its own inertia.
pub const GRIPPER_SIZE: f64 = 0.1;
/// The home configuration: the base at its start, each arm in Franka's ready pose (flange
/// down, in front of its mount).
pub const HOME: [f64; 17] = {
    let p = std::f64::consts::PI;
    let arm = [0.0, -p / 4.0, 0.0, -3.0 * p / 4.0, 0.0, p / 2.0, p / 4.0];
    let mut q = [0.0; 17];
    let mut i = 0;
    while i < 7 {
        q[3 + i] = arm[i];
        q[10 + i] = arm[i];
        i += 1;
    }
    q
};

/// How much a joint's velocity costs in the damped least squares, relative to an arm
/// joint's (rad/s): the base's translations (m/s) as much, its turning 25 times as much, so
/// the base drives rather than spins to move the hands sideways.
pub const BASE_WEIGHTS: [f64; 3] = [1.0, 1.0, 25.0];

/// Gain of the posture gradient in the null space of the two hands' task (1/s).
pub const POSTURE_GAIN: f64 = 2.0;

/// The 17 joints' names in the robot's order: the base's, the left arm's, the right arm's.
pub fn joint_names() -> Vec<String> {
    let Some((_, text)) = super::urdf::BUILTIN.iter().find(|(n, _)| *n == MODEL) else {
        return Vec::new();
    };
    let chains = HANDS.map(|h| Chain::from_urdf(text, Some(h)));
    let [Ok(left), Ok(right)] = chains else {
        return Vec::new();
    };
    let mut names: Vec<String> = left.movable().map(|j| j.name.clone()).collect();
    names.extend(
        right
            .movable()
            .map(|j| j.name.clone())
            .filter(|n| !names.contains(n))
            .collect::<Vec<_>>(),
    );
    names
}

/// One arm's chain (from the world anchor through the base) and how its joints map onto
/// the robot's 17.
struct Side {
    chain: Chain,
    dofs: Vec<Dof>,
    /// The robot's joint index of each of this chain's movable joints.
    map: Vec<usize>,
    /// Root body, then one body per chain joint.
    bodies: Vec<RigidBodyHandle>,
    /// The hand's offset from the bar's midpoint and its rotation from the bar's, in the
    /// bar's frame.
    offset: V3,
    turn: Quat,
}

/// S0's mobile manipulator.
pub struct DualArm {
    sides: [Side; 2],
    /// The posture the null space draws toward: the start (the base where it stood, the
    /// arms as inverse kinematics put them).
    home: Vec<f64>,
    /// Each joint's cost in the damped least squares ([`BASE_WEIGHTS`], 1 for the arms').
    weights: Vec<f64>,
    /// The robot's joints: position, velocity and torque limits (`joint` is unused).
    dofs: Vec<Dof>,
    physics: PhysicsWorld,
    /// Each movable joint's multibody link.
    links: Vec<MultibodyJointHandle>,
    bar: RigidBodyHandle,
    movers: Vec<(RigidBodyHandle, Vec<usize>)>,
    shapes: Vec<LinkShape>,
    base: Pose,
    rot0: Quat,
    x_ref: V3,
    rot_ref: Quat,
    omega_ref: V3,
    load: (V3, V3),
    joints: Joints,
    limited: bool,
    margin: f64,
}

impl DualArm {
    /// The robot from its URDF text, its world anchor at `base`, the bar's midpoint
    /// brought to `grasp` with both hands level across it (the arms' spacing apart, along
    /// the base's y), by inverse kinematics of each arm from [`HOME`] with the base still.
    pub fn new(urdf: &str, base: Pose, grasp: V3, gravity: V3, dt: f64) -> Result<DualArm, super::RobotError> {
        let err = |e: super::urdf::UrdfError| {
            super::RobotError::Urdf(super::urdf::UrdfError::Builtin {
                name: MODEL.to_string(),
                why: Box::new(e),
            })
        };
        let chains = [
            Chain::from_urdf(urdf, Some(HANDS[0])).map_err(err)?,
            Chain::from_urdf(urdf, Some(HANDS[1])).map_err(err)?,
        ];
        // The joints both chains start with (the base's).
        let shared = chains[0]
            .joints
            .iter()
            .zip(&chains[1].joints)
            .take_while(|(a, b)| a.name == b.name)
            .count();
        let [ldofs, rdofs] = [movable_dofs(&chains[0]), movable_dofs(&chains[1])];
        let nbase = ldofs.iter().filter(|d| d.joint < shared).count();
        let lmap: Vec<usize> = (0..ldofs.len()).collect();
        let rmap: Vec<usize> = (0..rdofs.len())
            .map(|k| if k < nbase { k } else { ldofs.len() + k - nbase })
            .collect();
        let n = ldofs.len() + rdofs.len() - nbase;
        if n != HOME.len() {
            return Err(super::RobotError::Home {
                robot: MODEL.to_string(),
                joints: n,
                home: HOME.len(),
            });
        }
        let dofs: Vec<Dof> = ldofs
            .iter()
            .chain(&rdofs[nbase..])
            .map(|d| Dof { joint: 0, ..*d })
            .collect();

        // Initial configuration: each arm by itself, the base held at its home.
        let mut q0 = HOME.to_vec();
        let mount_gap = {
            let f = [&chains[0], &chains[1]].map(|c| frames(c, &vec![0.0; movable_dofs(c).len()])[shared].translation);
            (f[0] - f[1]).length()
        };
        for (s, (chain, (cdofs, map))) in chains.iter().zip([(&ldofs, &lmap), (&rdofs, &rmap)]).enumerate() {
            let held: Vec<Dof> = cdofs
                .iter()
                .enumerate()
                .map(|(k, d)| {
                    let at = HOME[map[k]];
                    if k < nbase {
                        Dof {
                            lower: at,
                            upper: at,
                            ..*d
                        }
                    } else {
                        *d
                    }
                })
                .collect();
            let home: Vec<f64> = map.iter().map(|&g| HOME[g]).collect();
            let side = if s == 0 { 0.5 } else { -0.5 };
            let target = base.inverse_transform_point(grasp) + V3::new(0.0, side * mount_gap, 0.0);
            let q = solve_ik(chain, &held, &home, target)?;
            for (k, &g) in map.iter().enumerate() {
                q0[g] = q[k];
            }
        }

        let mut physics = PhysicsWorld::new();
        physics.gravity = gravity;
        physics.integration_parameters.dt = dt;
        physics.integration_parameters.length_unit = 0.1;
        // One solver iteration, as the single arm's world: the loop joint is the only
        // constraint besides joint limits, and it carries only the hands' tracking error.
        physics.integration_parameters.num_solver_iterations = 1;
        let root = physics.insert_body(link_body(
            RigidBodyBuilder::fixed().pose(base),
            &chains[0].inertials[0],
            false,
        ));
        let mut links = vec![None; n];
        let mut bodies: [Vec<RigidBodyHandle>; 2] = [vec![root], vec![root]];
        for s in 0..2 {
            let chain = &chains[s];
            let zero = frames(chain, &vec![0.0; movable_dofs(chain).len()]);
            let (cdofs, map) = if s == 0 { (&ldofs, &lmap) } else { (&rdofs, &rmap) };
            for (i, j) in chain.joints.iter().enumerate() {
                if s == 1 && i < shared {
                    bodies[1].push(bodies[0][i + 1]);
                    continue;
                }
                let h = physics.insert_body(link_body(
                    RigidBodyBuilder::dynamic().pose(base * zero[i]),
                    &chain.inertials[i + 1],
                    j.kind != JointKind::Fixed,
                ));
                let parent = bodies[s][i];
                let link = physics
                    .multibody_joints
                    .insert(parent, h, chain_joint(j), true)
                    .ok_or_else(|| super::RobotError::Loop(j.name.clone()))?;
                if let Some(k) = cdofs.iter().position(|d| d.joint == i) {
                    links[map[k]] = Some(link);
                }
                bodies[s].push(h);
            }
        }
        let links: Vec<MultibodyJointHandle> = links.into_iter().flatten().collect();
        if links.len() != n {
            return Err(super::RobotError::Incomplete {
                robot: MODEL.to_string(),
                linked: links.len(),
                joints: n,
            });
        }

        // Collision shapes: the chassis (the base's last link) and each arm's links beyond
        // its first joint's child (as the single arm's).
        let mut shapes = Vec::new();
        for (s, chain) in chains.iter().enumerate() {
            let cdofs = if s == 0 { &ldofs } else { &rdofs };
            let first_arm = cdofs.get(nbase).map_or(usize::MAX, |d| d.joint + 1);
            for (k, list) in chain.collisions.iter().enumerate() {
                let chassis = s == 0 && k == shared;
                if !(chassis || k > first_arm) {
                    continue;
                }
                for c in list {
                    shapes.push(LinkShape::new(
                        bodies[s][k],
                        to_pose(&c.origin) * z_axis_pose(&c.geometry),
                        parry_shape(&c.geometry),
                    ));
                }
            }
        }
        // Which joints move each link: the base's for the shared links, the base's and its
        // own arm's for an arm's.
        let mut movers = Vec::new();
        for (s, chain) in chains.iter().enumerate() {
            let (cdofs, map) = if s == 0 { (&ldofs, &lmap) } else { (&rdofs, &rmap) };
            for k in 0..chain.joints.len() {
                if s == 1 && k < shared {
                    continue;
                }
                let moved = cdofs
                    .iter()
                    .enumerate()
                    .filter(|(_, d)| d.joint <= k)
                    .map(|(i, _)| map[i])
                    .collect();
                movers.push((bodies[s][k + 1], moved));
            }
        }

        let sides = [0, 1].map(|s| {
            let (cdofs, map) = if s == 0 { (&ldofs, &lmap) } else { (&rdofs, &rmap) };
            Side {
                chain: chains[s].clone(),
                dofs: cdofs.clone(),
                map: map.clone(),
                bodies: bodies[s].clone(),
                offset: V3::ZERO,
                turn: Quat::IDENTITY,
            }
        });
        let mut robot = DualArm {
            sides,
            home: q0.clone(),
            weights: (0..n).map(|i| BASE_WEIGHTS.get(i).copied().unwrap_or(1.0)).collect(),
            dofs,
            physics,
            links,
            bar: root,
            movers,
            shapes,
            base,
            rot0: Quat::IDENTITY,
            x_ref: V3::ZERO,
            rot_ref: Quat::IDENTITY,
            omega_ref: V3::ZERO,
            load: (V3::ZERO, V3::ZERO),
            joints: Joints {
                q: q0.clone(),
                qd: vec![0.0; n],
                tau: vec![0.0; n],
            },
            limited: false,
            margin: 1.0,
        };
        robot.set_configuration(&q0);
        // The bar: midway between the hands, oriented as the left hand; fixed to the left
        // flange in the multibody, to the right one by the loop's impulse joint.
        let hands = [0, 1].map(|s| robot.hand(s));
        let mid = (hands[0].translation + hands[1].translation) * 0.5;
        let bar_pose = Pose::from_parts(mid, hands[0].rotation);
        // Two grippers at the hands: point masses on the hand-to-hand line plus each one's own
        // cube inertia, in the bar's frame (principal axes along the line and across it).
        let half = (hands[0].translation - hands[1].translation).length() * 0.5;
        let own = GRIPPER_MASS * GRIPPER_SIZE * GRIPPER_SIZE / 6.0;
        let across = 2.0 * (own + GRIPPER_MASS * half * half);
        let line = bar_pose.rotation.inverse() * (hands[0].translation - hands[1].translation);
        let frame = Quat::from_rotation_arc(V3::X, line.normalize_or(V3::X));
        let bar = robot.physics.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(bar_pose)
                .additional_mass_properties(MassProperties::with_principal_inertia_frame(
                    V3::ZERO,
                    2.0 * GRIPPER_MASS,
                    V3::new(2.0 * own, across, across),
                    frame,
                ))
                .can_sleep(false)
                .build(),
        );
        let [lh, rh] = [0, 1].map(|s| *robot.sides[s].bodies.last().unwrap_or(&root));
        let in_left = hands[0].inverse() * bar_pose;
        robot
            .physics
            .multibody_joints
            .insert(
                lh,
                bar,
                GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
                    .local_frame1(in_left)
                    .local_frame2(Pose::IDENTITY)
                    .contacts_enabled(false)
                    .build(),
                true,
            )
            .ok_or_else(|| super::RobotError::Loop("the grasp bar".into()))?;
        let in_right = hands[1].inverse() * bar_pose;
        robot.physics.impulse_joints.insert(
            rh,
            bar,
            FixedJointBuilder::new()
                .local_frame1(in_right)
                .local_frame2(Pose::IDENTITY)
                .contacts_enabled(false),
            true,
        );
        robot.movers.push((bar, robot.sides[0].map.clone()));
        robot.bar = bar;
        for s in 0..2 {
            let rel = bar_pose.inverse() * hands[s];
            robot.sides[s].offset = rel.translation;
            robot.sides[s].turn = rel.rotation;
        }
        super::multibody::with_masses(&mut robot.physics);
        robot.set_configuration(&q0);
        robot.rot0 = bar_pose.rotation;
        robot.x_ref = mid;
        robot.rot_ref = bar_pose.rotation;
        robot.read_joints();
        robot.margin = limit_margin(&robot.dofs, &robot.joints);
        Ok(robot)
    }

    /// A hand's pose (world) from the current joint positions.
    fn hand(&self, s: usize) -> Pose {
        let side = &self.sides[s];
        let q: Vec<f64> = side.map.iter().map(|&g| self.joints.q[g]).collect();
        self.base * frames(&side.chain, &q).last().copied().unwrap_or(Pose::IDENTITY)
    }

    /// The grasp bar's pose (world).
    pub fn bar(&self) -> Pose {
        *self.physics.bodies[self.bar].position()
    }

    /// How far the loop joint is from closed: the right hand's distance (m) from its place on
    /// the bar.
    pub fn loop_gap(&self) -> f64 {
        let bar = self.bar();
        let want = bar * self.sides[1].offset;
        let h = *self.sides[1].bodies.last().unwrap_or(&self.bar);
        (self.physics.bodies[h].translation() - want).length()
    }

    /// Puts the joints at `q` (the robot's order), at rest.
    fn set_configuration(&mut self, q: &[f64]) {
        let Some(first) = self.links.first() else {
            return;
        };
        let ids: Vec<Option<usize>> = self
            .links
            .iter()
            .map(|l| self.physics.multibody_joints.get(*l).map(|(_, id)| id))
            .collect();
        let Some((mb, _)) = self.physics.multibody_joints.get_mut(*first) else {
            return;
        };
        // As the single arm's: forward kinematics first gives the fixed root its fixed joint
        // (and the links their places in the generalised coordinates).
        mb.forward_kinematics(&self.physics.bodies, true);
        // `apply_displacements` adds to the coordinates: displace by the difference.
        let mut displacement = vec![0.0; mb.ndofs()];
        for (i, id) in ids.iter().enumerate() {
            if let Some(l) = id.and_then(|id| mb.link(id))
                && l.assembly_id() < displacement.len()
            {
                let c = l.joint.coords();
                let now = if self.dofs[i].prismatic { c[0] } else { c[3] };
                displacement[l.assembly_id()] = q[i] - now;
            }
        }
        mb.apply_displacements(&displacement);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&self.physics.bodies, true);
        mb.update_rigid_bodies(&mut self.physics.bodies, true);
    }

    fn read_joints(&mut self) {
        read_joints(&self.physics, &self.links, &self.dofs, &mut self.joints);
    }
}

impl Robot for DualArm {
    fn ee(&self) -> (V3, V3) {
        let b = &self.physics.bodies[self.bar];
        let p = b.translation();
        (p, b.velocity_at_point(p))
    }

    fn track(&mut self, v_ref: V3, dt: f64) {
        let n = self.dofs.len();
        let bar = self.bar();
        let x = bar.translation;
        self.x_ref += v_ref * dt;
        let lag = self.x_ref - x;
        if lag.length() > MAX_LAG {
            self.x_ref = x + lag * (MAX_LAG / lag.length());
        }
        // (1) Each hand's twist: the bar's reference motion carried to the hand, plus the
        // hand's own feedback toward its place on the reference bar.
        let mut jac = DMatrix::zeros(12, n);
        let mut twist = DVector::zeros(12);
        let mut all_frames = Vec::with_capacity(2);
        for s in 0..2 {
            let side = &self.sides[s];
            let q: Vec<f64> = side.map.iter().map(|&g| self.joints.q[g]).collect();
            let f: Vec<Pose> = frames(&side.chain, &q).into_iter().map(|f| self.base * f).collect();
            let hand = f.last().copied().unwrap_or(Pose::IDENTITY);
            let r = self.rot_ref * side.offset;
            let want = Pose::from_parts(self.x_ref + r, self.rot_ref * side.turn);
            let v = v_ref + self.omega_ref.cross(r) + (want.translation - hand.translation) * POSITION_GAIN;
            let w = self.omega_ref + rot_error(want.rotation, hand.rotation) * ORIENTATION_GAIN;
            let j = jacobian(&side.chain, &f, &side.dofs);
            for (k, &g) in side.map.iter().enumerate() {
                for row in 0..6 {
                    jac[(6 * s + row, g)] = j[(row, k)];
                }
            }
            for (row, x) in [v.x, v.y, v.z, w.x, w.y, w.z].into_iter().enumerate() {
                twist[6 * s + row] = x;
            }
            all_frames.push(f);
        }
        // (2) Damped least squares on both hands; in the null space, each arm drawn back to
        // its home posture (so the base, not the arms, takes up a long motion) and the base
        // to its starting heading.
        // Weighted: joint i's velocity costs WEIGHTS[i]·q̇ᵢ², so the solve is on J W^-½.
        let root_w = DVector::from_iterator(n, self.weights.iter().map(|w| w.sqrt().recip()));
        let jac_w = &jac * DMatrix::from_diagonal(&root_w);
        let (y, pinv) = dls(&jac_w, &twist);
        let grad = DVector::from_iterator(
            n,
            self.dofs.iter().zip(&self.joints.q).zip(&self.home).map(
                |((d, q), home)| {
                    if d.prismatic { 0.0 } else { -(q - home) }
                },
            ),
        );
        let y = y + (DMatrix::identity(n, n) - &pinv * &jac_w) * grad.component_mul(&root_w) * POSTURE_GAIN;
        let mut qd = y.component_mul(&root_w);
        let mut limited = within_joint_limits(&self.dofs, &self.joints.q, &mut qd, dt);
        // (3) Motors: the tree's mass matrix, gravity, half the load at each hand.
        let mut axes = vec![(V3::ZERO, V3::ZERO, false); n];
        for (s, f) in all_frames.iter().enumerate() {
            let side = &self.sides[s];
            for (k, a) in joint_axes(&side.chain, &side.dofs, f).into_iter().enumerate() {
                axes[side.map[k]] = a;
            }
        }
        let (mass, mut bias) = composite_dynamics(&self.physics, &self.movers, &axes);
        let (f_load, t_load) = self.load;
        // The bar hangs on the left flange in the multibody, so its weight came out in the left
        // arm's gravity torques: take it back out, and share it as the load is shared.
        let bar_weight = self.physics.gravity * self.physics.bodies[self.bar].mass();
        add_load(
            &mut bias,
            &axes,
            self.sides[0].map.iter().copied(),
            -bar_weight,
            V3::ZERO,
            x,
        );
        // Each arm holds half the wrench at the bar's midpoint (the base's joints, in both
        // chains, hold all of it).
        for side in &self.sides {
            add_load(
                &mut bias,
                &axes,
                side.map.iter().copied(),
                (f_load + bar_weight) * 0.5,
                t_load * 0.5,
                x,
            );
        }
        let err = DVector::from_iterator(n, (0..n).map(|i| (qd[i] - self.joints.qd[i]) / VELOCITY_TIME));
        let want = mass * err + bias;
        let (tau, saturated) = clamp_torques(&self.dofs, &want);
        limited |= saturated;
        for side in &self.sides {
            for b in &side.bodies {
                let rb = &mut self.physics.bodies[*b];
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        {
            let rb = &mut self.physics.bodies[self.bar];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        let mut applied = vec![false; n];
        for (s, f) in all_frames.iter().enumerate() {
            let side = &self.sides[s];
            for (k, d) in side.dofs.iter().enumerate() {
                let g = side.map[k];
                if applied[g] {
                    continue;
                }
                applied[g] = true;
                let j = &side.chain.joints[d.joint];
                let fr = f[d.joint];
                let a = fr.rotation * V3::new(j.axis.x, j.axis.y, j.axis.z);
                let (child, parent) = (side.bodies[d.joint + 1], side.bodies[d.joint]);
                if d.prismatic {
                    self.physics.bodies[child].add_force_at_point(a * tau[g], fr.translation, true);
                    self.physics.bodies[parent].add_force_at_point(-a * tau[g], fr.translation, true);
                } else {
                    self.physics.bodies[child].add_torque(a * tau[g], true);
                    self.physics.bodies[parent].add_torque(-a * tau[g], true);
                }
            }
        }
        // The grasp's wrench acts on the bar's midpoint; it is applied there, half on each
        // hand, as the motors' feedforward shares it — so the loop joint carries only the
        // hands' disagreement, not the load.
        for side in &self.sides {
            let hand = *side.bodies.last().unwrap_or(&self.bar);
            self.physics.bodies[hand].add_force_at_point(f_load * 0.5, x, true);
            self.physics.bodies[hand].add_torque(t_load * 0.5, true);
        }
        self.physics.step();
        self.joints.tau = tau;
        self.read_joints();
        self.limited = limited;
        self.margin = limit_margin(&self.dofs, &self.joints);
    }

    fn wrist(&self) -> (Quat, V3) {
        let b = &self.physics.bodies[self.bar];
        ((b.rotation() * self.rot0.inverse()).normalize(), b.angvel())
    }

    fn turn(&mut self, omega: V3, dt: f64) {
        self.rot_ref = (Quat::from_scaled_axis(omega * dt) * self.rot_ref).normalize();
        self.omega_ref = omega;
    }

    fn stall(&mut self, pos: V3, _vel: V3) {
        self.x_ref = pos;
        self.limited = true;
    }

    fn limited(&self) -> bool {
        self.limited
    }

    fn load(&mut self, force: V3, torque: V3) {
        self.load = (force, torque);
    }

    fn margin(&self) -> f64 {
        self.margin
    }

    fn joints(&self) -> Option<&Joints> {
        Some(&self.joints)
    }

    fn clearance(&self, to_obstacles: &ToObstacles) -> f64 {
        shapes_clearance(&self.physics, &self.shapes, to_obstacles)
    }
}
