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
    fn walk(d: &std::path::Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out)
            } else if p.extension().is_some_and(|x| x == "yaml")
                && !p.file_name().unwrap().to_str().unwrap().starts_with('_')
            {
                out.push(p)
            }
        }
    }
    let mut v = Vec::new();
    walk(&repo().join("scenarios"), &mut v);
    v.sort();
    assert!(v.len() >= 3, "scenarios/ should hold at least three files");
    v
}

/// A minimal valid scenario (the base the bad-input cases are edits of).
pub fn base() -> String {
    std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/ok-base.yaml")).unwrap()
}
