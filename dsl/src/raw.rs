//! The file format as serde reads it: loose types, every key known.
//!
//! These structs mirror the YAML one to one (`deny_unknown_fields` everywhere) and generate the
//! JSON Schema (`dyad schema`). They hold scalars as written — a number, or text such as
//! `40 N` or `uniform(100 ms, 300 ms)` — and [`crate::validate`] turns them into the typed
//! [`crate::model::Scenario`]. [`crate::instance`] writes an instance back through them, so
//! the schema, the reader and the writer cannot drift apart.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A number (SI) or text: a quantity with a unit, or a distribution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Scalar {
    /// A bare number, in the field's SI unit.
    Number(f64),
    /// `40 N`, `150 ms`, `uniform(100 ms, 300 ms)`, `choice(10, 20)`.
    Text(String),
}

/// Three scalars (x, y, z) or (roll, pitch, yaw).
pub type Vec3 = [Scalar; 3];

/// The whole file.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    /// Identifier (lower case, digits, `-`, `_`).
    pub scenario: String,
    /// One line on what the scenario tests.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Files (below this file's folder) whose keys this file extends; this file's keys win.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub include: Vec<String>,
    /// How long to simulate (e.g. `20 s`).
    pub duration: Scalar,
    /// Control rate (default `1 kHz`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<Scalar>,
    /// Seed of the run's random streams (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Trials the dyad repeats the task (default 1); a learning controller keeps what it
    /// learned from one trial to the next, and every trial is checked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trials: Option<u32>,
    /// Unassisted training trials before them (default 0): the robot only follows, and the
    /// human's path in the last one is the reference of `x_RMS` (S0 §IV).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training_trials: Option<u32>,
    /// The world.
    #[serde(default)]
    pub environment: RawEnvironment,
    /// The manipulated object.
    pub object: RawObject,
    /// The human and the robot.
    pub partners: RawPartners,
    /// Restrictions on the human and the world: a run that breaks one is discarded.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub assume: Vec<RawProperty>,
    /// Guarantees of the robot: a run that breaks one is a counterexample.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub properties: Vec<RawProperty>,
}

/// The world: gravity, obstacles, targets.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawEnvironment {
    /// Gravity vector (default `[0, 0, -9.81]` m/s², z up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<Vec3>,
    /// Static obstacles.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<RawObstacle>,
    /// Named places (m, world frame).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub targets: BTreeMap<String, Vec3>,
}

/// A cylinder or capsule: radius and height (capsule: of its straight part), axis along z.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawRound {
    /// Radius.
    pub radius: Scalar,
    /// Height along the body's z axis.
    pub height: Scalar,
}

/// A static obstacle: one shape at a pose.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawObstacle {
    /// Unique name.
    pub name: String,
    /// Full edge lengths of a box.
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub box_: Option<Vec3>,
    /// Radius of a sphere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sphere: Option<Scalar>,
    /// A cylinder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<RawRound>,
    /// A capsule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capsule: Option<RawRound>,
    /// Centre (m, world frame).
    pub at: Vec3,
    /// Roll, pitch, yaw (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Vec3>,
}

/// The manipulated object.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawObject {
    /// Full edge lengths of a box.
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub box_: Option<Vec3>,
    /// Radius of a sphere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sphere: Option<Scalar>,
    /// A cylinder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<RawRound>,
    /// A capsule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capsule: Option<RawRound>,
    /// Mass.
    pub mass: Scalar,
    /// Start position of its centre (m).
    pub at: Vec3,
    /// Start roll, pitch, yaw (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Vec3>,
    /// Named grasp points in the object frame (m).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub grasps: BTreeMap<String, Vec3>,
}

/// Where a partner holds the object: a point in the object frame or a grasp name.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum RawGrasp {
    /// A point (m, object frame).
    Point(Vec3),
    /// A name from `object.grasps`.
    Named(String),
}

/// The partners.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawPartners {
    /// The human.
    pub human: RawHuman,
    /// The robot.
    pub robot: RawRobot,
}

/// Seeded force noise of the human (Ornstein–Uhlenbeck).
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawNoise {
    /// Stationary standard deviation per axis (default 0.3 N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<Scalar>,
    /// Correlation time (default 200 ms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_constant: Option<Scalar>,
}

