//! A user's URDF (`model: { urdf: PATH, ee_link: NAME }`) as far as the scenario language
//! needs it: the file's text and hash (the instance carries both, so a run and its replay do
//! not depend on the file staying as it was), that `ee_link` is a link, and how many movable
//! joints lie between the root and it — the per-joint signals a formula may name. Building
//! the chain (inertias, axes, limits) is the engine's, which refuses what it cannot simulate.
//!
//! Its collision meshes are read here too (`crate::mesh`: `package://` resolution, STL and
//! OBJ), and carried the same way: bytes, hash and vertices.

use crate::diag::{Diagnostic, ErrorKind};
use crate::files::{Files, sha256_hex};
use crate::mesh::UrdfMesh;
use crate::model::{JointMotion, UrdfModel};
use crate::params::Cx;
use crate::raw::RawUrdf;
use std::path::Path;
use std::sync::Arc;

/// Largest URDF read (a primitive-geometry arm is ~10 kB).
pub const MAX_URDF_BYTES: u64 = 4 << 20;

/// Reads and checks the URDF a scenario names; `None` after reporting a problem.
pub(crate) fn load(cx: &mut Cx, at: &str, raw: &RawUrdf, files: &Files) -> Option<Arc<UrdfModel>> {
    let file_span = cx.span(&format!("{at}.urdf"));
    let link_span = cx.span(&format!("{at}.ee_link"));
    let written = Path::new(&raw.urdf);
    let path = match files.dir {
        Some(dir) if written.is_relative() => {
            // `..` resolved when the file exists, so a saved instance names it plainly.
            let joined = dir.join(written);
            std::fs::canonicalize(&joined).unwrap_or_else(|_| std::path::absolute(&joined).unwrap_or(joined))
        }
        _ => written.to_path_buf(),
    };
    let shown = path.display().to_string();
    let text: String =
        if let Some(t) = files.urdf {
            t.to_string()
        } else {
            if written.is_relative() && files.dir.is_none() {
                cx.push(
                    Diagnostic::new(
                        ErrorKind::Io,
                        file_span,
                        format!(
                            "the URDF path `{}` is relative, and this scenario text has no folder",
                            raw.urdf
                        ),
                    )
                    .help("give an absolute path, or load the scenario from its file"),
                );
                return None;
            }
            match read(&path) {
                Ok(t) => t,
                Err(m) => {
                    cx.push(Diagnostic::new(ErrorKind::Io, file_span, m).help(
                        "the path is relative to the scenario file's folder; check it with `dyad robot show PATH`",
                    ));
                    return None;
                }
            }
        };
    let sha256 = sha256_hex(text.as_bytes());
    if let Some(want) = &raw.sha256
        && !want.eq_ignore_ascii_case(&sha256)
    {
        cx.push(
            Diagnostic::new(
                ErrorKind::BadUrdf,
                cx.span(&format!("{at}.sha256")),
                format!("{shown} has SHA-256 {sha256}, not the {want} this scenario was written with"),
            )
            .help(
                "the URDF changed since the instance was saved: restore it, or delete `sha256:` to accept the new file",
            ),
        );
        return None;
    }
    let robot = match crate::urdf_file::parse(&text) {
        Ok(r) => r,
        Err(e) => {
            cx.push(
                Diagnostic::new(ErrorKind::BadUrdf, file_span, format!("{shown}: {e}"))
                    .help("check it with `dyad robot show PATH`"),
            );
            return None;
        }
    };
    if !robot.links.iter().any(|l| l.name == raw.ee_link) {
        let names: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
        cx.push(
            Diagnostic::new(
                ErrorKind::UnknownVariant,
                link_span,
                format!("{shown} has no link named `{}`", raw.ee_link),
            )
            .expected(format!("one of {}", names.join(", ")))
            .suggest(&raw.ee_link, names.iter().copied()),
        );
        return None;
    }
    // Up from the end effector: each link has at most one parent joint in a tree.
    let mut motions = Vec::new();
    let mut at_link = raw.ee_link.as_str();
    let mut steps = 0;
    while let Some(j) = robot.joints.iter().find(|j| j.child.link == at_link) {
        steps += 1;
        if steps > robot.joints.len() {
            cx.push(Diagnostic::new(
                ErrorKind::BadUrdf,
                file_span,
                format!("the joints of {shown} form a loop above `{}`", raw.ee_link),
            ));
            return None;
        }
        match j.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => motions.push(JointMotion::Revolute),
            urdf_rs::JointType::Prismatic => motions.push(JointMotion::Prismatic),
            _ => {}
        }
        at_link = j.parent.link.as_str();
    }
    let meshes = load_meshes(cx, at, raw, &robot, &path, files)?;
    Some(Arc::new(UrdfModel {
        meshes,
        path: path.to_string_lossy().into_owned(),
        ee_link: raw.ee_link.clone(),
        text: Arc::from(text),
        sha256,
        motions: {
            motions.reverse();
            motions
        },
    }))
}

