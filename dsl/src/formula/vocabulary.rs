//! The names a formula may use: signals (filtered by the scenario's controller and robot),
//! bodies and targets.

use crate::signals::{self, BODIES, SignalKind};
use crate::units::Dim;

/// What a signal name means to the formula checker.
#[derive(Clone, Debug, PartialEq)]
pub enum NameInfo {
    /// A scalar column with its dimension (`None`: unknown, e.g. a CSV column).
    Scalar(Option<Dim>),
    /// A 3-vector signal.
    Vector(Dim),
    /// An enum signal with its labels.
    Enum(Vec<String>),
    /// A 0/1 signal (event or flag).
    Indicator,
}

/// The names a formula may use.
pub trait Vocabulary {
    /// What `name` is, if it is a signal.
    fn signal(&self, name: &str) -> Option<NameInfo>;
    /// Every signal name (for "did you mean").
    fn signal_names(&self) -> Vec<String>;
    /// Whether `name` is a point that `dist`/`clearance` accept (body or target).
    fn is_point(&self, name: &str) -> bool;
    /// Whether `name` is a body `clearance` accepts.
    fn is_body(&self, name: &str) -> bool;
    /// Every point name.
    fn point_names(&self) -> Vec<String>;
}

/// The vocabulary of a scenario: the signal list filtered by controller, plus its targets.
#[derive(Clone, Debug)]
pub struct ScenarioVocabulary {
    controller: String,
    targets: Vec<String>,
    obstacles: Vec<String>,
    joints: Vec<crate::signals::JointMotion>,
    /// Whether the robot has a body (`BODY_SIGNALS`).
    body: bool,
    /// Whether it drives on the floor (`BASE_SIGNALS`).
    base: bool,
}

impl ScenarioVocabulary {
    /// Vocabulary for a scenario whose robot runs `controller`, with these targets and
    /// obstacles.
    pub fn for_controller(controller: &str, targets: &[&str], obstacles: &[&str]) -> ScenarioVocabulary {
        ScenarioVocabulary {
            controller: controller.to_string(),
            targets: targets.iter().map(|s| s.to_string()).collect(),
            obstacles: obstacles.iter().map(|s| s.to_string()).collect(),
            joints: Vec::new(),
            body: false,
            base: false,
        }
    }

    /// The same vocabulary for a robot whose movable joints move as `joints` says (its
    /// per-joint signals `robot.joints.q.j1` …, in rad or m).
    pub fn with_joints(mut self, joints: &[crate::signals::JointMotion]) -> ScenarioVocabulary {
        self.joints = joints.to_vec();
        self.body |= !joints.is_empty();
        self
    }

    /// Whether this is a teleoperation task's vocabulary (`signals::TELEOP`): its own
    /// signals and the arm's joints, no bodies, no derived distances.
    fn teleop(&self) -> bool {
        self.controller == signals::TELEOP
    }

    /// The vocabulary of a robot that has a body even without joints (a mobile base).
    pub fn with_body(mut self, body: bool) -> ScenarioVocabulary {
        self.body |= body;
        self
    }

    /// The vocabulary of a robot that drives on the floor (`robot.base.*`); it has a body.
    pub fn with_base(mut self, base: bool) -> ScenarioVocabulary {
        self.base |= base;
        self.body |= base;
        self
    }
}

impl Vocabulary for ScenarioVocabulary {
    fn signal(&self, name: &str) -> Option<NameInfo> {
        if let Some(d) = signals::joint_signal(name, &self.joints) {
            return Some(NameInfo::Scalar(Some(d)));
        }
        if let Some((_, d, _)) = signals::BODY_SIGNALS.iter().find(|(n, _, _)| *n == name)
            && self.body
            && !self.teleop()
        {
            return Some(NameInfo::Scalar(Some(*d)));
        }
        if let Some((_, d, _)) = signals::BASE_SIGNALS.iter().find(|(n, _, _)| *n == name)
            && self.base
        {
            return Some(NameInfo::Scalar(Some(*d)));
        }
        let spec = signals::signal(name).filter(|s| s.available_for(&self.controller))?;
        Some(match spec.kind {
            SignalKind::Scalar => NameInfo::Scalar(Some(spec.dim)),
            SignalKind::Vector => NameInfo::Vector(spec.dim),
            SignalKind::Enum(labels) => NameInfo::Enum(labels.iter().map(|s| s.to_string()).collect()),
            SignalKind::TargetEnum => NameInfo::Enum(target_labels(&self.targets)),
            SignalKind::Event | SignalKind::Flag => NameInfo::Indicator,
        })
    }
    fn signal_names(&self) -> Vec<String> {
        signals::SIGNALS
            .iter()
            .filter(|s| s.available_for(&self.controller))
            .map(|s| s.name.to_string())
            .chain(
                signals::JOINT_SIGNALS
                    .iter()
                    .flat_map(|(b, _, _, _)| (1..=self.joints.len()).map(move |i| signals::joint_column(b, i))),
            )
            .chain(
                signals::BODY_SIGNALS
                    .iter()
                    .filter(|_| self.body && !self.teleop())
                    .map(|(n, _, _)| n.to_string()),
            )
            .chain(
                signals::BASE_SIGNALS
                    .iter()
                    .filter(|_| self.base)
                    .map(|(n, _, _)| n.to_string()),
            )
            .collect()
    }
    fn is_point(&self, name: &str) -> bool {
        // A teleoperation task has no carried object and no targets to measure against.
        !self.teleop() && (BODIES.iter().any(|(b, _)| *b == name) || self.targets.iter().any(|t| t == name))
    }
    fn is_body(&self, name: &str) -> bool {
        !self.teleop() && name == "object"
    }
    fn point_names(&self) -> Vec<String> {
        if self.teleop() {
            return Vec::new();
        }
        let mut v: Vec<String> = BODIES.iter().map(|(b, _)| b.to_string()).collect();
        v.extend(self.targets.iter().cloned());
        v.extend(self.obstacles.iter().cloned());
        v
    }
}

/// Labels of `human.goal`: `none`, then the targets in name order.
pub fn target_labels(targets: &[String]) -> Vec<String> {
    let mut v = vec!["none".to_string()];
    v.extend(targets.iter().cloned());
    v
}
