//! From the raw file to a typed [`Scenario`]: the validation pass.
//!
//! Rules (each failure is a diagnostic naming the file, line and column; every rule is checked
//! and every problem reported, not just the first):
//!
//! 1. The id is 1–64 characters of `a-z 0-9 - _`, starting with a letter or digit.
//! 2. Every scalar parses as a quantity or distribution, is finite, and has the field's
//!    dimension (bare numbers are SI in the field's unit).
//! 3. Every value lies in its field's range, written as containment so NaN fails; for a
//!    distribution the whole support must lie in the range (a normal is truncated at ±3σ).
//! 4. Distributions are well formed: `uniform(lo, hi)` with lo ≤ hi, `normal(mu, sigma)` with
//!    σ > 0, `choice(…)` with 1–1000 values, `grid(lo, hi, n)` with lo ≤ hi and 2 ≤ n ≤ 10000;
//!    integer fields take only `choice` or `grid` with integer points.
//! 5. Resource limits: duration ≤ 3600 s, 1 Hz ≤ rate ≤ 10 kHz, duration × rate ≤ 4·10⁶
//!    ticks (for a family: at the largest values), ≤ 1000 obstacles, targets, intent entries,
//!    roles and properties.
//! 6. Names (obstacles, targets, grasps, properties) are identifiers and unique; every
//!    reference (goals, grasps, APF targets) names something defined.
//! 7. A shape has exactly one of `box`, `sphere`, `cylinder`, `capsule`, with positive sizes;
//!    masses are positive.
//! 8. The human's intent timeline is not empty; each entry has exactly one trigger (`at`,
//!    `when`, `after`) and exactly one action (`goal`, `park`, `release`, `hold`); `when`
//!    conditions are state formulas (no temporal operators).
//! 9. Formulas parse, every signal exists for this robot and controller, units agree.
//! 10. Models, plant modes, controller kinds and roles are known words.
//!
//! The scenario's structure (the environment, the object, the partners' containers, the
//! properties) is read here; the parameter blocks inside it — the human, the robot's plant,
//! limits and controller — are read through their declarations (`crate::params`), which apply
//! rules 2–4 and 6 to every field.
pub use crate::params::Cx;
pub use crate::units::{fmt_num, fmt_quantity};

use crate::controllers::{Controller, SngSpace};
use crate::diag::{Diagnostic, ErrorKind};
use crate::formula::ScenarioVocabulary;
use crate::model::*;
use crate::params::{Env, Param as _};
use crate::raw::{self, RawScenario, Scalar};
use crate::spans::SpanIndex;
use crate::units::Dim;
use std::collections::BTreeSet;

pub use crate::params::MAX_DURATION_S;
/// Largest number of ticks in one run (duration × rate).
pub const MAX_TICKS: f64 = 4.0e6;
/// Most trials (training included) one scenario may repeat.
pub const MAX_TRIALS: u32 = 50;
pub use crate::params::cx::MAX_LIST;

pub use crate::model::{BASE, HUMAN, LIMITS, ROBOT_GRASP, SENSOR_RATE};
pub use crate::params::{ANGLE, DURATION, GRAVITY, MASS, POSITION, RATE, SIZE, TIME_POINT};

