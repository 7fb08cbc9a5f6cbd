//! What Foxglove draws: `/tf` (the object, the gripper, the hand and an arm's links) and
//! `/scene` (obstacles, the arm's links in their frames, the object, targets, force arrows,
//! the partner's hand and forearm, S2's attractor, the role as text), at
//! [`super::SCENE_RATE`], as the Foxglove SDK's message types.

use super::proto::{IDENTITY, color_of, entity, pose_of, quat, stamp, v3};
use super::topics::topic;
use super::{RecordError, Recorder};
use dyad_dsl::model::{Shape, values};
use foxglove::messages::{
    ArrowPrimitive, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, SceneEntity, SceneUpdate,
    SpherePrimitive, TextPrimitive,
};
use std::io::{Seek, Write};

impl<W: Write + Seek> Recorder<W> {
    #[allow(clippy::too_many_arguments)] // one tick's frames
    pub(super) fn tf(
        &mut self,
        ns: u64,
        row: &[f64],
        pose: [f64; 3],
        q: [f64; 4],
        ee: [f64; 3],
        hand: [f64; 3],
    ) -> Result<(), RecordError> {
        let fixed = [
            ("world", "object", pose, q),
            ("world", "robot_ee", ee, [0.0, 0.0, 0.0, 1.0]),
            ("world", "human_hand", hand, [0.0, 0.0, 0.0, 1.0]),
        ];
        let arm = self.links.as_ref().map(|l| l.transforms(row)).unwrap_or_default();
        // A base that drives: world → `robot_base` at its axle's midpoint, turned by its heading.
        let base = self.base_col.map(|b| {
            let half = 0.5 * row[b + 2];
            (
                "world",
                BASE_FRAME,
                [row[b], row[b + 1], 0.0],
                [0.0, 0.0, half.sin(), half.cos()],
            )
        });
        let m = FrameTransforms {
            transforms: fixed
                .into_iter()
                .chain(base)
                .chain(arm)
                .map(|(parent, child, p, o)| FrameTransform {
                    timestamp: stamp(ns),
                    parent_frame_id: parent.into(),
                    child_frame_id: child.into(),
                    translation: v3(p),
                    rotation: Some(quat(o)),
                })
                .collect(),
        };
        self.put(const { topic("/tf") }, ns, &m)
    }

    #[allow(clippy::too_many_arguments)] // one scene: every body it draws
    pub(super) fn scene(
        &mut self,
        ns: u64,
        pose: [f64; 3],
        q: [f64; 4],
        hand: [f64; 3],
        hf: [f64; 3],
        ee: [f64; 3],
        wf: [f64; 3],
        role: &str,
        attractor: Option<[f64; 3]>,
    ) -> Result<(), RecordError> {
        let at = |e: &SceneEntity| SceneEntity {
            timestamp: stamp(ns),
            ..e.clone()
        };
        let mut entities: Vec<SceneEntity> = self.static_obstacles.iter().chain(&self.static_links).map(at).collect();
        entities.push(body_entity(
            ns,
            "object",
            &self.object,
            pose,
            q,
            [0.95, 0.55, 0.75, 0.9],
        ));
        entities.extend(self.static_targets.iter().map(at));
        for (id, at, f, color) in [
            ("force/human", hand, hf, [0.2, 0.4, 1.0, 1.0]),
            ("force/robot", ee, wf, [1.0, 0.3, 0.2, 1.0]),
        ] {
            let mut e = entity(ns, "world", id);
            let n = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            if n > 1e-9 {
                // Shortest-arc rotation from +x to f/|f| (anti-parallel: half turn about z).
                let d = [f[0] / n, f[1] / n, f[2] / n];
                let (w, x, y, z) = (1.0 + d[0], 0.0, -d[2], d[1]);
                let qn = (w * w + x * x + y * y + z * z).sqrt();
                let o = if qn < 1e-9 {
                    [0.0, 0.0, 1.0, 0.0]
                } else {
                    [x / qn, y / qn, z / qn, w / qn]
                };
                let length = 0.01 * n; // 1 cm per newton
                e.arrows.push(ArrowPrimitive {
                    pose: pose_of(at, o),
                    shaft_length: (length - 0.02).max(0.0),
                    shaft_diameter: 0.006,
                    head_length: 0.02,
                    head_diameter: 0.015,
                    color: color_of(color),
                });
            }
            entities.push(e);
        }
        // The partner: a hand at the grasp and a forearm reaching away from the object.
        {
            let mut e = entity(ns, "world", "human/arm");
            let away = [hand[0] - pose[0], hand[1] - pose[1], 0.0];
            let n = (away[0] * away[0] + away[1] * away[1]).sqrt();
            let d = if n > 1e-9 {
                [away[0] / n, away[1] / n, 0.0]
            } else {
                [1.0, 0.0, 0.0]
            };
            const FOREARM: f64 = 0.25;
            let mid = [hand[0] + d[0] * FOREARM / 2.0, hand[1] + d[1] * FOREARM / 2.0, hand[2]];
            // Foxglove's cylinder runs along z: turn z onto d (a quarter turn about z × d).
            let axis = [-d[1], d[0], 0.0];
            let h = std::f64::consts::FRAC_1_SQRT_2;
            let o = [axis[0] * h, axis[1] * h, 0.0, h];
            e.spheres.push(SpherePrimitive {
                pose: pose_of(hand, IDENTITY),
                size: v3([0.08; 3]),
                color: color_of(HUMAN_COLOR),
            });
            e.cylinders.push(CylinderPrimitive {
                pose: pose_of(mid, o),
                size: v3([0.07, 0.07, FOREARM]),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: color_of(HUMAN_COLOR),
            });
            entities.push(e);
        }
        // S2's attractor, where a `tp-gmm-attractor` runs.
        if let Some(a) = attractor {
            let mut e = entity(ns, "world", "robot/attractor");
            e.spheres.push(SpherePrimitive {
                pose: pose_of(a, IDENTITY),
                size: v3([0.025; 3]),
                color: color_of([0.1, 0.1, 0.1, 0.9]),
            });
            entities.push(e);
        }
        {
            let mut e = entity(ns, "world", "role");
            e.texts.push(TextPrimitive {
                pose: pose_of([pose[0], pose[1], pose[2] + 0.15], IDENTITY),
                billboard: true,
                font_size: 14.0,
                scale_invariant: true,
                color: color_of([1.0, 1.0, 1.0, 1.0]),
                text: role.into(),
            });
            entities.push(e);
        }
        let m = SceneUpdate {
            deletions: Vec::new(),
            entities,
        };
        self.put(const { topic("/scene") }, ns, &m)
    }
}

