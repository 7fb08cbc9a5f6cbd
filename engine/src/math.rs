//! Vector and rotation helpers on glam's f64 types (what rapier 0.36 uses).

pub use rapier3d_f64::math::{Pose, Rotation as Quat, Vector as V3};

/// Rotation from roll, pitch, yaw (R = Rz(yaw)·Ry(pitch)·Rx(roll)).
pub fn quat_from_rpy(rpy: [f64; 3]) -> Quat {
    Quat::from_euler(rapier3d_f64::glamx::EulerRot::ZYX, rpy[2], rpy[1], rpy[0])
}

/// Roll, pitch, yaw of a rotation (inverse of [`quat_from_rpy`]).
pub fn rpy_from_quat(q: Quat) -> [f64; 3] {
    let (yaw, pitch, roll) = q.to_euler(rapier3d_f64::glamx::EulerRot::ZYX);
    [roll, pitch, yaw]
}

/// A vector from an array.
pub fn v3(a: [f64; 3]) -> V3 {
    V3::new(a[0], a[1], a[2])
}

/// Whether every component is finite.
pub fn finite(v: V3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// The world axes about which roll, pitch and yaw turn at orientation `rpy` (R = Rz·Ry·Rx):
/// ω = a_roll·roll' + a_pitch·pitch' + a_yaw·yaw', so a world torque τ does the work
/// a_i·τ per radian of angle i (the generalised force of the angle).
pub fn rpy_axes(rpy: [f64; 3]) -> [V3; 3] {
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [V3::new(cy * cp, sy * cp, -sp), V3::new(-sy, cy, 0.0), V3::Z]
}

/// Solves [a0 a1 a2]ᵀ τ = g for τ (the world torque whose generalised forces on the three
/// angles are g); `None` at gimbal lock (pitch ±90°).
pub fn torque_for(axes: [V3; 3], g: [f64; 3]) -> Option<V3> {
    // Rows of Aᵀ are the axes: τ = (Aᵀ)⁻¹ g by Cramer's rule on the axes' cross products.
    let [a0, a1, a2] = axes;
    let det = a0.dot(a1.cross(a2));
    if det.abs() < 1e-9 {
        return None;
    }
    Some((a1.cross(a2) * g[0] + a2.cross(a0) * g[1] + a0.cross(a1) * g[2]) / det)
}

/// The angle rates whose angular velocity is ω, θ' = A⁻¹ω (A's columns the axes; the rows
/// of A⁻¹ are the axes' cross products over det A); `None` at gimbal lock.
pub fn rates_for(axes: [V3; 3], omega: V3) -> Option<[f64; 3]> {
    let [a0, a1, a2] = axes;
    let det = a0.dot(a1.cross(a2));
    if det.abs() < 1e-9 {
        return None;
    }
    Some([
        a1.cross(a2).dot(omega) / det,
        a2.cross(a0).dot(omega) / det,
        a0.cross(a1).dot(omega) / det,
    ])
}
