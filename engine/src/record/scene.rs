//! What Foxglove draws: `/tf` (the object, the gripper, the hand and an arm's links) and
//! `/scene` (obstacles, the arm's links in their frames, the object, targets, force arrows,
//! the partner's hand and forearm, S2's attractor, the role as text), at
//! [`super::SCENE_RATE`].

use super::json::{self, Json};
use super::topics::topic;
use super::{RecordError, Recorder};
use dyad_dsl::model::{Shape, values};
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
        let links = self.links.take();
        let mut j = Json::new(&mut self.buf);
        j.open().open_array("transforms");
        let fixed = [
            ("world", "object", pose, q),
            ("world", "robot_ee", ee, [0.0, 0.0, 0.0, 1.0]),
            ("world", "human_hand", hand, [0.0, 0.0, 0.0, 1.0]),
        ];
        let arm = links.as_ref().map(|l| l.transforms(row)).unwrap_or_default();
        for (parent, child, p, o) in fixed.into_iter().chain(arm) {
            j.open()
                .time("timestamp", ns)
                .str("parent_frame_id", parent)
                .str("child_frame_id", child)
                .vec3("translation", p)
                .quat("rotation", o)
                .close();
        }
        j.close_array().close();
        self.links = links;
        self.emit(const { topic("/tf") }, ns)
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
        let mut j = Json::new(&mut self.buf);
        j.open().empty_array("deletions").open_array("entities");
        for rest in self.static_obstacles.iter().chain(&self.static_links) {
            j.stamped(ns, rest);
        }
        body_entity(&mut j, ns, "object", &self.object, pose, q, [0.95, 0.55, 0.75, 0.9]);
        for rest in &self.static_targets {
            j.stamped(ns, rest);
        }
        for (id, at, f, color) in [
            ("force/human", hand, hf, [0.2, 0.4, 1.0, 1.0]),
            ("force/robot", ee, wf, [1.0, 0.3, 0.2, 1.0]),
        ] {
            entity_open(&mut j, ns, id);
            let n = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            j.open_array("arrows");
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
                j.open();
                j.open_key("pose").vec3("position", at).quat("orientation", o).close();
                j.num("shaft_length", (length - 0.02).max(0.0))
                    .num("shaft_diameter", 0.006)
                    .num("head_length", 0.02)
                    .num("head_diameter", 0.015);
                j.color("color", color).close();
            }
            j.close_array()
                .empty_array("cubes")
                .empty_array("spheres")
                .empty_array("cylinders");
            entity_close(&mut j);
        }
        // The partner: a hand at the grasp and a forearm reaching away from the object.
        {
            entity_open(&mut j, ns, "human/arm");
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
            j.empty_array("arrows")
                .empty_array("cubes")
                .open_array("spheres")
                .open();
            j.open_key("pose")
                .vec3("position", hand)
                .quat("orientation", [0.0, 0.0, 0.0, 1.0])
                .close();
            j.vec3("size", [0.08; 3])
                .color("color", HUMAN_COLOR)
                .close()
                .close_array();
            j.open_array("cylinders").open();
            j.open_key("pose").vec3("position", mid).quat("orientation", o).close();
            j.vec3("size", [0.07, 0.07, FOREARM])
                .num("bottom_scale", 1.0)
                .num("top_scale", 1.0)
                .color("color", HUMAN_COLOR)
                .close()
                .close_array();
            entity_close(&mut j);
        }
        // S2's attractor, where a `tp-gmm-attractor` runs.
        if let Some(a) = attractor {
            entity_open(&mut j, ns, "robot/attractor");
            j.empty_array("arrows")
                .empty_array("cubes")
                .open_array("spheres")
                .open();
            j.open_key("pose")
                .vec3("position", a)
                .quat("orientation", [0.0, 0.0, 0.0, 1.0])
                .close();
            j.vec3("size", [0.025; 3])
                .color("color", [0.1, 0.1, 0.1, 0.9])
                .close()
                .close_array();
            j.empty_array("cylinders");
            entity_close(&mut j);
        }
        {
            entity_open(&mut j, ns, "role");
            j.empty_array("arrows")
                .empty_array("cubes")
                .empty_array("spheres")
                .empty_array("cylinders");
            entity_texts(&mut j, [pose[0], pose[1], pose[2] + 0.15], role);
            j.close();
        }
        j.close_array().close();
        self.emit(const { topic("/scene") }, ns)
    }
}