/// The human partner.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawHuman {
    /// Human model (`intent-driven`).
    pub model: String,
    /// Where the human holds the object.
    pub grasp: RawGrasp,
    /// Grip stiffness toward the minimum-jerk reference.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<Scalar>,
    /// Grip damping.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Scalar>,
    /// Dead time between an intent entry firing and the force responding.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reaction_delay: Option<Scalar>,
    /// Saturation of the human force.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_force: Option<Scalar>,
    /// Mean speed of the minimum-jerk reference.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<Scalar>,
    /// Force noise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<RawNoise>,
    /// The intent timeline.
    pub intent: Vec<RawIntent>,
}

/// One entry of the intent timeline: one trigger, one action.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawIntent {
    /// Fire at this simulation time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<Scalar>,
    /// Fire on the first tick this condition holds (a formula without temporal operators).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub when: Option<String>,
    /// Fire this long after the previous entry fired.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after: Option<Scalar>,
    /// Head for this target (a new intention).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<String>,
    /// Stop the object at this target (parking short of or past the robot's target).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub park: Option<String>,
    /// Let go of the object.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<bool>,
    /// Hold the object where it is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold: Option<bool>,
}

/// A robot model: a built-in name or a URDF.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum RawRobotModel {
    /// A built-in model: `cartesian`, `ur5`, `ur5e`, `panda`, `wam`, `thrusttube-2dof`,
    /// `telepresence`.
    Named(String),
    /// `{ urdf: PATH, ee_link: NAME }`: the user's own robot.
    Urdf(RawUrdf),
}

/// A user's URDF.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawUrdf {
    /// Path relative to the scenario file (or absolute).
    pub urdf: String,
    /// The end-effector link.
    pub ee_link: String,
    /// SHA-256 of the file (lowercase hex): when given, a file whose text differs is refused.
    /// Instances written back by Dyad carry it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
    /// SHA-256 of each collision mesh (lowercase hex), keyed by the `filename` the URDF
    /// writes: when given, a mesh whose bytes differ is refused. Instances written back by
    /// Dyad carry it for a URDF with meshes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh_sha256: Option<std::collections::BTreeMap<String, String>>,
}

/// How the object and the robot move.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawPlant {
    /// `admittance` (S3: the end effector tracks Y(s) = K_A/(τ_A s + 1)) or `virtual`
    /// (S0: the object follows M ẍ + D ẋ = u_h + u_r).
    pub mode: String,
    /// Admittance gain K_A.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain: Option<Scalar>,
    /// Admittance time constant τ_A.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_constant: Option<Scalar>,
    /// Virtual mass M.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<Scalar>,
    /// Virtual damping D.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Scalar>,
}

/// Limits of the robot's end effector.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawLimits {
    /// Largest end-effector speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Scalar>,
    /// Largest end-effector acceleration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<Scalar>,
    /// Radius of the reachable sphere around the base.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace: Option<Scalar>,
    /// Largest force the robot can apply at the gripper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<Scalar>,
}

/// The robot partner.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawRobot {
    /// Robot model.
    pub model: RawRobotModel,
    /// Where the robot holds the object.
    pub grasp: RawGrasp,
    /// Position of the robot base (m, default origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<Vec3>,
    /// Plant mode and its parameters (default from the controller kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<RawPlant>,
    /// End-effector limits.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<RawLimits>,
    /// Wrist F/T sensor rate (default 125 Hz, S3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_rate: Option<Scalar>,
    /// The controller under test.
    pub controller: RawController,
    /// Scripted role switches.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub roles: Vec<RawRole>,
}

/// A scripted role switch.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawRole {
    /// When.
    pub at: Scalar,
    /// `follower` or `proactive`.
    pub role: String,
}

/// A property or assumption: a formula, or a template that expands to one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawProperty {
    /// Unique name.
    pub name: String,
    /// The formula (or use `template`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formula: Option<String>,
    /// `max_force`, `response_latency`, `clearance`, `reach_within` or `min_distance`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub template: Option<String>,
    /// max_force: the force bound.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<Scalar>,
    /// max_force: the vector signal (default `robot.wrench.force`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signal: Option<String>,
    /// response_latency: the formula that triggers a response.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trigger: Option<String>,
    /// response_latency: the formula that answers it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub response: Option<String>,
    /// response_latency, reach_within: the deadline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub within: Option<Scalar>,
    /// clearance, min_distance: the smallest allowed distance (default 0 m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<Scalar>,
    /// reach_within: the target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// reach_within: how close counts as reached (default 3 cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<Scalar>,
    /// min_distance: the two bodies or targets.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub between: Option<[String; 2]>,
}