/// The frame of a base that drives (`robot.base.*`): its axle's midpoint on the floor, x
/// along its heading.
pub(super) const BASE_FRAME: &str = "robot_base";

/// A base that drives, drawn in [`BASE_FRAME`] (frame-locked, so it follows `/tf`): the
/// telepresence robot's body (a cylinder, `robots::diffdrive::BODY`) and an arrow along its
/// heading to the handle's reach (`robots::diffdrive::HANDLE`), above the body.
pub(super) fn base_entity() -> SceneEntity {
    use crate::robots::diffdrive::{BODY, HANDLE};
    let (radius, bottom, top) = BODY;
    let mut e = entity(0, BASE_FRAME, "robot/base");
    e.frame_locked = true;
    e.cylinders.push(CylinderPrimitive {
        pose: pose_of([0.0, 0.0, 0.5 * (bottom + top)], IDENTITY),
        size: v3([2.0 * radius, 2.0 * radius, top - bottom]),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: color_of(super::links::LINK_COLOR),
    });
    e.arrows.push(ArrowPrimitive {
        pose: pose_of([0.0, 0.0, top + 0.02], IDENTITY),
        shaft_length: HANDLE,
        shaft_diameter: 0.02,
        head_length: 0.06,
        head_diameter: 0.05,
        color: color_of([0.1, 0.1, 0.1, 0.9]),
    });
    e
}

/// The colour of the partner's avatar in `/scene`.
pub(super) const HUMAN_COLOR: [f64; 4] = [0.95, 0.8, 0.65, 0.9];

/// The colour of obstacles in `/scene`.
pub(super) const OBSTACLE_COLOR: [f64; 4] = [0.6, 0.6, 0.6, 0.8];

/// A body of the scene (obstacle or object): a cube, sphere or cylinder entity.
pub(super) fn body_entity(ns: u64, id: &str, shape: &Shape, p: [f64; 3], o: [f64; 4], color: [f64; 4]) -> SceneEntity {
    let mut e = entity(ns, "world", id);
    let (pose, color) = (pose_of(p, o), color_of(color));
    match shape {
        Shape::Box(v) => e.cubes.push(CubePrimitive {
            pose,
            size: v3(values(v)),
            color,
        }),
        Shape::Sphere(r) => e.spheres.push(SpherePrimitive {
            pose,
            size: v3([2.0 * r.value(); 3]),
            color,
        }),
        Shape::Cylinder { radius, height } | Shape::Capsule { radius, height } => e.cylinders.push(CylinderPrimitive {
            pose,
            size: v3([2.0 * radius.value(), 2.0 * radius.value(), height.value()]),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color,
        }),
    }
    e
}

/// A target: a small green sphere.
pub(super) fn target_entity(ns: u64, name: &str, p: [f64; 3]) -> SceneEntity {
    let mut e = entity(ns, "world", &format!("target/{name}"));
    e.spheres.push(SpherePrimitive {
        pose: pose_of(p, IDENTITY),
        size: v3([0.03; 3]),
        color: color_of([0.2, 0.8, 0.3, 0.8]),
    });
    e
}
