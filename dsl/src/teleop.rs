//! The `teleop:` block: a shared-control teleoperation task (S4) instead of a carried object.
//!
//! An operator holds a haptic stylus that commands a remote arm; the arm sorts objects into
//! trays of their colour. The block says what the remote scene holds (a table, the objects
//! with their colours, the trays), the stylus and its mapping onto the remote workspace, the
//! operator (docs/human-models.md §9), and whether the stylus renders intent-aware guidance
//! (docs/algorithms.md §8.5) or only contact forces. Scalar parameters are declared blocks
//! (`crate::params`); the lists (objects, trays, changes of mind, moved objects) are read
//! here, like the environment's obstacles.
//!
//! A scenario is either a carrying task (`object:` and `partners:`) or a teleoperation task
//! (`teleop:`); `crate::validate` refuses a file with both or neither.

use crate::diag::{Diagnostic, ErrorKind};
use crate::files::ModelFile;
use crate::params::kinds::{RawVec3, Scalar, Word, scalar, vector};
use crate::params::{Block, Cx, Env, Field, Param, Slot};
use crate::units::Dim;
use crate::values::{Num, Vec3};
use crate::{block, word_param};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The remote arm. Only S4's: the tool frame, the gripper and the home pose are the Franka
/// Hand's on a Panda (docs/simulation.md §9).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TeleopRobot {
    /// Franka Emika Panda with the Franka Hand.
    Panda,
}

impl Word for TeleopRobot {
    const WORDS: &'static [(&'static str, TeleopRobot)] = &[("panda", TeleopRobot::Panda)];
    const WHAT: &'static str = "teleoperated robot";
    const DEFAULT: Option<TeleopRobot> = Some(TeleopRobot::Panda);
    const HELP: Option<&'static str> = Some("the teleoperation loop drives a panda with its Franka Hand");
}

word_param!(TeleopRobot);

/// The master device.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviceModel {
    /// 3D Systems Touch X: 3-DoF force, 7.9 N peak (S4 §IV).
    TouchX,
}

impl Word for DeviceModel {
    const WORDS: &'static [(&'static str, DeviceModel)] = &[("touch-x", DeviceModel::TouchX)];
    const WHAT: &'static str = "haptic device";
    const DEFAULT: Option<DeviceModel> = Some(DeviceModel::TouchX);
}

word_param!(DeviceModel);

/// Whether the stylus guides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GuidanceMode {
    /// S4's baseline: the stylus renders only the scaled contact forces.
    Manual,
    /// Intent-aware guidance along the intended object's or tray's primitive.
    Guided,
}

impl Word for GuidanceMode {
    const WORDS: &'static [(&'static str, GuidanceMode)] =
        &[("manual", GuidanceMode::Manual), ("guided", GuidanceMode::Guided)];
    const WHAT: &'static str = "guidance mode";
    const DEFAULT: Option<GuidanceMode> = None;
}

word_param!(GuidanceMode);

block! {
    /// How the stylus maps onto the remote workspace: remote = offset + scale·stylus.
    pub struct Mapping / RawMapping {
        /// Metres of remote motion per metre of stylus motion.
        scale: Num = Field::num("the mapping scale", Dim::NONE).default(5.0, "[DECISION] docs/simulation.md §9: the Touch X's 12 cm across S4's 60 cm scene").above(0.0).at_most(100.0),
        /// Where the stylus's centre maps to (m, world): the tool's start.
        offset: Vec3 = Field::num("the mapping offset", Dim::LENGTH).at_least(-100.0).at_most(100.0),
    }
}

block! {
    /// The table the objects and trays stand on.
    pub struct Table / RawTable {
        /// Centre of the table top (m, world; z is the top's height).
        at: Vec3 = Field::num("the table position", Dim::LENGTH).at_least(-100.0).at_most(100.0),
        /// Length and width of the top (m).
        length: Num = Field::num("the table length", Dim::LENGTH).default(1.2, "[DECISION] a lab table").above(0.0).at_most(20.0),
        /// Width of the top (m).
        width: Num = Field::num("the table width", Dim::LENGTH).default(1.2, "[DECISION] a lab table").above(0.0).at_most(20.0),
    }
}

