//! An arm's kinematics, free of any physics world: forward kinematics from the URDF chain,
//! the geometric Jacobian, damped least squares (Nakamura–Hanafusa) and the inverse
//! kinematics built on it, the joint limits' bounds on a tick's velocities and torques, and
//! the generalised forces of a wrench. `arm.rs` and `dual.rs` drive their multibodies with
//! these; the tests check them against hand-computed kinematics.

use super::RobotError;
use super::urdf::{Chain, JointKind};
use crate::math::{Pose, Quat, V3};
use nalgebra::{DMatrix, DVector, Isometry3};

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

/// Singularity damping λ₀ and the manipulability w₀ below which it acts.
pub const DAMPING: (f64, f64) = (0.05, 0.01);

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

pub(super) fn to_pose(i: &Isometry3<f64>) -> Pose {
    let t = i.translation.vector;
    let q = i.rotation.into_inner();
    Pose::from_parts(V3::new(t.x, t.y, t.z), Quat::from_xyzw(q.i, q.j, q.k, q.w).normalize())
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

impl Chain {
    /// The end-effector link's pose in the base frame at joint positions `q` (one per movable
    /// joint).
    pub fn forward(&self, q: &[f64]) -> Pose {
        frames(self, q).last().copied().unwrap_or(Pose::IDENTITY)
    }

    /// Joint positions that put the end-effector link at `target` (base frame) with the
    /// orientation it has at `home`, by damped least squares from `home`.
    pub fn inverse(&self, home: &[f64], target: V3) -> Result<Vec<f64>, RobotError> {
        solve_ik(self, &movable_dofs(self), home, target)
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
