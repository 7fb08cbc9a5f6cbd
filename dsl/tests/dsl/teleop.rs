//! The `teleop:` block: a teleoperation task reads, writes back and is refused as the
//! carrying task is.

use dyad_dsl::{ErrorKind, load_str};

/// A two-cube teleoperation scene (its numbers are S4's Touch X mapping, `scenarios/teleop`).
fn scene(extra: &str, properties: &str) -> String {
    format!(
        "scenario: t\nduration: 10 s\nteleop:\n  mapping: {{ scale: 5, offset: [0.5 m, 0, 0.25 m] }}\n  table: {{ at: [0.5 m, 0, 0] }}\n  objects:\n    - {{ name: red_1, colour: red, at: [0.55 m, -0.05 m, 0.02 m] }}\n    - {{ name: blue_1, colour: blue, at: [0.55 m, 0.05 m, 0.02 m], mass: 50 g }}\n  trays:\n    - {{ name: red_tray, colour: red, at: [0.45 m, -0.3 m, 0.01 m], size: [15 cm, 15 cm, 4 cm] }}\n    - {{ name: blue_tray, colour: blue, at: [0.45 m, 0.3 m, 0.01 m], size: [15 cm, 15 cm, 4 cm] }}\n  guidance: {{ mode: guided }}\n{extra}properties:\n{properties}"
    )
}

const LIMIT: &str = "  - { name: limit, formula: \"always norm(device.command) <= 7.9 N\" }\n";

fn refused(text: &str) -> (ErrorKind, String) {
    let e = load_str("t.yaml", text).expect_err("refused");
    (e.diagnostics[0].kind, e.render(false))
}

#[test]
fn a_teleoperation_scene_reads_with_its_defaults_and_plan() {
    let s = load_str("t.yaml", &scene("", LIMIT)).unwrap().scenario;
    let t = s.teleop.as_deref().expect("a teleoperation task");
    // Each object goes to the tray of its colour, in file order.
    assert_eq!(t.plan(), vec![(0, 0), (1, 1)]);
    assert_eq!(t.candidate_names(), ["red_1", "blue_1", "red_tray", "blue_tray"]);
    // Defaults: S4's gain and break time, 4 cm cubes of 100 g, docs/human-models.md §9.
    assert_eq!(t.guidance.gain.value(), 9.0);
    assert_eq!(t.guidance.break_time.value(), 0.3);
    assert_eq!(t.objects[0].size[2].value(), 0.04);
    assert_eq!((t.objects[0].mass.value(), t.objects[1].mass.value()), (0.1, 0.05));
    assert_eq!(t.operator.stiffness.value(), 300.0);
    assert_eq!(t.operator.perception_height.value(), 0.012);
    // `operator.goal` and `guidance.intent` are labelled by the candidates.
    assert_eq!(s.target_names(), t.candidate_names());
}

#[test]
fn an_instance_writes_its_teleoperation_task_back_and_reads_as_itself() {
    let extra = "  changes:\n    - { at: 2 s, object: blue_1 }\n  moves:\n    - { at: 3 s, object: red_1, to: [0.6 m, 0, 0.02 m] }\n  operator: { stiffness: \"uniform(200 N/m, 400 N/m)\" }\n";
    let s = load_str("t.yaml", &scene(extra, LIMIT)).unwrap().scenario;
    // The operator's stiffness is the family's one site.
    let sites = s.sites();
    assert_eq!(sites.len(), 1, "{sites:?}");
    let inst = s.instantiate(7);
    let k = inst.teleop.as_ref().unwrap().operator.stiffness.value();
    assert!((200.0..=400.0).contains(&k), "{k}");
    let yaml = inst.to_yaml();
    assert!(!yaml.contains("\npartners:") && !yaml.contains("\nobject:"), "{yaml}");
    let again = load_str("again.yaml", &yaml).unwrap().scenario.nominal();
    assert_eq!(again, inst);
    let t = again.teleop.as_ref().unwrap();
    assert_eq!((t.changes[0].object, t.moves[0].object), (1, 0));
    assert_eq!(t.moves[0].to[0].value(), 0.6);
}

#[test]
fn a_scenario_is_one_task_or_the_other() {
    let both = scene("", LIMIT).replace(
        "properties:",
        "object: { box: [0.1, 0.1, 0.1], mass: 1 kg, at: [0, 0, 0] }\nproperties:",
    );
    let (kind, text) = refused(&both);
    assert_eq!(kind, ErrorKind::WrongType, "{text}");
    assert!(text.contains("not both"), "{text}");
    let (kind, text) = refused("scenario: t\nduration: 1 s\n");
    assert_eq!(kind, ErrorKind::MissingKey, "{text}");
    assert!(text.contains("`teleop`"), "{text}");
}

#[test]
fn colours_names_and_references_are_checked() {
    // An object whose colour no tray has.
    let (kind, text) = refused(&scene("", LIMIT).replace("colour: blue, at: [0.55", "colour: green, at: [0.55"));
    assert_eq!(kind, ErrorKind::UndefinedName, "{text}");
    assert!(text.contains("no tray is `green`"), "{text}");
    // Two trays of one colour.
    let e = load_str(
        "t.yaml",
        &scene("", LIMIT).replace("name: blue_tray, colour: blue", "name: blue_tray, colour: red"),
    )
    .expect_err("two red trays");
    assert!(
        e.diagnostics.iter().any(|d| d.kind == ErrorKind::Duplicate),
        "{}",
        e.render(false)
    );
    // A change of mind to an object that is not there, with a suggestion.
    let (kind, text) = refused(&scene("  changes:\n    - { at: 2 s, object: blue_2 }\n", LIMIT));
    assert_eq!(kind, ErrorKind::UndefinedName, "{text}");
    assert!(text.contains("blue_1"), "{text}");
    // A name a formula could not write.
    let (kind, _) = refused(&scene("", LIMIT).replace("name: red_1", "name: red-1"));
    assert_eq!(kind, ErrorKind::Syntax);
    // Wrong units.
    let (kind, text) = refused(&scene("", LIMIT).replace("mass: 50 g", "mass: 50 N"));
    assert_eq!(kind, ErrorKind::WrongDimension, "{text}");
}

#[test]
fn formulas_name_the_teleoperation_signals_only() {
    // A carrying task's signal, and a distance to a body, are not a teleoperation task's.
    for formula in [
        "always norm(object.pose) < 1 m",
        "always dist(object, red_1) < 1 m",
        "always robot.clearance > 0 m",
    ] {
        let (kind, text) = refused(&scene("", &format!("  - {{ name: p, formula: \"{formula}\" }}\n")));
        assert!(
            matches!(
                kind,
                ErrorKind::UndefinedName | ErrorKind::UnknownSignal | ErrorKind::WrongType
            ),
            "{formula}: {text}"
        );
    }
    // Its own signals, labels and the arm's joints are.
    let ok = "  - { name: a, formula: \"always (guidance.against -> eventually[0 s, 301 ms] not guidance.against)\" }\n  - { name: b, formula: \"eventually operator.goal == blue_tray\" }\n  - { name: c, formula: \"always robot.joints.qd.j7 < 10 rad/s\" }\n";
    load_str("t.yaml", &scene("", ok)).unwrap();
    // And a carrying task cannot name them.
    let carry = super::util::base().replace(
        "properties:",
        "properties:\n  - { name: g, formula: \"always norm(device.force) < 8 N\" }",
    );
    let e = load_str("c.yaml", &carry).expect_err("carry");
    assert!(e.render(false).contains("device.force"), "{}", e.render(false));
}