block! {
    /// The operator holding the stylus (docs/human-models.md §9).
    pub struct Operator / RawOperator {
        /// Hand stiffness on the stylus.
        stiffness: Num = Field::num("the operator's hand stiffness", Dim::STIFFNESS).default(300.0, "docs/human-models.md §9").above(0.0).at_most(1e4),
        /// Hand damping on the stylus.
        damping: Num = Field::num("the operator's hand damping", Dim::DAMPING).default(5.0, "docs/human-models.md §9").at_least(0.0).at_most(1e3),
        /// Peak speed of the remote tool in a reach.
        peak_speed: Num = Field::num("the operator's peak speed", Dim::VELOCITY).default(0.25, "docs/human-models.md §9").above(0.0).at_most(5.0),
        /// Log-normal spread of movement durations (≈ their coefficient of variation).
        time_spread: Num = Field::num("the movement-time spread", Dim::NONE).default(0.10, "docs/human-models.md §9").at_least(0.0).at_most(1.0),
        /// Perception error σ of where the gripper is, per horizontal axis.
        perception_lateral: Num = Field::num("the lateral perception error", Dim::LENGTH).default(0.008, "docs/human-models.md §9").at_least(0.0).at_most(0.5),
        /// Perception error σ in height (depth through a camera view).
        perception_height: Num = Field::num("the height perception error", Dim::LENGTH).default(0.012, "docs/human-models.md §9").at_least(0.0).at_most(0.5),
        /// Hover height above a grasp or place point.
        hover: Num = Field::num("the hover height", Dim::LENGTH).default(0.08, "docs/human-models.md §9").at_least(0.0).at_most(1.0),
        /// How long the operator waits at a grasp or release before pressing.
        dwell: Num = Field::num("the dwell time", Dim::TIME).default(0.3, "docs/human-models.md §9").at_least(0.0).at_most(10.0),
        /// τ_y, how fast the operator yields to guidance they agree with.
        yield_time: Num = Field::num("the yield time", Dim::TIME).default(0.5, "docs/human-models.md §9").above(0.0).at_most(100.0),
        /// σ of the hand's force noise per axis.
        noise_force: Num = Field::num("the operator's force noise", Dim::FORCE).default(0.05, "docs/human-models.md §9").at_least(0.0).at_most(10.0),
        /// Correlation time of the force noise.
        noise_time: Num = Field::num("the operator's noise time constant", Dim::TIME).default(0.1, "docs/human-models.md §9").above(0.0).at_most(10.0),
    }
}

block! {
    /// The stylus's feedback: contact forces only, or intent-aware guidance (docs/algorithms.md §8.5).
    pub struct Guidance / RawGuidance {
        /// `manual` or `guided`.
        mode: GuidanceMode = Field::name("the guidance mode").required(),
        /// k, the guidance gain: F = k·max(N − r, 0)·(s_{t+1} − s_t).
        gain: Num = Field::num("the guidance gain k", Dim::STIFFNESS).default(9.0, "S4 §III-C").above(0.0).at_most(1e3),
        /// N, the number of steps beyond which nothing guides.
        threshold: Num = Field::count("the step threshold N").default(20.0, "S4 §III-C").at_least(1.0).at_most(1000.0),
        /// How long the operator must resist before the guidance breaks.
        break_time: Num = Field::num("the break time", Dim::TIME).default(0.3, "S4 §III-C").above(0.0).at_most(10.0),
        /// τ_g, the onset and offset smoothing.
        smoothing: Num = Field::num("the guidance smoothing τ_g", Dim::TIME).default(0.1, "[DECISION] docs/algorithms.md §8.5").above(0.0).at_most(10.0),
        /// Demonstrations per object and per tray when no primitives file is named.
        demonstrations: Num = Field::count("the demonstrations per primitive").default(10.0, "S4 §IV").at_least(2.0).at_most(100.0),
        /// The learned primitives (`dyad train promp` writes them); absent: learned from
        /// the demonstrator on this scenario's scene before the run.
        primitives: Option<ModelFile> = Field::name("the primitives file").source("learned before the run"),
        /// The trained intent networks (`dyad train intent-dqn` writes them); absent: the
        /// exact nearest-phase oracle (docs/algorithms.md §8.5).
        intent: Option<ModelFile> = Field::name("the intent networks file").source("the exact oracle"),
    }
}

