//! S4's teleoperation task through the binary: a run's measures and trace, its replay bit for
//! bit, and `dyad train promp` writing the primitives a guided scenario then runs on.

use super::util::{dyad, tmp};

/// Two cubes, two trays: S4's scene reduced to what a test can demonstrate quickly.
fn two_cubes(guidance: &str) -> String {
    format!(
        "scenario: two-cubes\nduration: 25 s\nseed: 3\nteleop:\n  mapping: {{ scale: 5, offset: [0.5 m, 0, 0.25 m] }}\n  table: {{ at: [0.5 m, 0, 0] }}\n  objects:\n    - {{ name: red_1, colour: red, at: [0.55 m, -0.05 m, 0.02 m] }}\n    - {{ name: blue_1, colour: blue, at: [0.55 m, 0.05 m, 0.02 m] }}\n  trays:\n    - {{ name: red_tray, colour: red, at: [0.45 m, -0.3 m, 0.01 m], size: [15 cm, 15 cm, 4 cm] }}\n    - {{ name: blue_tray, colour: blue, at: [0.45 m, 0.3 m, 0.01 m], size: [15 cm, 15 cm, 4 cm] }}\n  guidance: {guidance}\nproperties:\n  - {{ name: limit, formula: \"always norm(device.command) <= 7.9 N\" }}\n  - {{ name: sorted, formula: \"eventually remote.sorted > 1.5\" }}\n"
    )
}

