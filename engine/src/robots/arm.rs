//! An articulated arm: a rapier multibody built from a URDF chain, driven joint by joint.
//!
//! The arm lives in its own rapier world (gravity, no colliders: the arm's links do not touch
//! the object or the obstacles in this build). Each tick:
//!
//! 1. **Cartesian loop.** The gripper reference integrates the commanded velocity; the
//!    desired twist is v_ref + K_p (x_ref − x) and ω_ref + K_o e_R (the flange orientation
//!    held at its reference, turned by the wrist commands). The reference never runs more
//!    than [`MAX_LAG`] ahead of the gripper, so an arm that cannot follow (out of reach, at a
//!    limit) does not wind up.
//! 2. **Damped least squares** (Nakamura–Hanafusa): q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ on the geometric
//!    Jacobian from our own forward kinematics, λ² = λ₀² (1 − w/w₀)² below the
//!    manipulability w₀ (singularity damping), plus the null-space gradient of a joint-limit
//!    cost for redundant arms. A chain with fewer joints than the twist's six rows (the
//!    planar `thrusttube-2dof`) is solved as (JᵀJ + λ² I)⁻¹ Jᵀ ẋ with w = √det(JᵀJ): the rows
//!    no joint moves are left to the frame, not damped into the others. Joint velocities are
//!    scaled uniformly to the velocity limits,
//!    and a joint that would pass a position limit within the tick is stopped at it.
//! 3. **Motors.** τ = τ_ff + M(q)(q̇_ref − q̇)/T_v, clamped to the rated torque, where τ_ff
//!    cancels gravity and the grasp's load on the flange (J(q)ᵀ of the wrench) and M(q) is
//!    the joint-space mass matrix (composite bodies), so every mode of the arm settles at the
//!    same rate — per-joint gains M_ii/T_v made the Panda's near-parallel J1 and J3 fight
//!    each other into saturation. [Deviation from the issue's "rapier
//!    motors": rapier's multibody motors do not write back their impulse (docs/simulation.md
//!    §3), so the joint torque — the thing whose limit must bind and be reported — would be
//!    unknowable; the torque is computed here and applied as an equal and opposite pair on
//!    the joint's two links, which is exactly a joint torque.] Position limits are rapier's
//!    joint limits.
//!
//! The F/T reading is the grasp coupling's wrench (`coupling.rs`), which acts on the object
//! and, reversed, on the flange: a wrist sensor between the flange and a massless gripper
//! reads exactly that. It is the Newton–Euler wrench on the distal body: the test
//! `the_wrist_reading_is_newton_euler_on_the_held_object` rebuilds m(a − g) − F_human from
//! the object's velocities in a UR5 trace and finds the reading to 3e-13 N; its torque
//! balances I ω̇ and the forces' moments to 1.1e-5 N·m of 0.44 N·m
//! (`the_wrist_torque_balances_the_held_object_s_rotation`).
//! [Deviation from issue #9, within the explicit compliant wrist coupling of
//! docs/simulation.md §3: the object is not held by a fixed joint. The object lives in the scene's
//! world with its contacts and the human's force; the arm in its own, stepped with one solver
//! iteration. A fixed joint would put them in one rapier world, whose contacts take the
//! default four: with four, the 20 s UR5 ES2 benchmark (`arm/es2_c2_20s_1kHz_ur5`) took
//! 0.99 s against 0.48 s, the whole 1 s budget. And the force limit (`limits.force`, the
//! stall of `coupling.rs`) would have to become a matter of motor torques for every model.]

use super::RobotError;
pub use super::kinematics::{DAMPING, Joints};
use super::kinematics::{
    Dof, add_load, clamp_torques, dls, frames, jacobian, joint_axes, limit_margin, movable_dofs, rot_error, solve_ik,
    to_pose, within_joint_limits,
};
pub use super::multibody::MIN_MASS;
use super::multibody::{
    LinkShape, chain_joint, composite_dynamics, link_body, parry_shape, read_joints, shapes_clearance, with_masses,
    z_axis_pose,
};
use super::urdf::{Chain, JointKind};
use super::{Robot, ToObstacles};
use crate::math::{Pose, Quat, V3};
use nalgebra::{DMatrix, DVector};
use rapier3d_f64::prelude::*;

