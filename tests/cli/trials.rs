//! Multi-trial scenarios through the binary: `dyad run` reports every trial, records one file
//! per trial, and `dyad report maze` measures S0's study.

use super::util::{dyad, repo, tmp};

/// The maze's `sng` and `mcdm` files in a folder of their own, shortened to one training
/// trial and two assisted ones.
fn short_maze(name: &str) -> std::path::PathBuf {
    let d = tmp(name);
    let m = repo().join("scenarios/maze");
    let frag = std::fs::read_to_string(m.join("_maze.yaml"))
        .unwrap()
        .replace("trials: 5\ntraining_trials: 5", "trials: 2\ntraining_trials: 1");
    assert!(frag.contains("trials: 2\ntraining_trials: 1"));
    std::fs::write(d.join("_maze.yaml"), frag).unwrap();
    for f in ["sng.yaml", "mcdm.yaml"] {
        std::fs::copy(m.join(f), d.join(f)).unwrap();
    }
    d
}

#[test]
fn run_reports_every_trial_and_records_one_file_each() {
    let d = short_maze("trials-run");
    let out = d.join("m.mcap");
    let r = dyad(&[
        "run",
        d.join("mcdm.yaml").to_str().unwrap(),
        "--json",
        "--record",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["trials_run"], 3);
    assert_eq!(v["training_trials"], 1);
    let trials = v["trials"].as_array().unwrap();
    let kinds: Vec<&str> = trials.iter().map(|t| t["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["training", "assisted", "assisted"]);
    for (k, t) in trials.iter().enumerate() {
        assert_eq!(t["trial"], k as u64 + 1);
        assert!(t["metrics"]["x_RMS"].as_f64().is_some(), "{t}");
        let p = d.join(format!("m.trial-{:02}.mcap", k + 1));
        assert_eq!(t["trace"], p.display().to_string());
        assert!(p.exists());
    }
    // The last trial's controller starts from the model trained on the one before: replaying
    // it re-runs the two before it and matches bit for bit.
    let p = dyad(&["replay", d.join("m.trial-03.mcap").to_str().unwrap(), "--json"]);
    assert_eq!(p.code, 0, "{}{}", p.stdout, p.stderr);
    let rv: serde_json::Value = serde_json::from_str(&p.stdout).unwrap();
    assert_eq!(rv["status"], "identical");
    let i = dyad(&["inspect", d.join("m.trial-03.mcap").to_str().unwrap(), "--json"]);
    assert!(i.stdout.contains("\"trial\""), "{}", i.stdout);
}

#[test]
fn report_maze_measures_each_assisted_trial_of_each_condition() {
    let d = short_maze("trials-report");
    let r = dyad(&[
        "report",
        "maze",
        "--dir",
        d.to_str().unwrap(),
        "--subjects",
        "1",
        "--json",
        "--plot",
        d.join("maze.svg").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let svg = std::fs::read_to_string(d.join("maze.svg")).unwrap();
    for text in ["x_RMS (mm)", "completion time (s)", "trial 2", "e) MCDM"] {
        assert!(svg.contains(text), "no `{text}` in the figure");
    }
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 4, "2 conditions × 2 assisted trials: {}", r.stdout);
    for row in rows {
        assert!(["sng", "mcdm"].contains(&row["condition"].as_str().unwrap()));
        assert!([1, 2].contains(&row["trial"].as_u64().unwrap()));
        assert!(row["u_d"].as_f64().unwrap() >= 0.0);
        assert!(row["completion_s"].as_f64().is_some(), "{row}");
        assert_eq!(row["properties_hold"], true);
    }
    // MCDM's first assisted trial is the planner (no model yet): the same measures as `sng`.
    let get = |c: &str, k: u64| {
        rows.iter()
            .find(|r| r["condition"] == c && r["trial"] == k)
            .unwrap()
            .clone()
    };
    assert_eq!(get("sng", 1)["u_d"], get("mcdm", 1)["u_d"]);
    assert!(get("mcdm", 2)["u_d"].as_f64().unwrap() < get("sng", 2)["u_d"].as_f64().unwrap());
}

/// Progress of a multi-trial run into a log (stderr not a terminal): one line per trial, not
/// a line rewritten with carriage returns.
#[test]
fn trial_progress_in_a_log_is_one_line_per_trial() {
    let d = short_maze("trials-progress");
    let r = dyad(&["run", d.join("sng.yaml").to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(!r.stderr.contains('\r'), "{:?}", r.stderr);
    let lines: Vec<&str> = r.stderr.lines().filter(|l| l.ends_with(" done")).collect();
    assert_eq!(
        lines,
        ["trial 1/3 done", "trial 2/3 done", "trial 3/3 done"],
        "{:?}",
        r.stderr
    );
}
