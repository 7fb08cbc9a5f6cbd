//! Collision meshes of a user's URDF: where a `<mesh filename=…>` lives, and its vertices.
//!
//! The DSL reads every file a scenario depends on, so the mesh files are read here, next to
//! the URDF text, and travel with the instance the same way (bytes, SHA-256, and the
//! vertices the engine turns into a convex hull). Only `<collision>` meshes are read;
//! `<visual>` geometry does not take part in the simulation.
//!
//! Resolution of `filename`, relative to the URDF file:
//! - `package://NAME/REST`: ROS's package URI. The package folder is found the way a
//!   workspace is laid out: the nearest ancestor of the URDF's folder that is called `NAME`,
//!   holds a `package.xml` whose `<name>` is `NAME`, or has a child folder `NAME` (a package's `urdf/robot.urdf` next to its `meshes/`, or a
//!   workspace's `src/NAME`), then each folder of `ROS_PACKAGE_PATH` (itself `NAME` or
//!   holding it). ament's install prefixes (`AMENT_PREFIX_PATH/share/NAME`) are searched
//!   last. The file is `<package>/REST`.
//! - `file:///ABS` and absolute paths: as written.
//! - Anything else: relative to the URDF's folder.
//!
//! Formats: STL (binary or ASCII, by `stl_io`) and Wavefront OBJ (by `tobj`). COLLADA
//! (`.dae`, common for ROS *visual* meshes) is refused with the fix: export the collision
//! mesh as STL or OBJ.

use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest mesh file read (a robot link's collision mesh is tens to hundreds of kB).
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Largest vertex coordinate in a mesh file's own units (a kilometre in millimetres).
pub const MAX_VERTEX_COORDINATE: f64 = 1.0e6;

/// Largest `package.xml` looked into when resolving `package://` (a real one is a few KB).
const MAX_PACKAGE_XML_BYTES: u64 = 1 << 20;

/// A collision mesh as read: where it came from, its bytes and its vertices. Two are equal
/// when their filename and bytes are (where the file was found takes no part, as spans do
/// not: an instance replayed from a trace equals the one that was recorded).
#[derive(Clone)]
pub struct UrdfMesh {
    /// The `filename` attribute as the URDF writes it (the key the engine looks it up by).
    pub uri: String,
    /// The file it resolved to (shown in messages; empty when it came from a trace).
    pub path: String,
    /// The file's bytes (a trace attaches them, so replay does not read the disk).
    pub bytes: Arc<[u8]>,
    /// SHA-256 of the bytes, lowercase hex.
    pub sha256: String,
    /// Every vertex of the mesh, in the file's own units (before the URDF's `scale`).
    pub points: Arc<[[f64; 3]]>,
}

impl PartialEq for UrdfMesh {
    fn eq(&self, other: &Self) -> bool {
        self.uri == other.uri && self.sha256 == other.sha256
    }
}

impl std::fmt::Debug for UrdfMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UrdfMesh")
            .field("uri", &self.uri)
            .field("path", &self.path)
            .field("sha256", &self.sha256)
            .field("bytes", &self.bytes.len())
            .field("points", &self.points.len())
            .finish()
    }
}

/// Where `uri` points, for a URDF at `urdf` (see the module docs).
pub fn resolve(uri: &str, urdf: &Path) -> Result<PathBuf, String> {
    let dir = urdf.parent().unwrap_or(Path::new("."));
    if let Some(rest) = uri.strip_prefix("package://") {
        let (name, inner) = rest.split_once('/').unwrap_or((rest, ""));
        if name.is_empty() || inner.is_empty() {
            return Err(format!(
                "`{uri}` is not a package URI: it is written package://PACKAGE/PATH"
            ));
        }
        return package_dir(name, dir)
            .map(|p| p.join(inner))
            .ok_or_else(|| {
                format!(
                    "no folder of package `{name}` above {} (searched its ancestors, ROS_PACKAGE_PATH and AMENT_PREFIX_PATH)",
                    dir.display()
                )
            });
    }
    if let Some(abs) = uri.strip_prefix("file://") {
        return Ok(PathBuf::from(abs));
    }
    let p = Path::new(uri);
    Ok(if p.is_absolute() { p.to_path_buf() } else { dir.join(p) })
}

/// The folder of ROS package `name` as seen from `dir`.
fn package_dir(name: &str, dir: &Path) -> Option<PathBuf> {
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    for a in dir.ancestors() {
        if a.file_name().is_some_and(|n| n == name) || declares(a, name) {
            return Some(a.to_path_buf());
        }
        let child = a.join(name);
        if child.is_dir() {
            return Some(child);
        }
    }
    let env_dirs = |var: &str| -> Vec<PathBuf> {
        std::env::var_os(var)
            .map(|v| std::env::split_paths(&v).collect())
            .unwrap_or_default()
    };
    for p in env_dirs("ROS_PACKAGE_PATH") {
        if p.file_name().is_some_and(|n| n == name) && p.is_dir() {
            return Some(p);
        }
        if p.join(name).is_dir() {
            return Some(p.join(name));
        }
    }
    env_dirs("AMENT_PREFIX_PATH")
        .into_iter()
        .map(|p| p.join("share").join(name))
        .find(|p| p.is_dir())
}