#[test]
fn a_manual_sort_is_measured_recorded_and_replayed_bit_for_bit() {
    let d = tmp("teleop-replay");
    let scenario = d.join("manual.yaml");
    std::fs::write(&scenario, two_cubes("{ mode: manual }")).unwrap();
    let trace = d.join("manual.mcap");
    let r = dyad(&[
        "run",
        scenario.to_str().unwrap(),
        "--json",
        "--record",
        trace.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let m = &v["metrics"];
    // Both cubes sorted, each taking at least one close; the trial ends before the run.
    assert_eq!(m["sorted"], 2.0, "{m}");
    assert_eq!(m["completed"], 1.0, "{m}");
    assert!(m["attempts"].as_f64().unwrap() >= 2.0, "{m}");
    let time = m["time"].as_f64().unwrap();
    assert!(time > 5.0 && time < 25.0, "{m}");
    // A tool that moved from the start to two cubes and two trays 30 cm to each side has
    // travelled at least the 4 × 25 cm between them.
    assert!(m["path_length"].as_f64().unwrap() > 1.0, "{m}");
    assert!(m["sparc"].as_f64().unwrap() < 0.0, "{m}");
    let r = dyad(&["inspect", trace.to_str().unwrap()]);
    assert!(
        r.stdout.contains("/robot/joint_states") && r.stdout.contains("/signals"),
        "{}",
        r.stdout
    );
    // A carrying task's topics are not written for a teleoperation task.
    assert!(
        !r.stdout.contains("/object/pose") && !r.stdout.contains("/human/wrench"),
        "{}",
        r.stdout
    );
    let r = dyad(&["replay", trace.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("bit for bit"), "{}", r.stdout);
}

#[test]
fn train_promp_writes_the_primitives_a_guided_run_uses_and_its_trace_carries() {
    let d = tmp("teleop-promp");
    let scenario = d.join("manual.yaml");
    std::fs::write(&scenario, two_cubes("{ mode: manual }")).unwrap();
    let file = d.join("two.promp");
    let r = dyad(&[
        "train",
        "promp",
        scenario.to_str().unwrap(),
        "--demonstrations",
        "3",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains("red_1") && r.stdout.contains("3 demonstrations"),
        "{}",
        r.stdout
    );
    let bytes = std::fs::read(&file).unwrap();
    assert!(bytes.starts_with(b"DYADPROMP 1 "));
    let guided = d.join("guided.yaml");
    std::fs::write(&guided, two_cubes("{ mode: guided, primitives: two.promp }")).unwrap();
    let trace = d.join("guided.mcap");
    let r = dyad(&[
        "run",
        guided.to_str().unwrap(),
        "--json",
        "--record",
        trace.to_str().unwrap(),
    ]);
    assert!(r.code == 0 || r.code == 1, "{}{}", r.stdout, r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let limit = v["properties"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "limit")
        .unwrap()
        .clone();
    assert_eq!(limit["holds"], true, "{limit}");
    // The primitives travel in the trace: the replay needs no file on disk.
    std::fs::remove_file(&file).unwrap();
    let r = dyad(&["replay", trace.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("bit for bit"), "{}", r.stdout);
    // The DQN trained on the scene (briefly: a test of the command, not of the learner,
    // whose agreement the engine's tests assert) drives a guided run that reports how often
    // it agreed with the oracle.
    let intent = d.join("two.intent");
    std::fs::write(&file, &bytes).unwrap();
    let r = dyad(&[
        "train",
        "intent-dqn",
        guided.to_str().unwrap(),
        "--steps",
        "300",
        "--out",
        intent.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains("reach") && r.stdout.contains("held-out positions"),
        "{}",
        r.stdout
    );
    let dqn = d.join("dqn.yaml");
    std::fs::write(
        &dqn,
        two_cubes("{ mode: guided, primitives: two.promp, intent: two.intent }"),
    )
    .unwrap();
    let trace2 = d.join("dqn.mcap");
    let r = dyad(&[
        "run",
        dqn.to_str().unwrap(),
        "--json",
        "--record",
        trace2.to_str().unwrap(),
    ]);
    assert!(r.code == 0 || r.code == 1, "{}{}", r.stdout, r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let a = v["metrics"]["intent_agreement"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&a), "{v}");
    std::fs::remove_file(&intent).unwrap();
    std::fs::remove_file(&file).unwrap();
    let r = dyad(&["replay", trace2.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    // A primitives file for another scene is refused by name, before anything runs.
    let three = two_cubes("{ mode: guided, primitives: other.promp }").replace(
        "  trays:",
        "    - { name: red_2, colour: red, at: [0.62 m, 0, 0.02 m] }\n  trays:",
    );
    std::fs::write(d.join("other.promp"), &bytes).unwrap();
    std::fs::write(d.join("three.yaml"), three).unwrap();
    let r = dyad(&["run", d.join("three.yaml").to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stderr.contains("red_2") && r.stderr.contains("dyad train promp"),
        "{}",
        r.stderr
    );
    // A damaged one too.
    std::fs::write(d.join("other.promp"), &bytes[..bytes.len() / 2]).unwrap();
    let r = dyad(&["run", d.join("three.yaml").to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
}

#[test]
fn report_teleop_runs_the_balanced_design_and_tests_each_measure() {
    let r = dyad(&["report", "teleop", "--subjects", "2", "--trials", "1", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let trials = v["trials"].as_array().unwrap();
    assert_eq!(trials.len(), 4);
    // Operator 0 starts manual, operator 1 guided (S4's two groups).
    let block = |c: &str, s: u64| {
        trials
            .iter()
            .find(|t| t["condition"] == c && t["subject"] == s)
            .unwrap()["block"]
            .as_u64()
            .unwrap()
    };
    assert_eq!((block("manual", 0), block("guided", 0)), (1, 2));
    assert_eq!((block("manual", 1), block("guided", 1)), (2, 1));
    let c = v["comparisons"].as_array().unwrap();
    let names: Vec<&str> = c.iter().map(|x| x["measure"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "completion time",
            "energy",
            "trajectory length",
            "SPARC",
            "grasping attempts",
            "correctly sorted"
        ]
    );
    for x in c {
        let counts = matches!(x["measure"].as_str(), Some("grasping attempts" | "correctly sorted"));
        assert_eq!(x["test"], if counts { "W" } else { "t" }, "{x}");
        let p = x["p"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&p), "{x}");
    }
    // The means are the trials' own: the guided time is the mean of the two guided trials.
    let mean = |c: &str| {
        trials
            .iter()
            .filter(|t| t["condition"] == c)
            .map(|t| t["measures"]["time"].as_f64().unwrap())
            .sum::<f64>()
            / 2.0
    };
    assert!((c[0]["guided"][0].as_f64().unwrap() - mean("guided")).abs() < 1e-9);
    assert!((c[0]["manual"][0].as_f64().unwrap() - mean("manual")).abs() < 1e-9);
    let r = dyad(&["report", "teleop", "--file", "scenarios/conflict/es1-c1.yaml"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("not a teleoperation scenario"), "{}", r.stderr);
}
