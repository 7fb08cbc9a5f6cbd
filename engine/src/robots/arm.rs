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
//!    motors": rapier's multibody motors do not write back their impulse (notes/physics.md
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
//! [Deviation from issue #9, within DESIGN.md "Signals", which allows "an explicit compliant
//! wrist coupling": the object is not held by a fixed joint. The object lives in the scene's
//! world with its contacts and the human's force; the arm in its own, stepped with one solver
//! iteration. A fixed joint would put them in one rapier world, whose contacts take the
//! default four: with four, the 20 s UR5 ES2 benchmark (`arm/es2_c2_20s_1kHz_ur5`) took
//! 0.99 s against 0.48 s, the whole 1 s budget. And the force limit (`limits.force`, the
//! stall of `coupling.rs`) would have to become a matter of motor torques for every model.]

use super::RobotError;
use super::urdf::{Chain, Geometry, JointKind};
use super::{Robot, ToObstacles};
use crate::math::{Pose, Quat, V3};
use nalgebra::{DMatrix, DVector, Isometry3};
use rapier3d_f64::prelude::*;

/// The Cartesian loop's position gain K_p (1/s).
pub const POSITION_GAIN: f64 = 40.0;
/// The Cartesian loop's orientation gain K_o (1/s).
pub const ORIENTATION_GAIN: f64 = 20.0;
/// The joint velocity loop's time constant T_v (s).
pub const VELOCITY_TIME: f64 = 0.01;
/// How far the gripper reference may run ahead of the gripper (m).
pub const MAX_LAG: f64 = 0.02;
/// Singularity damping λ₀ and the manipulability w₀ below which it acts.
pub const DAMPING: (f64, f64) = (0.05, 0.01);
/// Gain of the joint-limit gradient in the null space of a redundant arm (1/s).
pub const LIMIT_GAIN: f64 = 2.0;
/// Links on movable joints lighter than this are given this mass (kg) so the multibody's
/// mass matrix stays invertible (massless frames on fixed joints, like a flange, stay
/// massless).
pub const MIN_MASS: f64 = 1e-3;

/// A movable joint's place in the multibody.
#[derive(Clone, Copy, Debug)]
pub(super) struct Dof {
    /// Index of the joint in the chain.
    pub(super) joint: usize,
    pub(super) lower: f64,
    pub(super) upper: f64,
    pub(super) velocity: f64,
    pub(super) effort: f64,
    pub(super) prismatic: bool,
}

/// The state of every movable joint after a tick.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Joints {
    /// Positions (rad or m).
    pub q: Vec<f64>,
    /// Velocities (rad/s or m/s).
    pub qd: Vec<f64>,
    /// Motor torques (N·m or N) applied over the tick.
    pub tau: Vec<f64>,
}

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

pub(super) fn to_pose(i: &Isometry3<f64>) -> Pose {
    let t = i.translation.vector;
    let q = i.rotation.into_inner();
    Pose::from_parts(V3::new(t.x, t.y, t.z), Quat::from_xyzw(q.i, q.j, q.k, q.w).normalize())
}

/// parry's shape for a URDF primitive (cylinders and capsules along parry's y; see
/// [`z_axis_pose`]).
pub(super) fn parry_shape(g: &Geometry) -> SharedShape {
    match *g {
        Geometry::Sphere(r) => SharedShape::ball(r),
        Geometry::Box([x, y, z]) => SharedShape::cuboid(0.5 * x, 0.5 * y, 0.5 * z),
        Geometry::Cylinder(r, h) => SharedShape::cylinder(0.5 * h, r),
        Geometry::Capsule(r, h) => SharedShape::capsule_y(0.5 * h, r),
        // The points are already a hull (`urdf::Chain` built it), so this cannot fail; the
        // fallback keeps a malformed one from panicking.
        Geometry::Mesh { ref hull, margin, .. } => {
            let pts: Vec<Vector> = hull.iter().map(|p| Vector::new(p[0], p[1], p[2])).collect();
            if margin > 0.0 {
                SharedShape::round_convex_hull(&pts, margin)
            } else {
                SharedShape::convex_hull(&pts)
            }
            .unwrap_or_else(|| SharedShape::ball(0.0))
        }
    }
}