/// An object to sort.
#[derive(Clone, Debug, PartialEq)]
pub struct TeleopObject {
    /// Unique name.
    pub name: String,
    /// Its colour: the tray of that colour is where it belongs (only the operator knows).
    pub colour: String,
    /// Start of its centre (m).
    pub at: Vec3,
    /// Full edge lengths (m).
    pub size: Vec3,
    /// Mass (kg).
    pub mass: Num,
    /// Yaw about z (rad).
    pub yaw: Num,
}

/// A tray.
#[derive(Clone, Debug, PartialEq)]
pub struct TeleopTray {
    /// Unique name.
    pub name: String,
    /// Its colour (unique among the trays).
    pub colour: String,
    /// Centre of its floor's top face (m).
    pub at: Vec3,
    /// Inner length, inner width and wall height (m).
    pub size: Vec3,
}

/// A change of mind: from `at` on, the operator reaches for `object` next.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// When (s).
    pub at: Num,
    /// Index of the object in [`Teleop::objects`].
    pub object: usize,
}

/// An object moved by the experimenter mid-task (S4 §IV: the trajectories follow it).
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// When (s).
    pub at: Num,
    /// Index of the object in [`Teleop::objects`].
    pub object: usize,
    /// Where its centre is put (m).
    pub to: Vec3,
}

/// A validated teleoperation task.
#[derive(Clone, Debug, PartialEq)]
pub struct Teleop {
    /// The remote arm.
    pub robot: TeleopRobot,
    /// Its base (m, world).
    pub base: Vec3,
    /// The master device.
    pub device: DeviceModel,
    /// Stylus to remote.
    pub mapping: Mapping,
    /// The table.
    pub table: Table,
    /// The objects, in the operator's sorting order.
    pub objects: Vec<TeleopObject>,
    /// The trays.
    pub trays: Vec<TeleopTray>,
    /// The operator.
    pub operator: Operator,
    /// The stylus's feedback.
    pub guidance: Guidance,
    /// Changes of mind, in file order.
    pub changes: Vec<Change>,
    /// Objects moved mid-task, in file order.
    pub moves: Vec<Move>,
}

impl Teleop {
    /// The operator's plan: each object, in order, into the tray of its colour.
    pub fn plan(&self) -> Vec<(usize, usize)> {
        self.objects
            .iter()
            .enumerate()
            .filter_map(|(i, o)| self.trays.iter().position(|t| t.colour == o.colour).map(|j| (i, j)))
            .collect()
    }

    /// The candidates' names in the engine's numbering: the objects, then the trays.
    pub fn candidate_names(&self) -> Vec<String> {
        self.objects
            .iter()
            .map(|o| o.name.clone())
            .chain(self.trays.iter().map(|t| t.name.clone()))
            .collect()
    }
}

/// A raw object.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawTeleopObject {
    /// Unique name.
    pub name: String,
    /// Its colour; a tray of the same colour must exist.
    pub colour: String,
    /// Start of its centre (m, world).
    pub at: RawVec3,
    /// Full edge lengths (default 4 cm each, S4's cubes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<RawVec3>,
    /// Mass (default 100 g).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<Scalar>,
    /// Yaw about z (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw: Option<Scalar>,
}

/// A raw tray.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawTeleopTray {
    /// Unique name.
    pub name: String,
    /// Its colour (unique among the trays).
    pub colour: String,
    /// Centre of its floor's top face (m, world).
    pub at: RawVec3,
    /// Inner length, inner width and wall height (m).
    pub size: RawVec3,
}

/// A raw change of mind.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawChange {
    /// When.
    pub at: Scalar,
    /// The object the operator reaches for from then on.
    pub object: String,
}

/// A raw move.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawMove {
    /// When.
    pub at: Scalar,
    /// The object moved.
    pub object: String,
    /// Where its centre is put (m, world).
    pub to: RawVec3,
}