/// The Cartesian loop's position gain K_p (1/s).
pub const POSITION_GAIN: f64 = 40.0;
/// The Cartesian loop's orientation gain K_o (1/s).
pub const ORIENTATION_GAIN: f64 = 20.0;
/// The joint velocity loop's time constant T_v (s).
pub const VELOCITY_TIME: f64 = 0.01;
/// How far the gripper reference may run ahead of the gripper (m).
pub const MAX_LAG: f64 = 0.02;
/// Gain of the joint-limit gradient in the null space of a redundant arm (1/s).
pub const LIMIT_GAIN: f64 = 2.0;

/// An articulated robot.
pub struct Arm {
    /// Collision shapes that `robot.clearance` measures.
    shapes: Vec<LinkShape>,
    chain: Chain,
    dofs: Vec<Dof>,
    physics: PhysicsWorld,
    /// Root body, then one body per chain joint (its child link).
    bodies: Vec<RigidBodyHandle>,
    /// The multibody link of each chain joint's child.
    links: Vec<MultibodyJointHandle>,
    /// Each link's body and the joints that move it (for [`composite_dynamics`]).
    movers: Vec<(RigidBodyHandle, Vec<usize>)>,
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

impl Arm {
    /// The arm `chain` with its base at `base` (world), its flange brought to `ee` by inverse
    /// kinematics from `home`, holding `home`'s flange orientation.
    pub fn new(chain: Chain, base: Pose, home: &[f64], ee: V3, gravity: V3, dt: f64) -> Result<Arm, RobotError> {
        let dofs = movable_dofs(&chain);
        if home.len() != dofs.len() {
            return Err(RobotError::Home {
                robot: chain.name.clone(),
                joints: dofs.len(),
                home: home.len(),
            });
        }
        let q0 = solve_ik(&chain, &dofs, home, base.inverse_transform_point(ee))?;
        let mut physics = PhysicsWorld::new();
        physics.gravity = gravity;
        physics.integration_parameters.dt = dt;
        physics.integration_parameters.length_unit = 0.1;
        // One solver substep: the arm world has no contacts, only joint limits, and the
        // multibody's mass matrix is rebuilt every substep (most of a tick's cost).
        physics.integration_parameters.num_solver_iterations = 1;
        let world0 = frames(&chain, &vec![0.0; dofs.len()]);
        let root = physics.insert_body(link_body(
            RigidBodyBuilder::fixed().pose(base),
            &chain.inertials[0],
            false,
        ));
        let mut bodies = vec![root];
        let mut links = Vec::new();
        for (i, j) in chain.joints.iter().enumerate() {
            let h = physics.insert_body(link_body(
                RigidBodyBuilder::dynamic().pose(base * world0[i]),
                &chain.inertials[i + 1],
                j.kind != JointKind::Fixed,
            ));
            let joint = chain_joint(j);
            let parent = bodies[i];
            let link = physics
                .multibody_joints
                .insert(parent, h, joint, true)
                .ok_or_else(|| RobotError::Loop(j.name.clone()))?;
            bodies.push(h);
            links.push(link);
        }
        // Collision shapes of the links that can swing into something: those beyond the first
        // movable joint's child (the base and the link turning on it sit on the mount).
        let mounted = dofs.first().map_or(usize::MAX, |d| d.joint + 1);
        let mut shapes = Vec::new();
        for (k, list) in chain.collisions.iter().enumerate().filter(|(k, _)| *k > mounted) {
            for c in list {
                shapes.push(LinkShape::new(
                    bodies[k],
                    to_pose(&c.origin) * z_axis_pose(&c.geometry),
                    parry_shape(&c.geometry),
                ));
            }
        }
        let movers = (0..chain.joints.len())
            .map(|k| {
                let moved = dofs
                    .iter()
                    .enumerate()
                    .filter(|(_, d)| d.joint <= k)
                    .map(|(i, _)| i)
                    .collect();
                (bodies[k + 1], moved)
            })
            .collect();
        let mut arm = Arm {
            movers,
            shapes,
            rot0: Quat::IDENTITY,
            x_ref: V3::ZERO,
            rot_ref: Quat::IDENTITY,
            omega_ref: V3::ZERO,
            load: (V3::ZERO, V3::ZERO),
            joints: Joints {
                q: q0.clone(),
                qd: vec![0.0; dofs.len()],
                tau: vec![0.0; dofs.len()],
            },
            limited: false,
            margin: 1.0,
            chain,
            dofs,
            physics,
            bodies,
            links,
            base,
        };
        with_masses(&mut arm.physics);
        arm.set_configuration(&q0);
        let flange = arm.flange();
        arm.rot0 = flange.rotation;
        arm.x_ref = flange.translation;
        arm.rot_ref = flange.rotation;
        arm.read_joints();
        arm.margin = limit_margin(&arm.dofs, &arm.joints);
        Ok(arm)
    }