/// The URDF's collision meshes: from the trace when it carries them, otherwise from disk,
/// each checked against `mesh_sha256` when the scenario gives it.
fn load_meshes(
    cx: &mut Cx,
    at: &str,
    raw: &RawUrdf,
    robot: &urdf_rs::Robot,
    urdf: &Path,
    files: &Files,
) -> Option<Vec<UrdfMesh>> {
    let file_span = cx.span(&format!("{at}.urdf"));
    let mut out = Vec::new();
    for (link, uri) in crate::mesh::collision_uris(robot) {
        let what = format!("link `{link}`'s collision mesh `{uri}`");
        let got = if files.urdf.is_some() {
            match files.meshes.and_then(|m| m.get(&uri)) {
                Some(bytes) => crate::mesh::from_bytes(&uri, String::new(), bytes.clone())
                    .map_err(|e| (ErrorKind::BadUrdf, e, "the trace is damaged: record the run again")),
                None => Err((
                    ErrorKind::Io,
                    "the trace carries no copy of it".into(),
                    "record the run again with this build, which attaches every mesh",
                )),
            }
        } else {
            match crate::mesh::resolve(&uri, urdf) {
                Err(e) => Err((
                    ErrorKind::Io,
                    e,
                    "a package:// path is found from the URDF's folder upwards, or on ROS_PACKAGE_PATH",
                )),
                Ok(p) if !p.exists() => Err((
                    ErrorKind::Io,
                    format!("{} does not exist", p.display()),
                    "fix the filename in the URDF, or put the mesh there",
                )),
                Ok(p) => crate::mesh::read(&uri, &p).map_err(|e| {
                    (
                        ErrorKind::BadUrdf,
                        e,
                        "export the collision mesh again as STL or OBJ, or replace it by a primitive",
                    )
                }),
            }
        };
        let mesh = match got {
            Ok(m) => m,
            Err((kind, e, help)) => {
                cx.push(Diagnostic::new(kind, file_span, format!("{what}: {e}")).help(help));
                return None;
            }
        };
        if let Some(want) = raw.mesh_sha256.as_ref().and_then(|m| m.get(&uri))
            && !want.eq_ignore_ascii_case(&mesh.sha256)
        {
            cx.push(
                Diagnostic::new(
                    ErrorKind::BadUrdf,
                    cx.span(&format!("{at}.mesh_sha256")),
                    format!(
                        "{what} ({}) has SHA-256 {}, not the {want} this scenario was written with",
                        if mesh.path.is_empty() {
                            "the trace's copy"
                        } else {
                            &mesh.path
                        },
                        mesh.sha256
                    ),
                )
                .help("the mesh changed since the instance was saved: restore it, or delete its `mesh_sha256:` entry"),
            );
            return None;
        }
        out.push(mesh);
    }
    Some(out)
}

/// A URDF file's text, through the bounded reader ([`MAX_URDF_BYTES`]); `dyad robot show`
/// reads a user's URDF with it too, so a file it shows is one a scenario may name.
pub fn read(path: &Path) -> Result<String, String> {
    crate::files::read_text(path, MAX_URDF_BYTES, "a URDF").map_err(|e| e.to_string())
}