/// URDF cylinders and capsules lie along their origin's z, parry's along y: a quarter turn
/// about x takes y to z.
pub(super) fn z_axis_pose(g: &Geometry) -> Pose {
    match g {
        Geometry::Cylinder(..) | Geometry::Capsule(..) => {
            Pose::from_rotation(Quat::from_rotation_x(std::f64::consts::FRAC_PI_2))
        }
        _ => Pose::IDENTITY,
    }
}

/// A rotation taking +x to `a` (rapier's revolute and prismatic joints move along their
/// frame's x axis).
pub(super) fn x_to(a: V3) -> Quat {
    Quat::from_rotation_arc(V3::X, a.normalize())
}

/// Pose of every chain joint's frame (= its child link's frame) and the flange, in the base
/// frame, at joint positions `q`.
pub(super) fn frames(chain: &Chain, q: &[f64]) -> Vec<Pose> {
    let mut t = Pose::IDENTITY;
    let mut out = Vec::with_capacity(chain.joints.len());
    let mut k = 0;
    for j in &chain.joints {
        t *= to_pose(&j.origin);
        let axis = V3::new(j.axis.x, j.axis.y, j.axis.z);
        match j.kind {
            JointKind::Revolute | JointKind::Continuous => {
                t *= Pose::from_rotation(Quat::from_axis_angle(axis, q[k]));
                k += 1;
            }
            JointKind::Prismatic => {
                t *= Pose::from_translation(axis * q[k]);
                k += 1;
            }
            JointKind::Fixed => {}
        }
        out.push(t);
    }
    out
}

/// The geometric Jacobian (6 × n: linear rows, then angular) of the end-effector link's
/// origin, in the frame the `frames` are given in.
pub(super) fn jacobian(chain: &Chain, frames: &[Pose], dofs: &[Dof]) -> DMatrix<f64> {
    let p_e = frames.last().map_or(V3::ZERO, |f| f.translation);
    let mut jac = DMatrix::zeros(6, dofs.len());
    for (c, d) in dofs.iter().enumerate() {
        let j = &chain.joints[d.joint];
        let f = frames[d.joint];
        let a = f.rotation * V3::new(j.axis.x, j.axis.y, j.axis.z);
        let (lin, ang) = if d.prismatic {
            (a, V3::ZERO)
        } else {
            (a.cross(p_e - f.translation), a)
        };
        for (r, v) in [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z].into_iter().enumerate() {
            jac[(r, c)] = v;
        }
    }
    jac
}

/// Damped least squares: q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ x (or its n × n form for n < 6 joints), λ
/// from the manipulability.
pub(super) fn dls(jac: &DMatrix<f64>, x: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let (rows, n) = jac.shape();
    let (l0, w0) = DAMPING;
    let damping = |w: f64| if w < w0 { l0 * l0 * (1.0 - w / w0).powi(2) } else { 0.0 };
    // A tiny floor keeps the solve defined when J loses rank exactly.
    let pinv = if n < rows {
        // Fewer joints than task rows (a planar device): J has full column rank at best, so
        // the manipulability is √det(JᵀJ) and the solve is (JᵀJ + λ²I)⁻¹Jᵀ (the same
        // damped inverse by the push-through identity, on the smaller matrix). Rows no joint
        // moves (the device's z and rotations) are left out, not fought.
        let jtj = jac.transpose() * jac;
        let lambda2 = damping(jtj.determinant().max(0.0).sqrt());
        let m = jtj + DMatrix::identity(n, n) * (lambda2 + 1e-9);
        m.try_inverse().unwrap_or_else(|| DMatrix::zeros(n, n)) * jac.transpose()
    } else {
        let jjt = jac * jac.transpose();
        let lambda2 = damping(jjt.determinant().max(0.0).sqrt());
        let m = jjt + DMatrix::identity(rows, rows) * (lambda2 + 1e-9);
        jac.transpose() * m.try_inverse().unwrap_or_else(|| DMatrix::zeros(rows, rows))
    };
    (&pinv * x, pinv)
}

