//! The typed scenario: SI quantities, every value with its source span.
//!
//! A [`Scenario`] may hold distributions (it is then a *family*); an [`crate::Instance`] is a
//! scenario whose every parameter is fixed. Both share these types: a [`Num`] is either fixed
//! or a [`Dist`], and [`Num::value`] gives the fixed value (for a distribution, its nominal
//! value: the midpoint, or the first choice).

pub use crate::grasp::{Grasp, RawGrasp};
pub use crate::signals::JointMotion;
pub use crate::timeline::{Action, IntentEntry, RawIntent, RawRoute, Route, Trigger};
pub use crate::values::*;

use crate::formula::Formula;
use crate::params::Field;
use crate::params::kinds::Word;
use crate::source::Span;
use crate::units::Dim;
use crate::{block, block_enum, word_param};

/// A shape; sizes in metres.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Full edge lengths.
    Box(Vec3),
    /// Radius.
    Sphere(Num),
    /// Radius and height (axis z).
    Cylinder {
        /// Radius.
        radius: Num,
        /// Height.
        height: Num,
    },
    /// Radius and height of the straight part (axis z).
    Capsule {
        /// Radius.
        radius: Num,
        /// Height.
        height: Num,
    },
}

/// A static obstacle.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Unique name.
    pub name: String,
    /// Shape.
    pub shape: Shape,
    /// Centre (m).
    pub at: Vec3,
    /// Roll, pitch, yaw (rad).
    pub rotation: Vec3,
    /// Where it was written.
    pub span: Span,
}

/// A named place.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// Name.
    pub name: String,
    /// Position (m).
    pub at: Vec3,
}

/// The world.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// Gravity (m/s²).
    pub gravity: Vec3,
    /// Obstacles, in file order.
    pub obstacles: Vec<Obstacle>,
    /// Targets, in name order.
    pub targets: Vec<Target>,
}

impl Environment {
    /// The target with this name.
    pub fn target(&self, name: &str) -> Option<&Target> {
        self.targets.iter().find(|t| t.name == name)
    }
}

/// The manipulated object.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Shape.
    pub shape: Shape,
    /// Mass (kg).
    pub mass: Num,
    /// Start position (m).
    pub at: Vec3,
    /// Start roll, pitch, yaw (rad).
    pub rotation: Vec3,
    /// Named grasp points (object frame, m), in name order.
    pub grasps: Vec<(String, Vec3)>,
}

/// Human partner models, as `partners.human.model` names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HumanModel {
    /// Executes the intent timeline with a minimum-jerk reference, grip impedance, dead time,
    /// saturation and Ornstein–Uhlenbeck noise.
    IntentDriven,
    /// The same timeline and grip with the mechanisms of docs/human-models.md: variability
    /// from trial to trial, signal-dependent noise, insisting and parking, adaptation across
    /// trials, task-dependent impedance, ex-Gaussian reaction times.
    Person,
}

impl Word for HumanModel {
    const WORDS: &'static [(&'static str, HumanModel)] = &[
        ("intent-driven", HumanModel::IntentDriven),
        ("person", HumanModel::Person),
    ];
    const WHAT: &'static str = "human model";
    const DEFAULT: Option<HumanModel> = None;
    const HELP: Option<&'static str> = Some("the human models are intent-driven and person (docs/human-models.md)");
}

word_param!(HumanModel);

