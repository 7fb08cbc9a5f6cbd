//! Where the conflict resolver's classifier comes from: the shipped model
//! (`engine/models/conflict-classifier.rf`, compiled in, the output of
//! `dyad train conflict-classifier` — see the README) or a user's model file named by the
//! scenario's `controller.model`. Each is read and checked once per process and shared, so
//! `dyad check`'s hundreds of runs do not re-read it.

use super::forest::{Forest, ModelError};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

/// The shipped model's bytes.
pub const BUILTIN: &[u8] = include_bytes!("../../../models/conflict-classifier.rf");

/// Where the shipped model lives in the repository (for messages and the README).
pub const BUILTIN_PATH: &str = "engine/models/conflict-classifier.rf";

/// The shipped model.
pub fn builtin() -> Result<Arc<Forest>, ModelError> {
    static MODEL: OnceLock<Result<Arc<Forest>, ModelError>> = OnceLock::new();
    MODEL
        .get_or_init(|| {
            Forest::from_bytes(BUILTIN)
                .map(Arc::new)
                .map_err(|e| ModelError(format!("the shipped classifier {BUILTIN_PATH} is unusable: {e}")))
        })
        .clone()
}

/// A model file, read once per process.
pub fn load(path: &Path) -> Result<Arc<Forest>, ModelError> {
    static CACHE: OnceLock<Mutex<BTreeMap<PathBuf, Arc<Forest>>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(BTreeMap::new()));
    if let Some(f) = cache.lock().ok().and_then(|c| c.get(path).cloned()) {
        return Ok(f);
    }
    let bytes = std::fs::read(path).map_err(|e| {
        ModelError(format!(
            "cannot read the classifier model {}: {e}; train one with `dyad train conflict-classifier --out {}`",
            path.display(),
            path.display()
        ))
    })?;
    let f = Arc::new(
        Forest::from_bytes(&bytes).map_err(|e| ModelError(format!("the classifier model {}: {e}", path.display())))?,
    );
    if let Ok(mut c) = cache.lock() {
        c.insert(path.to_path_buf(), f.clone());
    }
    Ok(f)
}
