//! An articulated robot in Foxglove: a transform per link on `/tf` — world → the chain's
//! root at the robot's base, then each joint's parent link → child link (its origin times
//! its motion at the recorded joint position) — and each link's collision primitives as
//! `/scene` entities in that link's frame (`frame_locked`), so the arm moves in the 3-D panel
//! with no URDF and no files beside the trace. Frame ids are the URDF's link names.
//!
//! Covered: the built-in single-chain arms, a user's URDF with its collision meshes (STL and
//! OBJ files embedded as model primitives, once, on `/robot/meshes`), and `mobile-2x7`'s tree
//! (its base's planar joints, the chassis and both arms). The telepresence base has no
//! links; it is drawn from `robot.base.*` (`super::scene::base_entity`).

use super::proto::{color_of, entity, pose_of, v3};
use crate::robots::urdf::{Chain, Geometry, JointKind};
use foxglove::messages::{CubePrimitive, CylinderPrimitive, ModelPrimitive, SceneEntity, SceneUpdate, SpherePrimitive};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// One joint as `/tf` shows it.
pub(super) struct LinkJoint {
    parent: String,
    child: String,
    origin: Isometry3<f64>,
    axis: nalgebra::Unit<nalgebra::Vector3<f64>>,
    kind: JointKind,
    /// Its column in the row (a movable joint's `robot.joints.q.jK`).
    q: Option<usize>,
}

/// A link's collision primitives, each with its pose in the link's frame.
type Shapes = Vec<(Geometry, Isometry3<f64>)>;

/// The robot's links for `/tf` and `/scene`.
pub(super) struct Links {
    root: String,
    base: [f64; 3],
    joints: Vec<LinkJoint>,
    /// Per link with primitives: (link, its shapes as (geometry, pose in the link)).
    shapes: Vec<(String, Shapes)>,
    /// The collision meshes, with the bytes of their files.
    meshes: Vec<MeshModel>,
}

/// A collision mesh as a model primitive: its link, pose in the link, scale, media type and
/// the file's bytes (as the trace attaches them).
struct MeshModel {
    link: String,
    origin: Isometry3<f64>,
    scale: [f64; 3],
    media_type: &'static str,
    bytes: std::sync::Arc<[u8]>,
}

/// The media type Foxglove reads a mesh file as, by its extension (the formats the language
/// reads: STL and OBJ).
fn media_type(uri: &str) -> Option<&'static str> {
    let ext = uri.rsplit('.').next()?.to_ascii_lowercase();
    match ext.as_str() {
        "stl" => Some("model/stl"),
        "obj" => Some("model/obj"),
        _ => None,
    }
}

/// The colour of the robot's links in `/scene`.
pub(super) const LINK_COLOR: [f64; 4] = [0.85, 0.6, 0.2, 0.9];

impl Links {
    /// The links of an instance's articulated robot, or `None` (no chain, or no joint
    /// columns to move it by).
    pub(super) fn new(inst: &dyad_dsl::Instance, layout: &dyad_trace::Layout) -> Option<Links> {
        // A tree is walked as its chains from the root to each end effector (`mobile-2x7`:
        // the base and chassis, then each arm), each joint once; a joint moves by its own
        // column, found by name in the robot's joint order.
        let chains: Vec<Chain> = match &inst.robot.model {
            dyad_dsl::model::RobotModel::Arm(name) if *name == crate::robots::dual::MODEL => {
                let (_, text) = crate::robots::urdf::BUILTIN.iter().find(|(n, _)| n == name)?;
                crate::robots::dual::HANDS
                    .iter()
                    .map(|h| Chain::from_urdf(text, Some(h)).ok())
                    .collect::<Option<_>>()?
            }
            model => vec![Chain::for_model(model)?.ok()?],
        };
        let names = crate::robots::joint_names(&inst.robot.model);
        let root = chains.first()?.root.clone();
        let mut joints: Vec<LinkJoint> = Vec::new();
        let mut shapes: Vec<(String, Shapes)> = Vec::new();
        let files = match &inst.robot.model {
            dyad_dsl::model::RobotModel::Urdf(u) => u.meshes.as_slice(),
            _ => &[],
        };
        let mut meshes: Vec<MeshModel> = Vec::new();
        for chain in &chains {
            if chain.root != root {
                return None;
            }
            let links = std::iter::once(&chain.root).chain(chain.joints.iter().map(|j| &j.child));
            for (link, c) in links.zip(&chain.collisions) {
                if !c.is_empty() && !shapes.iter().any(|(n, _)| n == link) {
                    shapes.push((link.clone(), c.iter().map(|c| (c.geometry.clone(), c.origin)).collect()));
                    for c in c {
                        if let Geometry::Mesh { uri, scale, .. } = &c.geometry
                            && let (Some(media_type), Some(file)) =
                                (media_type(uri), files.iter().find(|m| m.uri == *uri))
                        {
                            meshes.push(MeshModel {
                                link: link.clone(),
                                origin: c.origin,
                                scale: *scale,
                                media_type,
                                bytes: file.bytes.clone(),
                            });
                        }
                    }
                }
            }
            let mut parent = chain.root.clone();
            for j in &chain.joints {
                if !joints.iter().any(|seen| seen.child == j.child) {
                    let q = if j.kind == JointKind::Fixed {
                        None
                    } else {
                        let k = names.iter().position(|n| *n == j.name)? + 1;
                        Some(layout.get(&format!("robot.joints.q.j{k}"))?)
                    };
                    joints.push(LinkJoint {
                        parent: parent.clone(),
                        child: j.child.clone(),
                        origin: j.origin,
                        axis: j.axis,
                        kind: j.kind,
                        q,
                    });
                }
                parent = j.child.clone();
            }
        }
        Some(Links {
            root,
            base: dyad_dsl::model::values(&inst.robot.base),
            joints,
            shapes,
            meshes,
        })
    }

