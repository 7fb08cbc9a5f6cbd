//! `include:` merges files below the scenario's folder, and refuses the rest.

use dyad_dsl::{ErrorKind, load_file, load_str};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/include")
}

#[test]
fn included_keys_merge_under_the_including_file() {
    let s = load_file(&dir().join("uses-include.yaml")).unwrap().scenario;
    assert_eq!(s.id, "with-include");
    assert_eq!(s.duration.value(), 12.0, "the including file wins");
    assert_eq!(s.human.max_force.value(), 30.0, "mappings merge key by key");
    assert_eq!(s.object.mass.value(), 2.5, "the rest comes from the include");
}

#[test]
fn cycles_and_text_without_a_folder_are_refused() {
    let e = load_file(&dir().join("cycle.yaml")).unwrap_err();
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Include, "{}", e.render(false));
    let e = load_str("x.yaml", "include: a.yaml\nscenario: x\n").unwrap_err();
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Include);
}

#[test]
fn errors_inside_an_included_file_point_into_that_file() {
    let tmp = std::env::temp_dir().join("dyad-include-err");
    std::fs::create_dir_all(tmp.join("sub")).unwrap();
    let common = std::fs::read_to_string(dir().join("sub/_common.yaml"))
        .unwrap()
        .replace("mass: 2.5 kg", "mass: 2.5 m");
    std::fs::write(tmp.join("sub/_common.yaml"), common).unwrap();
    std::fs::copy(dir().join("uses-include.yaml"), tmp.join("uses-include.yaml")).unwrap();
    let e = load_file(&tmp.join("uses-include.yaml")).unwrap_err();
    let loc = e.locations()[0].clone();
    assert!(loc.starts_with("sub/_common.yaml:5:"), "{loc}");
}
