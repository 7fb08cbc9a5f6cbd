//! The topics a recording writes and each tick's messages on them (`/signals`, poses,
//! wrenches, role, prediction, intent, command, joint states).

use super::proto::{self, IDENTITY, quat, stamp, v3};
use super::{RecordError, Recorder};
use crate::math::quat_from_rpy;
use foxglove::messages::{JointState, JointStates, Pose, PoseInFrame};
use std::io::{Seek, Write};

/// A topic's channel in the file (`None` in the recorder's list: the topic does not apply to
/// this run and has no channel).
pub(super) struct Channel {
    pub(super) id: u16,
    pub(super) seq: u32,
}

/// Column indices the topics read.
#[derive(Clone, Copy)]
pub(super) struct Cols {
    pub(super) pose: usize,
    pub(super) rpy: usize,
    pub(super) ee: usize,
    pub(super) hforce: usize,
    pub(super) htorque: usize,
    pub(super) hand: usize,
    pub(super) wforce: usize,
    pub(super) wtorque: usize,
    pub(super) role: usize,
    pub(super) prediction: usize,
    pub(super) goal: usize,
    pub(super) changed: usize,
    pub(super) grasping: usize,
    pub(super) command: usize,
}

pub(super) const TOPICS: &[(&str, &str)] = &[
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
    ("/robustness", "dyad.Robustness"),
    // Last, and only where they apply, so every other topic keeps its channel id: an
    // articulated robot's joints, and the collision meshes of a robot that has them (one
    // message at t = 0: Foxglove keeps entities of lifetime 0, and a seek reads the topic's
    // last message before it).
    ("/robot/joint_states", "foxglove.JointStates"),
    ("/robot/meshes", "foxglove.SceneUpdate"),
    // A planning controller's path from the start, once at t = 0 (written when the run has
    // one, so its channel is added then).
    ("/robot/plan", "foxglove.SceneUpdate"),
];

/// The topics of a carrying task's object, partners and scene, which a teleoperation
/// task's recording leaves out (its signals are on `/signals`, its arm on
/// `/robot/joint_states`).
pub(super) const CARRY_TOPICS: &[&str] = &[
    "/object/pose",
    "/robot/ee",
    "/human/wrench",
    "/robot/wrench",
    "/robot/role",
    "/robot/prediction",
    "/human/intent",
    "/robot/command",
    "/tf",
    "/scene",
];

/// The index of `name` in [`TOPICS`]. Called in `const` blocks, so the tick does no string
/// search and a misspelt topic does not compile.
pub(super) const fn topic(name: &str) -> usize {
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

impl<W: Write + Seek> Recorder<W> {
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
        // Events on the tick they happen (the run's first tick sets the state, it is no event).
        let mut events: Vec<String> = Vec::new();
        let (last_r, last_p) = self.last_labels;
        if last_r != usize::MAX && ri != last_r {
            events.push(format!(
                "role: {} → {}",
                roles.get(last_r).map_or("?", String::as_str),
                roles.get(ri).map_or("?", String::as_str)
            ));
        }
        if last_p != usize::MAX && pi != last_p && pi != 0 {
            events.push(format!(
                "classifier vote: {}",
                predictions.get(pi).map_or("?", String::as_str)
            ));
        }
        if row[self.cols.changed] == 1.0 {
            let goal = goals.get(gi).map_or("", String::as_str);
            events.push(if row[self.cols.grasping] == 1.0 {
                format!("intent changed: goal {goal}")
            } else {
                format!("intent changed: goal {goal}, let go")
            });
        }
        self.last_labels = (ri, pi);
        self.role_labels = roles;
        self.prediction_labels = predictions;
        self.goal_labels = goals;
        r?;
        // Kept for the end: `/log` is written in time order with the verdicts' lines.
        self.events.extend(events.into_iter().map(|e| (ns, 2, e)));
        Ok(())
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
        let (changed, grasping) = (row[c.changed] == 1.0, row[c.grasping] == 1.0);
        // The tick's messages are kept between ticks and only their values change, so a tick
        // allocates nothing (moved out so they can be encoded while the writer is borrowed).
        let mut m = std::mem::take(&mut self.messages);
        let r = self.tick_messages(&mut m, ns, row, q, labels, [changed, grasping]);
        self.messages = m;
        r?;
        if k.is_multiple_of(self.scene_every) {
            self.tf(ns, row, pose, q, ee, hand)?;
            let attractor = self.attractor_col.map(|a| [row[a], row[a + 1], row[a + 2]]);
            self.scene(ns, pose, q, hand, hf, ee, wf, labels[0], attractor)?;
        }
        if k > 0 && k.is_multiple_of(self.flush_every) {
            self.writer.flush()?;
        }
        Ok(())
    }
}