/// The orientation error e_R with R_target = exp(e_R) · R (axis × angle, world).
pub(super) fn rot_error(target: Quat, current: Quat) -> V3 {
    let d = (target * current.inverse()).normalize();
    let d = if d.w < 0.0 { -d } else { d };
    d.to_scaled_axis()
}

/// A link's rigid body with its URDF inertial (`movable`: on a movable joint, so given at
/// least [`MIN_MASS`]).
pub(super) fn link_body(b: RigidBodyBuilder, inertial: &super::urdf::Inertial, movable: bool) -> RigidBody {
    let i = inertial.inertia;
    let inertia = rapier3d_f64::math::Matrix::from_cols_array(&[
        i[(0, 0)],
        i[(1, 0)],
        i[(2, 0)],
        i[(0, 1)],
        i[(1, 1)],
        i[(2, 1)],
        i[(0, 2)],
        i[(1, 2)],
        i[(2, 2)],
    ]);
    let light = movable && inertial.mass < MIN_MASS;
    let mass = if light { MIN_MASS } else { inertial.mass };
    let inertia = if light {
        rapier3d_f64::math::Matrix::from_diagonal(V3::splat(1e-6))
    } else {
        inertia
    };
    let com = V3::new(inertial.com.x, inertial.com.y, inertial.com.z);
    b.additional_mass_properties(MassProperties::with_inertia_matrix(com, mass, inertia))
        .can_sleep(false)
        .build()
}

/// Scales the joint velocities `qd` uniformly to the velocity limits and stops a joint that
/// would pass a position limit within the tick at it; whether either bound.
pub(super) fn within_joint_limits(dofs: &[Dof], q: &[f64], qd: &mut DVector<f64>, dt: f64) -> bool {
    let mut limited = false;
    let scale = dofs
        .iter()
        .zip(qd.iter())
        .map(|(d, v)| v.abs() / d.velocity)
        .fold(1.0, f64::max);
    if scale > 1.0 {
        *qd /= scale;
        limited = true;
    }
    for (i, d) in dofs.iter().enumerate() {
        let next = q[i] + qd[i] * dt;
        if next > d.upper || next < d.lower {
            qd[i] = ((next.clamp(d.lower, d.upper) - q[i]) / dt).clamp(-d.velocity, d.velocity);
            limited = true;
        }
    }
    limited
}

/// The motor torques `want` clamped at the rated ones; whether any was.
pub(super) fn clamp_torques(dofs: &[Dof], want: &DVector<f64>) -> (Vec<f64>, bool) {
    let saturated = dofs.iter().zip(want.iter()).any(|(d, w)| w.abs() > d.effort);
    let tau = dofs
        .iter()
        .zip(want.iter())
        .map(|(d, w)| w.clamp(-d.effort, d.effort))
        .collect();
    (tau, saturated)
}

/// Reads each movable joint's position and velocity off the multibody, `links` being the
/// joints' multibody links in the robot's joint order.
pub(super) fn read_joints(physics: &PhysicsWorld, links: &[MultibodyJointHandle], dofs: &[Dof], joints: &mut Joints) {
    let Some((mb, _)) = links.first().and_then(|l| physics.multibody_joints.get(*l)) else {
        return;
    };
    let v = mb.generalized_velocity();
    for (i, (l, d)) in links.iter().zip(dofs).enumerate() {
        let Some(link) = physics.multibody_joints.get(*l).and_then(|(_, id)| mb.link(id)) else {
            continue;
        };
        let c = link.joint.coords();
        // Revolute joints move about their frame's x axis (angular coordinate 3), prismatic
        // ones along it (coordinate 0).
        joints.q[i] = if d.prismatic { c[0] } else { c[3] };
        joints.qd[i] = v.get(link.assembly_id()).copied().unwrap_or(0.0);
    }
}

/// `robot.limits.margin`: the smallest distance of any joint to a position limit (as a
/// fraction of half its range), its velocity limit or its torque limit.
pub(super) fn limit_margin(dofs: &[Dof], joints: &Joints) -> f64 {
    let mut m: f64 = 1.0;
    for (i, d) in dofs.iter().enumerate() {
        if d.upper.is_finite() && d.lower.is_finite() && d.upper > d.lower {
            let half = 0.5 * (d.upper - d.lower);
            let q = joints.q[i];
            m = m.min((q - d.lower) / half).min((d.upper - q) / half);
        }
        m = m.min(1.0 - joints.qd[i].abs() / d.velocity);
        m = m.min(1.0 - joints.tau[i].abs() / d.effort);
    }
    m.max(0.0)
}

