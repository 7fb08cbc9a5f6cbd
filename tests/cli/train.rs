//! `dyad train conflict-classifier` and `dyad report conflict`, through the binary.

use super::util::{dyad, repo, tmp};

#[test]
fn train_writes_a_model_that_a_scenario_can_name_and_report_prints_s3s_table() {
    let d = tmp("train");
    let model = d.join("m.rf");
    let r = dyad(&[
        "train",
        "conflict-classifier",
        "--subjects",
        "2",
        "--repetitions",
        "1",
        "--test-per-subject",
        "4",
        "--trees",
        "4",
        "--out",
        model.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("held-out accuracy"), "{}", r.stdout);
    assert!(r.stdout.contains("| CD |"), "{}", r.stdout);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("m.report.json")).unwrap()).unwrap();
    assert_eq!(report["trials"], 32, "16 scenarios × 2 subjects");
    assert_eq!(report["test_trials"], 8);
    let acc = report["test"]["accuracy"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&acc));
    // A scenario naming the model, relative to its own folder.
    let text = std::fs::read_to_string(repo().join("scenarios/conflict/es3-c3.yaml")).unwrap();
    let mine = text.replace(
        "{ kind: conflict-resolver }",
        "{ kind: conflict-resolver, model: m.rf }",
    );
    assert_ne!(mine, text);
    let file = d.join("es3-mine.yaml");
    std::fs::write(&file, &mine).unwrap();
    let r = dyad(&["run", file.to_str().unwrap(), "--json"]);
    assert!(r.code == 0 || r.code == 1, "{}{}", r.stdout, r.stderr);
    // A missing model is a setup error that says how to make one.
    let missing = d.join("es3-missing.yaml");
    std::fs::write(&missing, mine.replace("m.rf", "nope.rf")).unwrap();
    let r = dyad(&["run", missing.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("nope.rf") && r.stderr.contains("dyad train conflict-classifier"),
        "{}",
        r.stderr
    );
    // Bad options are refused before anything runs.
    assert_eq!(dyad(&["train", "conflict-classifier", "--stride", "0"]).code, 2);
    let none = d.join("empty");
    std::fs::create_dir_all(&none).unwrap();
    let r = dyad(&["train", "conflict-classifier", "--scenarios", none.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("no training scenarios"), "{}", r.stderr);

    // A cell that cannot be set up (its model is missing) is invalid input, exit 2.
    let cells = d.join("cells");
    std::fs::create_dir_all(&cells).unwrap();
    std::fs::write(cells.join("es3-c3.yaml"), mine.replace("m.rf", "nope.rf")).unwrap();
    let r = dyad(&[
        "report",
        "conflict",
        "--dir",
        cells.to_str().unwrap(),
        "--subjects",
        "1",
        "--repetitions",
        "1",
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("nope.rf"), "{}", r.stderr);

    let fig = d.join("conflict.svg");
    let r = dyad(&[
        "report",
        "conflict",
        "--subjects",
        "1",
        "--repetitions",
        "1",
        "--plot",
        fig.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for row in ["| ES1 | C1 |", "| ES2 | C3 |", "| ES3 | C2 |", "F_H_AVE: vs C1"] {
        assert!(r.stdout.contains(row), "{row}: {}", r.stdout);
    }
    // The table as bar charts: a panel per measure, ES1–ES3 along x, C1–C3 as bars.
    let svg = std::fs::read_to_string(&fig).unwrap();
    for text in ["V_AVE (m/s)", "TCT (s)", "ES3", "C3"] {
        assert!(svg.contains(text), "no `{text}` in the figure");
    }
}

#[test]
fn the_report_tables_in_the_readme_are_the_commands_output() {
    // `dyad report conflict` with both partners at its defaults: every table row and claim
    // it prints is in the README (the v1 rows reproduce the earlier versions' bit for bit).
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    for partner in ["person", "intent-driven"] {
        let r = dyad(&["report", "conflict", "--partner", partner]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let rows: Vec<&str> = r
            .stdout
            .lines()
            .filter(|l| {
                l.starts_with("| ES") || l.starts_with("| S3") || l.starts_with("- F_H_AVE") || l.starts_with("- P_AVE")
            })
            .collect();
        assert!(rows.len() >= 20, "{partner}: {}", r.stdout);
        for row in rows {
            assert!(
                readme.contains(row),
                "{partner}: the README lacks\n{row}\n(re-run `dyad report conflict --partner {partner}`)"
            );
        }
    }
}
