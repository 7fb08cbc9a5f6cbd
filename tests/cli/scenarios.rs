//! Every shipped scenario runs through `dyad run` and its verdicts are asserted.
//!
//! Each file states what its nominal instance must give in a header line
//! `# expect: outcome=holds|violated|refused [PROPERTY=violated …]` (properties not listed
//! must hold) with the reason on the `# why:` line beside it.

use super::util::{dyad, repo, shipped};

#[test]
fn every_shipped_scenario_gives_the_verdicts_its_header_expects() {
    for f in shipped() {
        let text = std::fs::read_to_string(repo().join(&f)).unwrap();
        let expect = text
            .lines()
            .find_map(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{f} has no `# expect:` line"));
        let mut outcome = "";
        let mut violated = Vec::new();
        for item in expect.split_whitespace() {
            let (k, v) = item.split_once('=').unwrap();
            if k == "outcome" {
                outcome = v;
            } else {
                assert_eq!(v, "violated", "{f}: {item}");
                violated.push(k.to_string());
            }
        }
        let r = dyad(&["run", &f, "--json"]);
        if outcome == "refused" {
            assert_eq!(r.code, 2, "{f}: {}", r.stderr);
            assert!(r.stderr.contains("not implemented in this build"), "{f}: {}", r.stderr);
            continue;
        }
        let want_code = if outcome == "violated" { 1 } else { 0 };
        assert_eq!(r.code, want_code, "{f}: {}{}", r.stdout, r.stderr);
        let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        assert_eq!(v["outcome"], outcome, "{f}");
        for p in v["properties"].as_array().unwrap() {
            let name = p["name"].as_str().unwrap();
            let should_hold = !violated.iter().any(|x| x == name);
            assert_eq!(p["holds"].as_bool().unwrap(), should_hold, "{f}: {name}: {p}");
            assert_eq!(p["window_cut"], false, "{f}: {name}");
        }
        for name in &violated {
            assert!(
                v["properties"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|p| p["name"] == name.as_str()),
                "{f}: no property {name}"
            );
        }
    }
}
