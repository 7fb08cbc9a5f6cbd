//! The recorder: metadata, attachments, schemas and channels first, then each tick's
//! messages (`super::topics`, `super::scene`), then the verdicts, the log and `dyad.result`.

use super::proto::{self, stamp};
use super::scene::{OBSTACLE_COLOR, body_entity, target_entity};
use super::topics::{Channel, Cols, TOPICS, topic};
use super::{
    Build, CLASSIFIER, LAYOUT_VERSION, MESH_PREFIX, RecordError, RunSummary, SCENE_RATE, VerdictRecord, write_options,
};
use crate::math::quat_from_rpy;
use dyad_dsl::Instance;
use dyad_dsl::model::{Shape, values};
use dyad_trace::Layout;
use foxglove::messages::SceneEntity;
use mcap::records::MessageHeader;
use std::collections::BTreeMap;
use std::io::{Seek, Write};

/// The colour of the planned path on `/robot/plan`.
const PLAN_COLOR: [f64; 4] = [0.2, 0.55, 1.0, 0.9];

/// Records one run into an MCAP writer.
pub struct Recorder<W: Write + Seek> {
    pub(super) writer: mcap::Writer<W>,
    pub(super) channels: Vec<Option<Channel>>,
    pub(super) cols: Cols,
    pub(super) dt_ns: u64,
    pub(super) scene_every: u64,
    pub(super) flush_every: u64,
    /// The message being written (reused: a tick allocates no payload buffer).
    pub(super) buf: Vec<u8>,
    /// The messages every tick writes, reused likewise.
    pub(super) messages: super::topics::Messages,
    pub(super) goal_labels: Vec<String>,
    pub(super) role_labels: Vec<String>,
    pub(super) prediction_labels: Vec<String>,
    /// The scene's entities that never move (obstacles, targets), built once and restamped
    /// into every `/scene`.
    pub(super) static_obstacles: Vec<SceneEntity>,
    pub(super) static_targets: Vec<SceneEntity>,
    pub(super) object: Shape,
    /// Joint names and the first column of `robot.joints.q`, `.qd`, `.tau`.
    pub(super) joints: Option<(Vec<String>, [usize; 3])>,
    /// The previous tick's joint velocities (for the acceleration).
    pub(super) last_qd: Vec<f64>,
    pub(super) dt: f64,
    /// The role and classifier label of the tick before (`usize::MAX` before the first), so a
    /// switch and a new vote are logged on the tick they happen.
    pub(super) last_labels: (usize, usize),
    /// An articulated robot's links for `/tf` and `/scene` (`super::links`).
    pub(super) links: Option<super::links::Links>,
    /// Their `/scene` entities.
    pub(super) static_links: Vec<SceneEntity>,
    /// Role switches, intent changes and classifier votes as (time, level, line), written to
    /// `/log` at the end in time order with the verdicts' lines, so every channel's log times
    /// stay monotone in file order (docs/traces.md).
    pub(super) events: Vec<(u64, u8, String)>,
    /// `robot.tpgmm.attractor.x`, when the run has it.
    pub(super) attractor_col: Option<usize>,
    /// `robot.base.x` (then `.y`, `.heading`), for a robot that drives.
    pub(super) base_col: Option<usize>,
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
        let model = match &inst.teleop {
            Some(t) => t.guidance.primitives.as_ref(),
            None => inst.robot.controller.model_file(),
        };
        if let Some(m) = model {
            // The model the run used (a classifier, a TP-GMM, teleoperation primitives), byte
            // for byte (the instance names its SHA-256).
            writer.attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: CLASSIFIER.into(),
                media_type: "application/octet-stream".into(),
                data: std::borrow::Cow::Borrowed(&m.bytes),
            })?;
        }
        if let Some(m) = inst.teleop.as_ref().and_then(|t| t.guidance.intent.as_ref()) {
            // A teleoperation task's intent networks, byte for byte.
            writer.attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: super::INTENT.into(),
                media_type: "application/octet-stream".into(),
                data: std::borrow::Cow::Borrowed(&m.bytes),
            })?;
        }
        // A teleoperation task's arm is its `teleop.robot` (the placeholder robot is not drawn).
        let teleop = inst.teleop.is_some();
        let model = if teleop {
            dyad_dsl::model::RobotModel::Arm("panda")
        } else {
            inst.robot.model.clone()
        };
        let names: Vec<String> = crate::robots::joint_names(&model);
        let links = if teleop {
            None
        } else {
            super::links::Links::new(inst, layout)
        };
        let joints = match (
            layout.get("robot.joints.q.j1"),
            layout.get("robot.joints.qd.j1"),
            layout.get("robot.joints.tau.j1"),
        ) {
            (Some(q), Some(qd), Some(tau)) if names.len() == model.joints() => Some((names, [q, qd, tau])),
            _ => None,
        };
        let meshes = links.as_ref().and_then(|l| l.meshes());
        let mut channels = Vec::new();
        for (t, schema) in TOPICS {
            if (*t == "/robot/joint_states" && joints.is_none())
                || (*t == "/robot/meshes" && meshes.is_none())
                || *t == "/robot/plan"
                || (teleop && super::topics::CARRY_TOPICS.contains(t))
            {
                channels.push(None);
                continue;
            }
            let (encoding, data) = proto::schema(schema).ok_or(RecordError::Schema(schema))?;
            let sid = writer.add_schema(schema, encoding, &data)?;
            let mut cm = BTreeMap::new();
            cm.insert("source".to_string(), "sim".to_string());
            if *t == "/signals" {
                cm.insert("columns".to_string(), layout.names().join(";"));
            }
            let id = writer.add_channel(sid, t, encoding, &cm)?;
            channels.push(Some(Channel { id, seq: 0 }));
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
        let mut recorder = Recorder {
            writer,
            channels,
            cols,
            dt_ns,
            scene_every: ((rate / SCENE_RATE).round() as u64).max(1),
            flush_every: (rate.round() as u64).max(1),
            buf: Vec::with_capacity(4096),
            messages: super::topics::Messages::new(joints.as_ref().map_or(&[], |(n, _)| n.as_slice())),
            goal_labels: layout.labels.get("human.goal").cloned().unwrap_or_default(),
            role_labels: layout.labels.get("robot.role").cloned().unwrap_or_default(),
            prediction_labels: layout.labels.get("robot.prediction").cloned().unwrap_or_default(),
            static_obstacles: inst
                .environment
                .obstacles
                .iter()
                .map(|o| {
                    let (p, q) = (values(&o.at), quat(values(&o.rotation)));
                    body_entity(0, &format!("obstacle/{}", o.name), &o.shape, p, q, OBSTACLE_COLOR)
                })
                .collect(),
            static_targets: inst
                .environment
                .targets
                .iter()
                .map(|t| target_entity(0, &t.name, values(&t.at)))
                .collect(),
            object: inst.object.shape.clone(),
            last_qd: vec![0.0; joints.as_ref().map_or(0, |(n, _)| n.len())],
            joints,
            dt: dt_ns as f64 * 1e-9,
            last_labels: (usize::MAX, usize::MAX),
            events: Vec::new(),
            attractor_col: layout.get("robot.tpgmm.attractor.x"),
            base_col: layout.get("robot.base.x"),
            static_links: links
                .as_ref()
                .map(|l| l.entities())
                .unwrap_or_default()
                .into_iter()
                .chain(layout.get("robot.base.x").map(|_| super::scene::base_entity()))
                .collect(),
            links,
        };
        // The collision meshes, once, at t = 0.
        if let Some(m) = meshes {
            recorder.put(const { topic("/robot/meshes") }, 0, &m)?;
        }
        Ok(recorder)
    }

    /// Writes `m` on `topic` at `ns`.
    pub(super) fn put(&mut self, topic: usize, ns: u64, m: &impl prost::Message) -> Result<(), RecordError> {
        self.buf.clear();
        m.encode(&mut self.buf).map_err(|_| RecordError::Encode)?;
        self.emit(topic, ns)
    }

    pub(super) fn emit(&mut self, topic: usize, ns: u64) -> Result<(), RecordError> {
        let Some(ch) = self.channels.get_mut(topic).and_then(Option::as_mut) else {
            return Ok(());
        };
        let header = MessageHeader {
            channel_id: ch.id,
            sequence: ch.seq,
            log_time: ns,
            publish_time: ns,
        };
        ch.seq += 1;
        self.writer.write_to_known_channel(&header, &self.buf)?;
        Ok(())
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// Draws the path a planning controller planned from the start (`RunResult::planned_path`)
    /// on `/robot/plan`: one `foxglove.SceneUpdate` at t = 0 with the path as a line strip, so
    /// Foxglove shows it for the whole run (an entity of lifetime 0 stays until replaced).
    /// Called once, after the run and before [`Recorder::finish`]; the channel is added then.
    pub fn draw_plan(&mut self, path: &crate::PlannedPath) -> Result<(), RecordError> {
        const TOPIC: usize = const { topic("/robot/plan") };
        if self.channels[TOPIC].is_none() {
            let schema = TOPICS[TOPIC].1;
            let (encoding, data) = proto::schema(schema).ok_or(RecordError::Schema(schema))?;
            let sid = self.writer.add_schema(schema, encoding, &data)?;
            let mut cm = BTreeMap::new();
            cm.insert("source".to_string(), "sim".to_string());
            let id = self.writer.add_channel(sid, TOPICS[TOPIC].0, encoding, &cm)?;
            self.channels[TOPIC] = Some(Channel { id, seq: 0 });
        }
        let mut e = proto::entity(0, "world", "robot/plan");
        e.lines.push(foxglove::messages::LinePrimitive {
            r#type: foxglove::messages::line_primitive::Type::LineStrip as i32,
            pose: proto::pose_of([0.0; 3], proto::IDENTITY),
            thickness: 0.01,
            scale_invariant: false,
            points: path
                .points
                .iter()
                .map(|p| foxglove::messages::Point3 {
                    x: p[0],
                    y: p[1],
                    z: p[2],
                })
                .collect(),
            color: proto::color_of(PLAN_COLOR),
            colors: Vec::new(),
            indices: Vec::new(),
        });
        let m = foxglove::messages::SceneUpdate {
            deletions: Vec::new(),
            entities: vec![e],
        };
        self.put(TOPIC, 0, &m)
    }

    /// One `/log` line (foxglove.Log) at `ns`: level 1 debug … 5 fatal.
    pub(super) fn log(&mut self, ns: u64, level: u8, message: &str) -> Result<(), RecordError> {
        let m = foxglove::messages::Log {
            timestamp: stamp(ns),
            level: level as i32,
            message: message.into(),
            name: "dyad".into(),
            file: String::new(),
            line: 0,
        };
        self.put(const { topic("/log") }, ns, &m)
    }

    /// Writes the verdicts, the bodies' robustness, the log and `dyad.result`, then finishes
    /// the file.
    pub fn finish(mut self, summary: &RunSummary, verdicts: &[VerdictRecord], end_ns: u64) -> Result<W, RecordError> {
        // Each verdict at its own time — the first violation, or where a holding property
        // came closest — so Foxglove's timeline shows it there; the run's end keeps the
        // summary (`run ended`, `dyad.result`).
        let at_ns = |at_s: f64| -> u64 {
            if at_s.is_finite() && at_s > 0.0 {
                ((at_s * 1e9).round() as u64).min(end_ns)
            } else {
                0
            }
        };
        // In time order (stable: ties keep the file's order), so the channel's log times are
        // monotone.
        let mut order: Vec<&VerdictRecord> = verdicts.iter().collect();
        order.sort_by_key(|v| at_ns(v.at_s));
        for v in order {
            let ns = at_ns(v.at_s);
            let m = proto::Verdict {
                timestamp: stamp(ns),
                property: v.name.clone(),
                kind: v.kind.clone(),
                holds: v.holds,
                robustness: v.robustness,
                at_s: v.at_s,
                window_cut: v.window_cut,
            };
            self.put(const { topic("/verdicts") }, ns, &m)?;
        }
        // Each body's robustness at the scene rate, in time order, so a plot shows it cross
        // zero where the verdict says.
        let ticks = verdicts.iter().map(|v| v.body.len()).max().unwrap_or(0);
        for k in (0..ticks).step_by(self.scene_every as usize) {
            let ns = k as u64 * self.dt_ns;
            if ns > end_ns {
                break;
            }
            for v in verdicts {
                if let Some(r) = v.body.get(k).filter(|r| r.is_finite()) {
                    let m = proto::Robustness {
                        timestamp: stamp(ns),
                        property: v.name.clone(),
                        kind: v.kind.clone(),
                        robustness: *r,
                    };
                    self.put(const { topic("/robustness") }, ns, &m)?;
                }
            }
        }
        let mut logs: Vec<(u64, u8, String)> = std::mem::take(&mut self.events);
        logs.extend(verdicts.iter().filter(|v| !v.holds).map(|v| {
            (
                at_ns(v.at_s),
                4,
                format!(
                    "{} `{}` violated (robustness {}) at t = {} s",
                    v.kind, v.name, v.robustness, v.at_s
                ),
            )
        }));
        if summary.fault {
            logs.push((end_ns, 5, summary.outcome.clone()));
        }
        logs.push((end_ns, 2, format!("run ended: {}", summary.outcome)));
        logs.sort_by_key(|l| l.0);
        for (ns, level, msg) in &logs {
            self.log(*ns, *level, msg)?;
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