/// The controller under test, by kind; parameters default to the seed papers' values.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum RawController {
    /// S3 C1: a pure follower.
    Passive(RawPassive),
    /// S3 C2: hybrid APF toward a fixed target.
    Apf(RawApf),
    /// S3 C3: target estimation, APF, classifier, role switching.
    ConflictResolver(RawResolver),
    /// S0 a): SNG feedback planning.
    Sng(RawSng),
    /// S0 b): tHMM learning from demonstration.
    Thmm(RawThmm),
    /// S0 c): learner initialised with a simulated plan.
    PlanInit(RawFusion),
    /// S0 d): γ-blend of plan and learner.
    Homotopy(RawFusion),
    /// S0 e): MCDM fusion on the efficient frontier.
    Mcdm(RawFusion),
}

/// No parameters.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawPassive {}

/// Hybrid APF parameters (S3 eq. 2).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawApf {
    /// The fixed target (a name from `environment.targets`).
    pub target: String,
    /// ξ (default 125 N/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain: Option<Scalar>,
    /// d_t, catchment radius (default 8 cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub catchment: Option<Scalar>,
    /// d_s, start ramp radius (default 4 cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_ramp: Option<Scalar>,
}

/// Conflict-resolver parameters (S3; ALGORITHMS.md §8.1–8.4).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawResolver {
    /// ξ (default 125 N/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain: Option<Scalar>,
    /// d_t (default 8 cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub catchment: Option<Scalar>,
    /// d_s (default 4 cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_ramp: Option<Scalar>,
    /// n, force-angle samples (default 30).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<Scalar>,
    /// θ_THR (default 0.08 rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settle_threshold: Option<Scalar>,
    /// Force gate F_min (default 1 N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_gate: Option<Scalar>,
    /// R_ws, virtual workspace radius (default 0.5 m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace_radius: Option<Scalar>,
    /// Centre of the workspace circle (m, world; default the robot's base, as S3). An arm
    /// mounted behind the task keeps the task's circle with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace_centre: Option<Vec3>,
    /// T_fade (default 0.5 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fade: Option<Scalar>,
    /// Voting window (default 20 predictions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vote_window: Option<Scalar>,
    /// Voting hop (default 10 predictions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vote_hop: Option<Scalar>,
    /// Classifier model file, relative to the scenario (default: the shipped model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// SHA-256 of the model file (lowercase hex): when given, a file whose bytes differ is
    /// refused. Instances written back by Dyad carry it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_sha256: Option<String>,
}

/// SNG planner parameters (S0; ALGORITHMS.md §1).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawSng {
    /// The goal (a target name).
    pub goal: String,
    /// `plane` (default): the object's reference point in the horizontal plane; `pose`: its
    /// full 6-D pose, so the plan may tilt it (S0 §V).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub space: Option<String>,
    /// Coverage α (default 0.99).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<Scalar>,
    /// Confidence Pc (default 0.99).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub confidence: Option<Scalar>,
    /// ẋ_d (default 0.025 m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<Scalar>,
    /// K_v (default 400 N*s/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain: Option<Scalar>,
    /// u_max (default 20 N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_force: Option<Scalar>,
    /// r_min (default 0 m): a sample whose ball would be smaller is discarded, so gaps
    /// narrower than this count as obstacle in the coverage estimate.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_radius: Option<Scalar>,
}

/// tHMM learner parameters (S0; ALGORITHMS.md §2).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawThmm {
    /// Number of states N (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub states: Option<Scalar>,
    /// Look-ahead Δ (default 0.1 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lookahead: Option<Scalar>,
    /// K_p (default 300 N/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<Scalar>,
    /// K_d (default 60 N*s/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<Scalar>,
}

/// Parameters of the plan + learner combinations.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawFusion {
    /// The planner.
    pub sng: RawSng,
    /// The learner.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thmm: Option<RawThmm>,
}
