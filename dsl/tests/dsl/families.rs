//! Families: distributions, nominal instances and seeded draws.

use super::util::base;
use dyad_dsl::{Dist, Site, load_str};

fn family() -> dyad_dsl::Scenario {
    let text = base().replace(
        "    intent:",
        "    reaction_delay: uniform(100 ms, 300 ms)\n    stiffness: normal(200 N/m, 20 N/m)\n    max_force: choice(30 N, 40 N, 50 N)\n    speed: grid(0.05 m/s, 0.15 m/s, 3)\n    intent:",
    )
    .replace("goal: B", "goal: \"choice(E, B)\"");
    load_str("family.yaml", &text).unwrap().scenario
}

#[test]
fn nominal_values_are_midpoints_and_first_choices() {
    let s = family();
    let n = s.nominal();
    assert_eq!(n.human.reaction_delay.value(), 0.2);
    assert_eq!(n.human.stiffness.value(), 200.0);
    assert_eq!(n.human.max_force.value(), 30.0);
    assert_eq!(n.human.speed.value(), 0.1);
    assert_eq!(n.sites().len(), 0, "an instance is concrete");
    assert_eq!(s.sites().len(), 5);
    assert!(
        s.sites()
            .iter()
            .any(|x| matches!(x, Site::Num { path, dist: Dist::Uniform { lo, hi }, .. }
        if path == "partners.human.reaction_delay" && (*lo, *hi) == (0.1, 0.3)))
    );
    assert!(s.sites().iter().any(|x| matches!(x, Site::Name { path, choices }
        if path == "partners.human.intent[0].goal" && choices == &["E", "B"])));
}

#[test]
fn draws_are_seeded_inside_their_support_and_differ_across_seeds() {
    let s = family();
    let a = s.instantiate(7);
    assert_eq!(a, s.instantiate(7), "same seed, same instance");
    let mut seen = std::collections::BTreeSet::new();
    for seed in 0..200 {
        let i = s.instantiate(seed);
        let d = i.human.reaction_delay.value();
        assert!((0.1..=0.3).contains(&d));
        let k = i.human.stiffness.value();
        assert!((140.0..=260.0).contains(&k), "normal truncated at 3 sigma: {k}");
        assert!([30.0, 40.0, 50.0].contains(&i.human.max_force.value()));
        let v = i.human.speed.value();
        assert!([0.05, 0.1, 0.15].iter().any(|g| (g - v).abs() < 1e-12), "{v}");
        seen.insert(d.to_bits());
        assert_eq!(i.seed, seed);
    }
    assert!(seen.len() > 190, "uniform draws differ across seeds");
}

#[test]
fn an_unquoted_distribution_in_a_flow_mapping_gets_a_hint() {
    let text = base().replace(
        "{ kind: passive }",
        "{ kind: conflict-resolver, vote_window: uniform(10, 30) }",
    );
    let e = load_str("x.yaml", &text).unwrap_err();
    assert!(
        e.diagnostics[0]
            .help
            .as_deref()
            .unwrap_or("")
            .contains("quote the value"),
        "{}",
        e.render(false)
    );
}

#[test]
fn integer_fields_refuse_continuous_distributions() {
    let text = base().replace(
        "{ kind: passive }",
        "{ kind: conflict-resolver, vote_window: \"uniform(10, 30)\" }",
    );
    let e = load_str("x.yaml", &text).unwrap_err();
    assert!(e.has(dyad_dsl::ErrorKind::BadDistribution), "{}", e.render(false));
    let text = base().replace(
        "{ kind: passive }",
        "{ kind: conflict-resolver, vote_window: \"choice(10, 20, 40)\" }",
    );
    load_str("x.yaml", &text).unwrap();
    let text = base().replace("{ kind: passive }", "{ kind: conflict-resolver, vote_window: 20.5 }");
    assert!(load_str("x.yaml", &text).is_err());
}

#[test]
fn defaults_come_from_the_seed_papers() {
    let text = base().replace("{ kind: passive }", "{ kind: conflict-resolver }");
    let s = load_str("x.yaml", &text).unwrap().scenario;
    let dyad_dsl::controllers::Controller::ConflictResolver(c) = &s.robot.controller else {
        panic!()
    };
    // S3: K_A = 0.0167, tau_A = 0.054, n = 30, d_t = 8 cm, d_s = 4 cm, xi = 125, theta = 0.08.
    assert_eq!(c.gain.value(), 125.0);
    assert_eq!(c.catchment.value(), 0.08);
    assert_eq!(c.start_ramp.value(), 0.04);
    assert_eq!(c.window.value(), 30.0);
    assert_eq!(c.settle_threshold.value(), 0.08);
    assert_eq!(c.vote_window.value(), 20.0);
    assert_eq!(c.vote_hop.value(), 10.0);
    let dyad_dsl::model::Plant::Admittance(dyad_dsl::model::AdmittanceParams { gain, time_constant }) = &s.robot.plant
    else {
        panic!()
    };
    assert_eq!((gain.value(), time_constant.value()), (0.0167, 0.054));
    assert_eq!(s.robot.sensor_rate.value(), 125.0);
    // S0: M = 100 kg, D = 400 N s/m for the planners and learners.
    let text = base().replace("{ kind: passive }", "{ kind: sng, goal: B }");
    let s = load_str("x.yaml", &text).unwrap().scenario;
    let dyad_dsl::model::Plant::Virtual(dyad_dsl::model::VirtualParams { mass, damping }) = &s.robot.plant else {
        panic!()
    };
    assert_eq!((mass.value(), damping.value()), (100.0, 400.0));
    let dyad_dsl::controllers::Controller::Sng(p) = &s.robot.controller else {
        panic!()
    };
    assert_eq!(
        (p.alpha.value(), p.confidence.value(), p.speed.value()),
        (0.99, 0.99, 0.025)
    );
    // The plane and no smallest ball unless asked (docs/algorithms.md §1.1: r_min = 0).
    assert_eq!(p.space, dyad_dsl::controllers::SngSpace::Plane);
    assert_eq!(p.min_radius.value(), 0.0);
    let text = base().replace(
        "{ kind: passive }",
        "{ kind: sng, goal: B, space: pose, min_radius: 4 cm }",
    );
    let s = load_str("x.yaml", &text).unwrap().scenario;
    let dyad_dsl::controllers::Controller::Sng(p) = &s.robot.controller else {
        panic!()
    };
    assert_eq!(
        (p.space, p.min_radius.value()),
        (dyad_dsl::controllers::SngSpace::Pose, 0.04)
    );
    // Written back, and read back equal.
    let inst = s.nominal();
    let again = load_str("i.yaml", &inst.to_yaml()).unwrap().scenario.nominal();
    assert_eq!(again, inst);
}

#[test]
fn a_pose_plan_is_for_the_planner_alone_and_spaces_are_spelled_out() {
    let e = load_str(
        "x.yaml",
        &base().replace("{ kind: passive }", "{ kind: sng, goal: B, space: poses }"),
    )
    .unwrap_err();
    let text = e.render(false);
    assert!(
        text.contains("unknown SNG space `poses`") && text.contains("pose"),
        "{text}"
    );
    let e = load_str(
        "x.yaml",
        &base().replace("{ kind: passive }", "{ kind: mcdm, sng: { goal: B, space: pose } }"),
    )
    .unwrap_err();
    let text = e.render(false);
    assert!(text.contains("a 6-D pose plan runs only as `kind: sng`"), "{text}");
    assert!(text.contains("x.yaml"), "{text}");
}