/// The `teleop:` block as the file holds it.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawTeleop {
    /// The remote arm (`panda`, the default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// Its base (m, world; default the origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<RawVec3>,
    /// The master device (`touch-x`, the default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<String>,
    /// Stylus to remote: `{ scale, offset }`.
    pub mapping: RawMapping,
    /// The table: `{ at, length, width }`.
    pub table: RawTable,
    /// The objects, in the operator's sorting order.
    pub objects: Vec<RawTeleopObject>,
    /// The trays.
    pub trays: Vec<RawTeleopTray>,
    /// The operator (defaults: docs/human-models.md §9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operator: Option<RawOperator>,
    /// The stylus's feedback: `{ mode: manual | guided, … }`.
    pub guidance: RawGuidance,
    /// Changes of mind: `- { at: 2 s, object: NAME }`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub changes: Vec<RawChange>,
    /// Objects moved mid-task: `- { at: 8 s, object: NAME, to: [x, y, z] }`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub moves: Vec<RawMove>,
}

const POSITION: Field = Field::num("position", Dim::LENGTH).at_least(-100.0).at_most(100.0);
const BASE: Field = Field::num("the robot base", Dim::LENGTH)
    .default(0.0, "the origin")
    .at_least(-100.0)
    .at_most(100.0);
const SIZE: Field = Field::num("size", Dim::LENGTH)
    .default(0.04, "S4 §IV: 4 cm cubes")
    .above(0.0)
    .at_most(1.0);
const MASS: Field = Field::num("the object's mass", Dim::MASS)
    .default(
        0.1,
        "[DECISION] a 4 cm wooden cube is ~40 g; 100 g leaves margin on the grip",
    )
    .above(0.0)
    .at_most(5.0);
const YAW: Field = Field::num("the object's yaw", Dim::ANGLE)
    .default(0.0, "facing the robot")
    .at_least(-7.0)
    .at_most(7.0);
const TRAY_SIZE: Field = Field::num("the tray's size", Dim::LENGTH).above(0.0).at_most(5.0);
const TIME_POINT: Field = Field::num("the time", Dim::TIME).at_least(0.0).at_most(1e6);
const MAPPING: Field = Field::name("the mapping").required();
const TABLE: Field = Field::name("the table").required();
const OPERATOR: Field = Field::name("the operator").source("docs/human-models.md §9");
const GUIDANCE: Field = Field::name("the guidance").required();
const ROBOT: Field = Field::name("the teleoperated robot");
const DEVICE: Field = Field::name("the haptic device");

