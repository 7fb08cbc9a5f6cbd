//! MCAP traces: recording a run, reading one back, comparing two.
//!
//! Layout (DESIGN.md "Traces", notes/mcap.md §4), JSON messages with `jsonschema` schemas:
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
//! `robot.mesh:FILENAME` for each collision mesh it names (additions to DESIGN.md's layout,
//! so a trace replays without the files); before `finish()`: metadata
//! `dyad.result`. zstd, 1 MiB chunks, single-threaded compression, message indexes and CRCs
//! on. Files are written to `NAME.mcap.tmp` and renamed after a checked `finish()`; the
//! recorder flushes a chunk at least every simulated second, so a run that is killed leaves
//! a `.tmp` readable up to its last chunk.
//!
//! The writer is the mcap crate patched in `vendor/mcap/` (PATCHES.md there): a chunk is
//! compressed in one zstd call when it closes, not streamed write by write, which is most of
//! what brought a tick's recording to the 10 µs budget. Each tick's row is formatted once
//! ([`json::Buffer::set_row`]); the typed topics copy their numbers from it.

mod json;
pub mod read;
pub mod schemas;

use crate::math::quat_from_rpy;
use dyad_dsl::Instance;
use dyad_dsl::model::{Shape, values};
use dyad_trace::Layout;
use json::Json;
use mcap::records::MessageHeader;
use std::collections::BTreeMap;
use std::io::{Seek, Write};

/// The trace layout version written in `dyad.run`.
pub const LAYOUT_VERSION: &str = "dyad-trace/1";

/// Attachment-name prefix of a user URDF's collision mesh (`robot.mesh:` + its filename).
pub const MESH_PREFIX: &str = "robot.mesh:";
/// Attachment name of the conflict resolver's own classifier model file.
pub const CLASSIFIER: &str = "controller.model";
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
        }
    }
}

impl std::error::Error for RecordError {}

impl From<mcap::McapError> for RecordError {
    fn from(e: mcap::McapError) -> Self {
        RecordError::Mcap(e)
    }
}

struct Channel {
    id: u16,
    seq: u32,
}

/// Column indices the topics read.
#[derive(Clone, Copy)]
struct Cols {
    pose: usize,
    rpy: usize,
    ee: usize,
    hforce: usize,
    htorque: usize,
    hand: usize,
    wforce: usize,
    wtorque: usize,
    role: usize,
    prediction: usize,
    goal: usize,
    changed: usize,
    grasping: usize,
    command: usize,
}

/// Records one run into an MCAP writer.
pub struct Recorder<W: Write + Seek> {
    writer: mcap::Writer<W>,
    channels: Vec<Channel>,
    cols: Cols,
    dt_ns: u64,
    scene_every: u64,
    flush_every: u64,
    buf: json::Buffer,
    goal_labels: Vec<String>,
    role_labels: Vec<String>,
    prediction_labels: Vec<String>,
    /// The scene's entities that never move (obstacles, targets), each as its JSON after
    /// its stamp (see [`static_entity`]): written once, copied into every `/scene`.
    static_obstacles: Vec<Vec<u8>>,
    static_targets: Vec<Vec<u8>>,
    object: Shape,
    /// Joint names and the first column of `robot.joints.q`, `.qd`, `.tau`.
    joints: Option<(Vec<String>, [usize; 3])>,
    /// The previous tick's joint velocities (for the acceleration).
    last_qd: Vec<f64>,
    dt: f64,
}

const TOPICS: &[(&str, &str)] = &[
    ("/signals", "dyad.Signals"),
    ("/object/pose", "foxglove.PoseInFrame"),
    ("/robot/ee", "foxglove.PoseInFrame"),
    ("/human/wrench", "dyad.Wrench"),
    ("/robot/wrench", "dyad.Wrench"),
    ("/robot/role", "dyad.Role"),
    ("/robot/prediction", "dyad.Prediction"),
    ("/human/intent", "dyad.Intent"),
    ("/robot/command", "dyad.Vector3Stamped"),
    ("/tf", "foxglove.FrameTransforms"),
    ("/scene", "foxglove.SceneUpdate"),
    ("/verdicts", "dyad.Verdict"),
    ("/log", "foxglove.Log"),
    // Last, and only for articulated robots, so every other topic keeps its channel id.
    ("/robot/joint_states", "foxglove.JointStates"),
];

