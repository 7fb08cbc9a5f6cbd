//! The signal vocabulary shared by the engine, the properties and the traces.
//!
//! This is the single list (its table: `docs/scenario-reference.md`, "Signals"): the engine publishes a column for every
//! entry that applies to the scenario, the formula checker resolves names against it, and the
//! trace writer takes topics and units from it. Vectors are 3-D even in planar scenarios; a
//! vector `v` is stored as the columns `v.x`, `v.y`, `v.z`.

use crate::units::Dim;

/// How a joint moves: about its axis or along it. It decides the units of the joint's
/// signals (rad, rad/s, N·m or m, m/s, N).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointMotion {
    /// About its axis.
    Revolute,
    /// Along its axis.
    Prismatic,
}

/// What a signal holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignalKind {
    /// One number per tick.
    Scalar,
    /// Three numbers per tick (`.x`, `.y`, `.z`).
    Vector,
    /// One label per tick, stored as its index.
    Enum(&'static [&'static str]),
    /// A label per tick whose labels are the scenario's target names (plus `none`).
    TargetEnum,
    /// 1 on the tick something happened, else 0.
    Event,
    /// 1 while something holds, else 0.
    Flag,
}

/// Which scenarios publish a signal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Availability {
    /// Every scenario, carrying or teleoperation (`t`).
    Everywhere,
    /// Every carrying scenario (not a teleoperation task, which publishes its own).
    Always,
    /// Only when the robot runs this controller kind (or one built on it).
    Controller(&'static [&'static str]),
}

/// One signal of the vocabulary.
#[derive(Clone, Copy, Debug)]
pub struct SignalSpec {
    /// Dotted, lower-case name.
    pub name: &'static str,
    /// What it holds.
    pub kind: SignalKind,
    /// Its unit.
    pub dim: Dim,
    /// Who publishes it.
    pub availability: Availability,
    /// One line of meaning.
    pub doc: &'static str,
}

/// What publishes a teleoperation task's signals, in place of a controller kind (a
/// teleoperation scenario's vocabulary and trace layout are built for this name).
pub const TELEOP: &str = "teleop";
/// Labels of `guidance.phase` (docs/algorithms.md §8.5).
pub const GUIDANCE_PHASES: &[&str] = &["idle", "guiding", "releasing", "broken"];
const TELEOPS: &[&str] = &[TELEOP];

/// Labels of `robot.role`.
pub const ROLES: &[&str] = &["follower", "proactive"];
/// Labels of `robot.prediction` (S3: WH = 1, CD = 2, CP = 3; `none` while no classifier runs).
pub const PREDICTIONS: &[&str] = &["none", "WH", "CD", "CP"];

const fn s(name: &'static str, kind: SignalKind, dim: Dim, doc: &'static str) -> SignalSpec {
    SignalSpec {
        name,
        kind,
        dim,
        availability: Availability::Always,
        doc,
    }
}

const fn c(
    name: &'static str,
    kind: SignalKind,
    dim: Dim,
    controllers: &'static [&'static str],
    doc: &'static str,
) -> SignalSpec {
    SignalSpec {
        name,
        kind,
        dim,
        availability: Availability::Controller(controllers),
        doc,
    }
}

use SignalKind::*;

const APF_USERS: &[&str] = &["apf", "conflict-resolver"];
const SNG_USERS: &[&str] = &["sng", "plan-init", "homotopy", "mcdm"];
const THMM_USERS: &[&str] = &["thmm", "plan-init", "homotopy", "mcdm"];
const S2_USERS: &[&str] = &["tp-gmm-attractor", "demonstrator"];