/// The messages every tick writes, kept between ticks (frame ids set once).
#[derive(Default)]
pub(super) struct Messages {
    signals: proto::Signals,
    poses: [PoseInFrame; 2],
    wrenches: [proto::Wrench; 2],
    labels: [proto::Labelled; 2],
    intent: proto::Intent,
    command: proto::Vector3Stamped,
    joints: JointStates,
}

impl Messages {
    /// The set for a run: frame ids, and one joint state per named joint.
    pub(super) fn new(joint_names: &[String]) -> Messages {
        let mut m = Messages::default();
        for p in &mut m.poses {
            p.frame_id = "world".into();
        }
        for (w, frame) in m.wrenches.iter_mut().zip(["human_hand", "robot_ee"]) {
            w.frame_id = frame.into();
        }
        m.command.frame_id = "world".into();
        m.joints.joints = joint_names
            .iter()
            .map(|n| JointState {
                name: n.clone(),
                ..Default::default()
            })
            .collect();
        m
    }
}

/// Sets `s` to `to` without allocating when it already holds it.
fn set(s: &mut String, to: &str) {
    if s != to {
        s.clear();
        s.push_str(to);
    }
}

impl<W: Write + Seek> Recorder<W> {
    #[allow(clippy::too_many_arguments)] // the tick's values, unpacked once
    fn tick_messages(
        &mut self,
        m: &mut Messages,
        ns: u64,
        row: &[f64],
        q: [f64; 4],
        labels: [&str; 3],
        [changed, grasping]: [bool; 2],
    ) -> Result<(), RecordError> {
        let c = self.cols;
        let at = stamp(ns);
        let col = |i: usize| v3([row[i], row[i + 1], row[i + 2]]);
        // /signals: values only, in the order of the channel's `columns` metadata (names
        // would triple a message that is written every tick).
        m.signals.timestamp = at;
        m.signals.values.clear();
        m.signals.values.extend_from_slice(row);
        self.put(const { topic("/signals") }, ns, &m.signals)?;
        for (p, (t, i, o)) in m.poses.iter_mut().zip([
            (const { topic("/object/pose") }, c.pose, q),
            (const { topic("/robot/ee") }, c.ee, IDENTITY),
        ]) {
            p.timestamp = at;
            p.pose = Some(Pose {
                position: col(i),
                orientation: Some(quat(o)),
            });
            self.put(t, ns, p)?;
        }
        for (w, (t, f, tq)) in m.wrenches.iter_mut().zip([
            (const { topic("/human/wrench") }, c.hforce, c.htorque),
            (const { topic("/robot/wrench") }, c.wforce, c.wtorque),
        ]) {
            w.timestamp = at;
            w.force = col(f);
            w.torque = col(tq);
            self.put(t, ns, w)?;
        }
        let [role, prediction, goal] = labels;
        for (l, (t, label, i)) in m.labels.iter_mut().zip([
            (const { topic("/robot/role") }, role, c.role),
            (const { topic("/robot/prediction") }, prediction, c.prediction),
        ]) {
            l.timestamp = at;
            set(&mut l.label, label);
            l.index = row[i];
            self.put(t, ns, l)?;
        }
        m.intent.timestamp = at;
        set(&mut m.intent.goal, goal);
        (m.intent.changed, m.intent.grasping) = (changed, grasping);
        self.put(const { topic("/human/intent") }, ns, &m.intent)?;
        m.command.timestamp = at;
        m.command.vector = col(c.command);
        self.put(const { topic("/robot/command") }, ns, &m.command)?;
        if let Some((_, [q, qd, tau])) = self.joints {
            m.joints.timestamp = at;
            for (i, j) in m.joints.joints.iter_mut().enumerate() {
                // The arm starts at rest, so the first tick's acceleration is its velocity's
                // change from zero.
                let acc = (row[qd + i] - self.last_qd[i]) / self.dt;
                self.last_qd[i] = row[qd + i];
                j.position = Some(row[q + i]);
                j.velocity = Some(row[qd + i]);
                j.acceleration = Some(acc);
                j.effort = Some(row[tau + i]);
            }
            self.put(const { topic("/robot/joint_states") }, ns, &m.joints)?;
        }
        Ok(())
    }
}