/// The colour of the partner's avatar in `/scene`.
pub(super) const HUMAN_COLOR: [f64; 4] = [0.95, 0.8, 0.65, 0.9];

/// The colour of obstacles in `/scene`.
pub(super) const OBSTACLE_COLOR: [f64; 4] = [0.6, 0.6, 0.6, 0.8];

/// A static entity's JSON after its stamp: what `write` gives at t = 0 less the leading
/// `{"timestamp":{"sec":0,"nsec":0}` (nothing else in an entity depends on the time).
pub(super) fn static_entity(write: impl FnOnce(&mut Json)) -> Vec<u8> {
    const AT_ZERO: &[u8] = b"{\"timestamp\":{\"sec\":0,\"nsec\":0}";
    let mut buf = json::Buffer::default();
    write(&mut Json::new(&mut buf));
    debug_assert!(buf.text.starts_with(AT_ZERO));
    buf.text[AT_ZERO.len()..].to_vec()
}

/// A body of the scene (obstacle or object): a cube, sphere or cylinder entity.
pub(super) fn body_entity(j: &mut Json, ns: u64, id: &str, shape: &Shape, p: [f64; 3], o: [f64; 4], color: [f64; 4]) {
    entity_open(j, ns, id);
    let (kind, size) = match shape {
        Shape::Box(v) => ("cubes", values(v)),
        Shape::Sphere(r) => ("spheres", [2.0 * r.value(); 3]),
        Shape::Cylinder { radius, height } | Shape::Capsule { radius, height } => (
            "cylinders",
            [2.0 * radius.value(), 2.0 * radius.value(), height.value()],
        ),
    };
    for k in ["arrows", "cubes", "spheres", "cylinders"] {
        if k == kind {
            j.open_array(k).open();
            j.open_key("pose").vec3("position", p).quat("orientation", o).close();
            if k == "cylinders" {
                j.vec3("size", size).num("bottom_scale", 1.0).num("top_scale", 1.0);
            } else {
                j.vec3("size", size);
            }
            j.color("color", color).close().close_array();
        } else {
            j.empty_array(k);
        }
    }
    entity_close(j);
}

/// A target: a small green sphere.
pub(super) fn target_entity(j: &mut Json, ns: u64, name: &str, p: [f64; 3]) {
    entity_open(j, ns, &format!("target/{name}"));
    j.empty_array("arrows")
        .empty_array("cubes")
        .open_array("spheres")
        .open();
    j.open_key("pose")
        .vec3("position", p)
        .quat("orientation", [0.0, 0.0, 0.0, 1.0])
        .close();
    j.vec3("size", [0.03, 0.03, 0.03])
        .color("color", [0.2, 0.8, 0.3, 0.8])
        .close()
        .close_array();
    j.empty_array("cylinders");
    entity_close(j);
}

fn entity_open(j: &mut Json, ns: u64, id: &str) {
    j.open().time("timestamp", ns).str("frame_id", "world").str("id", id);
    j.open_key("lifetime").int("sec", 0).int("nsec", 0).close();
    j.bool("frame_locked", false).empty_array("metadata");
}

fn entity_close(j: &mut Json) {
    j.empty_array("lines")
        .empty_array("triangles")
        .empty_array("texts")
        .empty_array("models")
        .close();
}

fn entity_texts(j: &mut Json, at: [f64; 3], text: &str) {
    j.empty_array("lines")
        .empty_array("triangles")
        .open_array("texts")
        .open();
    j.open_key("pose")
        .vec3("position", at)
        .quat("orientation", [0.0, 0.0, 0.0, 1.0])
        .close();
    j.bool("billboard", true)
        .num("font_size", 14.0)
        .bool("scale_invariant", true)
        .color("color", [1.0, 1.0, 1.0, 1.0])
        .str("text", text);
    j.close().close_array().empty_array("models");
}
