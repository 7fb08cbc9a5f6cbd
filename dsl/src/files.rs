//! The files a scenario names — its includes, a robot's URDF and meshes, a classifier model —
//! and how they are read: through one bounded reader, their bytes and SHA-256 carried with
//! the instance (and its traces), so that a run and its replay do not depend on the files
//! staying as they were.

use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
    /// The scenario's model file (a classifier, a TP-GMM, a teleoperation task's primitives)
    /// when it does not come from disk (a trace's `controller.model` attachment).
    pub classifier: Option<&'a [u8]>,
    /// A teleoperation task's intent networks when they do not come from disk (a trace's
    /// `teleop.intent` attachment).
    pub intent: Option<&'a [u8]>,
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

/// Why a file was not read. Every file Dyad reads — scenario, include, URDF, mesh, model,
/// trace, CSV, results, cache — goes through [`read_bounded`], so each refusal reads the
/// same way whatever the file was for.
#[derive(Debug)]
pub struct ReadError {
    /// The file as the user named it.
    pub path: PathBuf,
    /// What it was read as ("a URDF").
    pub what: &'static str,
    /// What was wrong.
    pub why: Why,
}

/// What was wrong with a file that was not read.
#[derive(Debug)]
pub enum Why {
    /// The operating system's error (no such file, permission denied, …).
    Io(std::io::Error),
    /// Not a regular file: a folder, a FIFO (reading it blocks until someone writes), a
    /// device (`/dev/zero` never ends) or a socket. A symbolic link counts as what it
    /// points to.
    NotRegular(&'static str),
    /// Larger than the limit for its kind.
    TooLarge {
        /// The limit (bytes).
        limit: u64,
        /// The size the file system gives, if it gave one over the limit.
        size: Option<u64>,
    },
    /// Not UTF-8 text ([`read_text`]).
    NotText {
        /// The first invalid byte.
        offset: usize,
    },
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (p, what) = (self.path.display(), self.what);
        match &self.why {
            Why::Io(e) => write!(f, "cannot read {what} {p}: {e}"),
            Why::NotRegular("a folder") => write!(f, "{p} is a folder, not {what}"),
            Why::NotRegular(kind) => write!(
                f,
                "{p} is {kind}, not a regular file: Dyad reads {what} only from a regular file (copy the data into one)"
            ),
            Why::TooLarge { limit, size } => {
                let size = size.map(|n| format!(" ({n} bytes)")).unwrap_or_default();
                write!(
                    f,
                    "{p} is larger{size} than {}, the most Dyad reads as {what}",
                    bytes(*limit)
                )
            }
            Why::NotText { offset } => write!(f, "{p} is not UTF-8 text (invalid byte at offset {offset})"),
        }
    }
}

impl std::error::Error for ReadError {}

/// A byte count as people write it: `4 MiB` when it is a whole number of MiB.
pub fn bytes(n: u64) -> String {
    match n {
        n if n >= 1 << 30 && n % (1 << 30) == 0 => format!("{} GiB", n >> 30),
        n if n >= 1 << 20 && n % (1 << 20) == 0 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 && n % (1 << 10) == 0 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

/// The kind of a file that is not regular, for a message.
fn kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() { "a folder" } else { "not a regular file" }
}

/// A regular file's bytes, at most `limit` of them, read as `what` ("a URDF"). The file is
/// looked at before it is opened, because opening a FIFO blocks until a writer comes, and
/// again once open, in case it was swapped in between; the read itself stops one byte past
/// the limit, because a file may grow while it is read.
pub fn read_bounded(path: &Path, limit: u64, what: &'static str) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let err = |why| ReadError {
        path: path.to_path_buf(),
        what,
        why,
    };
    let regular = |m: std::fs::Metadata| {
        if !m.is_file() {
            return Err(err(Why::NotRegular(kind(m.file_type()))));
        }
        if m.len() > limit {
            return Err(err(Why::TooLarge {
                limit,
                size: Some(m.len()),
            }));
        }
        Ok(())
    };
    regular(std::fs::metadata(path).map_err(|e| err(Why::Io(e)))?)?;
    let file = std::fs::File::open(path).map_err(|e| err(Why::Io(e)))?;
    regular(file.metadata().map_err(|e| err(Why::Io(e)))?)?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| err(Why::Io(e)))?;
    if bytes.len() as u64 > limit {
        return Err(err(Why::TooLarge { limit, size: None }));
    }
    Ok(bytes)
}