/// `robot.clearance` of `shapes` (a body, the shape's pose in it, the shape), distal ones
/// last: they are measured first, since they work nearest the task and the bound they set
/// lets the proximal ones stop at a box test.
pub(super) fn shapes_clearance(physics: &PhysicsWorld, shapes: &[LinkShape], to_obstacles: &ToObstacles) -> f64 {
    shapes.iter().rev().fold(f64::INFINITY, |best, s| {
        let pose = *physics.bodies[s.body].position() * s.local;
        to_obstacles(s.shape.as_ref(), &pose, &s.aabb.transform_by(&pose), best)
    })
}

/// A collision shape `robot.clearance` measures: its link's body, its pose there, the shape
/// and the shape's own bounding box (computed once).
pub(super) struct LinkShape {
    pub(super) body: RigidBodyHandle,
    pub(super) local: Pose,
    pub(super) shape: SharedShape,
    pub(super) aabb: rapier3d_f64::parry::bounding_volume::Aabb,
}

impl LinkShape {
    pub(super) fn new(body: RigidBodyHandle, local: Pose, shape: SharedShape) -> LinkShape {
        let aabb = shape.compute_local_aabb();
        LinkShape {
            body,
            local,
            shape,
            aabb,
        }
    }
}

/// Gives every body the mass it was built with now: rapier folds a builder's
/// `additional_mass_properties` in at the first step, so until then `mass()` is 0 and the
/// first tick's motors would hold nothing against gravity.
pub(super) fn with_masses(physics: &mut PhysicsWorld) {
    let PhysicsWorld { bodies, colliders, .. } = physics;
    for (_, b) in bodies.iter_mut() {
        b.recompute_mass_properties_from_colliders(colliders);
    }
}

/// The multibody joint of a chain joint: its origin, motion about or along its axis
/// (rapier's move about or along x: `x_to` turns x onto the axis), its limits.
pub(super) fn chain_joint(j: &super::urdf::Joint) -> GenericJoint {
    let axis = V3::new(j.axis.x, j.axis.y, j.axis.z);
    let s = Pose::from_rotation(x_to(axis));
    let origin = to_pose(&j.origin);
    match j.kind {
        JointKind::Fixed => GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
            .local_frame1(origin)
            .local_frame2(Pose::IDENTITY),
        JointKind::Revolute | JointKind::Continuous => {
            let b = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(origin * s)
                .local_frame2(s);
            if j.kind == JointKind::Revolute {
                b.limits(JointAxis::AngX, [j.lower, j.upper])
            } else {
                b
            }
        }
        JointKind::Prismatic => GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
            .local_frame1(origin * s)
            .local_frame2(s)
            .limits(JointAxis::LinX, [j.lower, j.upper]),
    }
    .contacts_enabled(false)
    .build()
}

/// Each movable joint's axis and a point on it (world), and whether it slides: what the
/// Jacobian columns and the generalised forces are made of.
pub(super) fn joint_axes(chain: &Chain, dofs: &[Dof], frames: &[Pose]) -> Vec<(V3, V3, bool)> {
    dofs.iter()
        .map(|d| {
            let j = &chain.joints[d.joint];
            let f = frames[d.joint];
            (
                f.rotation * V3::new(j.axis.x, j.axis.y, j.axis.z),
                f.translation,
                d.prismatic,
            )
        })
        .collect()
}