/// The index of `name` in [`TOPICS`]. Called in `const` blocks, so the tick does no string
/// search and a misspelt topic does not compile.
const fn topic(name: &str) -> usize {
    let mut i = 0;
    while i < TOPICS.len() {
        if TOPICS[i].0.len() == name.len() {
            let (a, b) = (TOPICS[i].0.as_bytes(), name.as_bytes());
            let mut j = 0;
            while j < a.len() && a[j] == b[j] {
                j += 1;
            }
            if j == a.len() {
                return i;
            }
        }
        i += 1;
    }
    panic!("not a topic in TOPICS")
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

impl<W: Write + Seek> Recorder<W> {
    /// Starts a recording of `inst` whose run has `layout`: writes `dyad.run`, the
    /// `instance.yaml` attachment, the schemas and the channels.
    pub fn new(w: W, inst: &Instance, layout: &Layout, build: &Build) -> Result<Recorder<W>, RecordError> {
        Recorder::for_trial(w, inst, layout, build, 1)
    }

    /// [`Recorder::new`] for trial `trial` (1-based) of a multi-trial instance: `dyad.run`
    /// then also says `trial` and `trials` (a single-trial recording does not, so its bytes
    /// are what they were before multi-trial scenarios existed).
    pub fn for_trial(
        w: W,
        inst: &Instance,
        layout: &Layout,
        build: &Build,
        trial: u32,
    ) -> Result<Recorder<W>, RecordError> {
        let mut writer = write_options().create(w)?;
        let yaml = inst.to_yaml();
        let dt_ns = inst.dt_ns();
        let mut meta = BTreeMap::new();
        meta.insert("layout".to_string(), LAYOUT_VERSION.to_string());
        meta.insert("scenario_id".to_string(), inst.id.clone());
        meta.insert("instance_sha256".to_string(), inst.sha256());
        meta.insert("seed".to_string(), inst.seed.to_string());
        meta.insert("dyad_version".to_string(), build.version.clone());
        meta.insert("git_commit".to_string(), build.commit.clone());
        meta.insert("rate_hz".to_string(), format!("{}", inst.rate.value()));
        meta.insert("dt_ns".to_string(), dt_ns.to_string());
        if inst.trials.is_multi() {
            meta.insert("trial".to_string(), trial.to_string());
            meta.insert("trials".to_string(), inst.trials.total().to_string());
        }
        meta.insert("mcap_crate".to_string(), mcap::VERSION.to_string());
        meta.insert(
            "sim_engine".to_string(),
            "rapier3d-f64 0.36.1 enhanced-determinism".to_string(),
        );
        writer.write_metadata(&mcap::records::Metadata {
            name: "dyad.run".into(),
            metadata: meta,
        })?;
        writer.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: "instance.yaml".into(),
            media_type: "application/yaml".into(),
            data: std::borrow::Cow::Borrowed(yaml.as_bytes()),
        })?;
        if let dyad_dsl::model::RobotModel::Urdf(u) = &inst.robot.model {
            // The URDF the run simulated, byte for byte: `dyad replay` runs it again from here.
            writer.attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: "robot.urdf".into(),
                media_type: "application/xml".into(),
                data: std::borrow::Cow::Borrowed(u.text.as_bytes()),
            })?;
            // Its collision meshes too, each under the filename the URDF writes.
            for m in &u.meshes {
                writer.attach(&mcap::Attachment {
                    log_time: 0,
                    create_time: 0,
                    name: format!("{MESH_PREFIX}{}", m.uri),
                    media_type: "application/octet-stream".into(),
                    data: std::borrow::Cow::Borrowed(&m.bytes),
                })?;
            }
        }
        if let dyad_dsl::controllers::Controller::ConflictResolver(dyad_dsl::controllers::ResolverParams {
            model: Some(m),
            ..
        }) = &inst.robot.controller
        {
            // The classifier the run used, byte for byte (the instance names its SHA-256).
            writer.attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: CLASSIFIER.into(),
                media_type: "application/octet-stream".into(),
                data: std::borrow::Cow::Borrowed(&m.bytes),
            })?;
        }
        let names: Vec<String> = crate::robots::joint_names(&inst.robot.model);
        let joints = match (
            layout.get("robot.joints.q.j1"),
            layout.get("robot.joints.qd.j1"),
            layout.get("robot.joints.tau.j1"),
        ) {
            (Some(q), Some(qd), Some(tau)) if names.len() == inst.robot.model.joints() => Some((names, [q, qd, tau])),
            _ => None,
        };
        let mut channels = Vec::new();
        for (t, schema) in TOPICS {
            if *t == "/robot/joint_states" && joints.is_none() {
                continue;
            }
            let sid = writer.add_schema(schema, "jsonschema", schemas::schema(schema).as_bytes())?;
            let mut cm = BTreeMap::new();
            cm.insert("source".to_string(), "sim".to_string());
            if *t == "/signals" {
                cm.insert("columns".to_string(), layout.names().join(";"));
            }
            let id = writer.add_channel(sid, t, "json", &cm)?;
            channels.push(Channel { id, seq: 0 });
        }
        let g = |n: &str| layout.get(n).unwrap_or(0);
        let cols = Cols {
            pose: g("object.pose.x"),
            rpy: g("object.rpy.x"),
            ee: g("robot.ee.pose.x"),
            hforce: g("human.force.x"),
            htorque: g("human.torque.x"),
            hand: g("human.hand.x"),
            wforce: g("robot.wrench.force.x"),
            wtorque: g("robot.wrench.torque.x"),
            role: g("robot.role"),
            prediction: g("robot.prediction"),
            goal: g("human.goal"),
            changed: g("human.intent_changed"),
            grasping: g("human.grasping"),
            command: g("robot.command.x"),
        };
        let rate = inst.rate.value();
        let quat = |rpy: [f64; 3]| {
            let q = quat_from_rpy(rpy);
            [q.x, q.y, q.z, q.w]
        };
        Ok(Recorder {
            writer,
            channels,
            cols,
            dt_ns,
            scene_every: ((rate / SCENE_RATE).round() as u64).max(1),
            flush_every: (rate.round() as u64).max(1),
            buf: json::Buffer::default(),
            goal_labels: layout.labels.get("human.goal").cloned().unwrap_or_default(),
            role_labels: layout.labels.get("robot.role").cloned().unwrap_or_default(),
            prediction_labels: layout.labels.get("robot.prediction").cloned().unwrap_or_default(),
            static_obstacles: inst
                .environment
                .obstacles
                .iter()
                .map(|o| {
                    static_entity(|j| {
                        let (p, q) = (values(&o.at), quat(values(&o.rotation)));
                        body_entity(j, 0, &format!("obstacle/{}", o.name), &o.shape, p, q, OBSTACLE_COLOR);
                    })
                })
                .collect(),
            static_targets: inst
                .environment
                .targets
                .iter()
                .map(|t| static_entity(|j| target_entity(j, 0, &t.name, values(&t.at))))
                .collect(),
            object: inst.object.shape.clone(),
            last_qd: vec![0.0; joints.as_ref().map_or(0, |(n, _)| n.len())],
            joints,
            dt: dt_ns as f64 * 1e-9,
        })
    }

    fn emit(&mut self, topic: usize, ns: u64) -> Result<(), RecordError> {
        let ch = &mut self.channels[topic];
        let header = MessageHeader {
            channel_id: ch.id,
            sequence: ch.seq,
            log_time: ns,
            publish_time: ns,
        };
        ch.seq += 1;
        self.writer.write_to_known_channel(&header, &self.buf.text)?;
        Ok(())
    }

    /// Records tick `k` (the row of the run's layout).
    pub fn tick(&mut self, k: u64, row: &[f64]) -> Result<(), RecordError> {
        let ns = k * self.dt_ns;
        let c = &self.cols;
        let v3 = |i: usize| [row[i], row[i + 1], row[i + 2]];
        let q = quat_from_rpy(v3(c.rpy));
        let q = [q.x, q.y, q.z, q.w];
        let (pose, ee, hand, hf, wf) = (v3(c.pose), v3(c.ee), v3(c.hand), v3(c.hforce), v3(c.wforce));
        let (role_i, pred_i, goal_i) = (row[c.role], row[c.prediction], row[c.goal]);
        let label = |labels: &[String], v: f64| labels.get(v as usize).map_or(0, |_| v as usize);
        let (ri, pi, gi) = (
            label(&self.role_labels, role_i),
            label(&self.prediction_labels, pred_i),
            label(&self.goal_labels, goal_i),
        );
        // Moved out and back so the labels can be borrowed while the buffer is written.
        let (roles, predictions, goals) = (
            std::mem::take(&mut self.role_labels),
            std::mem::take(&mut self.prediction_labels),
            std::mem::take(&mut self.goal_labels),
        );
        let r = self.tick_topics(
            k,
            ns,
            row,
            [pose, ee, hand, hf, wf],
            q,
            [
                roles.get(ri).map_or("", String::as_str),
                predictions.get(pi).map_or("", String::as_str),
                goals.get(gi).map_or("", String::as_str),
            ],
        );
        self.role_labels = roles;
        self.prediction_labels = predictions;
        self.goal_labels = goals;
        r
    }

    #[allow(clippy::too_many_arguments)] // the tick's values, unpacked once
    fn tick_topics(
        &mut self,
        k: u64,
        ns: u64,
        row: &[f64],
        v: [[f64; 3]; 5],
        q: [f64; 4],
        labels: [&str; 3],
    ) -> Result<(), RecordError> {
        let c = self.cols;
        let [pose, ee, hand, hf, wf] = v;
        let [role, prediction, goal] = labels;
        let (changed, grasping) = (row[c.changed] == 1.0, row[c.grasping] == 1.0);
        // /signals
        {
            // Values only, in the order of the channel's `columns` metadata: a message per tick
            // must stay small (names would triple it).
            // Each column is formatted once a tick (`set_row`); the typed topics below copy
            // the columns they show, so their numbers are the same text as here.
            self.buf.set_row(row);
            let mut j = Json::new(&mut self.buf);
            j.open().time("timestamp", ns).row("values").close();
        }
        self.emit(const { topic("/signals") }, ns)?;
        for (t, p, o) in [
            (const { topic("/object/pose") }, c.pose, q),
            (const { topic("/robot/ee") }, c.ee, [0.0, 0.0, 0.0, 1.0]),
        ] {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", ns)
                .str("frame_id", "world")
                .open_key("pose")
                .cell_vec3("position", p)
                .quat("orientation", o)
                .close()
                .close();
            self.emit(t, ns)?;
        }
        for (t, f, tq, frame) in [
            (const { topic("/human/wrench") }, c.hforce, c.htorque, "human_hand"),
            (const { topic("/robot/wrench") }, c.wforce, c.wtorque, "robot_ee"),
        ] {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", ns)
                .str("frame_id", frame)
                .cell_vec3("force", f)
                .cell_vec3("torque", tq)
                .close();
            self.emit(t, ns)?;
        }
        {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", ns)
                .str("role", role)
                .cell("index", c.role)
                .close();
        }
        self.emit(const { topic("/robot/role") }, ns)?;
        {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", ns)
                .str("label", prediction)
                .cell("index", c.prediction)
                .close();
        }
        self.emit(const { topic("/robot/prediction") }, ns)?;
        {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", ns)
                .str("goal", goal)
                .bool("changed", changed)
                .bool("grasping", grasping)
                .close();
        }
        self.emit(const { topic("/human/intent") }, ns)?;
        {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", ns)
                .str("frame_id", "world")
                .cell_vec3("vector", c.command)
                .close();
        }
        self.emit(const { topic("/robot/command") }, ns)?;
        if let Some((names, [q, qd, tau])) = &self.joints {
            let mut j = Json::new(&mut self.buf);
            j.open().time("timestamp", ns).open_array("joints");
            for (i, name) in names.iter().enumerate() {
                // The arm starts at rest, so the first tick's acceleration is its velocity's
                // change from zero.
                let acc = (row[qd + i] - self.last_qd[i]) / self.dt;
                self.last_qd[i] = row[qd + i];
                j.open()
                    .str("name", name)
                    .cell("position", q + i)
                    .cell("velocity", qd + i)
                    .num("acceleration", acc)
                    .cell("effort", tau + i)
                    .close();
            }
            j.close_array().close();
            self.emit(const { topic("/robot/joint_states") }, ns)?;
        }
        if k.is_multiple_of(self.scene_every) {
            self.tf(ns, pose, q, ee, hand)?;
            self.scene(ns, pose, q, hand, hf, ee, wf, role)?;
        }
        if k > 0 && k.is_multiple_of(self.flush_every) {
            self.writer.flush()?;
        }
        Ok(())
    }

    fn tf(&mut self, ns: u64, pose: [f64; 3], q: [f64; 4], ee: [f64; 3], hand: [f64; 3]) -> Result<(), RecordError> {
        let mut j = Json::new(&mut self.buf);
        j.open().open_array("transforms");
        for (child, p, o) in [
            ("object", pose, q),
            ("robot_ee", ee, [0.0, 0.0, 0.0, 1.0]),
            ("human_hand", hand, [0.0, 0.0, 0.0, 1.0]),
        ] {
            j.open()
                .time("timestamp", ns)
                .str("parent_frame_id", "world")
                .str("child_frame_id", child)
                .vec3("translation", p)
                .quat("rotation", o)
                .close();
        }
        j.close_array().close();
        self.emit(const { topic("/tf") }, ns)
    }

    #[allow(clippy::too_many_arguments)] // one scene: every body it draws
    fn scene(
        &mut self,
        ns: u64,
        pose: [f64; 3],
        q: [f64; 4],
        hand: [f64; 3],
        hf: [f64; 3],
        ee: [f64; 3],
        wf: [f64; 3],
        role: &str,
    ) -> Result<(), RecordError> {
        let mut j = Json::new(&mut self.buf);
        j.open().empty_array("deletions").open_array("entities");
        for rest in &self.static_obstacles {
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

    /// Writes the verdicts, the log and `dyad.result`, then finishes the file.
    pub fn finish(mut self, summary: &RunSummary, verdicts: &[VerdictRecord], end_ns: u64) -> Result<W, RecordError> {
        for v in verdicts {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", end_ns)
                .str("property", &v.name)
                .str("kind", &v.kind)
                .bool("holds", v.holds);
            if v.robustness.is_finite() {
                j.num("robustness", v.robustness);
            } else {
                j.str("robustness", if v.robustness > 0.0 { "inf" } else { "-inf" });
            }
            j.num("at_s", v.at_s).bool("window_cut", v.window_cut).close();
            self.emit(const { topic("/verdicts") }, end_ns)?;
        }
        let mut logs: Vec<(u64, u8, String)> = verdicts
            .iter()
            .filter(|v| !v.holds)
            .map(|v| {
                let at = (v.at_s * 1e9).round() as u64;
                (
                    at.min(end_ns),
                    4,
                    format!(
                        "{} `{}` violated (robustness {}) at t = {} s",
                        v.kind, v.name, v.robustness, v.at_s
                    ),
                )
            })
            .collect();
        if summary.fault {
            logs.push((end_ns, 5, summary.outcome.clone()));
        }
        logs.push((end_ns, 2, format!("run ended: {}", summary.outcome)));
        for (_, level, msg) in &logs {
            let mut j = Json::new(&mut self.buf);
            j.open()
                .time("timestamp", end_ns)
                .int("level", *level as u64)
                .str("message", msg)
                .str("name", "dyad")
                .str("file", "")
                .int("line", 0)
                .close();
            self.emit(const { topic("/log") }, end_ns)?;
        }
        let mut meta = BTreeMap::new();
        meta.insert("outcome".to_string(), summary.outcome.clone());
        meta.insert("ticks".to_string(), summary.ticks.to_string());
        meta.insert("failed_properties".to_string(), summary.failed.join(","));
        meta.insert(
            "first_failure_ns".to_string(),
            summary.first_failure_ns.map(|n| n.to_string()).unwrap_or_default(),
        );
        self.writer.write_metadata(&mcap::records::Metadata {
            name: "dyad.result".into(),
            metadata: meta,
        })?;
        self.writer.finish()?;
        Ok(self.writer.into_inner())
    }
}

/// The colour of obstacles in `/scene`.
const OBSTACLE_COLOR: [f64; 4] = [0.6, 0.6, 0.6, 0.8];

/// A static entity's JSON after its stamp: what `write` gives at t = 0 less the leading
/// `{"timestamp":{"sec":0,"nsec":0}` (nothing else in an entity depends on the time).
fn static_entity(write: impl FnOnce(&mut Json)) -> Vec<u8> {
    const AT_ZERO: &[u8] = b"{\"timestamp\":{\"sec\":0,\"nsec\":0}";
    let mut buf = json::Buffer::default();
    write(&mut Json::new(&mut buf));
    debug_assert!(buf.text.starts_with(AT_ZERO));
    buf.text[AT_ZERO.len()..].to_vec()
}

/// A body of the scene (obstacle or object): a cube, sphere or cylinder entity.
fn body_entity(j: &mut Json, ns: u64, id: &str, shape: &Shape, p: [f64; 3], o: [f64; 4], color: [f64; 4]) {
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
fn target_entity(j: &mut Json, ns: u64, name: &str, p: [f64; 3]) {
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

/// Records a run of `inst` to `path` (through `path.tmp`, renamed after a checked finish).
/// `run` gets a per-tick sink and returns the summary and verdicts of the run.
pub fn record_to_file(
    path: &std::path::Path,
    inst: &Instance,
    layout: &Layout,
    build: &Build,
    run: impl FnOnce(&mut dyn FnMut(u64, &[f64])) -> (RunSummary, Vec<VerdictRecord>, u64),
) -> Result<(RunSummary, Vec<VerdictRecord>), RecordError> {
    record_trial_to_file(path, inst, layout, build, 1, run)
}

/// [`record_to_file`] for trial `trial` of a multi-trial instance.
pub fn record_trial_to_file(
    path: &std::path::Path,
    inst: &Instance,
    layout: &Layout,
    build: &Build,
    trial: u32,
    run: impl FnOnce(&mut dyn FnMut(u64, &[f64])) -> (RunSummary, Vec<VerdictRecord>, u64),
) -> Result<(RunSummary, Vec<VerdictRecord>), RecordError> {
    let tmp = path.with_extension("mcap.tmp");
    let file = std::fs::File::create(&tmp).map_err(|error| RecordError::File {
        action: "create",
        path: tmp.clone(),
        to: None,
        error,
    })?;
    let mut rec = Recorder::for_trial(std::io::BufWriter::new(file), inst, layout, build, trial)?;
    let mut error: Option<RecordError> = None;
    let (summary, verdicts, end_ns) = run(&mut |k, row| {
        if error.is_none()
            && let Err(e) = rec.tick(k, row)
        {
            error = Some(e);
        }
    });
    if let Some(e) = error {
        return Err(e);
    }
    let mut w = rec.finish(&summary, &verdicts, end_ns)?;
    w.flush().map_err(|error| RecordError::File {
        action: "write",
        path: tmp.clone(),
        to: None,
        error,
    })?;
    drop(w);
    std::fs::rename(&tmp, path).map_err(|error| RecordError::File {
        action: "rename",
        path: tmp.clone(),
        to: Some(path.to_path_buf()),
        error,
    })?;
    Ok((summary, verdicts))
}
