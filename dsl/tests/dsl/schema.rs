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
        // A file that includes a fragment is checked as the loader merges it.
        let whole = serde_json::to_value(dyad_dsl::load::merged_value(&p).unwrap()).unwrap();
        let errors: Vec<String> = val.iter_errors(&whole).map(|e| e.to_string()).collect();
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
