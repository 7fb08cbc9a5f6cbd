//! Helpers shared by the test modules.

use std::path::PathBuf;

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Every shipped scenario file (`scenarios/**/*.yaml`, fragments `_*.yaml` excluded).
pub fn shipped() -> Vec<PathBuf> {
    let v = dyad_dsl::load::scenario_files(&repo().join("scenarios"));
    assert!(v.len() >= 3, "scenarios/ should hold at least three files");
    v
}

/// A minimal valid scenario (the base the bad-input cases are edits of).
pub fn base() -> String {
    std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/ok-base.yaml")).unwrap()
}
