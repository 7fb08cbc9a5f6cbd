//! `dyad validate`, `dyad explain` and `dyad schema`.

use super::util::{dyad, shipped, tmp};

#[test]
fn every_shipped_scenario_validates() {
    let files = shipped();
    let mut args = vec!["validate"];
    args.extend(files.iter().map(String::as_str));
    let r = dyad(&args);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert_eq!(r.stdout.lines().filter(|l| l.starts_with("ok ")).count(), files.len());
    // A folder is searched too.
    let r = dyad(&["validate", "scenarios"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn a_bad_file_exits_2_with_file_line_and_column() {
    let d = tmp("bad");
    let f = d.join("bad.yaml");
    let text = std::fs::read_to_string(super::util::repo().join("scenarios/conflict/es1-c1.yaml"))
        .unwrap()
        .replace("mass: 2.5 kg", "mass: 2.5 m");
    std::fs::write(&f, text).unwrap();
    let r = dyad(&["validate", f.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("wrong-dimension"), "{}", r.stderr);
    assert!(r.stderr.contains("bad.yaml:"), "{}", r.stderr);
    let r = dyad(&["validate", "--json", f.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v[0]["status"], "invalid");
    assert_eq!(v[0]["diagnostics"][0]["code"], "wrong-dimension");
    assert!(v[0]["diagnostics"][0]["line"].as_u64().unwrap() > 0);
}

#[test]
fn bad_command_lines_exit_2() {
    assert_eq!(dyad(&["validate"]).code, 2);
    assert_eq!(dyad(&["no-such-command"]).code, 2);
    assert_eq!(dyad(&["validate", "no/such/file.yaml"]).code, 2);
}

#[test]
fn explain_prints_a_concrete_scenario_that_validates() {
    for args in [vec!["explain"], vec!["explain", "scenarios/conflict/es2-c3.yaml"]] {
        let r = dyad(&args);
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert!(r.stdout.contains("Family parameters"));
        assert!(
            r.stdout.contains("reaction_delay: uniform(0.1 s, 0.3 s)"),
            "{}",
            r.stdout
        );
        let d = tmp(&format!("explain-{}", args.len()));
        let f = d.join("instance.yaml");
        std::fs::write(&f, &r.stdout).unwrap();
        let v = dyad(&["validate", "--json", f.to_str().unwrap()]);
        assert_eq!(v.code, 0, "{}", v.stdout);
        let j: serde_json::Value = serde_json::from_str(&v.stdout).unwrap();
        assert_eq!(j[0]["parameters"], 0, "the explained instance is concrete");
    }
}

#[test]
fn schema_prints_the_committed_json_schema() {
    let r = dyad(&["schema"]);
    assert_eq!(r.code, 0);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["title"], "Dyad scenario v1");
    let committed = std::fs::read_to_string(super::util::repo().join("dyad.schema.json")).unwrap();
    assert!(
        r.stdout == committed,
        "dyad.schema.json is stale: run `cargo run -- schema > dyad.schema.json`"
    );
    let val = jsonschema::validator_for(&v).unwrap();
    for f in shipped() {
        // A file that includes a fragment is checked as the loader merges it.
        let whole = dyad::dsl::load::merged_value(&super::util::repo().join(&f)).unwrap();
        assert!(val.is_valid(&serde_json::to_value(whole).unwrap()), "{f}");
    }
}
