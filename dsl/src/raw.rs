//! The file format as serde reads it: loose types, every key known.
//!
//! These structs mirror the YAML one to one (`deny_unknown_fields` everywhere) and generate the
//! JSON Schema (`dyad schema`). They hold scalars as written — a number, or text such as
//! `40 N` or `uniform(100 ms, 300 ms)` — and [`crate::validate`] turns them into the typed
//! [`crate::model::Scenario`]. [`crate::instance`] writes an instance back through them, so
//! the schema, the reader and the writer cannot drift apart. The parameter blocks (the human,
//! the plant, the limits, the controllers) are declared with their typed form
//! (`crate::params`) and re-exported here, so this module is still the whole format.

pub use crate::controllers::{RawApf, RawController, RawFusion, RawPassive, RawResolver, RawSng, RawThmm};
pub use crate::grasp::RawGrasp;
pub use crate::model::{RawAdmittance, RawHuman, RawLimits, RawNoise, RawPlant, RawVirtual};
pub use crate::params::kinds::RawFile;
pub use crate::teleop::RawTeleop;
pub use crate::templates::RawProperty;
pub use crate::timeline::RawIntent;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

pub use crate::params::kinds::{RawVec3 as Vec3, Scalar};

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
    /// The manipulated object (a carrying task; absent in a teleoperation task).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object: Option<RawObject>,
    /// The human and the robot (a carrying task; absent in a teleoperation task).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub partners: Option<RawPartners>,
    /// A shared-control teleoperation task (S4) instead of `object` and `partners`: the
    /// stylus, the remote arm's scene, the operator and the guidance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub teleop: Option<crate::teleop::RawTeleop>,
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

/// The partners.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawPartners {
    /// The human.
    pub human: RawHuman,
    /// The robot.
    pub robot: RawRobot,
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