/// Every signal, in the order traces store them.
pub const SIGNALS: &[SignalSpec] = &[
    SignalSpec {
        name: "t",
        kind: Scalar,
        dim: Dim::TIME,
        availability: Availability::Everywhere,
        doc: "simulation time",
    },
    s(
        "object.pose",
        Vector,
        Dim::LENGTH,
        "position of the object's origin (world frame)",
    ),
    s("object.rpy", Vector, Dim::ANGLE, "roll, pitch and yaw of the object"),
    s("object.vel", Vector, Dim::VELOCITY, "linear velocity of the object"),
    s(
        "object.angvel",
        Vector,
        Dim::ANGULAR_VELOCITY,
        "angular velocity of the object",
    ),
    s(
        "human.force",
        Vector,
        Dim::FORCE,
        "force the human applies at the human grasp",
    ),
    s(
        "human.torque",
        Vector,
        Dim::TORQUE,
        "torque the human applies at the human grasp",
    ),
    s("human.hand", Vector, Dim::LENGTH, "position of the human grasp"),
    s(
        "human.goal",
        TargetEnum,
        Dim::NONE,
        "the target the human is heading for",
    ),
    s(
        "human.intent_changed",
        Event,
        Dim::NONE,
        "the tick the human's intent entry fired",
    ),
    s("human.grasping", Flag, Dim::NONE, "the human holds the object"),
    s(
        "robot.wrench.force",
        Vector,
        Dim::FORCE,
        "the robot's wrist F/T force reading",
    ),
    s(
        "robot.wrench.torque",
        Vector,
        Dim::TORQUE,
        "the robot's wrist F/T torque reading",
    ),
    s("robot.ee.pose", Vector, Dim::LENGTH, "end-effector position"),
    s("robot.ee.vel", Vector, Dim::VELOCITY, "end-effector velocity"),
    s(
        "robot.limits.margin",
        Scalar,
        Dim::NONE,
        "smallest distance to a limit as a fraction of it, 1 far and 0 at the limit: an arm's joint positions (of half their range), velocities and torques; a cartesian robot's speed and reach",
    ),
    s(
        "robot.command",
        Vector,
        Dim::FORCE,
        "the controller's force input to the plant",
    ),
    s("robot.role", Enum(ROLES), Dim::NONE, "the robot's role"),
    s(
        "robot.prediction",
        Enum(PREDICTIONS),
        Dim::NONE,
        "the interaction classifier's voted output",
    ),
    s(
        "robot.has_target",
        Flag,
        Dim::NONE,
        "the controller has a target to pull toward",
    ),
    s(
        "robot.target_estimate",
        Vector,
        Dim::LENGTH,
        "the target the controller pulls toward",
    ),
    c(
        "robot.apf.force",
        Vector,
        Dim::FORCE,
        APF_USERS,
        "the attractive potential-field force F_ATT",
    ),
    c(
        "robot.apf.scale",
        Scalar,
        Dim::NONE,
        APF_USERS,
        "role scale s of F_ATT (1 proactive, 0 follower)",
    ),
    c(
        "robot.resolver.settled",
        Flag,
        Dim::NONE,
        &["conflict-resolver"],
        "the force direction has settled",
    ),
    c(
        "robot.sng.ball",
        Scalar,
        Dim::NONE,
        SNG_USERS,
        "index of the SNG ball in use",
    ),
    c(
        "robot.sng.cost",
        Scalar,
        Dim::LENGTH,
        SNG_USERS,
        "cost-to-go of the SNG ball in use",
    ),
    c(
        "robot.sng.path_clearance",
        Scalar,
        Dim::LENGTH,
        SNG_USERS,
        "smallest clearance along the plan's own path from the start (k(x), u_h = 0)",
    ),
    c(
        "robot.load_force",
        Scalar,
        Dim::FORCE,
        S2_USERS,
        "the robot's press on the load: its wrist force along the grasp's inward direction (S2's force constraint)",
    ),
    c(
        "robot.tpgmm.attractor",
        Vector,
        Dim::LENGTH,
        &["tp-gmm-attractor"],
        "the attractor ŷ that GMR on time gives for this run's frames (S2 eq. 5)",
    ),
    c(
        "robot.tpgmm.spread",
        Vector,
        Dim::LENGTH,
        &["tp-gmm-attractor"],
        "the standard deviation per axis of GMR's covariance Σ̂ (seed or exact mode)",
    ),
    c(
        "robot.thmm.certainty",
        Scalar,
        Dim::NONE,
        THMM_USERS,
        "certainty γ of the tHMM state estimate",
    ),
    c(
        "robot.thmm.state",
        Scalar,
        Dim::NONE,
        THMM_USERS,
        "Viterbi state of the tHMM",
    ),
    c(
        "device.stylus",
        Vector,
        Dim::LENGTH,
        TELEOPS,
        "the stylus tip (device frame, m from the workspace centre)",
    ),
    c(
        "device.command",
        Vector,
        Dim::FORCE,
        TELEOPS,
        "the feedback commanded to the stylus (S4 eq. 1), before the device saturates it",
    ),
    c(
        "device.force",
        Vector,
        Dim::FORCE,
        TELEOPS,
        "the force the stylus renders (the command saturated at the device's limit)",
    ),
    c(
        "operator.force",
        Vector,
        Dim::FORCE,
        TELEOPS,
        "the operator's hand force on the stylus",
    ),
    c(
        "operator.goal",
        TargetEnum,
        Dim::NONE,
        TELEOPS,
        "the object or tray the operator is heading for",
    ),
    c(
        "operator.changed",
        Event,
        Dim::NONE,
        TELEOPS,
        "the tick the operator changed their mind",
    ),
    c(
        "guidance.force",
        Vector,
        Dim::FORCE,
        TELEOPS,
        "the guidance force F = k·max(N − r, 0)·(s_{t+1} − s_t), smoothed",
    ),
    c(
        "guidance.phase",
        Enum(GUIDANCE_PHASES),
        Dim::NONE,
        TELEOPS,
        "why the guidance is what it is: idle, guiding, releasing or broken",
    ),
    c(
        "guidance.intent",
        TargetEnum,
        Dim::NONE,
        TELEOPS,
        "the object or tray the guidance pulls toward (none when it does not)",
    ),
    c(
        "guidance.against",
        Flag,
        Dim::NONE,
        TELEOPS,
        "the guidance is guiding toward something other than the operator's goal (not its release's decaying tail)",
    ),
    c(
        "guidance.compared",
        Flag,
        Dim::NONE,
        TELEOPS,
        "an intent network's answer is set against the exact oracle's (away from trajectory overlaps)",
    ),
    c(
        "guidance.agrees",
        Flag,
        Dim::NONE,
        TELEOPS,
        "compared, and the network named the oracle's candidate",
    ),
    c(
        "remote.tool",
        Vector,
        Dim::LENGTH,
        TELEOPS,
        "the remote gripper's grasp point (world)",
    ),
    c(
        "remote.contact",
        Vector,
        Dim::FORCE,
        TELEOPS,
        "F_eff, the normal contact forces on the gripper and the held object",
    ),
    c(
        "remote.holding",
        Flag,
        Dim::NONE,
        TELEOPS,
        "the gripper holds an object",
    ),
    c(
        "remote.attempts",
        Scalar,
        Dim::NONE,
        TELEOPS,
        "grasp attempts so far (every close counts)",
    ),
    c("remote.placed", Scalar, Dim::NONE, TELEOPS, "objects resting in a tray"),
    c(
        "remote.sorted",
        Scalar,
        Dim::NONE,
        TELEOPS,
        "objects resting in the tray of their colour",
    ),
    c(
        "remote.dropped",
        Scalar,
        Dim::NONE,
        TELEOPS,
        "objects that were held and now rest outside every tray",
    ),
    c(
        "remote.table_clearance",
        Scalar,
        Dim::LENGTH,
        TELEOPS,
        "height of the arm's lowest point (fingertips or link) above the table top",
    ),
];