block! {
    /// Seeded force noise of the human: an Ornstein–Uhlenbeck process per axis.
    pub struct Noise / RawNoise {
        /// The stationary standard deviation per axis.
        force: Num = Field::num("the noise level", Dim::FORCE).default(0.3, "[DECISION]").at_least(0.0).at_most(100.0),
        /// The correlation time.
        time_constant: Num = Field::num("the noise time constant", Dim::TIME).default(0.2, "[DECISION]").above(0.0).at_most(10.0),
        /// `person` only: signal-dependent noise, standard deviation per newton of the commanded
        /// force (Harris & Wolpert 1998; docs/human-models.md §2).
        per_force: Num = Field::num("the signal-dependent noise", Dim::NONE).default(0.03, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(1.0).unless_default(),
    }
}

block! {
    /// `person` only: how a person varies from trial to trial (docs/human-models.md §1).
    pub struct Variability / RawVariability {
        /// Standard deviation of each intermediate goal's horizontal offset, drawn per trial.
        via: Num = Field::num("the via-point scatter", Dim::LENGTH).default(0.01, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(1.0).unless_default(),
        /// Log-normal spread of the movement time, drawn per trial (≈ its coefficient of variation).
        time: Num = Field::num("the movement-time spread", Dim::NONE).default(0.10, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(1.0).unless_default(),
    }
}

block! {
    /// `person` only: raising effort while the goal is not reached, and ending a parked
    /// trial (docs/human-models.md §3).
    pub struct Insist / RawInsist {
        /// How fast effort rises while the object does not move toward the goal.
        rate: Num = Field::num("the effort escalation rate", Dim::FORCE_RATE).default(10.0, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(1e4).unless_default(),
        /// Time constant of relaxing once the object moves the person's way.
        relax: Num = Field::num("the effort relaxation time", Dim::TIME).default(0.5, "[DECISION] docs/human-models.md §7").above(0.0).at_most(60.0).unless_default(),
        /// Speed toward the goal below which the person counts as blocked.
        stall_speed: Num = Field::num("the stall speed", Dim::VELOCITY).default(0.01, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(10.0).unless_default(),
        /// How long the object stays parked before the person stops pushing.
        park_dwell: Num = Field::num("the parking dwell", Dim::TIME).default(2.0, "S3 §3.1.2").at_least(0.0).at_most(60.0).unless_default(),
    }
}

block! {
    /// `person` only: the two-state adaptation of the person's path across trials
    /// (Emken et al. 2007's form, Smith et al. 2006's values; docs/human-models.md §4).
    pub struct Adapt / RawAdapt {
        /// A_f, the fast state's retention per trial.
        retention_fast: Num = Field::num("the fast retention", Dim::NONE).default(0.92, "Smith et al. 2006").at_least(0.0).at_most(1.0).unless_default(),
        /// B_f, the fast state's learning rate per trial.
        gain_fast: Num = Field::num("the fast learning rate", Dim::NONE).default(0.03, "Smith et al. 2006").at_least(0.0).at_most(1.0).unless_default(),
        /// A_s, the slow state's retention per trial.
        retention_slow: Num = Field::num("the slow retention", Dim::NONE).default(0.996, "Smith et al. 2006").at_least(0.0).at_most(1.0).unless_default(),
        /// B_s, the slow state's learning rate per trial.
        gain_slow: Num = Field::num("the slow learning rate", Dim::NONE).default(0.004, "Smith et al. 2006").at_least(0.0).at_most(1.0).unless_default(),
    }
}

block! {
    /// `person` only: grip stiffness that grows with force and with co-contraction when
    /// the object moves unexpectedly (docs/human-models.md §5).
    pub struct Impedance / RawImpedance {
        /// Stiffness added per newton of the person's force (Tee et al. 2004's form).
        per_force: Num = Field::num("the stiffness per force", Dim::STIFFNESS_PER_FORCE).default(10.0, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(1e3).unless_default(),
        /// Stiffness factor of full co-contraction.
        cocontraction: Num = Field::num("the co-contraction factor", Dim::NONE).default(2.0, "[DECISION] docs/human-models.md §7").at_least(1.0).at_most(10.0).unless_default(),
        /// Velocity error that counts as unexpected motion.
        surprise: Num = Field::num("the surprise threshold", Dim::VELOCITY).default(0.05, "[DECISION] docs/human-models.md §7").above(0.0).at_most(10.0).unless_default(),
        /// Time constant of stiffening.
        rise: Num = Field::num("the stiffening time", Dim::TIME).default(0.05, "[DECISION] docs/human-models.md §7").above(0.0).at_most(10.0).unless_default(),
        /// Time constant of relaxing back.
        decay: Num = Field::num("the relaxing time", Dim::TIME).default(0.5, "[DECISION] docs/human-models.md §7").above(0.0).at_most(60.0).unless_default(),
    }
}

block! {
    /// `person` only: the reaction time's ex-Gaussian spread around `reaction_delay`
    /// (docs/human-models.md §6).
    pub struct Reaction / RawReaction {
        /// σ, the normal part's standard deviation.
        sigma: Num = Field::num("the reaction-time deviation", Dim::TIME).default(0.02, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(2.0).unless_default(),
        /// τ, the exponential tail's mean.
        tau: Num = Field::num("the reaction-time tail", Dim::TIME).default(0.05, "[DECISION] docs/human-models.md §7").at_least(0.0).at_most(2.0).unless_default(),
    }
}

block! {
    /// The human partner: the model, where it holds the object, its grip and its reaction,
    /// and the intent timeline it executes.
    pub struct Human / RawHuman {
        /// The human model (`intent-driven` or `person`).
        model: HumanModel = Field::name("the human model").required(),
        /// Where the human holds the object: a point in the object frame or a grasp name.
        grasp: Grasp = Field::name("human grasp").required(),
        /// Grip stiffness toward the minimum-jerk reference.
        stiffness: Num = Field::num("the human's grip stiffness", Dim::STIFFNESS).default(200.0, "[DECISION] a firm grip, ~6 N per 3 cm lag").at_least(0.0).at_most(1e5),
        /// Grip damping.
        damping: Num = Field::num("the human's grip damping", Dim::DAMPING).default(20.0, "[DECISION]").at_least(0.0).at_most(1e4),
        /// Dead time between an intent entry firing and the force responding.
        reaction_delay: Num = Field::num("the reaction delay", Dim::TIME).default(0.15, "simple visual reaction time").at_least(0.0).at_most(2.0),
        /// Saturation of the human force.
        max_force: Num = Field::num("the human's force limit", Dim::FORCE).default(50.0, "[DECISION]").above(0.0).at_most(1000.0),
        /// How hard the human presses the object toward its reference point while holding it
        /// (S2 §V: the load is carried by pressing its sides); `squeeze:` entries change it.
        squeeze: Num = crate::timeline::SQUEEZE.default(0.0, "none (S3's and S0's partners carry without pressing)").unless_default(),
        /// Mean speed of the minimum-jerk reference.
        speed: Num = Field::num("the human's speed", Dim::VELOCITY).default(0.1, "[DECISION] S3's tasks take seconds").above(0.0).at_most(5.0),
        /// Force noise.
        noise: Noise = Field::name("the force noise").source("the noise's own defaults"),
        /// `person`: variation from trial to trial.
        variability: Variability = Field::name("the person's variability").source("its own defaults").unless_default(),
        /// `person`: effort escalation and parking.
        insist: Insist = Field::name("the person's insistence").source("its own defaults").unless_default(),
        /// `person`: adaptation across trials.
        adapt: Adapt = Field::name("the person's adaptation").source("its own defaults").unless_default(),
        /// `person`: task-dependent grip impedance.
        impedance: Impedance = Field::name("the person's impedance").source("its own defaults").unless_default(),
        /// `person`: reaction-time distribution.
        reaction: Reaction = Field::name("the person's reaction times").source("its own defaults").unless_default(),
        /// The intent timeline.
        intent: Vec<IntentEntry> = Field::name("the human's intent timeline").required(),
        /// `person`: other routes through the task, one drawn per trial.
        routes: Vec<Route> = Field::name("the person's routes").source("none").unless_default(),
    }
}

/// Robot models.
#[derive(Clone, Debug, PartialEq)]
pub enum RobotModel {
    /// A free end-effector body with velocity, acceleration and workspace limits.
    Cartesian,
    /// A built-in articulated arm (`ur5`, `ur5e`, `panda`, `wam`): the engine's URDF model,
    /// a multibody with joint, velocity and torque limits.
    Arm(&'static str),
    /// `telepresence`: S1's differential-drive base, kinematic, holding the grasp on a
    /// handle ahead of its axle (no joints).
    Telepresence,
    /// The user's own URDF (`{ urdf: PATH, ee_link: NAME }`), read when the scenario is
    /// loaded: its text travels with the instance, so a run (and its replay) does not depend
    /// on the file staying as it was.
    Urdf(std::sync::Arc<UrdfModel>),
}

/// A user's URDF as the scenario loaded it. The DSL checks only what formulas depend on
/// (the file, its hash, the end-effector link, the movable joints between it and the root);
/// the engine builds the chain and refuses what it cannot simulate.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfModel {
    /// The file, absolute when the scenario has a folder (as written otherwise).
    pub path: String,
    /// The end-effector link.
    pub ee_link: String,
    /// The file's text.
    pub text: std::sync::Arc<str>,
    /// SHA-256 of the text, lowercase hex.
    pub sha256: String,
    /// Movable joints from the root to `ee_link`, root first (continuous ones count as
    /// revolute).
    pub motions: Vec<JointMotion>,
    /// The collision meshes the file names, as read (`crate::mesh`).
    pub meshes: Vec<crate::mesh::UrdfMesh>,
}

impl RobotModel {
    /// The name as written in a scenario.
    /// A user URDF is named `urdf`.
    pub fn name(&self) -> &'static str {
        match self {
            RobotModel::Cartesian => "cartesian",
            RobotModel::Telepresence => "telepresence",
            RobotModel::Arm(name) => name,
            RobotModel::Urdf(_) => "urdf",
        }
    }

    /// Whether the robot has a body that `robot.clearance` measures (links or a base):
    /// every model but `cartesian`.
    pub fn has_body(&self) -> bool {
        self.joints() > 0 || self.drives()
    }

    /// Whether the robot drives on the floor (`BASE_SIGNALS`: `telepresence`).
    pub fn drives(&self) -> bool {
        matches!(self, RobotModel::Telepresence)
    }

    /// Movable joints (0 for `cartesian`).
    pub fn joints(&self) -> usize {
        self.joint_motions().len()
    }

    /// How each movable joint moves, root first (empty for `cartesian`).
    pub fn joint_motions(&self) -> &[JointMotion] {
        match self {
            RobotModel::Urdf(u) => &u.motions,
            _ => arm_joints(self.name()),
        }
    }
}

/// Robot models this build knows.
pub const ROBOT_MODELS: &[&str] = &[
    "cartesian",
    "mobile-2x7",
    "panda",
    "telepresence",
    "thrusttube-2dof",
    "ur5",
    "ur5e",
    "wam",
];

const R: JointMotion = JointMotion::Revolute;
const P: JointMotion = JointMotion::Prismatic;

/// The movable joints of each built-in articulated model, which decide the per-joint
/// signals a formula may name and their units; the engine's tests check them against its
/// URDFs.
pub const ARM_JOINTS: &[(&str, &[JointMotion])] = &[
    // Base x, y, yaw, then the left arm's seven and the right arm's seven.
    ("mobile-2x7", &[P, P, R, R, R, R, R, R, R, R, R, R, R, R, R, R, R]),
    ("panda", &[R; 7]),
    ("thrusttube-2dof", &[P; 2]),
    ("ur5", &[R; 6]),
    ("ur5e", &[R; 6]),
    ("wam", &[R; 7]),
];

/// The movable joints of the robot model named `name` (none for `cartesian` or an unknown
/// name).
pub fn arm_joints(name: &str) -> &'static [JointMotion] {
    ARM_JOINTS.iter().find(|(n, _)| *n == name).map_or(&[], |(_, j)| j)
}

block! {
    /// S3's admittance plant: the end effector tracks V_REF = Y(s) F_T, Y(s) = K_A/(τ_A s + 1).
    pub struct AdmittanceParams / RawAdmittance {
        /// K_A, the admittance gain.
        gain: Num = Field::num("the admittance gain K_A", Dim::ADMITTANCE).default(0.0167, "S3").above(0.0).at_most(10.0),
        /// τ_A, the admittance time constant.
        time_constant: Num = Field::num("the admittance time constant τ_A", Dim::TIME).default(0.054, "S3").above(0.0).at_most(10.0),
    }
}

block! {
    /// S0's virtual plant: the object follows M ẍ + D ẋ = u_h + u_r; the robot renders it.
    pub struct VirtualParams / RawVirtual {
        /// M, the virtual mass.
        mass: Num = Field::num("the virtual mass M", Dim::MASS).default(100.0, "S0 Table I").above(0.0).at_most(1e4),
        /// D, the virtual damping.
        damping: Num = Field::num("the virtual damping D", Dim::DAMPING).default(400.0, "S0 Table I").at_least(0.0).at_most(1e5),
    }
}

block! {
    /// S2's operational-space plant: the end effector is a unit mass whose acceleration the
    /// controller commands (S2 eq. 1 under perfect dynamic decoupling); the human acts on it
    /// only through the load, which the controller reads at the wrist.
    pub struct OperationalParams / RawOperational {}
}

block_enum! {
    /// How the object and the robot move, selected by `mode:` (default from the controller:
    /// S0's methods move the virtual plant, S2's the operational one, the others the
    /// admittance).
    pub enum Plant / RawPlant, tag = "mode" {
        /// S3: the end effector tracks Y(s) = K_A/(τ_A s + 1) of the force on it.
        Admittance(AdmittanceParams) = "admittance",
        /// S0: the object follows M ẍ + D ẋ = u_h + u_r.
        Virtual(VirtualParams) = "virtual",
        /// S2: the end effector is a unit mass, ẍ = the controller's command.
        Operational(OperationalParams) = "operational",
    }
}

block! {
    /// Limits of the robot's end effector.
    pub struct Limits / RawLimits {
        /// The largest end-effector speed.
        velocity: Num = Field::num("the velocity limit", Dim::VELOCITY).default(1.0, "UR5 TCP, conservative").above(0.0).at_most(10.0),
        /// The largest end-effector acceleration.
        acceleration: Num = Field::num("the acceleration limit", Dim::ACCELERATION).default(5.0, "[DECISION]").above(0.0).at_most(100.0),
        /// The radius of the reachable sphere around the base.
        workspace: Num = Field::num("the workspace radius", Dim::LENGTH).default(0.85, "UR5 reach").above(0.0).at_most(10.0),
        /// The largest force the robot can apply at the gripper.
        force: Num = Field::num("the force limit", Dim::FORCE).default(150.0, "ISO/TS 15066's default transient limit for collaborative operation, within a UR5's capacity").above(0.0).at_most(10_000.0),
    }
}

/// Robot roles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// Follows the human force only.
    Follower,
    /// Adds its own force toward its target.
    Proactive,
}

impl Role {
    /// Index in [`crate::signals::ROLES`].
    pub fn index(self) -> u32 {
        match self {
            Role::Follower => 0,
            Role::Proactive => 1,
        }
    }
}

/// A scripted role switch.
#[derive(Clone, Debug, PartialEq)]
pub struct RoleEntry {
    /// When (s).
    pub at: Num,
    /// Role from then on.
    pub role: Role,
}

// The specs of the robot container's own fields (its blocks declare theirs).

/// The robot's base (m, world); default the origin.
pub const BASE: Field = Field::num("robot base", Dim::LENGTH)
    .default(0.0, "the origin")
    .at_least(-1000.0)
    .at_most(1000.0);
/// F/T sensor rate; default 125 Hz (S3).
pub const SENSOR_RATE: Field = Field::num("the sensor rate", Dim::FREQUENCY)
    .default(125.0, "S3")
    .at_least(1.0)
    .at_most(10_000.0);
/// The robot's grasp.
pub const ROBOT_GRASP: Field = Field::name("robot grasp").required();
/// The robot's limits (a block).
pub const LIMITS: Field = Field::name("the limits").source("the limits' own defaults");
/// The human (a block).
pub const HUMAN: Field = Field::name("the human").required();

/// The robot partner.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// Model.
    pub model: RobotModel,
    /// Grasp.
    pub grasp: Grasp,
    /// Base position (m).
    pub base: Vec3,
    /// Plant.
    pub plant: Plant,
    /// Limits.
    pub limits: Limits,
    /// F/T sensor rate (Hz).
    pub sensor_rate: Num,
    /// Controller.
    pub controller: crate::controllers::Controller,
    /// Where the controller was written.
    pub controller_span: Span,
    /// Scripted role switches, in file order.
    pub roles: Vec<RoleEntry>,
}

/// A named formula.
#[derive(Clone, Debug, PartialEq)]
pub struct Property {
    /// Unique name.
    pub name: String,
    /// Typed formula (a template's expansion).
    pub formula: Formula,
    /// The formula's text (a template's expansion).
    pub source: String,
    /// For `response_latency`: the trigger and the response, so the measured latency can be
    /// reported beside the robustness.
    pub latency: Option<(Formula, Formula)>,
    /// As written in the file (written back by `Instance::to_yaml`).
    pub raw: crate::templates::RawProperty,
    /// Where it was written.
    pub span: Span,
}

/// A validated scenario (a family when some parameter is a distribution).
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Identifier.
    pub id: String,
    /// Description.
    pub description: Option<String>,
    /// Simulated time (s).
    pub duration: Num,
    /// Control rate (Hz).
    pub rate: Num,
    /// Seed of the run's random streams.
    pub seed: u64,
    /// Trials in sequence (S0's repeated task).
    pub trials: Trials,
    /// The world.
    pub environment: Environment,
    /// The object (a carrying task; see [`Scenario::teleop`]).
    pub object: Object,
    /// The human (a carrying task).
    pub human: Human,
    /// The robot (a carrying task; a teleoperation task's arm is [`Scenario::teleop`]'s).
    pub robot: Robot,
    /// A teleoperation task (S4). When it is `Some`, the file had no `object` and no
    /// `partners`, and `object`, `human` and `robot` hold the inert placeholders of
    /// [`crate::validate`] that nothing of the teleoperation loop reads [DECISION: a task
    /// enum splitting the two kinds of scenario touches every reader of the carrying task's
    /// fields (≈190 places); it is deferred, and these fields are never written back for a
    /// teleoperation task].
    pub teleop: Option<Box<crate::teleop::Teleop>>,
    /// Assumptions.
    pub assume: Vec<Property>,
    /// Properties.
    pub properties: Vec<Property>,
}

/// How often the task is repeated: `training` unassisted trials, then `count` trials under
/// the controller (S0 §IV: five training trials, then five per condition).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Trials {
    /// Trials under the controller (≥ 1).
    pub count: u32,
    /// Unassisted trials before them.
    pub training: u32,
}

impl Trials {
    /// One trial, no training: an ordinary run.
    pub const SINGLE: Trials = Trials { count: 1, training: 0 };

    /// All trials.
    pub fn total(&self) -> u32 {
        self.count + self.training
    }

    /// Whether this is more than one ordinary run.
    pub fn is_multi(&self) -> bool {
        self.total() > 1
    }
}

impl Scenario {
    /// The same family with another human partner model (a study's or a training run's
    /// `--partner`): everything else, the human's parameters included, unchanged.
    pub fn with_human_model(&self, model: HumanModel) -> Scenario {
        let mut s = self.clone();
        s.human.model = model;
        s
    }

    /// Names of the targets, in order.
    pub fn target_names(&self) -> Vec<String> {
        if let Some(t) = &self.teleop {
            // What `operator.goal` and `guidance.intent` name: the objects, then the trays.
            return t.candidate_names();
        }
        self.environment.targets.iter().map(|t| t.name.clone()).collect()
    }
}