    /// The `/robot/meshes` message (a `foxglove.SceneUpdate` at t = 0): each link's
    /// collision meshes as model primitives in its frame, the file's bytes embedded; `None`
    /// when the robot has none.
    pub(super) fn meshes(&self) -> Option<SceneUpdate> {
        if self.meshes.is_empty() {
            return None;
        }
        let mut links: Vec<&str> = self.meshes.iter().map(|m| m.link.as_str()).collect();
        links.dedup();
        let entities = links
            .into_iter()
            .map(|link| {
                let mut e = entity(0, link, &format!("robot/mesh/{link}"));
                e.frame_locked = true;
                e.models = self
                    .meshes
                    .iter()
                    .filter(|m| m.link == link)
                    .map(|m| ModelPrimitive {
                        pose: pose(&m.origin, [0.0; 3]),
                        scale: v3(m.scale),
                        color: color_of(LINK_COLOR),
                        override_color: true,
                        url: String::new(),
                        media_type: m.media_type.into(),
                        data: foxglove::bytes::Bytes::copy_from_slice(&m.bytes),
                    })
                    .collect();
                e
            })
            .collect();
        Some(SceneUpdate {
            deletions: Vec::new(),
            entities,
        })
    }

    /// The transforms of this row, parent first: (parent frame, child frame, translation,
    /// rotation as x, y, z, w).
    pub(super) fn transforms(&self, row: &[f64]) -> Vec<(&str, &str, [f64; 3], [f64; 4])> {
        let mut out = Vec::with_capacity(self.joints.len() + 1);
        out.push(("world", self.root.as_str(), self.base, [0.0, 0.0, 0.0, 1.0]));
        for j in &self.joints {
            let mut t = j.origin;
            match (j.kind, j.q) {
                (JointKind::Revolute | JointKind::Continuous, Some(c)) => {
                    t *= UnitQuaternion::from_axis_angle(&j.axis, row[c]);
                }
                (JointKind::Prismatic, Some(c)) => t *= Translation3::from(j.axis.into_inner() * row[c]),
                _ => {}
            }
            let (p, r) = (t.translation.vector, t.rotation.into_inner());
            out.push((
                j.parent.as_str(),
                j.child.as_str(),
                [p.x, p.y, p.z],
                [r.i, r.j, r.k, r.w],
            ));
        }
        out
    }

    /// Each link with primitives as one `/scene` entity in its own frame (stamped at 0; the
    /// scene restamps it), as the scene's other static entities are kept.
    pub(super) fn entities(&self) -> Vec<SceneEntity> {
        self.shapes
            .iter()
            .map(|(link, shapes)| link_entity(link, shapes))
            .collect()
    }
}

fn pose(iso: &Isometry3<f64>, shift: [f64; 3]) -> Option<foxglove::messages::Pose> {
    let p = iso * nalgebra::Point3::new(shift[0], shift[1], shift[2]);
    let r = iso.rotation.into_inner();
    pose_of([p.x, p.y, p.z], [r.i, r.j, r.k, r.w])
}

/// A link's primitives: boxes as cubes, spheres, cylinders (URDF's along z, as Foxglove's),
/// capsules as a cylinder and two spheres.
fn link_entity(link: &str, shapes: &[(Geometry, Isometry3<f64>)]) -> SceneEntity {
    let mut e = entity(0, link, &format!("robot/{link}"));
    e.frame_locked = true;
    for (g, o) in shapes {
        if let Geometry::Box(s) = g {
            e.cubes.push(CubePrimitive {
                pose: pose(o, [0.0; 3]),
                size: v3(*s),
                color: color_of(LINK_COLOR),
            });
        }
    }
    for (g, o) in shapes {
        let (r, ends) = match g {
            Geometry::Sphere(r) => (*r, vec![0.0]),
            Geometry::Capsule(r, l) => (*r, vec![-0.5 * l, 0.5 * l]),
            _ => continue,
        };
        for z in ends {
            e.spheres.push(SpherePrimitive {
                pose: pose(o, [0.0, 0.0, z]),
                size: v3([2.0 * r; 3]),
                color: color_of(LINK_COLOR),
            });
        }
    }
    for (g, o) in shapes {
        if let Geometry::Cylinder(r, l) | Geometry::Capsule(r, l) = g {
            e.cylinders.push(CylinderPrimitive {
                pose: pose(o, [0.0; 3]),
                size: v3([2.0 * r, 2.0 * r, *l]),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: color_of(LINK_COLOR),
            });
        }
    }
    e
}