    /// Puts the joints at `q`, at rest.
    fn set_configuration(&mut self, q: &[f64]) {
        let Some(first) = self.links.first() else {
            return;
        };
        let Some((mb, _)) = self.physics.multibody_joints.get_mut(*first) else {
            return;
        };
        // Forward kinematics first: it gives the fixed root its fixed joint (a new
        // multibody's root starts free, with six coordinates). Then the generalised
        // coordinates are ordered root to tip, one per movable joint.
        mb.forward_kinematics(&self.physics.bodies, true);
        mb.apply_displacements(q);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&self.physics.bodies, true);
        mb.update_rigid_bodies(&mut self.physics.bodies, true);
    }

    /// Tracks a flange position `x` (world) moving at `v` for one tick: the reference is set,
    /// not integrated, so an arm driven by a master device follows where the device points
    /// (teleoperation), still within [`MAX_LAG`] of the flange.
    pub fn follow(&mut self, x: V3, v: V3, dt: f64) {
        self.x_ref = x - v * dt;
        self.track(v, dt);
    }

    /// The end-effector link's pose (world).
    pub fn flange(&self) -> Pose {
        let h = *self.bodies.last().unwrap_or(&self.bodies[0]);
        *self.physics.bodies[h].position()
    }

    fn read_joints(&mut self) {
        let links: Vec<MultibodyJointHandle> = self.dofs.iter().map(|d| self.links[d.joint]).collect();
        read_joints(&self.physics, &links, &self.dofs, &mut self.joints);
    }

    /// The joint-space mass matrix M(q) and the torques that hold gravity and the load
    /// `force`/`torque` at `at` (see [`composite_dynamics`]).
    fn dynamics(&self, frames: &[Pose], force: V3, torque: V3, at: V3) -> (DMatrix<f64>, DVector<f64>) {
        let axes = joint_axes(&self.chain, &self.dofs, frames);
        let (mass, mut bias) = composite_dynamics(&self.physics, &self.movers, &axes);
        add_load(&mut bias, &axes, 0..self.dofs.len(), force, torque, at);
        (mass, bias)
    }

    /// Frames of the chain in the world at the current joint positions.
    fn world_frames(&self) -> Vec<Pose> {
        frames(&self.chain, &self.joints.q)
            .into_iter()
            .map(|f| self.base * f)
            .collect()
    }
}

impl Robot for Arm {
    fn ee(&self) -> (V3, V3) {
        let h = *self.bodies.last().unwrap_or(&self.bodies[0]);
        let b = &self.physics.bodies[h];
        let p = b.translation();
        (p, b.velocity_at_point(p))
    }