/// Reads `teleop:` at `path` (rules of this module: unique names, every colour with exactly
/// one tray, changes and moves naming objects).
pub(crate) fn read(cx: &mut Cx, path: &str, raw: &RawTeleop, env: &Env) -> Teleop {
    let at = |k: &str| format!("{path}.{k}");
    let robot = <TeleopRobot as Param>::read(cx, &at("robot"), raw.robot.as_ref(), &ROBOT, env);
    let base = cx.vec3(&at("base"), raw.base.as_ref(), &BASE, "the robot base", [0.0; 3]);
    let device = <DeviceModel as Param>::read(cx, &at("device"), raw.device.as_ref(), &DEVICE, env);
    let mapping = Mapping::read(cx, &at("mapping"), Some(&raw.mapping), &MAPPING, env);
    let table = Table::read(cx, &at("table"), Some(&raw.table), &TABLE, env);
    let operator = Operator::read(cx, &at("operator"), raw.operator.as_ref(), &OPERATOR, env);
    let guidance = Guidance::read(cx, &at("guidance"), Some(&raw.guidance), &GUIDANCE, env);

    cx.list_limit(&at("objects"), raw.objects.len(), "objects");
    cx.list_limit(&at("trays"), raw.trays.len(), "trays");
    let mut names = std::collections::BTreeSet::new();
    let mut unique = |cx: &mut Cx, p: &str, name: &str| {
        // Formulas name them (`operator.goal == red_1`): a formula's name syntax.
        let ok = name.len() <= 64
            && name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !crate::signals::BODIES.iter().any(|(b, _)| *b == name)
            && name != "none";
        if !ok {
            cx.push(
                Diagnostic::new(ErrorKind::Syntax, cx.span(p), format!("`{name}` is not a valid name"))
                    .expected("letters, digits and `_`, starting with a letter, and not `object` or `none`"),
            );
        }
        if !names.insert(name.to_string()) {
            cx.push(Diagnostic::new(
                ErrorKind::Duplicate,
                cx.span(p),
                format!("`{name}` names two objects or trays"),
            ));
        }
    };
    let mut trays = Vec::new();
    for (i, t) in raw.trays.iter().enumerate().take(crate::params::cx::MAX_LIST) {
        let p = format!("{path}.trays[{i}]");
        unique(cx, &format!("{p}.name"), &t.name);
        cx.ident(&format!("{p}.colour"), &t.colour, "colour");
        if trays.iter().any(|x: &TeleopTray| x.colour == t.colour) {
            cx.push(
                Diagnostic::new(
                    ErrorKind::Duplicate,
                    cx.span(&format!("{p}.colour")),
                    format!("two trays are `{}`", t.colour),
                )
                .help("give each tray its own colour: the operator sorts by colour"),
            );
        }
        trays.push(TeleopTray {
            name: t.name.clone(),
            colour: t.colour.clone(),
            at: cx.vec3(
                &format!("{p}.at"),
                Some(&t.at),
                &POSITION,
                "the tray position",
                [0.0; 3],
            ),
            size: cx.vec3(
                &format!("{p}.size"),
                Some(&t.size),
                &TRAY_SIZE,
                "the tray size",
                [0.0; 3],
            ),
        });
    }
    if raw.objects.is_empty() {
        cx.push(
            Diagnostic::new(
                ErrorKind::MissingKey,
                cx.span(&at("objects")),
                "there are no objects to sort",
            )
            .help("add an object such as `- { name: red-1, colour: red, at: [0.55, 0, 0.02] }`"),
        );
    }
    let mut objects = Vec::new();
    for (i, o) in raw.objects.iter().enumerate().take(crate::params::cx::MAX_LIST) {
        let p = format!("{path}.objects[{i}]");
        unique(cx, &format!("{p}.name"), &o.name);
        cx.ident(&format!("{p}.colour"), &o.colour, "colour");
        if !trays.iter().any(|t| t.colour == o.colour) {
            let colours: Vec<&str> = trays.iter().map(|t| t.colour.as_str()).collect();
            cx.push(
                Diagnostic::new(
                    ErrorKind::UndefinedName,
                    cx.span(&format!("{p}.colour")),
                    format!("no tray is `{}`", o.colour),
                )
                .expected(format!("a tray colour: {}", colours.join(", ")))
                .help("add a tray of that colour or change the object's"),
            );
        }
        objects.push(TeleopObject {
            name: o.name.clone(),
            colour: o.colour.clone(),
            at: cx.vec3(
                &format!("{p}.at"),
                Some(&o.at),
                &POSITION,
                "the object position",
                [0.0; 3],
            ),
            size: cx.vec3(
                &format!("{p}.size"),
                o.size.as_ref(),
                &SIZE,
                "the object size",
                [0.04; 3],
            ),
            mass: cx.num(&format!("{p}.mass"), o.mass.as_ref(), &MASS, "the object's mass"),
            yaw: cx.num(&format!("{p}.yaw"), o.yaw.as_ref(), &YAW, "the object's yaw"),
        });
    }
    let object_names: Vec<String> = objects.iter().map(|o| o.name.clone()).collect();
    let find = |cx: &mut Cx, p: &str, name: &str| -> usize {
        match object_names.iter().position(|n| n == name) {
            Some(i) => i,
            None => {
                let d = Diagnostic::new(
                    ErrorKind::UndefinedName,
                    cx.span(p),
                    format!("object `{name}` is not defined"),
                )
                .expected(format!("one of {}", object_names.join(", ")))
                .suggest(name, object_names.iter().map(String::as_str));
                cx.push(d);
                0
            }
        }
    };
    cx.list_limit(&at("changes"), raw.changes.len(), "changes");
    let mut changes = Vec::new();
    for (i, c) in raw.changes.iter().enumerate().take(crate::params::cx::MAX_LIST) {
        let p = format!("{path}.changes[{i}]");
        changes.push(Change {
            at: cx.num(&format!("{p}.at"), Some(&c.at), &TIME_POINT, "the change time"),
            object: find(cx, &format!("{p}.object"), &c.object),
        });
    }
    cx.list_limit(&at("moves"), raw.moves.len(), "moves");
    let mut moves = Vec::new();
    for (i, m) in raw.moves.iter().enumerate().take(crate::params::cx::MAX_LIST) {
        let p = format!("{path}.moves[{i}]");
        moves.push(Move {
            at: cx.num(&format!("{p}.at"), Some(&m.at), &TIME_POINT, "the move time"),
            object: find(cx, &format!("{p}.object"), &m.object),
            to: cx.vec3(&format!("{p}.to"), Some(&m.to), &POSITION, "the new position", [0.0; 3]),
        });
    }
    Teleop {
        robot,
        base,
        device,
        mapping,
        table,
        objects,
        trays,
        operator,
        guidance,
        changes,
        moves,
    }
}