/// Whether `dir/package.xml` names package `name` (ROS finds a package by that `<name>`, so
/// a package cloned into a folder of another name is still found).
fn declares(dir: &Path, name: &str) -> bool {
    let Ok(text) = crate::files::read_text(&dir.join("package.xml"), MAX_PACKAGE_XML_BYTES, "a package.xml") else {
        return false;
    };
    text.split("<name>")
        .nth(1)
        .and_then(|rest| rest.split("</name>").next())
        .is_some_and(|n| n.trim() == name)
}

/// A mesh file's vertices, by its extension (`.stl`, `.obj`; any case).
pub fn vertices(uri: &str, bytes: &[u8]) -> Result<Vec<[f64; 3]>, String> {
    let ext = Path::new(uri)
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let points = match ext.as_str() {
        "stl" => {
            let mut r = std::io::Cursor::new(bytes);
            let stl = stl_io::create_stl_reader(&mut r).map_err(|e| format!("not an STL file: {e}"))?;
            let mut out = Vec::new();
            for t in stl {
                let t = t.map_err(|e| format!("not a whole STL file ({e}; {} triangles read)", out.len() / 3))?;
                out.extend(t.vertices.iter().map(|v| v.0.map(f64::from)));
            }
            out
        }
        "obj" => {
            let opts = tobj::LoadOptions {
                ignore_points: true,
                ignore_lines: true,
                ..Default::default()
            };
            let mut r = std::io::BufReader::new(bytes);
            let (models, _) = tobj::load_obj_buf(&mut r, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
                .map_err(|e| format!("not a Wavefront OBJ file: {e}"))?;
            models
                .iter()
                .flat_map(|m| {
                    m.mesh
                        .positions
                        .chunks_exact(3)
                        .map(|p| [p[0], p[1], p[2]].map(f64::from))
                })
                .collect()
        }
        "dae" => {
            return Err("COLLADA (.dae) meshes are not read: export this collision mesh as STL or OBJ".into());
        }
        other => {
            return Err(format!("a mesh file ends in .stl or .obj, not `.{other}`"));
        }
    };
    if points.is_empty() {
        return Err("the mesh has no vertices".into());
    }
    if let Some(p) = points.iter().find(|p| p.iter().any(|x| !x.is_finite())) {
        return Err(format!("the mesh has a non-finite vertex {p:?}"));
    }
    // In the file's own units: a robot part in millimetres is at most a kilometre, 1e6.
    if let Some(p) = points
        .iter()
        .find(|p| p.iter().any(|x| x.abs() > MAX_VERTEX_COORDINATE))
    {
        return Err(format!(
            "the mesh has a vertex {p:?} farther than {MAX_VERTEX_COORDINATE:e} from its origin (in the file's units)"
        ));
    }
    Ok(points)
}

/// Reads a mesh file and its vertices.
pub fn read(uri: &str, path: &Path) -> Result<UrdfMesh, String> {
    let bytes = crate::files::read_bounded(path, MAX_MESH_BYTES, "a mesh file").map_err(|e| e.to_string())?;
    from_bytes(uri, path.display().to_string(), bytes)
}

/// A mesh from bytes already in hand (a trace's attachment).
pub fn from_bytes(uri: &str, path: String, bytes: Vec<u8>) -> Result<UrdfMesh, String> {
    let points = vertices(uri, &bytes)?;
    Ok(UrdfMesh {
        uri: uri.to_string(),
        path,
        sha256: crate::files::sha256_hex(&bytes),
        bytes: Arc::from(bytes),
        points: Arc::from(points),
    })
}

/// The collision meshes a URDF names, each once, in the order they first appear.
pub fn collision_uris(robot: &urdf_rs::Robot) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for l in &robot.links {
        for c in &l.collision {
            if let urdf_rs::Geometry::Mesh { filename, .. } = &c.geometry
                && !out.iter().any(|(_, u)| u == filename)
            {
                out.push((l.name.clone(), filename.clone()));
            }
        }
    }
    out
}

/// Reads every collision mesh of the URDF text `text` read from `urdf`: the `dyad robot`
/// commands' path. An error names the link, the mesh and the file. Text that is not a URDF
/// has no meshes (the chain builder says what is wrong with it).
pub fn read_all(text: &str, urdf: &Path) -> Result<Vec<UrdfMesh>, String> {
    let Ok(robot) = crate::urdf_file::parse(text) else {
        return Ok(Vec::new());
    };
    collision_uris(&robot)
        .into_iter()
        .map(|(link, uri)| {
            resolve(&uri, urdf)
                .and_then(|p| read(&uri, &p))
                .map_err(|e| format!("link `{link}`'s collision mesh `{uri}`: {e}"))
        })
        .collect()
}
