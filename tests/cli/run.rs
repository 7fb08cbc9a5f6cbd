//! `dyad run`.

use super::util::{dyad, tmp};

#[test]
fn run_prints_metrics_and_json_with_the_documented_fields() {
    let r = dyad(&["run", "scenarios/conflict/es1-c1.yaml"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("V_AVE") && r.stdout.contains("TCT"), "{}", r.stdout);
    let r = dyad(&["run", "scenarios/conflict/es1-c2.yaml", "--seed", "5", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    for k in [
        "scenario",
        "instance_sha256",
        "ticks",
        "wall_s",
        "outcome",
        "metrics",
        "properties",
    ] {
        assert!(v.get(k).is_some(), "missing {k}: {v}");
    }
    assert_eq!(v["scenario"], "es1-c2");
    assert_eq!(v["ticks"], 15001);
    assert_eq!(v["outcome"], "holds");
    assert_eq!(
        v["properties"].as_array().unwrap().len(),
        4,
        "the assumption and three properties"
    );
    assert_eq!(v["instance_sha256"].as_str().unwrap().len(), 64);
    // The default scenario runs with no file.
    assert_eq!(dyad(&["run"]).code, 0);
}

#[test]
fn a_planner_without_walls_to_sample_is_refused_with_exit_2_and_a_position() {
    // The SNG planner samples the obstacles' bounding box: with no obstacles there is no box.
    let d = super::util::tmp("lacks");
    let text = std::fs::read_to_string(super::util::repo().join("scenarios/conflict/es1-c1.yaml")).unwrap();
    let f = d.join("es1-sng.yaml");
    let text = text
        .replace("{ kind: passive }", "{ kind: sng, goal: B }")
        .replace(
            "  obstacles:\n    - { name: table, box: [1.2 m, 1.4 m, 0.05 m], at: [0.35 m, 0, -0.025 m] }\n",
            "",
        )
        .replace(
            "  - { name: collision-free, formula: \"always clearance(object) > 0 m\" }\n",
            "",
        );
    std::fs::write(&f, text).unwrap();
    let r = dyad(&["run", f.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("es1-sng.yaml:"), "{}", r.stderr);
    assert!(r.stderr.contains("no obstacles"), "{}", r.stderr);
}

#[test]
fn a_diverging_simulation_exits_3() {
    let d = tmp("diverge");
    let f = d.join("diverge.yaml");
    let text = std::fs::read_to_string(super::util::repo().join("scenarios/conflict/es1-c1.yaml"))
        .unwrap()
        .replace("mass: 2.5 kg", "mass: 10 g")
        .replace(
            "stiffness: uniform(150 N/m, 400 N/m)",
            "stiffness: 100000 N/m\n    damping: 0\n    max_force: 1000 N",
        )
        .replace("speed: uniform(0.08 m/s, 0.15 m/s)", "speed: 2 m/s");
    std::fs::write(&f, text).unwrap();
    let r = dyad(&["run", f.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("simulation fault at tick"), "{}", r.stdout);
}

#[test]
fn a_property_that_looks_past_the_end_of_the_run_is_refused() {
    let d = tmp("horizon");
    let f = d.join("h.yaml");
    let text = std::fs::read_to_string(super::util::repo().join("scenarios/conflict/es1-c1.yaml"))
        .unwrap()
        .replace("eventually[0 s, 13 s]", "eventually[0 s, 30 s]");
    std::fs::write(&f, text).unwrap();
    let r = dyad(&["run", f.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("looks 32 s ahead"), "{}", r.stderr);
    assert!(r.stderr.contains("h.yaml:"), "{}", r.stderr);
}

#[test]
fn explain_shows_what_a_template_expands_to() {
    let d = tmp("template");
    let f = d.join("t.yaml");
    let text = std::fs::read_to_string(super::util::repo().join("scenarios/conflict/es1-c1.yaml"))
        .unwrap()
        .replace(
            "properties:\n",
            "properties:\n  - { name: t-force, template: max_force, limit: 35 N }\n",
        );
    std::fs::write(&f, text).unwrap();
    let r = dyad(&["explain", f.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("# t-force: always (norm(robot.wrench.force) <= 35)"),
        "{}",
        r.stdout
    );
}