impl Teleop {
    /// Hands every family parameter to `f` with its path below `path`.
    pub(crate) fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        let at = |k: &str| format!("{path}.{k}");
        self.base.visit(&at("base"), f);
        self.mapping.visit(&at("mapping"), f);
        self.table.visit(&at("table"), f);
        for (i, o) in self.objects.iter_mut().enumerate() {
            let p = format!("{path}.objects[{i}]");
            o.at.visit(&format!("{p}.at"), f);
            o.size.visit(&format!("{p}.size"), f);
            f(&format!("{p}.mass"), Slot::Num(&mut o.mass));
            f(&format!("{p}.yaw"), Slot::Num(&mut o.yaw));
        }
        for (i, t) in self.trays.iter_mut().enumerate() {
            let p = format!("{path}.trays[{i}]");
            t.at.visit(&format!("{p}.at"), f);
            t.size.visit(&format!("{p}.size"), f);
        }
        self.operator.visit(&at("operator"), f);
        self.guidance.visit(&at("guidance"), f);
        for (i, c) in self.changes.iter_mut().enumerate() {
            f(&format!("{path}.changes[{i}].at"), Slot::Num(&mut c.at));
        }
        for (i, m) in self.moves.iter_mut().enumerate() {
            let p = format!("{path}.moves[{i}]");
            f(&format!("{p}.at"), Slot::Num(&mut m.at));
            m.to.visit(&format!("{p}.to"), f);
        }
    }

    /// The block as an instance writes it (every value, SI units).
    pub(crate) fn write(&self) -> RawTeleop {
        let name = |i: usize| self.objects.get(i).map_or_else(String::new, |o| o.name.clone());
        RawTeleop {
            robot: Param::write(&self.robot, &ROBOT),
            base: Some(vector(&self.base)),
            device: Param::write(&self.device, &DEVICE),
            mapping: self.mapping.write_block(),
            table: self.table.write_block(),
            objects: self
                .objects
                .iter()
                .map(|o| RawTeleopObject {
                    name: o.name.clone(),
                    colour: o.colour.clone(),
                    at: vector(&o.at),
                    size: Some(vector(&o.size)),
                    mass: Some(scalar(&o.mass)),
                    yaw: Some(scalar(&o.yaw)),
                })
                .collect(),
            trays: self
                .trays
                .iter()
                .map(|t| RawTeleopTray {
                    name: t.name.clone(),
                    colour: t.colour.clone(),
                    at: vector(&t.at),
                    size: vector(&t.size),
                })
                .collect(),
            operator: Some(self.operator.write_block()),
            guidance: self.guidance.write_block(),
            changes: self
                .changes
                .iter()
                .map(|c| RawChange {
                    at: scalar(&c.at),
                    object: name(c.object),
                })
                .collect(),
            moves: self
                .moves
                .iter()
                .map(|m| RawMove {
                    at: scalar(&m.at),
                    object: name(m.object),
                    to: vector(&m.to),
                })
                .collect(),
        }
    }
}

/// The fields of the teleoperation blocks, for the reference tables.
pub fn reference_blocks() -> Vec<(&'static str, &'static str, Vec<crate::params::FieldDoc>)> {
    vec![
        (
            "teleop.mapping",
            "A teleoperation task's stylus-to-remote mapping (docs/simulation.md §9).",
            Mapping::fields(),
        ),
        (
            "teleop.table",
            "The table of a teleoperation task's scene.",
            Table::fields(),
        ),
        (
            "teleop.operator",
            "The simulated operator holding the stylus (docs/human-models.md §9).",
            Operator::fields(),
        ),
        (
            "teleop.guidance",
            "The stylus's feedback: contact forces only, or intent-aware guidance (docs/algorithms.md §8.5).",
            Guidance::fields(),
        ),
    ]
}