/// [`read_bounded`], as UTF-8 text.
pub fn read_text(path: &Path, limit: u64, what: &'static str) -> Result<String, ReadError> {
    String::from_utf8(read_bounded(path, limit, what)?).map_err(|e| ReadError {
        path: path.to_path_buf(),
        what,
        why: Why::NotText {
            offset: e.utf8_error().valid_up_to(),
        },
    })
}

/// Lowercase hex SHA-256.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Why a file could not be written.
#[derive(Debug)]
pub struct WriteError {
    /// The file as the user named it.
    pub path: PathBuf,
    /// What it was written as ("a trace").
    pub what: &'static str,
    /// What was wrong.
    pub why: WriteWhy,
}

/// What was wrong with a file that was not written.
#[derive(Debug)]
pub enum WriteWhy {
    /// The target exists and is not a regular file (a folder, a device, a FIFO): writing
    /// "to" `/dev/null` by renaming over it would replace the device.
    NotRegular(&'static str),
    /// The operating system's error, with what was being done.
    Io(&'static str, std::io::Error),
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (p, what) = (self.path.display(), self.what);
        match &self.why {
            WriteWhy::NotRegular(kind) => write!(
                f,
                "{p} is {kind}: Dyad writes {what} only as a regular file (name a new file)"
            ),
            WriteWhy::Io(doing, e) => write!(f, "cannot {doing} {what} {p}: {e}"),
        }
    }
}

impl std::error::Error for WriteError {}

/// Checks that `path` may be written as `what`: absent, or a regular file (a symbolic link
/// counts as what it points to). Called before the work that produces the file, so a bad
/// `--record` or `--out` is found before a long run, not after.
pub fn writable(path: &Path, what: &'static str) -> Result<(), WriteError> {
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => Err(WriteError {
            path: path.to_path_buf(),
            what,
            why: WriteWhy::NotRegular(kind(m.file_type())),
        }),
        _ => Ok(()),
    }
}

/// A temporary name beside `path`, unique to this process, thread and moment: two
/// commands writing `x.v1` and `x.v2` (or the same file) never share one, and the rename
/// into place stays within one file system.
pub fn temporary_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let thread = format!("{:?}", std::thread::current().id());
    let thread: String = thread.chars().filter(char::is_ascii_digit).collect();
    path.with_file_name(format!(".{name}.{}-{thread}-{nanos}.tmp", std::process::id()))
}

/// Writes `bytes` to `path` as `what`, whole or not at all: into a temporary name beside it,
/// then renamed into place; the temporary file is removed if anything fails.
pub fn write_atomic(path: &Path, bytes: &[u8], what: &'static str) -> Result<(), WriteError> {
    writable(path, what)?;
    let tmp = temporary_beside(path);
    let io = |doing, e| WriteError {
        path: path.to_path_buf(),
        what,
        why: WriteWhy::Io(doing, e),
    };
    if let Err(e) = std::fs::write(&tmp, bytes) {
        let _ = std::fs::remove_file(&tmp);
        return Err(io("write", e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io("rename into place", e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_beside_their_file_and_never_shared() {
        // `x.v1` and `x.v2` once both wrote through `x.mcap.tmp`.
        let (a, b) = (
            temporary_beside(Path::new("d/x.v1")),
            temporary_beside(Path::new("d/x.v2")),
        );
        assert_ne!(a, b);
        for (t, name) in [(&a, ".x.v1."), (&b, ".x.v2.")] {
            assert_eq!(t.parent(), Some(Path::new("d")));
            let f = t.file_name().unwrap().to_string_lossy();
            assert!(f.starts_with(name) && f.ends_with(".tmp"), "{f}");
        }
    }

    #[test]
    fn a_file_is_written_whole_and_never_over_a_folder() {
        let dir = std::env::temp_dir().join(format!("dyad-files-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        write_atomic(&dir.join("f"), b"one", "a test file").unwrap();
        write_atomic(&dir.join("f"), b"two", "a test file").unwrap();
        assert_eq!(std::fs::read(dir.join("f")).unwrap(), b"two");
        let e = write_atomic(&dir.join("sub"), b"x", "a test file").unwrap_err();
        assert!(matches!(e.why, WriteWhy::NotRegular("a folder")), "{e}");
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(left.len(), 2, "{left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
