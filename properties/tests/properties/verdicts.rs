//! Verdicts on runs and on hand traces: spans, cut windows, latencies, assumptions.

use super::util::{formula, trace};
use dyad_properties::verdict::{measured_latency, verdict};

#[test]
fn a_top_level_always_is_judged_where_its_windows_fit() {
    // x violates only in the last 2 s, where the body's 2 s window is cut: not judged.
    let x = [1.0, 1.0, 1.0, 1.0, 1.0, -1.0];
    let t = trace(1.0, &[("x", &x)]);
    let f = formula("always eventually[0 s, 2 s] (x > 0)", &["x"]);
    let v = verdict("p", &f, None, &t).unwrap();
    assert!(v.holds && !v.window_cut, "{v:?}");
    assert_eq!(v.robustness, 1.0);
    // A plain always is judged on every sample and reports its first violation.
    let f = formula("always (x > 0)", &["x"]);
    let v = verdict("p", &f, None, &t).unwrap();
    assert!(!v.holds);
    assert_eq!((v.robustness, v.at_s), (-1.0, 5.0));
    assert_eq!(v.values["x"], -1.0);
}

#[test]
fn a_bounded_look_ahead_past_the_end_is_flagged_and_never_holds() {
    let t = trace(1.0, &[("x", &[1.0, 1.0, 1.0])]);
    let f = formula("eventually[0 s, 5 s] (x > 0)", &["x"]);
    let v = verdict("p", &f, None, &t).unwrap();
    assert!(v.window_cut && !v.holds && v.robustness == 1.0, "{v:?}");
}

#[test]
fn response_latency_is_measured_in_seconds() {
    // Trigger at 1 s and 5 s; the response holds from 1.3 s and from 5.2 s.
    let n = 80;
    let trig: Vec<f64> = (0..n).map(|k| if k == 10 || k == 50 { 1.0 } else { 0.0 }).collect();
    let resp: Vec<f64> = (0..n)
        .map(|k| if (13..40).contains(&k) || k >= 52 { 1.0 } else { 0.0 })
        .collect();
    let t = trace(0.1, &[("trig", &trig), ("resp", &resp)]);
    let (tf, rf) = (
        formula("trig >= 0.5", &["trig", "resp"]),
        formula("resp >= 0.5", &["trig", "resp"]),
    );
    let l = measured_latency(&tf, &rf, &t).unwrap().unwrap();
    assert!((l - 0.3).abs() < 1e-9, "{l}");
    let f = formula(
        "always ((trig >= 0.5) -> eventually[0 s, 0.5 s] (resp >= 0.5))",
        &["trig", "resp"],
    );
    let v = verdict("latency", &f, Some(&(tf.clone(), rf.clone())), &t).unwrap();
    assert!(v.holds);
    assert_eq!(v.latency_s, Some(l));
    let f = formula(
        "always ((trig >= 0.5) -> eventually[0 s, 0.2 s] (resp >= 0.5))",
        &["trig", "resp"],
    );
    assert!(!verdict("latency", &f, None, &t).unwrap().holds);
}

#[test]
fn templates_expand_to_the_documented_formulas() {
    let text = dyad_dsl::DEFAULT_SCENARIO.replace(
        "properties:\n",
        "properties:
  - { name: t-force, template: max_force, limit: 40 N }
  - { name: t-latency, template: response_latency, trigger: human.intent_changed, response: \"robot.role == follower\", within: 1.5 s }
  - { name: t-clear, template: clearance, min: 1 cm }
  - { name: t-reach, template: reach_within, target: E, within: 10 s }
  - { name: t-apart, template: min_distance, between: [robot.ee, human.hand], min: 20 cm }
",
    );
    let s = dyad_dsl::load_str("d", &text)
        .unwrap_or_else(|e| panic!("{}", e.render(false)))
        .scenario;
    let src: Vec<&str> = s.properties.iter().map(|p| p.source.as_str()).collect();
    assert_eq!(src[0], "always norm(robot.wrench.force) <= 40 N");
    assert_eq!(
        src[1],
        "always ((human.intent_changed) -> eventually[0 s, 1.5 s] (robot.role == follower))"
    );
    assert_eq!(src[2], "always clearance(object) > 0.01 m");
    assert_eq!(src[3], "eventually[0 s, 10 s] dist(object, E) < 0.03 m");
    assert_eq!(src[4], "always dist(robot.ee, human.hand) >= 0.2 m");
    assert!(s.properties[1].latency.is_some());
    // The instance writes the template back and reads it again.
    let inst = s.nominal();
    let again = dyad_dsl::load_str("i", &inst.to_yaml()).unwrap().scenario.nominal();
    assert_eq!(again, inst);
}
