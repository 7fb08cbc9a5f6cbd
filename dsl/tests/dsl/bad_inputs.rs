//! Every bad-input class is refused with a diagnostic at the right line and column.
//!
//! The cases are files in `tests/bad/`; `tests/bad/expect.tsv` names, for each, the error
//! code and the `line:col` of the first diagnostic (0:0 = the whole file). Some cases are
//! generated here because they are too large to ship.

use super::util::base;
use dyad_dsl::{ErrorKind, load_file, load_str};
use std::path::PathBuf;

fn bad_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad")
}

#[test]
fn every_case_file_is_refused_where_expected() {
    let expect = std::fs::read_to_string(bad_dir().join("expect.tsv")).unwrap();
    let mut listed = Vec::new();
    for line in expect.lines().filter(|l| !l.trim().is_empty()) {
        let cols: Vec<&str> = line.split('\t').collect();
        let (file, code, at) = (cols[0], cols[1], cols[2]);
        listed.push(file.to_string());
        let err = load_file(&bad_dir().join(file)).expect_err(file);
        let first = &err.diagnostics[0];
        assert_eq!(first.kind.code(), code, "{file}: {}", err.render(false));
        let (line_no, col): (usize, usize) = {
            let (l, c) = at.split_once(':').unwrap();
            (l.parse().unwrap(), c.parse().unwrap())
        };
        let json = err.to_json();
        assert_eq!(json[0]["line"], line_no, "{file}: {}", err.render(false));
        assert_eq!(json[0]["column"], col, "{file}: {}", err.render(false));
        let rendered = err.render(false);
        assert!(
            rendered.contains(file),
            "{file}: the message names the file:\n{rendered}"
        );
        if line_no > 0 {
            assert!(rendered.contains(&format!("{file}:{line_no}:{col}")), "{rendered}");
        }
        assert!(!first.message.is_empty());
    }
    let mut on_disk: Vec<String> = std::fs::read_dir(bad_dir())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml"))
        .collect();
    on_disk.sort();
    listed.sort();
    assert_eq!(on_disk, listed, "every case file has an expectation and vice versa");
}

#[test]
fn a_validation_pass_reports_every_problem_not_just_the_first() {
    let text = base()
        .replace("mass: 2.5 kg", "mass: -1 kg")
        .replace("goal: B", "goal: Q")
        .replace("robot.wrench.force", "robot.wrench.forse");
    let err = load_str("many.yaml", &text).unwrap_err();
    let kinds: Vec<ErrorKind> = err.diagnostics.iter().map(|d| d.kind).collect();
    assert_eq!(
        kinds,
        vec![
            ErrorKind::OutOfRange,
            ErrorKind::UndefinedName,
            ErrorKind::UnknownSignal
        ]
    );
}

#[test]
fn a_million_obstacles_are_refused_before_parsing() {
    let mut text = base();
    text.push_str("\nenvironment:\n  obstacles:\n");
    for i in 0..1_000_000 {
        text.push_str(&format!("    - {{ name: o{i}, sphere: 1 cm, at: [0, 0, 5] }}\n"));
    }
    let err = load_str("huge.yaml", &text).unwrap_err();
    assert_eq!(err.diagnostics[0].kind, ErrorKind::Limit);
}

#[test]
fn more_obstacles_than_the_list_limit_are_refused() {
    let mut obstacles = String::from("environment:\n  targets: { B: [0.3, 0.4, 0.1] }\n  obstacles:\n");
    for i in 0..1001 {
        obstacles.push_str(&format!("    - {{ name: o{i}, sphere: 1 cm, at: [0, 0, 5] }}\n"));
    }
    let text = base().replace(
        "environment:\n  targets: { B: [0.3, 0.4, 0.1], E: [0.3, -0.4, 0.1] }\n",
        &obstacles,
    );
    let err = load_str("many.yaml", &text).unwrap_err();
    assert!(err.has(ErrorKind::Limit), "{}", err.render(false));
}

#[test]
fn a_file_too_large_on_disk_is_refused_without_reading_it() {
    let dir = std::env::temp_dir().join("dyad-dsl-large");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("large.yaml");
    std::fs::write(&p, vec![b'#'; 2 << 20]).unwrap();
    let err = load_file(&p).unwrap_err();
    assert_eq!(err.diagnostics[0].kind, ErrorKind::Limit);
}

#[test]
fn a_missing_file_and_a_folder_are_io_errors() {
    let err = load_file(&bad_dir().join("no-such-file.yaml")).unwrap_err();
    assert_eq!(err.diagnostics[0].kind, ErrorKind::Io);
    let err = load_file(&bad_dir()).unwrap_err();
    assert_eq!(err.diagnostics[0].kind, ErrorKind::Io);
}

#[test]
fn a_device_file_is_refused_as_not_a_regular_file_not_read_forever() {
    // `/dev/zero` reports size 0 and never ends: it is refused before it is opened.
    let e = load_file(std::path::Path::new("/dev/zero")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Io, "{r}");
    assert!(r.contains("/dev/zero is a character device, not a regular file"), "{r}");
}
