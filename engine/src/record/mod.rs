//! MCAP traces: recording a run, reading one back, comparing two.
//!
//! Layout (docs/traces.md §4), protobuf messages (`proto`: the Foxglove SDK's types for the
//! well-known schemas, Dyad's own for `dyad.*`; §3):
//!
//! | topic | schema | rate |
//! |---|---|---|
//! | `/signals` | `dyad.Signals`: every column of the run as an array, in the order of the channel's `columns` metadata (`;`-separated; what `dyad monitor --mcap` reads) | control |
//! | `/object/pose`, `/robot/ee` | `foxglove.PoseInFrame` | control |
//! | `/human/wrench`, `/robot/wrench` | `dyad.Wrench` | control |
//! | `/robot/role` | `dyad.Role` | control |
//! | `/robot/prediction` | `dyad.Prediction` | control |
//! | `/human/intent` | `dyad.Intent` | control |
//! | `/robot/command` | `dyad.Vector3Stamped` (the controller's force) | control |
//! | `/robot/joint_states` | `foxglove.JointStates` (articulated robots only; acceleration by difference of velocities) | control |
//! | `/tf` | `foxglove.FrameTransforms` | 50 Hz |
//! | `/scene` | `foxglove.SceneUpdate` (obstacles, object, targets, force arrows, role text) | 50 Hz |
//! | `/verdicts` | `dyad.Verdict` | once, at the end |
//! | `/log` | `foxglove.Log` (violations at level 4, a simulation fault at 5) | at the end |
//!
//! One clock: `log_time = publish_time = tick × dt` in integer nanoseconds; `sequence` is the
//! channel's message count. Before the first message: metadata `dyad.run` and the attachment
//! `instance.yaml` (the exact bytes of the concrete instance) and, when the robot is the
//! user's own URDF, `robot.urdf` (its exact bytes, whose SHA-256 the instance carries) and
//! `robot.mesh:FILENAME` for each collision mesh it names (so a trace replays without
//! the files); before `finish()`: metadata
//! `dyad.result`. zstd, 1 MiB chunks, single-threaded compression, message indexes and CRCs
//! on. Files are written to `NAME.mcap.tmp` and renamed after a checked `finish()`; the
//! recorder flushes a chunk at least every simulated second, so a run that is killed leaves
//! a `.tmp` readable up to its last chunk.
//!
//! The writer is the mcap crate patched in `vendor/mcap/` (PATCHES.md there): a chunk is
//! compressed in one zstd call when it closes, not streamed write by write, which is most of
//! what brought a tick's recording to the 10 µs budget. A recording of the first layout
//! (`dyad-trace/1`, JSON) is still read: every reader decodes through [`proto::to_json`].

pub mod compare;
mod file;
pub mod layout;
mod links;
pub mod proto;
pub mod read;
mod recorder;
mod scene;
mod topics;
mod verify;

pub use file::{Closing, record_to_file, record_trial_to_file};
pub use recorder::Recorder;

/// The trace layout version written in `dyad.run`.
pub const LAYOUT_VERSION: &str = "dyad-trace/2";

/// Attachment-name prefix of a user URDF's collision mesh (`robot.mesh:` + its filename).
pub const MESH_PREFIX: &str = "robot.mesh:";
/// Attachment name of the controller's own model file (a conflict resolver's classifier, a
/// `tp-gmm-attractor`'s TP-GMM).
pub const CLASSIFIER: &str = "controller.model";
/// The attachment holding a teleoperation task's intent networks.
pub const INTENT: &str = "teleop.intent";
/// Rate of `/tf` and `/scene` (Hz).
pub const SCENE_RATE: f64 = 50.0;

/// The build that writes a recording (compared on replay).
#[derive(Clone, Debug, PartialEq)]
pub struct Build {
    /// dyad's version.
    pub version: String,
    /// The git commit it was built from (or `unknown`).
    pub commit: String,
}

/// What a recording says about how the run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// `holds`, `violated`, `discarded`, or `simulation fault: …`.
    pub outcome: String,
    /// Whether the simulation itself failed (the `/log` then has a level-5 entry).
    pub fault: bool,
    /// Samples recorded.
    pub ticks: u64,
    /// Names of the violated properties.
    pub failed: Vec<String>,
    /// Time of the earliest violation (ns), if any.
    pub first_failure_ns: Option<u64>,
}

/// A verdict as the trace stores it.
#[derive(Clone, Debug, PartialEq)]
pub struct VerdictRecord {
    /// Property or assumption name.
    pub name: String,
    /// `property` or `assumption`.
    pub kind: String,
    /// Whether it holds.
    pub holds: bool,
    /// Robustness.
    pub robustness: f64,
    /// Time of the first violation or tightest margin (s).
    pub at_s: f64,
    /// Whether a window was cut.
    pub window_cut: bool,
    /// The robustness of the formula's body at every tick (what the formula's leading
    /// temporal operator quantifies over; the `/robustness` channel at the scene rate), or
    /// empty when not computed. Non-finite samples are not written.
    pub body: Vec<f64>,
}

/// Why recording failed.
#[derive(Debug)]
pub enum RecordError {
    /// The MCAP writer failed.
    Mcap(mcap::McapError),
    /// The file could not be created, written or renamed into place.
    File {
        /// What was being done: `create`, `write`, `rename … to`.
        action: &'static str,
        /// The file.
        path: std::path::PathBuf,
        /// Where it was renamed to, for `rename`.
        to: Option<std::path::PathBuf>,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The target cannot be written as a trace (it is a folder or a device).
    Target(dyad_dsl::files::WriteError),
    /// A topic's schema is not one Dyad has a descriptor for (a bug, not an input).
    Schema(&'static str),
    /// A message could not be encoded (a bug, not an input).
    Encode,
}

impl std::fmt::Display for RecordError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RecordError::Mcap(e) => write!(f, "MCAP: {e}"),
            RecordError::File {
                action,
                path,
                to: Some(to),
                error,
            } => write!(f, "cannot {action} {} to {}: {error}", path.display(), to.display()),
            RecordError::File {
                action, path, error, ..
            } => write!(f, "cannot {action} {}: {error}", path.display()),
            RecordError::Target(e) => write!(f, "{e}"),
            RecordError::Schema(s) => write!(f, "no protobuf descriptor for the schema `{s}`"),
            RecordError::Encode => f.write_str("a message could not be encoded as protobuf"),
        }
    }
}

impl std::error::Error for RecordError {}

impl From<mcap::McapError> for RecordError {
    fn from(e: mcap::McapError) -> Self {
        RecordError::Mcap(e)
    }
}

/// The writer options every recording (and every replay) uses.
pub fn write_options() -> mcap::WriteOptions {
    mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .chunk_size(Some(1 << 20))
        .compression_threads(0)
        // Level 1 ("fast" strategy): measured 17 µs/tick against 21 µs at the default level 3
        // on es2-c2, and the file came out smaller (8.4 MB against 9.1 MB for 15 s).
        .compression_level(1)
        // A 4,096-entry hash table (16 KiB, in L1) instead of level 1's larger one: on 160 MB
        // of a 60 s run's chunks, 4.0 µs a tick against 4.35, the file 2 % larger
        // (25.7 MB against 25.2 MB). A patched option (vendor/mcap/PATCHES.md, change 5).
        .zstd_hash_log(12)
        .profile("")
        // The writer is mcap-rust patched for one compression call a chunk
        // (vendor/mcap/PATCHES.md).
        .library(format!(
            "dyad/{} mcap-rust/{}+dyad-patch",
            env!("CARGO_PKG_VERSION"),
            mcap::VERSION
        ))
}
