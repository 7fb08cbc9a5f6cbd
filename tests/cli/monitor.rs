//! `dyad monitor` on CSV files.

use super::util::{dyad, tmp};

fn csv(name: &str, text: &str) -> String {
    let d = tmp(name);
    let f = d.join("data.csv");
    std::fs::write(&f, text).unwrap();
    f.display().to_string()
}

const AB: &str = "t,a,b\n0,100,20\n1,-1,-2\n2,-2,10\n3,5,4\n4,-1,-1\n";

#[test]
fn the_last_line_is_the_robustness_at_t_0() {
    let f = csv("last", AB);
    let r = dyad(&["monitor", "--formula", "eventually[0 s, 1 s] (a >= 0)", "--csv", &f]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(r.stdout.trim(), "100");
    let r = dyad(&[
        "monitor",
        "--formula",
        "(a >= 0) until (b >= 0)",
        "--csv",
        &f,
        "--trace",
    ]);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines, vec!["0,20", "1,-1", "2,10", "3,4", "4,-1", "20"]);
    let r = dyad(&["monitor", "--formula", "once[1 s, 2 s] (a >= 0)", "--csv", &f]);
    assert_eq!(r.stdout.trim(), "-inf");
    let r = dyad(&["monitor", "--formula", "historically[1 s, 2 s] (a >= 0)", "--csv", &f]);
    assert_eq!(r.stdout.trim(), "inf");
}

#[test]
fn bad_formulas_and_files_exit_2_with_a_position() {
    let f = csv("bad", AB);
    let r = dyad(&["monitor", "--formula", "always (c >= 0)", "--csv", &f]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("--formula:1:9"), "{}", r.stderr);
    assert!(r.stderr.contains("unknown signal `c`"), "{}", r.stderr);
    let r = dyad(&["monitor", "--formula", "always[0 s, 0.5 s] (a >= 0)", "--csv", &f]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("not a multiple of the sample period"), "{}", r.stderr);
    let g = csv("uneven", "t,a\n0,1\n1,2\n3,4\n");
    let r = dyad(&["monitor", "--formula", "a > 0", "--csv", &g]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("uniform"), "{}", r.stderr);
    let h = csv("nan", "t,a\n0,1\n1,nan\n");
    assert_eq!(dyad(&["monitor", "--formula", "a > 0", "--csv", &h]).code, 2);
}