fn shape(
    cx: &mut Cx,
    path: &str,
    box_: &Option<raw::Vec3>,
    sphere: &Option<Scalar>,
    cyl: &Option<raw::RawRound>,
    cap: &Option<raw::RawRound>,
    what: &str,
) -> Shape {
    let count = box_.is_some() as usize + sphere.is_some() as usize + cyl.is_some() as usize + cap.is_some() as usize;
    if count != 1 {
        cx.push(
            Diagnostic::new(
                ErrorKind::WrongType,
                cx.span(path),
                if count == 0 {
                    format!("{what} has no shape")
                } else {
                    format!("{what} has {count} shapes")
                },
            )
            .expected(
                "exactly one of box: [x, y, z], sphere: r, cylinder: {radius, height}, capsule: {radius, height}",
            ),
        );
    }
    if let Some(b) = box_ {
        return Shape::Box(cx.vec3(
            &format!("{path}.box"),
            Some(b),
            &SIZE,
            &format!("{what}'s box size"),
            [0.0; 3],
        ));
    }
    if let Some(r) = sphere {
        return Shape::Sphere(cx.num(
            &format!("{path}.sphere"),
            Some(r),
            &SIZE,
            &format!("{what}'s sphere radius"),
        ));
    }
    let round = |cx: &mut Cx, key: &str, r: &raw::RawRound| {
        (
            cx.num(
                &format!("{path}.{key}.radius"),
                Some(&r.radius),
                &SIZE,
                &format!("{what}'s {key} radius"),
            ),
            cx.num(
                &format!("{path}.{key}.height"),
                Some(&r.height),
                &SIZE,
                &format!("{what}'s {key} height"),
            ),
        )
    };
    if let Some(c) = cyl {
        let (radius, height) = round(cx, "cylinder", c);
        return Shape::Cylinder { radius, height };
    }
    if let Some(c) = cap {
        let (radius, height) = round(cx, "capsule", c);
        return Shape::Capsule { radius, height };
    }
    Shape::Sphere(Num::fixed(0.1, Dim::LENGTH, cx.span(path)))
}

