//! S2's controllers (docs/algorithms.md §3): [`attractor`] (`tp-gmm-attractor`, the
//! reproduction of a learned TP-GMM) and [`demonstrator`] (the simulated teacher of S2 §V-A).
//! Both move the operational plant — the end effector a unit mass whose acceleration is the
//! command, S2 eq. 1 under its perfect-decoupling assumption — and both publish
//! `robot.load_force`, the press on the load along the grasp's inward direction.

pub mod attractor;
pub mod demonstrator;

use super::{ControllerError, Observation};
use crate::math::{V3, v3};
use dyad_dsl::Instance;
use dyad_dsl::model::values;
use dyad_dsl::values::{Name, Num};

/// A task frame: the object pose a TP-GMM frame stands on.
#[derive(Clone, Copy, Debug)]
pub struct TaskFrame {
    /// Origin (m).
    pub origin: V3,
    /// Yaw about z (rad).
    pub yaw: f64,
}

/// The frame on a target with a yaw; no target is the object's starting position.
pub fn frame(
    inst: &Instance,
    what: &'static str,
    name: Option<&Name>,
    yaw: &Num,
) -> Result<TaskFrame, ControllerError> {
    let Some(name) = name else {
        return Ok(TaskFrame {
            origin: v3(values(&inst.object.at)),
            yaw: yaw.value(),
        });
    };
    let t = inst
        .environment
        .target(name.value())
        .ok_or_else(|| ControllerError::UndefinedTarget {
            what,
            name: name.value().to_string(),
        })?;
    Ok(TaskFrame {
        origin: v3(values(&t.at)),
        yaw: yaw.value(),
    })
}

/// The robot's grasp seen from the load: the unit vector from the grasp point toward the
/// object's reference point, in the object frame (zero for a grasp at the reference point).
pub fn inward(inst: &Instance) -> V3 {
    let g = v3(values(&inst.robot.grasp.point));
    let n = g.length();
    if n > 0.0 { -g / n } else { V3::ZERO }
}

/// The press on the load: the wrist force along the inward direction as the object is held.
pub fn load_force(obs: &Observation, inward: V3) -> f64 {
    V3::new(obs.wrist[0], obs.wrist[1], obs.wrist[2]).dot(obs.object_rot * inward)
}