    fn track(&mut self, v_ref: V3, dt: f64) {
        let frames = self.world_frames();
        let flange = self.flange();
        let x = flange.translation;
        // (1) Cartesian loop, the reference kept within MAX_LAG of the gripper.
        self.x_ref += v_ref * dt;
        let lag = self.x_ref - x;
        if lag.length() > MAX_LAG {
            self.x_ref = x + lag * (MAX_LAG / lag.length());
        }
        let v = v_ref + (self.x_ref - x) * POSITION_GAIN;
        let w = self.omega_ref + rot_error(self.rot_ref, flange.rotation) * ORIENTATION_GAIN;
        // (2) Damped least squares, joint-limit gradient in the null space.
        let jac = jacobian(&self.chain, &frames, &self.dofs);
        let twist = DVector::from_vec(vec![v.x, v.y, v.z, w.x, w.y, w.z]);
        let (mut qd, pinv) = dls(&jac, &twist);
        let n = self.dofs.len();
        if n > 6 {
            let grad = DVector::from_iterator(
                n,
                self.dofs.iter().zip(&self.joints.q).map(|(d, q)| {
                    if d.upper.is_finite() && d.lower.is_finite() && d.upper > d.lower {
                        let mid = 0.5 * (d.upper + d.lower);
                        -(q - mid) / (d.upper - d.lower).powi(2)
                    } else {
                        0.0
                    }
                }),
            );
            let null = DMatrix::identity(n, n) - &pinv * &jac;
            qd += null * grad * LIMIT_GAIN;
        }
        let mut limited = within_joint_limits(&self.dofs, &self.joints.q, &mut qd, dt);
        // (3) Motors: feedforward for gravity and the grasp's load, velocity loop through the
        // joint-space mass matrix, clamp.
        let (f_load, t_load) = self.load;
        let p_flange = x;
        let (mass, bias) = self.dynamics(&frames, f_load, t_load, p_flange);
        let err = DVector::from_iterator(n, (0..n).map(|i| (qd[i] - self.joints.qd[i]) / VELOCITY_TIME));
        let want = mass * err + bias;
        let (tau, saturated) = clamp_torques(&self.dofs, &want);
        limited |= saturated;
        // Apply: the joint torques as pairs on child and parent, the load on the flange.
        for b in &self.bodies {
            let rb = &mut self.physics.bodies[*b];
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        for (i, d) in self.dofs.iter().enumerate() {
            let j = &self.chain.joints[d.joint];
            let f = frames[d.joint];
            let a = f.rotation * V3::new(j.axis.x, j.axis.y, j.axis.z);
            let (child, parent) = (self.bodies[d.joint + 1], self.bodies[d.joint]);
            if d.prismatic {
                self.physics.bodies[child].add_force_at_point(a * tau[i], f.translation, true);
                self.physics.bodies[parent].add_force_at_point(-a * tau[i], f.translation, true);
            } else {
                self.physics.bodies[child].add_torque(a * tau[i], true);
                self.physics.bodies[parent].add_torque(-a * tau[i], true);
            }
        }
        let tip = self.bodies[self.bodies.len() - 1];
        self.physics.bodies[tip].add_force_at_point(f_load, p_flange, true);
        self.physics.bodies[tip].add_torque(t_load, true);
        self.physics.step();
        self.joints.tau = tau;
        self.read_joints();
        self.limited = limited;
        self.margin = limit_margin(&self.dofs, &self.joints);
    }

    fn wrist(&self) -> (Quat, V3) {
        let h = *self.bodies.last().unwrap_or(&self.bodies[0]);
        let b = &self.physics.bodies[h];
        ((b.rotation() * self.rot0.inverse()).normalize(), b.angvel())
    }

    fn turn(&mut self, omega: V3, dt: f64) {
        self.rot_ref = (Quat::from_scaled_axis(omega * dt) * self.rot_ref).normalize();
        self.omega_ref = omega;
    }

    fn stall(&mut self, pos: V3, _vel: V3) {
        // The grasp spring is at its force limit: stop pushing toward where the reference was.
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