/// Per-joint signals of articulated robots: `BASE.j1` … `BASE.jN`, root to end effector,
/// with their dimension for a revolute and for a prismatic joint.
pub const JOINT_SIGNALS: &[(&str, Dim, Dim, &str)] = &[
    ("robot.joints.q", Dim::ANGLE, Dim::LENGTH, "joint position"),
    (
        "robot.joints.qd",
        Dim::ANGULAR_VELOCITY,
        Dim::VELOCITY,
        "joint velocity",
    ),
    (
        "robot.joints.tau",
        Dim::TORQUE,
        Dim::FORCE,
        "motor torque (force, for a prismatic joint)",
    ),
];

/// Scalar signals only a robot with a body (links or a base) publishes, with their
/// dimension.
pub const BODY_SIGNALS: &[(&str, Dim, &str)] = &[(
    "robot.clearance",
    Dim::LENGTH,
    "smallest signed distance from the robot's body to an obstacle: an arm's link collision shapes beyond its first joint, a base's body (negative inside one; +inf without collision shapes)",
)];

/// Scalar signals only a robot that drives on the floor publishes (`telepresence`), with
/// their dimension: where its base is, so a trace can draw it and a formula can ask where
/// it stands (S1's approach to a group).
pub const BASE_SIGNALS: &[(&str, Dim, &str)] = &[
    (
        "robot.base.x",
        Dim::LENGTH,
        "the base's position on the floor, x: its axle's midpoint",
    ),
    (
        "robot.base.y",
        Dim::LENGTH,
        "the base's position on the floor, y: its axle's midpoint",
    ),
    (
        "robot.base.heading",
        Dim::ANGLE,
        "the base's heading, from +x toward +y (not wrapped: a base that turns twice reads 4π)",
    ),
];

