//! The JSON Schema: it validates every shipped file, and the copy in the repository is the
//! current one.

use super::util::{repo, shipped};

fn validator() -> jsonschema::Validator {
    jsonschema::validator_for(&dyad_dsl::schema::json_schema()).unwrap()
}

fn yaml_as_json(text: &str) -> serde_json::Value {
    let v: serde_yaml::Value = serde_yaml::from_str(text).unwrap();
    serde_json::to_value(v).unwrap()
}

#[test]
fn the_schema_accepts_every_shipped_scenario_and_instance() {
    let val = validator();
    for p in shipped() {
        let text = std::fs::read_to_string(&p).unwrap();
        let errors: Vec<String> = val.iter_errors(&merged(&p, &text)).map(|e| e.to_string()).collect();
        assert!(errors.is_empty(), "{}: {errors:?}", p.display());
        let inst = dyad_dsl::load_file(&p).unwrap().scenario.nominal();
        assert!(val.is_valid(&yaml_as_json(&inst.to_yaml())), "{}", p.display());
    }
    assert!(val.is_valid(&yaml_as_json(dyad_dsl::DEFAULT_SCENARIO)));
}

#[test]
fn the_schema_rejects_unknown_keys_and_missing_ones() {
    let val = validator();
    let base = super::util::base();
    assert!(val.is_valid(&yaml_as_json(&base)));
    assert!(!val.is_valid(&yaml_as_json(&base.replace("mass: 2.5 kg", "mas: 2.5 kg"))));
    assert!(!val.is_valid(&yaml_as_json(&base.replace("kind: passive", "kind: nonsense"))));
}

#[test]
fn the_committed_schema_file_is_current() {
    let committed = std::fs::read_to_string(repo().join("dyad.schema.json")).unwrap();
    assert_eq!(
        committed,
        dyad_dsl::schema::json_schema_text(),
        "run `cargo run -- schema > dyad.schema.json`"
    );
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
