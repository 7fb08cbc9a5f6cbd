//! SNG covers kept in a folder between processes: the `dyad_engine::CoverStore` the command
//! line hands its runs.
//!
//! An entry is the file `DIR/<name>`; it is read through a bounded reader (a cover of the
//! largest maps is a few megabytes; anything past [`MAX_COVER_BYTES`], or not a regular
//! file, is ignored and the cover rebuilt) and written to a temporary name unique to this
//! process and thread, then renamed, so concurrent writers never leave a torn file.

use dyad_engine::CoverStore;
use std::path::{Path, PathBuf};

/// Largest cover file read.
pub const MAX_COVER_BYTES: u64 = 64 << 20;

/// Covers in a folder.
#[derive(Clone, Debug)]
pub struct DiskCovers {
    dir: PathBuf,
}

impl DiskCovers {
    /// The covers kept in `dir` (created when the first is written).
    pub fn new(dir: &Path) -> DiskCovers {
        DiskCovers { dir: dir.to_path_buf() }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

impl CoverStore for DiskCovers {
    fn load(&self, name: &str) -> Option<String> {
        // A cache that cannot be read (missing, not a regular file, too large) only costs
        // the rebuild.
        dyad_dsl::files::read_text(&self.dir.join(name), MAX_COVER_BYTES, "a cover cache").ok()
    }

    fn store(&self, name: &str, text: &str) {
        // A folder that cannot be written only costs the rebuild next time.
        let _ = (|| -> std::io::Result<()> {
            std::fs::create_dir_all(&self.dir)?;
            let tmp = self.dir.join(format!(
                ".{name}.{}.{:?}.tmp",
                std::process::id(),
                std::thread::current().id()
            ));
            std::fs::write(&tmp, text)?;
            std::fs::rename(&tmp, self.dir.join(name)).inspect_err(|_| {
                let _ = std::fs::remove_file(&tmp);
            })
        })();
    }
}
