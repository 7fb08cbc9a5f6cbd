//! `dyad run --record`, `dyad inspect`, `dyad replay`, `dyad monitor --mcap`.

use super::util::{dyad, repo, shipped, tmp};
use serde_json::Value;

/// The robustness `dyad run --json` reports for property `name`.
fn robustness_of(run: &Value, name: &str) -> f64 {
    let props = run["properties"].as_array().unwrap();
    props.iter().find(|p| p["name"] == name).unwrap()["robustness"]
        .as_f64()
        .unwrap()
}

fn record(file: &str, out: &std::path::Path) -> super::util::Run {
    dyad(&["run", file, "--record", out.to_str().unwrap()])
}

/// Writes `bytes` with byte `at` XOR-ed with `mask` to `path` (a hand-damaged trace).
fn write_flipped(bytes: &[u8], at: usize, mask: u8, path: &std::path::Path) {
    let mut bad = bytes.to_vec();
    bad[at] ^= mask;
    std::fs::write(path, &bad).unwrap();
}

#[test]
fn every_runnable_shipped_scenario_replays_bit_for_bit() {
    let d = tmp("replay-all");
    let mut replayed = 0;
    let mut refused = Vec::new();
    for f in shipped() {
        let out = d.join(format!("{}.mcap", f.replace('/', "_")));
        let r = record(&f, &out);
        if r.code == 2 {
            // Refused by this build (its header says so; see scenarios.rs).
            refused.push(format!("{f}: {}", r.stderr.lines().next().unwrap_or("")));
            continue;
        }
        // A multi-trial scenario records one file per trial. Replaying trial k re-runs the
        // k − 1 before it, so one file replays trial 7 (the second assisted trial of the
        // maze, the first whose controller starts from a learned model) and the others the
        // first assisted one.
        let multi = dyad::dsl::load_file(&super::util::repo().join(&f))
            .unwrap()
            .scenario
            .trials
            .is_multi();
        let out = if multi {
            for k in 1..=10 {
                let p = d.join(format!("{}.trial-{k:02}.mcap", f.replace('/', "_")));
                assert!(p.exists(), "{f}: no {}", p.display());
            }
            let k = if f.ends_with("mcdm.yaml") { 7 } else { 6 };
            d.join(format!("{}.trial-{k:02}.mcap", f.replace('/', "_")))
        } else {
            out
        };
        assert!(out.exists(), "{f}: {}", r.stderr);
        let p = dyad(&["replay", out.to_str().unwrap(), "--json"]);
        assert_eq!(p.code, 0, "{f}: {}{}", p.stdout, p.stderr);
        let v: serde_json::Value = serde_json::from_str(&p.stdout).unwrap();
        assert_eq!(v["status"], "identical");
        let s = dyad::dsl::load_file(&super::util::repo().join(&f)).unwrap().scenario;
        assert_eq!(
            v["verdicts_confirmed"].as_u64().unwrap() as usize,
            s.assume.len() + s.properties.len(),
            "{f}"
        );
        replayed += 1;
    }
    assert_eq!(
        replayed, 63,
        "C1-C3 for ES1-ES3 and C2, C3 on the UR5, ES2/C2 on the user URDF elbow6 (primitives and meshes) and on mobile-2x7, ES2/C2 and C3 with a person, the two planted families, TS1-TS16, the five maze conditions and SNG on the ThrustTube, the door, the out-of-reach UR5, the telepresence tray, S2's five demonstrations, three tests and family, S4's seven teleoperation scenarios; refused: {refused:#?}"
    );
}