/// Validates a raw scenario (rules 1–10 of this module).
pub(crate) fn validate(
    raw: &RawScenario,
    spans: &SpanIndex,
    sources: &crate::source::SourceMap,
    files: &crate::files::Files,
) -> Result<Scenario, Vec<Diagnostic>> {
    let mut cx = Cx {
        spans,
        sources,
        diags: Vec::new(),
    };

    // 1. id
    let id = raw.scenario.clone();
    let id_ok = !id.is_empty()
        && id.len() <= 64
        && id
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_lowercase() || c.is_ascii_digit())
        && id
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '_');
    if !id_ok {
        cx.push(
            Diagnostic::new(
                ErrorKind::Syntax,
                cx.span("scenario"),
                format!("scenario id `{id}` is not valid"),
            )
            .expected("1–64 characters of a-z, 0-9, `-` or `_`"),
        );
    }

    let duration = cx.num("duration", Some(&raw.duration), &DURATION, "duration");
    let rate = cx.num("rate", raw.rate.as_ref(), &RATE, "rate");
    let max = |n: &Num| match &n.param {
        crate::model::Param::Fixed(v) => *v,
        crate::model::Param::Dist(d) => d.support().1,
    };
    let ticks = max(&duration) * max(&rate);
    if ticks.is_nan() || ticks > MAX_TICKS {
        cx.push(
            Diagnostic::new(
                ErrorKind::Limit,
                cx.span("duration"),
                format!("duration × rate is {ticks:.3e} ticks, above the limit of {MAX_TICKS:.0e}"),
            )
            .help("shorten the duration or lower the rate"),
        );
    }

    let trials = Trials {
        count: raw.trials.unwrap_or(1),
        training: raw.training_trials.unwrap_or(0),
    };
    if trials.count == 0 {
        cx.push(
            Diagnostic::new(ErrorKind::OutOfRange, cx.span("trials"), "`trials: 0` runs nothing")
                .expected("at least 1 trial")
                .help("write `trials: 1` or remove the key"),
        );
    } else if trials.total() > MAX_TRIALS {
        cx.push(
            Diagnostic::new(
                ErrorKind::Limit,
                cx.span("trials"),
                format!(
                    "{} trials ({} training) are more than the limit of {MAX_TRIALS}",
                    trials.total(),
                    trials.training
                ),
            )
            .help("repeat fewer trials"),
        );
    }

    // Environment.
    let env = &raw.environment;
    let gravity = cx.vec3(
        "environment.gravity",
        env.gravity.as_ref(),
        &GRAVITY,
        "gravity",
        [0.0, 0.0, -9.81],
    );
    cx.list_limit("environment.obstacles", env.obstacles.len(), "obstacles");
    cx.list_limit("environment.targets", env.targets.len(), "targets");
    let mut obstacles = Vec::new();
    let mut names = BTreeSet::new();
    for (i, o) in env.obstacles.iter().enumerate().take(MAX_LIST) {
        let p = format!("environment.obstacles[{i}]");
        cx.ident(&format!("{p}.name"), &o.name, "obstacle name");
        if !names.insert(o.name.clone()) {
            cx.push(Diagnostic::new(
                ErrorKind::Duplicate,
                cx.span(&format!("{p}.name")),
                format!("obstacle `{}` is defined twice", o.name),
            ));
        }
        let shape = shape(
            &mut cx,
            &p,
            &o.box_,
            &o.sphere,
            &o.cylinder,
            &o.capsule,
            &format!("obstacle `{}`", o.name),
        );
        let at = cx.vec3(
            &format!("{p}.at"),
            Some(&o.at),
            &POSITION,
            "obstacle position",
            [0.0; 3],
        );
        let rotation = cx.vec3(
            &format!("{p}.rotation"),
            o.rotation.as_ref(),
            &ANGLE,
            "obstacle rotation",
            [0.0; 3],
        );
        obstacles.push(Obstacle {
            name: o.name.clone(),
            shape,
            at,
            rotation,
            span: cx.span(&p),
        });
    }
    let mut targets = Vec::new();
    for (name, at) in env.targets.iter().take(MAX_LIST) {
        let p = format!("environment.targets.{name}");
        if !(name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && name.len() <= 64)
            || crate::signals::BODIES.iter().any(|(b, _)| b == name)
        {
            cx.push(
                Diagnostic::new(
                    ErrorKind::Syntax,
                    cx.spans.key(&p),
                    format!("target name `{name}` is not valid"),
                )
                .expected("letters, digits and `_`, starting with a letter, and not a body name (object)"),
            );
        }
        if names.contains(name) {
            cx.push(Diagnostic::new(
                ErrorKind::Duplicate,
                cx.spans.key(&p),
                format!("`{name}` names both an obstacle and a target"),
            ));
        }
        targets.push(Target {
            name: name.clone(),
            at: cx.vec3(&p, Some(at), &POSITION, "target position", [0.0; 3]),
        });
    }
    let target_names: Vec<String> = targets.iter().map(|t| t.name.clone()).collect();

    // The task: a carried object with its partners, or a teleoperation task.
    let placeholder = placeholder_carry();
    let (o, partners) = match (&raw.teleop, &raw.object, &raw.partners) {
        (None, Some(o), Some(p)) => (o, p),
        (Some(_), None, None) => (&placeholder.0, &placeholder.1),
        (Some(_), _, _) => {
            cx.push(
                Diagnostic::new(
                    ErrorKind::WrongType,
                    cx.spans.key("teleop"),
                    "a scenario is a carrying task (`object`, `partners`) or a teleoperation task (`teleop`), not both",
                )
                .help("remove `object` and `partners`, or `teleop`"),
            );
            (&placeholder.0, &placeholder.1)
        }
        (None, o, p) => {
            for (key, missing) in [("object", o.is_none()), ("partners", p.is_none())] {
                if missing {
                    cx.push(
                        Diagnostic::new(ErrorKind::MissingKey, cx.span(""), format!("`{key}` is missing"))
                            .expected("`object` and `partners` (a carrying task) or `teleop` (a teleoperation task)"),
                    );
                }
            }
            (
                o.as_ref().unwrap_or(&placeholder.0),
                p.as_ref().unwrap_or(&placeholder.1),
            )
        }
    };
    let teleop = raw.teleop.as_ref().map(|t| {
        if !obstacles.is_empty() || !targets.is_empty() {
            cx.push(
                Diagnostic::new(
                    ErrorKind::WrongType,
                    cx.span("environment"),
                    "a teleoperation task's scene is `teleop.table`, its objects and its trays",
                )
                .help("remove `environment.obstacles` and `environment.targets`"),
            );
        }
        let env = Env {
            targets: &[],
            grasps: &[],
            vocab: None,
            files,
        };
        Box::new(crate::teleop::read(&mut cx, "teleop", t, &env))
    });

    // Object.
    let oshape = shape(
        &mut cx,
        "object",
        &o.box_,
        &o.sphere,
        &o.cylinder,
        &o.capsule,
        "the object",
    );
    let mass = cx.num("object.mass", Some(&o.mass), &MASS, "the object's mass");
    let oat = cx.vec3("object.at", Some(&o.at), &POSITION, "object position", [0.0; 3]);
    let orot = cx.vec3(
        "object.rotation",
        o.rotation.as_ref(),
        &ANGLE,
        "object rotation",
        [0.0; 3],
    );
    cx.list_limit("object.grasps", o.grasps.len(), "grasps");
    let mut grasps = Vec::new();
    for (name, p) in o.grasps.iter().take(MAX_LIST) {
        let path = format!("object.grasps.{name}");
        cx.ident(&path, name, "grasp name");
        grasps.push((
            name.clone(),
            cx.vec3(&path, Some(p), &POSITION, "grasp point", [0.0; 3]),
        ));
    }
    let object = Object {
        shape: oshape,
        mass,
        at: oat,
        rotation: orot,
        grasps,
    };

    // The robot's controller and model first: they decide which signals formulas may use.
    let r = &partners.robot;
    let rp = "partners.robot";
    let env = Env {
        targets: &target_names,
        grasps: &object.grasps,
        vocab: None,
        files,
    };
    let controller = Controller::read(&mut cx, &format!("{rp}.controller"), &r.controller, &env);
    if let Controller::PlanInit(f) | Controller::Homotopy(f) | Controller::Mcdm(f) = &controller
        && f.sng.space == SngSpace::Pose
    {
        cx.push(
            Diagnostic::new(
                ErrorKind::UnknownVariant,
                cx.span(&format!("{rp}.controller.sng.space")),
                "the tHMM learner and its fusions learn planar paths; a 6-D pose plan runs only as `kind: sng`",
            )
            .help("use `kind: sng` for `space: pose`, or remove `space` to plan in the plane"),
        );
    }
    // A teleoperation task's formulas name its own signals and its objects and trays.
    let candidates = teleop.as_ref().map(|t| t.candidate_names());
    let kind = if teleop.is_some() {
        crate::signals::TELEOP
    } else {
        controller.kind()
    };
    let tn: Vec<&str> = candidates
        .as_ref()
        .unwrap_or(&target_names)
        .iter()
        .map(String::as_str)
        .collect();
    let on: Vec<&str> = obstacles.iter().map(|o| o.name.as_str()).collect();
    let user_urdf = match &r.model {
        raw::RawRobotModel::Urdf(u) => crate::urdf::load(&mut cx, &format!("{rp}.model"), u, files),
        raw::RawRobotModel::Named(_) => None,
    };
    let joints = match (&r.model, &user_urdf) {
        _ if teleop.is_some() => crate::model::arm_joints("panda"),
        (raw::RawRobotModel::Named(n), _) => crate::model::arm_joints(n),
        (raw::RawRobotModel::Urdf(_), Some(u)) => &u.motions[..],
        (raw::RawRobotModel::Urdf(_), None) => &[],
    };
    let mobile = matches!(&r.model, raw::RawRobotModel::Named(n) if n == "telepresence");
    let vocab = ScenarioVocabulary::for_controller(kind, &tn, &on)
        .with_joints(joints)
        .with_base(mobile);
    let env = Env {
        vocab: Some(&vocab),
        ..env
    };

    // The human, a declared block.
    let human = Human::read(&mut cx, "partners.human", Some(&partners.human), &HUMAN, &env);

    // The rest of the robot.
    let model = match &r.model {
        raw::RawRobotModel::Named(n) if n == "cartesian" => RobotModel::Cartesian,
        raw::RawRobotModel::Named(n) if n == "telepresence" => RobotModel::Telepresence,
        raw::RawRobotModel::Named(n) if let Some((m, _)) = crate::model::ARM_JOINTS.iter().find(|(m, _)| m == n) => {
            RobotModel::Arm(m)
        }
        raw::RawRobotModel::Named(n) => {
            let d = Diagnostic::new(
                ErrorKind::UnknownVariant,
                cx.span(&format!("{rp}.model")),
                format!("unknown robot model `{n}`"),
            )
            .expected(format!("one of {}", ROBOT_MODELS.join(", ")))
            .suggest(n, ROBOT_MODELS.iter().copied());
            cx.push(d);
            RobotModel::Cartesian
        }
        // Its problems were reported where it was read (above).
        raw::RawRobotModel::Urdf(_) => user_urdf.map_or(RobotModel::Cartesian, RobotModel::Urdf),
    };
    let rgrasp = Grasp::read(&mut cx, &format!("{rp}.grasp"), Some(&r.grasp), &ROBOT_GRASP, &env);
    let base = Vec3::read(&mut cx, &format!("{rp}.base"), r.base.as_ref(), &BASE, &env);
    // Without `plant:`, S0's methods move the virtual plant, S2's the operational one and
    // the others the admittance.
    let default_plant = if controller.is_s0() {
        raw::RawPlant::Virtual(Default::default())
    } else if controller.is_s2() {
        raw::RawPlant::Operational(Default::default())
    } else {
        raw::RawPlant::Admittance(Default::default())
    };
    let plant = Plant::read(
        &mut cx,
        &format!("{rp}.plant"),
        r.plant.as_ref().unwrap_or(&default_plant),
        &env,
    );
    let limits = Limits::read(&mut cx, &format!("{rp}.limits"), r.limits.as_ref(), &LIMITS, &env);
    let sensor_rate = Num::read(
        &mut cx,
        &format!("{rp}.sensor_rate"),
        r.sensor_rate.as_ref(),
        &SENSOR_RATE,
        &env,
    );
    {
        let support = |n: &Num| match &n.param {
            crate::model::Param::Fixed(v) => (*v, *v),
            crate::model::Param::Dist(d) => d.support(),
        };
        let (fastest_sensor, slowest_sim) = (support(&sensor_rate).1, support(&rate).0);
        if fastest_sensor > slowest_sim {
            cx.push(
                Diagnostic::new(
                    ErrorKind::OutOfRange,
                    cx.span(&format!("{rp}.sensor_rate")),
                    format!(
                        "the sensor rate ({fastest_sensor} Hz) is above the simulation rate ({slowest_sim} Hz); a sensor samples at most once a tick"
                    ),
                )
                .help("lower `sensor_rate` or raise `rate`"),
            );
        }
    }
    cx.list_limit(&format!("{rp}.roles"), r.roles.len(), "roles");
    let mut roles = Vec::new();
    for (i, e) in r.roles.iter().enumerate().take(MAX_LIST) {
        let p = format!("{rp}.roles[{i}]");
        let at = cx.num(&format!("{p}.at"), Some(&e.at), &TIME_POINT, "the role switch time");
        let role = match e.role.as_str() {
            "follower" => Role::Follower,
            "proactive" => Role::Proactive,
            other => {
                let d = Diagnostic::new(
                    ErrorKind::UnknownVariant,
                    cx.span(&format!("{p}.role")),
                    format!("unknown role `{other}`"),
                )
                .expected("follower or proactive")
                .suggest(other, crate::signals::ROLES.iter().copied());
                cx.push(d);
                Role::Follower
            }
        };
        roles.push(RoleEntry { at, role });
    }
    let robot = Robot {
        model,
        grasp: rgrasp,
        base,
        plant,
        limits,
        sensor_rate,
        controller,
        controller_span: cx.span(&format!("{rp}.controller")),
        roles,
    };

    // Properties and assumptions.
    let props = |cx: &mut Cx, key: &str, list: &[raw::RawProperty], seen: &mut BTreeSet<String>| {
        cx.list_limit(key, list.len(), key);
        let mut out = Vec::new();
        for (i, p) in list.iter().enumerate().take(MAX_LIST) {
            let path = format!("{key}[{i}]");
            cx.ident(&format!("{path}.name"), &p.name, "property name");
            if !seen.insert(p.name.clone()) {
                cx.push(Diagnostic::new(
                    ErrorKind::Duplicate,
                    cx.span(&format!("{path}.name")),
                    format!("`{}` is defined twice", p.name),
                ));
            }
            if let Some((source, formula, latency)) = crate::templates::expand(cx, &path, p, &vocab) {
                out.push(Property {
                    name: p.name.clone(),
                    formula,
                    source,
                    latency,
                    raw: p.clone(),
                    span: cx.span(&path),
                });
            }
        }
        out
    };
    let mut seen = BTreeSet::new();
    let assume = props(&mut cx, "assume", &raw.assume, &mut seen);
    let properties = props(&mut cx, "properties", &raw.properties, &mut seen);
    // What `dyad run` would refuse, refused here: a look-ahead longer than the shortest run
    // the family can draw.
    let shortest = match &duration.param {
        crate::model::Param::Fixed(v) => *v,
        crate::model::Param::Dist(d) => d.support().0,
    };
    if cx.diags.is_empty()
        && let Some((_, span, message)) =
            crate::formula::horizon::horizon_problem(shortest, assume.iter().chain(&properties))
    {
        cx.push(
            Diagnostic::new(ErrorKind::OutOfRange, span, message)
                .help("lengthen `duration` or shorten the formula's time bounds"),
        );
    }

    if !cx.diags.is_empty() {
        let mut d = cx.diags;
        d.sort_by_key(|d| d.span.map(|s| (s.file.0, s.start)).unwrap_or((0, 0)));
        return Err(d);
    }
    Ok(Scenario {
        id,
        description: raw.description.clone(),
        duration,
        rate,
        seed: raw.seed.unwrap_or(0),
        trials,
        environment: Environment {
            gravity,
            obstacles,
            targets,
        },
        object,
        human,
        robot,
        teleop,
        assume,
        properties,
    })
}

