//! The files a scenario names — its includes, a robot's URDF and meshes, a classifier model —
//! and how they are read: through one bounded reader, their bytes and SHA-256 carried with
//! the instance (and its traces), so that a run and its replay do not depend on the files
//! staying as they were.

use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

/// Where a scenario's files come from.
#[derive(Clone, Copy, Debug, Default)]
pub struct Files<'a> {
    /// The scenario's folder; relative paths resolve from here.
    pub dir: Option<&'a Path>,
    /// The robot's URDF text when it does not come from disk (a trace's `robot.urdf`
    /// attachment, for replay).
    pub urdf: Option<&'a str>,
    /// With `urdf`, its collision meshes' bytes by the `filename` the URDF writes (the
    /// trace's `robot.mesh:…` attachments); no mesh is then read from disk.
    pub meshes: Option<&'a BTreeMap<String, Vec<u8>>>,
    /// The conflict resolver's classifier model when it does not come from disk (a trace's
    /// `controller.model` attachment).
    pub classifier: Option<&'a [u8]>,
}

/// Largest classifier model read (the shipped one is 2.7 MB).
pub const MAX_MODEL_BYTES: u64 = 64 << 20;

/// A file a scenario names, as the language read it.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelFile {
    /// The path, absolute when the scenario has a folder (as written otherwise).
    pub path: String,
    /// The file's bytes.
    pub bytes: std::sync::Arc<[u8]>,
    /// SHA-256 of the bytes, lowercase hex.
    pub sha256: String,
}

/// A file's bytes, at most one past `limit`: a device file (`/dev/zero`) reports size 0 and
/// never ends, so the size the metadata gives is not enough.
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// Lowercase hex SHA-256.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}
