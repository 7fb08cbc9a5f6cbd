//! An arm's rapier side: the multibody joint and rigid body of each URDF link, the collision
//! shapes `robot.clearance` measures, reading joint states back, and the joint-space mass
//! matrix by composite bodies from the bodies' mass properties.

use super::ToObstacles;
use super::kinematics::{Dof, Joints, to_pose, x_to};
use super::urdf::{Geometry, JointKind};
use crate::math::{Pose, Quat, V3};
use nalgebra::{DMatrix, DVector};
use rapier3d_f64::prelude::*;

/// Links on movable joints lighter than this are given this mass (kg) so the multibody's
/// mass matrix stays invertible (massless frames on fixed joints, like a flange, stay
/// massless).
pub const MIN_MASS: f64 = 1e-3;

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