/// The carrying task's blocks a teleoperation scenario holds without reading them (see
/// `Scenario::teleop`): a 4 cm box, a passive robot and an intent-driven human who holds.
fn placeholder_carry() -> (raw::RawObject, raw::RawPartners) {
    let zero = || {
        [
            raw::Scalar::Number(0.0),
            raw::Scalar::Number(0.0),
            raw::Scalar::Number(0.0),
        ]
    };
    let object = raw::RawObject {
        box_: Some([
            raw::Scalar::Number(0.04),
            raw::Scalar::Number(0.04),
            raw::Scalar::Number(0.04),
        ]),
        sphere: None,
        cylinder: None,
        capsule: None,
        mass: raw::Scalar::Number(0.1),
        at: zero(),
        rotation: None,
        grasps: Default::default(),
    };
    let human = raw::RawHuman {
        model: Some("intent-driven".into()),
        grasp: Some(raw::RawGrasp::Point(zero())),
        intent: Some(vec![raw::RawIntent {
            at: Some(raw::Scalar::Number(0.0)),
            when: None,
            after: None,
            goal: None,
            park: None,
            release: None,
            hold: Some(true),
            squeeze: None,
        }]),
        ..Default::default()
    };
    let robot = raw::RawRobot {
        model: raw::RawRobotModel::Named("cartesian".into()),
        grasp: raw::RawGrasp::Point(zero()),
        base: None,
        plant: None,
        limits: None,
        sensor_rate: None,
        controller: raw::RawController::Passive(Default::default()),
        roles: Vec::new(),
    };
    (object, raw::RawPartners { human, robot })
}
