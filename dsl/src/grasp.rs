//! Where a partner holds the object: a point in the object frame, or a name from
//! `object.grasps` — the type, as the file writes it, and how it reads and writes back.

use crate::diag::{Diagnostic, ErrorKind};
use crate::params::kinds::{RawVec3, vector};
use crate::params::{Cx, Env, Field, Param, Slot, missing};
use crate::units::Dim;
use crate::values::{Num, Vec3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Where a partner holds the object.
#[derive(Clone, Debug, PartialEq)]
pub struct Grasp {
    /// The grasp's name if it came from `object.grasps`.
    pub name: Option<String>,
    /// Point in the object frame (m).
    pub point: Vec3,
}

/// Where a partner holds the object: a point in the object frame or a grasp name.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum RawGrasp {
    /// A point (m, object frame).
    Point(RawVec3),
    /// A name from `object.grasps`.
    Named(String),
}

/// Where a partner holds the object: a point in the object frame or a name from
/// `object.grasps`; required.
impl Param for Grasp {
    type Raw = RawGrasp;

    fn read(cx: &mut Cx, path: &str, raw: Option<&RawGrasp>, spec: &Field, env: &Env) -> Grasp {
        match raw {
            Some(g) => read_grasp(cx, path, g, env.grasps, spec.label),
            None => {
                missing(
                    cx,
                    path,
                    spec,
                    "a point [x, y, z] in the object frame or a name from object.grasps",
                );
                Grasp {
                    name: None,
                    point: [0.0; 3].map(|v| Num::fixed(v, Dim::LENGTH, cx.span(path))),
                }
            }
        }
    }

    fn write(&self, _spec: &Field) -> Option<RawGrasp> {
        Some(match &self.name {
            Some(n) => RawGrasp::Named(n.clone()),
            None => RawGrasp::Point(vector(&self.point)),
        })
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        // A named grasp is the object's: its point is visited there.
        if self.name.is_none() {
            self.point.visit(path, f);
        }
    }

    fn kind(_spec: &Field) -> String {
        "[x, y, z] (m, object frame) or a grasp name".into()
    }
}

fn read_grasp(cx: &mut Cx, path: &str, g: &RawGrasp, grasps: &[(String, Vec3)], what: &str) -> Grasp {
    match g {
        RawGrasp::Point(p) => Grasp {
            name: None,
            point: cx.vec3(path, Some(p), &crate::params::POSITION, what, [0.0; 3]),
        },
        RawGrasp::Named(n) => match grasps.iter().find(|(k, _)| k == n) {
            Some((_, p)) => Grasp {
                name: Some(n.clone()),
                point: p.clone(),
            },
            None => {
                let names: Vec<&str> = grasps.iter().map(|(k, _)| k.as_str()).collect();
                let d = Diagnostic::new(
                    ErrorKind::UndefinedName,
                    cx.span(path),
                    format!("grasp `{n}` is not defined"),
                )
                .expected("a point [x, y, z] in the object frame or a name from object.grasps")
                .suggest(n, names);
                cx.push(d);
                Grasp {
                    name: Some(n.clone()),
                    point: [0.0; 3].map(|v| Num::fixed(v, Dim::LENGTH, cx.span(path))),
                }
            }
        },
    }
}