#[test]
fn inspect_reports_topics_and_verdicts_and_monitor_reads_the_trace() {
    let d = tmp("inspect");
    let out = d.join("es1.mcap");
    assert_eq!(record("scenarios/conflict/es1-c1.yaml", &out).code, 0);
    let r = dyad(&["inspect", out.to_str().unwrap(), "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["complete"], true);
    assert_eq!(v["run"]["scenario_id"], "es1-c1");
    assert_eq!(v["run"]["seed"], "11");
    assert_eq!(v["topics"]["/signals"]["messages"], 15001);
    assert_eq!(v["topics"]["/scene"]["schema"], "foxglove.SceneUpdate");
    assert_eq!(v["verdicts"].as_array().unwrap().len(), 4);
    // The monitor on the trace agrees with the run's own verdict.
    let run = dyad(&["run", "scenarios/conflict/es1-c1.yaml", "--json"]);
    let j: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    let want = robustness_of(&j, "bounded-force");
    let m = dyad(&[
        "monitor",
        "--mcap",
        out.to_str().unwrap(),
        "--formula",
        "always norm(robot.wrench.force) <= 40 N",
    ]);
    assert_eq!(m.code, 0, "{}", m.stderr);
    assert_eq!(m.stdout.trim().parse::<f64>().unwrap(), want);
}

#[test]
fn damaged_changed_and_foreign_traces_give_the_right_errors() {
    let d = tmp("damaged");
    let good = d.join("good.mcap");
    assert_eq!(record("scenarios/conflict/es1-c2.yaml", &good).code, 0);
    let bytes = std::fs::read(&good).unwrap();
    // A flipped byte in a chunk: a CRC or a record length no longer holds; replay refuses
    // the file (2).
    let f = d.join("flipped.mcap");
    write_flipped(&bytes, bytes.len() / 2, 0x55, &f);
    let r = dyad(&["replay", f.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}", r.stdout);
    assert!(r.stderr.contains("damaged"), "{}", r.stderr);
    // A flipped byte anywhere is a finding, never a crash: inspect reads what it can and
    // exits 0 or 2. (A flip that decompressed to a record length of 3e18 once made the mcap
    // reader allocate that much and abort; vendor/mcap/PATCHES.md.)
    for i in 1..64 {
        let at = i * bytes.len() / 64;
        write_flipped(&bytes, at, 0x55, &f);
        let r = dyad(&["inspect", f.to_str().unwrap()]);
        assert!(
            r.code == 0 || r.code == 2,
            "byte {at} flipped: exit {}\n{}",
            r.code,
            r.stderr
        );
    }
    // Truncated: inspect shows what is readable and where it breaks; replay refuses it.
    let t = d.join("truncated.mcap");
    std::fs::write(&t, &bytes[..bytes.len() / 2]).unwrap();
    let r = dyad(&["inspect", t.to_str().unwrap(), "--json"]);
    assert_eq!(r.code, 2);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["complete"], false);
    assert!(v["messages"].as_u64().unwrap() > 0 && v["error"].is_string(), "{v}");
    assert_eq!(v["run"]["scenario_id"], "es1-c2");
    assert_eq!(dyad(&["replay", t.to_str().unwrap()]).code, 2);
    // A changed attachment: its SHA-256 no longer matches dyad.run.
    let yaml_at = bytes.windows(9).position(|w| w == b"scenario:").unwrap();
    let c = d.join("changed.mcap");
    write_flipped(&bytes, yaml_at + 10, 0x01, &c);
    let r = dyad(&["replay", c.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("SHA-256") || r.stderr.contains("damaged"),
        "{}",
        r.stderr
    );
    // Not a trace at all.
    let n = d.join("not.mcap");
    std::fs::write(&n, b"hello").unwrap();
    assert_eq!(dyad(&["replay", n.to_str().unwrap()]).code, 2);
    assert_eq!(dyad(&["inspect", n.to_str().unwrap()]).code, 2);
}

/// A user URDF travels with its trace: `robot.urdf` is attached byte for byte, and replay
/// runs from it even after the file on disk is gone; a changed copy is refused.
/// A user URDF whose collision meshes are found through `package://`: the trace attaches
/// every mesh under its filename, and replay runs from those copies with the meshes gone.
#[test]
fn a_user_urdf_s_meshes_travel_with_its_trace() {
    let d = tmp("mesh-trace");
    let repo = super::util::repo();
    let pkg = d.join("robots/elbow6_description");
    for sub in ["urdf", "meshes"] {
        std::fs::create_dir_all(pkg.join(sub)).unwrap();
        for f in std::fs::read_dir(repo.join("scenarios/robots/elbow6_description").join(sub)).unwrap() {
            let f = f.unwrap().path();
            std::fs::copy(&f, pkg.join(sub).join(f.file_name().unwrap())).unwrap();
        }
    }
    std::fs::create_dir_all(d.join("conflict")).unwrap();
    std::fs::copy(
        repo.join("scenarios/conflict/es2-c2-ur5.yaml"),
        d.join("conflict/es2-c2-ur5.yaml"),
    )
    .unwrap();
    let s = "include: es2-c2-ur5.yaml\nscenario: e6m\nduration: 2 s\n\
             partners:\n  robot:\n    model: { urdf: ../robots/elbow6_description/urdf/elbow6.urdf, ee_link: tcp }\n    base: [-0.35 m, 0, -0.30 m]\n\
             properties:\n  - { name: clear, formula: \"always robot.clearance > 0 m\" }\n";
    let file = d.join("conflict/e6m.yaml");
    std::fs::write(&file, s).unwrap();
    let out = d.join("e6m.mcap");
    let r = record(file.to_str().unwrap(), &out);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let r = dyad(&["inspect", out.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let names: Vec<&str> = v["attachments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    let want: Vec<String> = [
        "base.stl",
        "forearm.stl",
        "upper_arm.stl",
        "wrist_flange.obj",
        "wrist_roll.stl",
    ]
    .iter()
    .map(|m| format!("robot.mesh:package://elbow6_description/meshes/{m}"))
    .chain(["instance.yaml".into(), "robot.urdf".into()])
    .collect();
    let mut sorted = want.clone();
    sorted.sort();
    assert_eq!(names, sorted, "{v}");
    let obj = std::fs::read(pkg.join("meshes/wrist_flange.obj")).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    assert!(
        bytes.windows(obj.len()).any(|w| w == obj.as_slice()),
        "the mesh's exact bytes"
    );
    std::fs::remove_dir_all(pkg.join("meshes")).unwrap();
    let p = dyad(&["replay", out.to_str().unwrap(), "--json"]);
    assert_eq!(p.code, 0, "{}{}", p.stdout, p.stderr);
    let v: serde_json::Value = serde_json::from_str(&p.stdout).unwrap();
    assert_eq!(v["status"], "identical");
    // With the meshes gone the scenario itself cannot run: exit 2, naming the link and file.
    let r = dyad(&["validate", file.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stderr.contains("base_link") && r.stderr.contains("elbow6_description"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_user_urdf_travels_with_its_trace() {
    let d = tmp("urdf-trace");
    let repo = super::util::repo();
    std::fs::create_dir_all(d.join("conflict")).unwrap();
    std::fs::create_dir_all(d.join("robots")).unwrap();
    std::fs::copy(
        repo.join("scenarios/conflict/es2-c2-ur5.yaml"),
        d.join("conflict/es2-c2-ur5.yaml"),
    )
    .unwrap();
    let urdf = std::fs::read(repo.join("scenarios/robots/elbow6.urdf")).unwrap();
    std::fs::write(d.join("robots/elbow6.urdf"), &urdf).unwrap();
    let s = "include: es2-c2-ur5.yaml\nscenario: e6\nduration: 3 s\n\
             partners:\n  robot:\n    model: { urdf: ../robots/elbow6.urdf, ee_link: tcp }\n    base: [-0.35 m, 0, -0.30 m]\n\
             properties:\n  - { name: f, formula: \"always norm(robot.wrench.force) <= 40 N\" }\n";
    let file = d.join("conflict/e6.yaml");
    std::fs::write(&file, s).unwrap();
    let out = d.join("e6.mcap");
    let r = record(file.to_str().unwrap(), &out);
    assert!(r.code <= 1, "{}{}", r.stdout, r.stderr);
    let r = dyad(&["inspect", out.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(
        v["attachments"],
        serde_json::json!(["instance.yaml", "robot.urdf"]),
        "{v}"
    );
    let bytes = std::fs::read(&out).unwrap();
    assert!(
        bytes.windows(urdf.len()).any(|w| w == urdf.as_slice()),
        "the URDF's exact bytes"
    );
    std::fs::remove_file(d.join("robots/elbow6.urdf")).unwrap();
    let p = dyad(&["replay", out.to_str().unwrap(), "--json"]);
    assert_eq!(p.code, 0, "{}{}", p.stdout, p.stderr);
    let v: serde_json::Value = serde_json::from_str(&p.stdout).unwrap();
    assert_eq!(v["status"], "identical");
    // One byte of the attached URDF changed (its name): refused, not re-simulated.
    let at = bytes.windows(13).position(|w| w == b"name=\"elbow6\"").unwrap();
    let c = d.join("changed.mcap");
    write_flipped(&bytes, at + 7, 0x01, &c);
    let r = dyad(&["replay", c.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
}

#[test]
fn a_classifier_model_travels_with_its_trace() {
    // A conflict resolver naming its own model file: the file's bytes travel in the instance
    // and its trace (`controller.model`), so a replay needs no file, and a changed file is
    // refused by the hash the instance was written with.
    let d = tmp("model-trace");
    let repo = super::util::repo();
    std::fs::copy(repo.join("engine/models/conflict-classifier.rf"), d.join("m.rf")).unwrap();
    let text = std::fs::read_to_string(repo.join("scenarios/conflict/es2-c3.yaml"))
        .unwrap()
        .replace(
            "{ kind: conflict-resolver }",
            "{ kind: conflict-resolver, model: m.rf }",
        );
    assert!(text.contains("model: m.rf"));
    let file = d.join("mine.yaml");
    std::fs::write(&file, &text).unwrap();
    let out = d.join("mine.mcap");
    let r = record(file.to_str().unwrap(), &out);
    assert!(r.code <= 1, "{}{}", r.stdout, r.stderr);
    let r = dyad(&["inspect", out.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(
        v["attachments"],
        serde_json::json!(["controller.model", "instance.yaml"]),
        "{v}"
    );
    let explained = dyad(&["explain", file.to_str().unwrap()]);
    // The instance pins the file to its hash.
    let sha = super::util::sha256_hex(&std::fs::read(d.join("m.rf")).unwrap());
    assert!(
        explained.stdout.contains(&format!("sha256: {sha}")),
        "{}",
        explained.stdout
    );
    // Pinned to that hash, the scenario loads; once the file changes, it is refused.
    let pinned = d.join("pinned.yaml");
    std::fs::write(
        &pinned,
        text.replace("model: m.rf", &format!("model: {{ file: m.rf, sha256: {sha} }}")),
    )
    .unwrap();
    let r = dyad(&["validate", pinned.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let mut changed = std::fs::read(d.join("m.rf")).unwrap();
    changed.push(0);
    std::fs::write(d.join("m.rf"), &changed).unwrap();
    let r = dyad(&["validate", pinned.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stderr.contains("bad-model") && r.stderr.contains("not the") && r.stderr.contains(&sha),
        "{}",
        r.stderr
    );
    std::fs::remove_file(d.join("m.rf")).unwrap();
    let p = dyad(&["replay", out.to_str().unwrap(), "--json"]);
    assert_eq!(p.code, 0, "{}{}", p.stdout, p.stderr);
    let v: serde_json::Value = serde_json::from_str(&p.stdout).unwrap();
    assert_eq!(v["status"], "identical");
    // Without the file, the scenario itself no longer loads: the error names it.
    let r = dyad(&["validate", file.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("m.rf") && r.stderr.contains("dyad train conflict-classifier"),
        "{}",
        r.stderr
    );
}

#[test]
fn verdicts_in_the_trace_are_stamped_at_the_times_run_reports() {
    let d = tmp("verdict-times");
    let t = d.join("es2-c2-ur5.mcap");
    let r = dyad(&[
        "run",
        "scenarios/conflict/es2-c2-ur5.yaml",
        "--record",
        t.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let run: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let i = dyad(&["inspect", t.to_str().unwrap(), "--json"]);
    assert_eq!(i.code, 0, "{}", i.stderr);
    let inspected: serde_json::Value = serde_json::from_str(&i.stdout).unwrap();
    let verdicts = inspected["verdicts"].as_array().unwrap();
    let props = run["properties"].as_array().unwrap();
    assert_eq!(verdicts.len(), props.len());
    let mut late = 0;
    for p in props {
        let v = verdicts.iter().find(|v| v["property"] == p["name"]).unwrap();
        let ns = v["timestamp"]["sec"].as_u64().unwrap() * 1_000_000_000 + v["timestamp"]["nsec"].as_u64().unwrap();
        let at = p["at_s"].as_f64().unwrap();
        assert_eq!(ns, (at * 1e9).round() as u64, "{}", p["name"]);
        late += (ns > 14_000_000_000) as usize;
    }
    // Not every verdict at the 15 s end, as before this layout.
    assert!(late < props.len(), "{verdicts:?}");
}

#[test]
fn plot_draws_the_violated_properties_and_refuses_unknown_names() {
    let d = tmp("plot");
    let t = d.join("es2-c2.mcap");
    assert_eq!(
        dyad(&["run", "scenarios/conflict/es2-c2.yaml", "--record", t.to_str().unwrap()]).code,
        1
    );
    let r = dyad(&["plot", t.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let svg = std::fs::read_to_string(d.join("es2-c2.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    // ES2 under C2 breaks parks-at-E and conflict-latency; the bound of parks-at-E is 3 cm.
    for text in [
        "parks-at-E: violated",
        "conflict-latency: violated",
        "bound 0.03",
        "violated at 1.705 s",
    ] {
        assert!(svg.contains(text), "no `{text}` in the figure");
    }
    assert!(
        !svg.contains("bounded-force"),
        "a holding property is drawn only when asked"
    );
    let out = d.join("force.svg");
    let r = dyad(&[
        "plot",
        t.to_str().unwrap(),
        "--property",
        "bounded-force",
        "--signal",
        "robot.wrench.force",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("bounded-force: holds") && svg.contains("bound 40") && svg.contains("robot.wrench.force.z"));
    for bad in [["--property", "nope"], ["--signal", "nope"]] {
        let r = dyad(&["plot", t.to_str().unwrap(), bad[0], bad[1]]);
        assert_eq!(r.code, 2, "{bad:?}");
        assert!(r.stderr.contains("nope"), "{}", r.stderr);
    }
    let not = d.join("not.mcap");
    std::fs::write(&not, b"not a trace").unwrap();
    assert_eq!(dyad(&["plot", not.to_str().unwrap()]).code, 2);
    // A second run is drawn only when it is of the same scenario.
    let other = d.join("es2-c3.mcap");
    dyad(&[
        "run",
        "scenarios/conflict/es2-c3.yaml",
        "--record",
        other.to_str().unwrap(),
    ]);
    let r = dyad(&["plot", t.to_str().unwrap(), "--compare", other.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("compare runs of one scenario"), "{}", r.stderr);
    let r = dyad(&[
        "plot",
        t.to_str().unwrap(),
        "--compare",
        t.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(
        svg.contains("parks-at-E: first: violated, second: violated") && svg.contains("second: violated at 1.705 s")
    );
    // `dyad check --out` draws each counterexample beside its trace.
    let cx = d.join("cx");
    let r = dyad(&[
        "check",
        "scenarios/explore/planted-apf-gain.yaml",
        "--budget",
        "8",
        "--out",
        cx.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let svg = std::fs::read_to_string(cx.join("planted-apf-gain/bounded-force/plot.svg")).unwrap();
    assert!(svg.contains("bounded-force: shrunk: violated, found: violated") && svg.contains("bound 40"));
}

/// Follows a Foxglove message path's field part (`.force.x`) into a decoded message.
fn field<'a>(msg: &'a Value, fields: &str) -> Option<&'a Value> {
    fields
        .split('.')
        .filter(|f| !f.is_empty())
        .try_fold(msg, |v, f| v.get(f))
}

#[test]
fn robustness_is_recorded_over_time_and_the_layout_names_only_what_the_trace_holds() {
    let d = tmp("layout");
    let t = d.join("es2-c2.mcap");
    let file = "scenarios/conflict/es2-c2.yaml";
    let run = dyad(&["run", file, "--record", t.to_str().unwrap(), "--json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let verdicts: Value = serde_json::from_str(&run.stdout).unwrap();
    let bytes = std::fs::read(&t).unwrap();
    let rec = dyad_engine::record::read::inspect(&bytes);
    let (names, columns, period) = dyad_engine::record::read::signal_columns(&bytes).unwrap();
    let col = |n: &str| &columns[names.iter().position(|c| c == n).unwrap()];
    let (fx, fy, fz) = (
        col("robot.wrench.force.x"),
        col("robot.wrench.force.y"),
        col("robot.wrench.force.z"),
    );
    // `always norm(robot.wrench.force) <= 40 N`: its body's robustness is 40 − |F| at each
    // sample, computed here from the recorded force.
    let mut samples = 0;
    let mut least = f64::INFINITY;
    for m in rec.messages.iter().filter(|m| m.topic == "/robustness") {
        let v: Value = m.json().unwrap();
        if v["property"] != "bounded-force" {
            continue;
        }
        let k = (m.log_time as f64 * 1e-9 / period).round() as usize;
        let want = 40.0 - (fx[k] * fx[k] + fy[k] * fy[k] + fz[k] * fz[k]).sqrt();
        let got = v["robustness"].as_f64().unwrap();
        assert!(
            (got - want).abs() < 1e-9,
            "at {} ns: {got} against 40 − |F| = {want}",
            m.log_time
        );
        least = least.min(got);
        samples += 1;
    }
    // At the scene rate (50 Hz) over the 15 s run.
    assert_eq!(samples, 751);
    let bf = robustness_of(&verdicts, "bounded-force");
    assert!(
        least >= bf - 1e-9 && least - bf < 0.5,
        "sampled least {least}, verdict {bf}"
    );

    // The layout for this scenario: every panel placed once, every message path on a topic
    // the trace holds, with a field its messages have, a robustness filter per property.
    let r = dyad(&["layout", file]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let layout: Value = serde_json::from_str(&r.stdout).unwrap();
    let config = layout["configById"].as_object().unwrap();
    fn leaves(v: &Value, out: &mut Vec<String>) {
        match v {
            Value::String(s) => out.push(s.clone()),
            Value::Object(o) => {
                assert!(matches!(o["direction"].as_str(), Some("row" | "column")), "{v}");
                leaves(&o["first"], out);
                leaves(&o["second"], out);
            }
            _ => panic!("not a layout tree: {v}"),
        }
    }
    let mut placed = Vec::new();
    leaves(&layout["layout"], &mut placed);
    placed.sort();
    let mut ids: Vec<String> = config.keys().cloned().collect();
    ids.sort();
    assert_eq!(placed, ids);
    let mut plotted = Vec::new();
    for (id, cfg) in config {
        for p in cfg["paths"].as_array().into_iter().flatten() {
            let path = p["value"].as_str().unwrap();
            let (topic, rest) = path.split_at(path[1..].find(['.', '{']).unwrap() + 1);
            let (filter, fields) = match rest.strip_prefix('{') {
                Some(r) => {
                    let (f, fields) = r.split_once('}').unwrap();
                    (Some(f), fields)
                }
                None => (None, rest),
            };
            let msgs: Vec<Value> = rec
                .messages
                .iter()
                .filter(|m| m.topic == topic)
                .map(|m| m.json().unwrap())
                .filter(|v: &Value| match filter {
                    Some(f) => {
                        let (k, want) = f.split_once("==").unwrap();
                        v[k] == want.trim_matches('"')
                    }
                    None => true,
                })
                .collect();
            assert!(!msgs.is_empty(), "{id}: `{path}` selects no message of the trace");
            for v in &msgs {
                let x = field(v, fields).unwrap_or_else(|| panic!("{id}: `{path}`: no field in {v}"));
                assert!(x.is_number() || x.is_string(), "{id}: `{path}` is {x}");
            }
            if let Some(f) = filter {
                plotted.push(f.to_string());
            }
        }
    }
    for p in verdicts["properties"].as_array().unwrap() {
        let name = p["name"].as_str().unwrap();
        assert!(
            plotted.contains(&format!("property==\"{name}\"")),
            "no robustness plot of {name}"
        );
    }
    // The shipped layout is the one for the embedded default scenario.
    let shipped = std::fs::read_to_string(repo().join("docs/foxglove-layout.json")).unwrap();
    assert_eq!(
        shipped,
        dyad(&["layout"]).stdout,
        "regenerate with `dyad layout --out docs/foxglove-layout.json`"
    );
}

/// A trace of the first layout, `dyad-trace/1` (JSON messages with JSON Schemas), recorded by
/// dyad at b2d32e6 before the protobuf layout (`tests/traces/dyad-trace-1-ur5.mcap`: 2 s of
/// `es2-c2-ur5` without `parks-at-E`, whose window is longer than the run), is still read:
/// `inspect` lists it and its verdicts, `monitor --mcap` evaluates a property on its
/// `/signals` to the robustness that build recorded, and `replay` re-simulates it and finds
/// every message equal value for value, saying so.
#[test]
fn a_trace_of_the_json_layout_is_still_inspected_monitored_and_replayed() {
    let t = repo().join("tests/traces/dyad-trace-1-ur5.mcap");
    let t = t.to_str().unwrap();
    let r = dyad(&["inspect", t, "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let i: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(i["run"]["layout"], "dyad-trace/1");
    assert_eq!(i["messages"], 21030);
    let recorded = i["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["property"] == "bounded-force")
        .unwrap()["robustness"]
        .as_f64()
        .unwrap();
    let r = dyad(&[
        "monitor",
        "--mcap",
        t,
        "--formula",
        "always norm(robot.wrench.force) <= 40 N",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let monitored: f64 = r.stdout.trim().parse().unwrap();
    assert_eq!(
        monitored.to_bits(),
        recorded.to_bits(),
        "{monitored} against {recorded}"
    );
    let r = dyad(&["replay", t, "--json"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let j: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["status"], "identical");
    assert_eq!(j["compared"], "values");
    assert_eq!(j["messages"], 21030);
    assert_eq!(j["verdicts_confirmed"], 8);
    assert!(
        j["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("`dyad-trace/1`")),
        "{j}"
    );
}

/// A planning controller's path from the start is drawn once, at t = 0, on `/robot/plan`: a
/// line strip in the world frame that begins where the object starts (the first `/signals`
/// row) and ends within the goal tolerance of the planner's target (`robot.target_estimate`),
/// for S0's planar plan (the maze's assisted trial) and the 6-D board plan; a run of a
/// controller that plans nothing (the maze's training trial, the robot following) has no
/// such channel.
#[test]
fn a_planning_controller_s_path_is_drawn_on_robot_plan() {
    let dir = tmp("trace-plan");
    for (file, trace) in [
        ("scenarios/door/board-6d.yaml", "board.mcap"),
        ("scenarios/maze/sng.yaml", "maze.mcap"),
    ] {
        let out = dir.join(trace);
        let r = record(file, &out);
        assert!(r.code == 0 || r.code == 1, "{file}: {}", r.stderr);
        let traces: Vec<std::path::PathBuf> = if file.contains("maze") {
            // Ten trials, the first five training ones.
            vec![dir.join("maze.trial-01.mcap"), dir.join("maze.trial-10.mcap")]
        } else {
            vec![out]
        };
        for (n, path) in traces.iter().enumerate() {
            let bytes = std::fs::read(path).unwrap();
            let rec = dyad_engine::record::read::inspect(&bytes);
            assert!(rec.complete, "{}: {:?}", path.display(), rec.error);
            let plans: Vec<&dyad_engine::record::read::Message> =
                rec.messages.iter().filter(|m| m.topic == "/robot/plan").collect();
            if file.contains("maze") && n == 0 {
                assert!(plans.is_empty(), "a training trial plans nothing");
                continue;
            }
            assert_eq!(plans.len(), 1, "{}", path.display());
            assert_eq!(plans[0].log_time, 0);
            let v = plans[0].json().unwrap();
            let e = &v["entities"][0];
            assert_eq!(
                (e["id"].as_str(), e["frame_id"].as_str()),
                (Some("robot/plan"), Some("world"))
            );
            let points = e["lines"][0]["points"].as_array().unwrap();
            assert!(points.len() > 10 && points.len() <= dyad_engine::PlannedPath::POINTS + 1);
            let p = |q: &Value| {
                [
                    q["x"].as_f64().unwrap(),
                    q["y"].as_f64().unwrap(),
                    q["z"].as_f64().unwrap(),
                ]
            };
            let (names, cols, _) = dyad_engine::record::read::signal_columns(&bytes).unwrap();
            let at0 = |n: &str| cols[names.iter().position(|x| x == n).unwrap()][0];
            let start = [at0("object.pose.x"), at0("object.pose.y"), at0("object.pose.z")];
            let goal = [
                at0("robot.target_estimate.x"),
                at0("robot.target_estimate.y"),
                at0("robot.target_estimate.z"),
            ];
            let d = |a: [f64; 3], b: [f64; 3]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
            assert!(
                d(p(&points[0]), start) < 1e-9,
                "{file}: starts at {:?}, not {start:?}",
                p(&points[0])
            );
            let end = p(points.last().unwrap());
            // The planar plan is kept at S0's demonstration rate (the samples its HMM learns
            // from), so its last sample may fall one sample (< 1 cm at the plan's speed) short
            // of where the simulation stopped, inside the goal tolerance.
            assert!(
                d(end, goal) < dyad_engine::metrics::GOAL_TOLERANCE + 0.01,
                "{file}: ends at {end:?}, {} m from the goal {goal:?}",
                d(end, goal)
            );
        }
    }
}

/// The telepresence base is drawn: `/tf` places `robot_base` at its axle's midpoint turned by
/// its heading (`robot.base.*`), and the handle the diff-drive kinematics put 0.30 m ahead of
/// the axle, computed here from that transform, is where `/robot/ee` says the grasp is, at
/// every scene frame; `/scene` has the base's body in that frame.
#[test]
fn the_telepresence_base_is_drawn_where_its_handle_holds_the_grasp() {
    let out = tmp("trace-base").join("tp.mcap");
    let r = record("scenarios/robots/telepresence-tray.yaml", &out);
    assert!(r.code == 0 || r.code == 1, "{}", r.stderr);
    let bytes = std::fs::read(&out).unwrap();
    let rec = dyad_engine::record::read::inspect(&bytes);
    let ee: std::collections::BTreeMap<u64, Value> = rec
        .messages
        .iter()
        .filter(|m| m.topic == "/robot/ee")
        .map(|m| (m.log_time, m.json().unwrap()))
        .collect();
    let mut frames = 0;
    let mut turned = 0.0_f64;
    for m in rec.messages.iter().filter(|m| m.topic == "/tf") {
        let v = m.json().unwrap();
        let t = v["transforms"]
            .as_array()
            .unwrap()
            .iter()
            .find(|t| t["child_frame_id"] == "robot_base")
            .expect("world → robot_base");
        assert_eq!(t["parent_frame_id"], "world");
        let (x, y) = (
            t["translation"]["x"].as_f64().unwrap(),
            t["translation"]["y"].as_f64().unwrap(),
        );
        let q = &t["rotation"];
        assert_eq!(
            (q["x"].as_f64(), q["y"].as_f64()),
            (Some(0.0), Some(0.0)),
            "a turn about z"
        );
        let heading = 2.0 * q["z"].as_f64().unwrap().atan2(q["w"].as_f64().unwrap());
        turned = turned.max(heading.abs());
        let handle = [x + 0.30 * heading.cos(), y + 0.30 * heading.sin()];
        let p = &ee[&m.log_time]["pose"]["position"];
        let grasp = [p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap()];
        assert!(
            (handle[0] - grasp[0]).hypot(handle[1] - grasp[1]) < 1e-9,
            "t = {} ns: handle {handle:?}, grasp {grasp:?}",
            m.log_time
        );
        frames += 1;
    }
    assert!(frames > 100 && turned > 0.5, "{frames} frames, turned {turned} rad");
    let scene = rec
        .messages
        .iter()
        .find(|m| m.topic == "/scene")
        .unwrap()
        .json()
        .unwrap();
    let base = scene["entities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == "robot/base")
        .expect("the base in /scene");
    assert_eq!(
        (base["frame_id"].as_str(), base["frame_locked"].as_bool()),
        (Some("robot_base"), Some(true))
    );
    assert_eq!(base["cylinders"][0]["size"]["x"].as_f64(), Some(0.5));
}