/// The joint-space mass matrix M(q) of a tree of links and the torques that hold it against
/// gravity, by composite bodies: M_ij = Σ_k m_k J_v,kᵢ·J_v,kⱼ + J_ω,kᵢ·I_k J_ω,kⱼ, where
/// `movers` lists each link's body with the joints (indices into `axes`) that move it — all
/// of them for the links of a chain past the last joint, the base's only for a base carrying
/// two arms.
pub(super) fn composite_dynamics(
    physics: &PhysicsWorld,
    movers: &[(RigidBodyHandle, Vec<usize>)],
    axes: &[(V3, V3, bool)],
) -> (DMatrix<f64>, DVector<f64>) {
    let n = axes.len();
    let g = physics.gravity;
    let mut mass = DMatrix::zeros(n, n);
    let mut bias = DVector::zeros(n);
    let mut jv = vec![V3::ZERO; n];
    let mut jw = vec![V3::ZERO; n];
    for (h, moved) in movers {
        let b = &physics.bodies[*h];
        let (m, c) = (b.mass(), b.center_of_mass());
        let local = b.mass_properties().local_mprops;
        let rot = b.position().rotation * local.principal_inertia_local_frame;
        let pi = local.principal_inertia();
        let inertia = |w: V3| {
            let l = rot.inverse() * w;
            rot * V3::new(l.x * pi.x, l.y * pi.y, l.z * pi.z)
        };
        for &i in moved {
            let (a, p, prismatic) = axes[i];
            (jv[i], jw[i]) = if prismatic { (a, V3::ZERO) } else { (a.cross(c - p), a) };
        }
        for &i in moved {
            bias[i] -= jv[i].dot(g * m);
            let iw = inertia(jw[i]);
            for &j in moved {
                mass[(i, j)] += m * jv[i].dot(jv[j]) + jw[j].dot(iw);
            }
        }
    }
    (mass, bias)
}

/// Subtracts the generalised forces of a wrench (`force` at `at`, `torque`) on the link the
/// joints `moving` carry, so that the motors hold it.
pub(super) fn add_load(
    bias: &mut DVector<f64>,
    axes: &[(V3, V3, bool)],
    moving: impl IntoIterator<Item = usize>,
    force: V3,
    torque: V3,
    at: V3,
) {
    for i in moving {
        let (a, p, prismatic) = axes[i];
        bias[i] -= if prismatic {
            a.dot(force)
        } else {
            a.dot((at - p).cross(force) + torque)
        };
    }
}

/// The chain's movable joints in order, with their limits (a velocity or effort of 0 in the
/// URDF means none).
pub(super) fn movable_dofs(chain: &Chain) -> Vec<Dof> {
    chain
        .joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.kind != JointKind::Fixed)
        .map(|(i, j)| Dof {
            joint: i,
            lower: j.lower,
            upper: j.upper,
            velocity: if j.velocity > 0.0 { j.velocity } else { f64::INFINITY },
            effort: if j.effort > 0.0 { j.effort } else { f64::INFINITY },
            prismatic: j.kind == JointKind::Prismatic,
        })
        .collect()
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

/// Joint positions that put the end-effector link at `target` (base frame) with `home`'s
/// orientation, by damped least squares from `home`.
pub(super) fn solve_ik(chain: &Chain, dofs: &[Dof], home: &[f64], target: V3) -> Result<Vec<f64>, RobotError> {
    let f0 = frames(chain, home);
    let Some(start) = f0.last().copied() else {
        return Err(RobotError::NoJoints(chain.name.clone()));
    };
    let mut q = home.to_vec();
    let mut err = f64::INFINITY;
    for _ in 0..500 {
        let f = frames(chain, &q);
        let e = f[f.len() - 1];
        let dp = target - e.translation;
        let dr = rot_error(start.rotation, e.rotation);
        err = dp.length();
        if err < 1e-7 && dr.length() < 1e-6 {
            break;
        }
        let jac = jacobian(chain, &f, dofs);
        let x = DVector::from_vec(vec![dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]);
        let (dq, _) = dls(&jac, &x);
        // Steps of at most 0.2 rad keep the iteration on the linearisation.
        let step = dq.amax();
        let scale = if step > 0.2 { 0.2 / step } else { 1.0 };
        for (i, d) in dofs.iter().enumerate() {
            q[i] = (q[i] + scale * dq[i]).clamp(d.lower, d.upper);
        }
    }
    if err > 1e-4 {
        return Err(RobotError::Unreachable {
            robot: chain.name.clone(),
            ee_link: chain.ee_link.clone(),
            target: [target.x, target.y, target.z],
            miss: err,
        });
    }
    Ok(q)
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
