//! The property language: parsing, name resolution, unit checks, state robustness.

use dyad_dsl::formula::{CmpOp, Expr, Formula, ScenarioVocabulary, Vocabulary, parse_formula};

fn vocab() -> ScenarioVocabulary {
    ScenarioVocabulary::for_controller("conflict-resolver", &["B", "E"], &["table"])
}

fn parse(t: &str) -> Formula {
    parse_formula(t, &vocab()).unwrap_or_else(|e| panic!("{t}: {e:?}"))
}

#[test]
fn the_design_examples_parse_to_the_expected_trees() {
    let f = parse("always norm(robot.wrench.force) <= 40 N");
    assert_eq!(
        f,
        Formula::Always(
            None,
            Box::new(Formula::Cmp {
                lhs: Expr::Norm("robot.wrench.force".into()),
                op: CmpOp::Le,
                rhs: Expr::Const(40.0)
            })
        )
    );
    let f = parse("always (human.intent_changed -> eventually[0 s, 1.5 s] robot.role == follower)");
    let Formula::Always(None, body) = f else { panic!() };
    let Formula::Implies(a, b) = *body else { panic!() };
    assert_eq!(*a, Formula::Indicator(Expr::Column("human.intent_changed".into())));
    let Formula::Eventually(Some(iv), inner) = *b else {
        panic!()
    };
    assert_eq!((iv.lo, iv.hi), (0.0, 1.5));
    assert_eq!(
        *inner,
        Formula::Indicator(Expr::EnumIs {
            column: "robot.role".into(),
            index: 0,
            label: "follower".into()
        })
    );
    let f = parse("always clearance(object) > 0 m");
    assert!(f.columns().contains("clearance(object)"));
}

#[test]
fn every_operator_of_the_language_parses() {
    for t in [
        "not (t > 1 s) and t < 2 s or t >= 3 s",
        "(t > 1 s) iff (t > 2 s)",
        "(t > 1 s) until[0 s, 1 s] (t > 2 s)",
        "(t > 1 s) since (t > 2 s)",
        "once[0.1 s, 0.5 s] robot.prediction == CD",
        "historically robot.prediction != CP",
        "rise (human.goal == E)",
        "fall (robot.role == proactive)",
        "prev (t > 0 s) and next (t > 0 s)",
        "abs(robot.wrench.force.x - human.force.x) <= 5 N",
        "min(dist(object, B), dist(object, E)) < 2 cm",
        "max(norm(human.force), norm(robot.wrench.force)) <= 2 * 30 N",
        "norm(robot.wrench.force) / 2 <= 20 N",
        "-object.vel.y <= 1 m/s",
        "dist(robot.ee, human.hand) >= 10 cm",
        "robot.apf.scale <= 1",
        "true",
        "eventually[0 s, 1 s] false or true",
    ] {
        parse(t);
    }
}

#[test]
fn unit_mismatches_and_unknown_names_are_refused_with_a_position() {
    let cases = [
        ("norm(human.force) <= 40 m", dyad_dsl::ErrorKind::WrongDimension, 0),
        (
            "norm(human.force) + dist(object, B) <= 1",
            dyad_dsl::ErrorKind::WrongDimension,
            0,
        ),
        (
            "always norm(robot.wrench.forse) <= 40 N",
            dyad_dsl::ErrorKind::UnknownSignal,
            12,
        ),
        ("robot.role == leeder", dyad_dsl::ErrorKind::UndefinedName, 14),
        ("robot.role <= follower", dyad_dsl::ErrorKind::WrongType, 0),
        ("dist(object, Q) < 1 cm", dyad_dsl::ErrorKind::UndefinedName, 13),
        ("clearance(B) > 0", dyad_dsl::ErrorKind::UndefinedName, 10),
        ("norm(human.force)", dyad_dsl::ErrorKind::WrongType, 0),
        ("eventually[1 s, 0 s] true", dyad_dsl::ErrorKind::BadInterval, 10),
        ("eventually[-1 s, 0 s] true", dyad_dsl::ErrorKind::BadInterval, 10),
        ("always (t <= ", dyad_dsl::ErrorKind::Syntax, 13),
        ("human.force <= 1 N", dyad_dsl::ErrorKind::WrongType, 0),
        ("robot.sng.ball > 1", dyad_dsl::ErrorKind::UnknownSignal, 0),
    ];
    for (t, kind, at) in cases {
        let e = parse_formula(t, &vocab()).expect_err(t);
        assert_eq!(e.kind, kind, "{t}: {e:?}");
        assert_eq!(e.range.start, at, "{t}: {e:?}");
    }
}

#[test]
fn printed_formulas_parse_back_to_the_same_tree() {
    for t in [
        "always (human.intent_changed -> eventually[0 s, 1.5 s] robot.role == follower)",
        "always norm(robot.wrench.force) <= 40 N",
        "(t > 1 s) until[0 s, 1 s] (dist(object, B) < 3 cm)",
        "historically[0 s, 0.2 s] robot.prediction != CP",
        "min(dist(object, B), 2 * dist(object, E)) < 2 cm",
    ] {
        let f = parse(t);
        let again = parse(&f.to_string());
        assert_eq!(f, again, "{t} printed as {f}");
    }
}

