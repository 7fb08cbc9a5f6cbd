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
