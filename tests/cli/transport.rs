//! S2 through the binary: the five demonstrations recorded and learned by `dyad train tp-gmm`
//! give the shipped model; demonstrations from CSV files; what is refused and how.

use super::util::{dyad, repo, tmp};

/// A model file's JSON body (after its header line).
fn body(bytes: &[u8]) -> serde_json::Value {
    let nl = bytes.iter().position(|&b| b == b'\n').unwrap();
    serde_json::from_slice(&bytes[nl + 1..]).unwrap()
}

#[test]
fn the_shipped_s2_model_is_what_train_learns_from_the_five_recorded_demonstrations() {
    let d = tmp("tpgmm-shipped");
    for k in 1..=5 {
        let trace = d.join(format!("s2-demo-{k}.mcap"));
        let r = dyad(&[
            "run",
            &format!("scenarios/transport/s2-demo-{k}.yaml"),
            "--record",
            trace.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    }
    let model = d.join("m.tpgmm");
    let r = dyad(&[
        "train",
        "tp-gmm",
        "--demos",
        d.to_str().unwrap(),
        "--out",
        model.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stdout.contains("start frame") && r.stdout.contains("target frame"),
        "{}",
        r.stdout
    );
    let mut mine = body(&std::fs::read(&model).unwrap());
    let mut shipped = body(&std::fs::read(repo().join("scenarios/transport/s2.tpgmm")).unwrap());
    // The build that trained it and the traces' bytes (which name their build) may differ;
    // everything learned must not.
    for m in [&mut mine, &mut shipped] {
        m["dyad"] = serde_json::Value::Null;
        for demo in m["demos"].as_array_mut().unwrap() {
            demo["sha256"] = serde_json::Value::Null;
        }
    }
    assert_eq!(
        mine, shipped,
        "retrain: dyad train tp-gmm --demos DIR --out scenarios/transport/s2.tpgmm"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("m.report.json")).unwrap()).unwrap();
    assert_eq!(report["states"], 5);
    assert_eq!(report["components"].as_array().unwrap().len(), 5);
    let ll: Vec<f64> = report["log_likelihood"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        ll.windows(2).all(|w| w[1] >= w[0] - 1e-9),
        "EM never loses likelihood: {ll:?}"
    );
}

/// A straight carry as a demonstration CSV (docs/algorithms.md §3.5): the end effector at rest
/// pressing 10 N along x while it moves along y.
fn csv(start_y: f64, target_y: f64) -> String {
    let mut s = String::from(
        "t,x,y,z,vx,vy,vz,fx,fy,fz,start.x,start.y,start.z,start.yaw,target.x,target.y,target.z,target.yaw\n",
    );
    for k in 0..=400 {
        let t = k as f64 * 0.01;
        let y = start_y + (target_y - start_y) * t / 4.0;
        let v = (target_y - start_y) / 4.0;
        s.push_str(&format!(
            "{t},0.3,{y},0.25,0,{v},0,10,0,0,0.45,{start_y},0.25,0,0.45,{target_y},0.25,0\n"
        ));
    }
    s
}

#[test]
fn demonstrations_come_from_csv_files_and_bad_ones_are_refused_with_the_column_named() {
    let d = tmp("tpgmm-csv");
    std::fs::write(d.join("a.csv"), csv(-0.2, 0.2)).unwrap();
    std::fs::write(d.join("b.csv"), csv(-0.25, 0.1)).unwrap();
    let model = d.join("m.tpgmm");
    let r = dyad(&[
        "train",
        "tp-gmm",
        "--demos",
        d.join("a.csv").to_str().unwrap(),
        d.join("b.csv").to_str().unwrap(),
        "--states",
        "3",
        "--out",
        model.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let m = body(&std::fs::read(&model).unwrap());
    assert_eq!(m["priors"].as_array().unwrap().len(), 3);
    // The attractor of a 10 N press at rest sits 10/500 m = 2 cm ahead in x: in the start
    // frame every component's x is 0.3 + 0.02 − 0.45 = −0.13 m (the motion along y adds
    // K^V v / K^P there, not in x).
    for c in m["mu"].as_array().unwrap() {
        let x = c[0][1].as_f64().unwrap();
        assert!((x + 0.13).abs() < 1e-9, "{x}");
    }
    // Refusals: a missing column, a frame that changes, NaN, nothing to learn from.
    let bad = d.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    let cases = [
        ("no-fz.csv", csv(-0.2, 0.2).replace(",fz,", ",gz,"), "`fz`"),
        (
            "moving-frame.csv",
            {
                let mut s = csv(-0.2, 0.2);
                s.push_str("4.01,0.3,0.2,0.25,0,0,0,10,0,0,0.45,-0.3,0.25,0,0.45,0.2,0.25,0\n");
                s
            },
            "`start.y` changes",
        ),
        ("nan.csv", csv(-0.2, 0.2).replacen("0.3,", "NaN,", 2), "NaN"),
    ];
    for (name, text, says) in cases {
        let f = bad.join(name);
        std::fs::write(&f, text).unwrap();
        let r = dyad(&[
            "train",
            "tp-gmm",
            "--demos",
            f.to_str().unwrap(),
            "--out",
            model.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 2, "{name}: {}", r.stderr);
        assert!(
            r.stderr.contains(name) && r.stderr.contains(says),
            "{name}: {}",
            r.stderr
        );
    }
    let empty = d.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let r = dyad(&["train", "tp-gmm", "--demos", empty.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("holds no demonstrations"), "{}", r.stderr);
    // A trace of a controller without frames says what to record instead.
    let trace = d.join("c2.mcap");
    assert_eq!(
        dyad(&[
            "run",
            "scenarios/conflict/es2-c2.yaml",
            "--record",
            trace.to_str().unwrap()
        ])
        .code,
        1
    );
    let r = dyad(&["train", "tp-gmm", "--demos", trace.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("`demonstrator`"), "{}", r.stderr);
    assert_eq!(dyad(&["train", "tp-gmm", "--demos", "x.csv", "--states", "0"]).code, 2);
}

#[test]
fn a_scenario_whose_model_is_missing_or_damaged_is_refused_before_it_runs() {
    let d = tmp("tpgmm-model");
    let text = std::fs::read_to_string(repo().join("scenarios/transport/s2-reproduce.yaml")).unwrap();
    let good = std::fs::read(repo().join("scenarios/transport/s2.tpgmm")).unwrap();
    let mut damaged = good.clone();
    let at = damaged.len() / 2;
    damaged[at] ^= 0x01;
    std::fs::write(d.join("damaged.tpgmm"), &damaged).unwrap();
    let cases = [
        (
            text.replace("model: s2.tpgmm", "model: nope.tpgmm"),
            "dyad train tp-gmm",
        ),
        (text.replace("model: s2.tpgmm", "model: damaged.tpgmm"), "damaged"),
        (text.replace("model: s2.tpgmm, ", ""), "dyad train tp-gmm"),
    ];
    for (i, (yaml, says)) in cases.iter().enumerate() {
        let f = d.join(format!("case-{i}.yaml"));
        std::fs::write(&f, yaml).unwrap();
        let r = dyad(&["run", f.to_str().unwrap()]);
        assert_eq!(r.code, 2, "case {i}: {}{}", r.stdout, r.stderr);
        assert!(r.stderr.contains(says), "case {i}: {}", r.stderr);
    }
}

#[test]
fn a_reproduction_trace_carries_its_model_and_replays_bit_for_bit_without_it() {
    let d = tmp("tpgmm-replay");
    std::fs::copy(repo().join("scenarios/transport/s2.tpgmm"), d.join("m.tpgmm")).unwrap();
    let text = std::fs::read_to_string(repo().join("scenarios/transport/s2-release.yaml")).unwrap();
    let f = d.join("s2-release.yaml");
    std::fs::write(&f, text.replace("model: s2.tpgmm", "model: m.tpgmm")).unwrap();
    let trace = d.join("t.mcap");
    let r = dyad(&["run", f.to_str().unwrap(), "--record", trace.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    std::fs::remove_file(d.join("m.tpgmm")).unwrap();
    let r = dyad(&["replay", trace.to_str().unwrap(), "--json"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["status"], "identical");
}

#[test]
fn report_transport_prints_the_readme_s_tables_and_draws_the_figure() {
    let d = tmp("tpgmm-report");
    let fig = d.join("fig.svg");
    let r = dyad(&["report", "transport", "--plot", fig.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let lines: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with("figure "))
        .collect();
    assert!(lines.len() >= 20, "{}", r.stdout);
    for l in lines {
        assert!(
            readme.contains(l),
            "the README lacks\n{l}\n(re-run `dyad report transport`)"
        );
    }
    // Every S2 claim holds in simulation, by its stated rule.
    assert_eq!(r.stdout.matches("| holds |").count(), 4, "{}", r.stdout);
    let svg = std::fs::read_to_string(&fig).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("press on the load"),
        "{}",
        &svg[..200.min(svg.len())]
    );
    // The folder must hold the study's files.
    let r = dyad(&["report", "transport", "--dir", d.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("s2-demo-1.yaml"), "{}", r.stderr);
}