#[test]
fn state_robustness_follows_the_stl_definitions() {
    // rho(e <= c) = c - e; and/or = min/max; -> = max(-a, b); enum indicator = ±0.5. The
    // compiled form on one row, as the engine evaluates `when:` conditions.
    let columns = [
        ("robot.wrench.force.x", 3.0),
        ("robot.wrench.force.y", 4.0),
        ("robot.wrench.force.z", 0.0),
        ("robot.role", 0.0),
        ("dist(object,B)", 0.05),
        ("t", 2.0),
    ];
    let row: Vec<f64> = columns.iter().map(|(_, v)| *v).collect();
    let r = |t: &str| {
        let c = dyad_dsl::formula::Compiled::new(&parse(t), &|n| columns.iter().position(|(c, _)| *c == n)).unwrap();
        assert!(!c.is_temporal());
        c.eval_row(&row, &mut Vec::new())
    };
    assert_eq!(r("norm(robot.wrench.force) <= 40 N"), 35.0);
    assert_eq!(r("norm(robot.wrench.force) >= 40 N"), -35.0);
    assert_eq!(r("robot.role == follower"), 0.5);
    assert_eq!(r("robot.role == proactive"), -0.5);
    assert_eq!(r("robot.role != proactive"), 0.5);
    assert!((r("dist(object, B) < 3 cm") + 0.02).abs() < 1e-15);
    assert_eq!(r("t > 1 s and t < 5 s"), 1.0);
    assert_eq!(r("t > 3 s or t < 5 s"), 3.0);
    assert_eq!(r("t > 3 s -> t > 10 s"), 1.0);
    assert_eq!(r("t == 2 s"), 0.0);
    assert_eq!(r("(t > 1 s) iff (t > 3 s)"), -2.0);
    assert!(!parse("t > 1 s and robot.role == follower").is_temporal());
    assert!(parse("eventually t > 1 s").is_temporal());
}

#[test]
fn the_vocabulary_follows_the_controller() {
    let passive = ScenarioVocabulary::for_controller("passive", &[], &[]);
    assert!(passive.signal("robot.apf.force").is_none());
    assert!(vocab().signal("robot.apf.force").is_some());
    let sng = ScenarioVocabulary::for_controller("homotopy", &[], &[]);
    assert!(sng.signal("robot.sng.ball").is_some());
    assert!(sng.signal("robot.thmm.certainty").is_some());
}

/// An arm's per-joint signals exist for its joints only, with their units: a torque bound
/// in N·m type-checks, one in N does not, and a seventh joint of a six-joint arm is unknown.
#[test]
fn joint_signals_follow_the_robot() {
    use dyad_dsl::formula::NameInfo;
    use dyad_dsl::model::JointMotion::{Prismatic, Revolute};
    let ur5 = ScenarioVocabulary::for_controller("apf", &[], &[]).with_joints(&[Revolute; 6]);
    assert!(
        matches!(ur5.signal("robot.joints.tau.j6"), Some(NameInfo::Scalar(Some(d))) if d == dyad_dsl::units::Dim::TORQUE)
    );
    assert!(ur5.signal("robot.joints.q.j7").is_none());
    assert!(ur5.signal("robot.joints.q.j0").is_none());
    assert!(ur5.signal("robot.joints.q.j01").is_none());
    assert!(ur5.signal("robot.joints.q.j+1").is_none());
    assert!(ur5.signal_names().contains(&"robot.joints.qd.j3".to_string()));
    assert!(parse_formula("always abs(robot.joints.tau.j2) < 150 N*m", &ur5).is_ok());
    assert!(parse_formula("always abs(robot.joints.tau.j2) < 150 N", &ur5).is_err());
    assert!(parse_formula("always robot.joints.q.j1 < 2 rad", &ur5).is_ok());
    let cartesian = ScenarioVocabulary::for_controller("apf", &[], &[]);
    assert!(cartesian.signal("robot.joints.q.j1").is_none());
    // A prismatic axis (the planar device) moves in m, m/s and N.
    let device = ScenarioVocabulary::for_controller("sng", &[], &[]).with_joints(&[Prismatic; 2]);
    assert!(parse_formula("always abs(robot.joints.tau.j1) < 200 N", &device).is_ok());
    assert!(parse_formula("always abs(robot.joints.tau.j1) < 200 N*m", &device).is_err());
    assert!(parse_formula("always robot.joints.q.j2 < 0.3 m", &device).is_ok());
    assert!(parse_formula("always robot.joints.qd.j2 < 2 m/s", &device).is_ok());
    assert!(parse_formula("always robot.joints.q.j2 < 0.3 rad", &device).is_err());
    assert!(device.signal("robot.joints.q.j3").is_none());
    // An articulated robot's links have a clearance; a cartesian gripper has no links.
    assert!(parse_formula("always robot.clearance > 0 m", &ur5).is_ok());
    assert!(parse_formula("always robot.clearance > 0 s", &ur5).is_err());
    assert!(parse_formula("always robot.clearance > 0 m", &cartesian).is_err());
    // A mobile base has a body but no joints.
    let base = ScenarioVocabulary::for_controller("passive", &[], &[]).with_body(true);
    assert!(parse_formula("always robot.clearance > 0.1 m", &base).is_ok());
    assert!(base.signal("robot.joints.q.j1").is_none());
}