/// The column of joint `i` (1-based) of a per-joint signal.
pub fn joint_column(base: &str, i: usize) -> String {
    format!("{base}.j{i}")
}

/// The per-joint signal and its dimension that `name` is, for a robot whose movable joints
/// move as `joints` says.
pub fn joint_signal(name: &str, joints: &[JointMotion]) -> Option<Dim> {
    let (base, j) = name.rsplit_once(".j")?;
    let i: usize = j.parse().ok()?;
    let spec = JOINT_SIGNALS.iter().find(|(b, _, _, _)| *b == base)?;
    // Only the column's own spelling (`j3`, not `j03` or `j+3`): the name is the column.
    let motion = joints.get(i.checked_sub(1)?)?;
    (joint_column(base, i) == name).then_some(match motion {
        JointMotion::Revolute => spec.1,
        JointMotion::Prismatic => spec.2,
    })
}

/// Looks a signal up by name.
pub fn signal(name: &str) -> Option<&'static SignalSpec> {
    SIGNALS.iter().find(|s| s.name == name)
}

impl SignalSpec {
    /// Whether a scenario whose robot runs `controller` publishes this signal.
    pub fn available_for(&self, controller: &str) -> bool {
        match self.availability {
            Availability::Everywhere => true,
            Availability::Always => controller != TELEOP,
            Availability::Controller(list) => list.contains(&controller),
        }
    }
}

/// Bodies that `dist(…)` and `clearance(…)` accept besides targets and obstacles, with the
/// vector signal that gives their position.
pub const BODIES: &[(&str, &str)] = &[
    ("object", "object.pose"),
    ("robot.ee", "robot.ee.pose"),
    ("human.hand", "human.hand"),
];

/// A body whose position the engine knows at every tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Body {
    /// The manipulated object (its origin).
    Object,
    /// The robot's end effector.
    RobotEe,
    /// The human's grasp point.
    HumanHand,
}

impl Body {
    /// The body named `name` in a formula (`object`, `robot.ee`, `human.hand`).
    pub fn named(name: &str) -> Option<Body> {
        match name {
            "object" => Some(Body::Object),
            "robot.ee" => Some(Body::RobotEe),
            "human.hand" => Some(Body::HumanHand),
            _ => None,
        }
    }

    /// Its name in a formula.
    pub fn name(self) -> &'static str {
        match self {
            Body::Object => "object",
            Body::RobotEe => "robot.ee",
            Body::HumanHand => "human.hand",
        }
    }
}

/// A point `dist(…)` measures from: a body, or a named target of the scenario.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Point {
    /// A moving body.
    Body(Body),
    /// A target of `environment.targets`, by name.
    Target(String),
}

impl Point {
    /// Its name in a formula.
    pub fn name(&self) -> &str {
        match self {
            Point::Body(b) => b.name(),
            Point::Target(t) => t,
        }
    }
}

/// A quantity the engine computes from the instance's geometry and publishes as a *derived
/// column* (the monitor only ever reads columns).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Derived {
    /// `dist(a, b)`: the distance between two points (m).
    Dist(Point, Point),
    /// `clearance(body)`: the body's signed distance to the nearest obstacle (m; negative
    /// inside one).
    Clearance(Body),
}

impl Derived {
    /// The column that holds it, named by its canonical text: `dist(object,B)`,
    /// `clearance(object)` (the trace layout's names).
    pub fn column(&self) -> String {
        match self {
            Derived::Dist(a, b) => format!("dist({},{})", a.name(), b.name()),
            Derived::Clearance(b) => format!("clearance({})", b.name()),
        }
    }
}

impl std::fmt::Display for Derived {
    /// As a formula writes it: `dist(object, B)`, `clearance(object)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Derived::Dist(a, b) => write!(f, "dist({}, {})", a.name(), b.name()),
            Derived::Clearance(b) => write!(f, "clearance({})", b.name()),
        }
    }
}

/// Component suffixes of vector signals.
pub const COMPONENTS: &[&str] = &["x", "y", "z"];
