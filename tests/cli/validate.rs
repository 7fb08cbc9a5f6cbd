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
        let path = super::util::repo().join(&f);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(val.is_valid(&merged(&path, &text)), "{f}");
    }
}

/// A file as the schema sees it once its `include:`s are merged under it (mappings merge key
/// by key, this file's keys win, as `dyad_dsl::load` merges them): editors check a file that
/// includes a fragment against the whole.
fn merged(path: &std::path::Path, text: &str) -> serde_json::Value {
    fn merge(base: &mut serde_json::Value, over: serde_json::Value) {
        match (base, over) {
            (serde_json::Value::Object(b), serde_json::Value::Object(o)) => {
                for (k, v) in o {
                    match b.get_mut(&k) {
                        Some(slot) if slot.is_object() && v.is_object() => merge(slot, v),
                        _ => {
                            b.insert(k, v);
                        }
                    }
                }
            }
            (b, o) => *b = o,
        }
    }
    let v: serde_yaml::Value = serde_yaml::from_str(text).unwrap();
    let mut own = serde_json::to_value(v).unwrap();
    let includes: Vec<String> = match own.as_object_mut().and_then(|m| m.remove("include")) {
        Some(serde_json::Value::String(s)) => vec![s],
        Some(serde_json::Value::Array(a)) => a.iter().filter_map(|x| x.as_str().map(String::from)).collect(),
        _ => vec![],
    };
    let mut base = serde_json::json!({});
    for inc in includes {
        let p = path.parent().unwrap().join(inc);
        let t = std::fs::read_to_string(&p).unwrap();
        merge(&mut base, merged(&p, &t));
    }
    merge(&mut base, own);
    base
}
