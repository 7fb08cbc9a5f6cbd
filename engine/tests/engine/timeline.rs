//! The intent timeline as executed.

use super::util::{col, instance, run, scenario};

#[test]
fn a_when_switch_fires_on_the_first_tick_its_condition_holds() {
    let inst = instance(&scenario(
        "    intent:\n      - { at: 0 s, goal: B }\n      - { when: \"dist(object, B) < 30 cm\", goal: E }",
        "    controller: { kind: passive }",
        "",
    ));
    let r = run(&inst);
    let changed = col(&r, "human.intent_changed");
    let d = col(&r, "dist(object,B)");
    let fired: Vec<usize> = (0..changed.len()).filter(|&k| changed[k] == 1.0).collect();
    assert_eq!(fired.len(), 1, "one change (the first entry sets the initial intent)");
    let k = fired[0];
    assert!(d[k] < 0.30 && d[k - 1] >= 0.30, "tick {k}: {} then {}", d[k - 1], d[k]);
    let goal = col(&r, "human.goal");
    assert_eq!(r.trace.label("human.goal", k - 1), Some("B"));
    assert_eq!(r.trace.label("human.goal", k), Some("E"));
    assert_eq!(
        goal[0],
        1.0 + ["B", "E", "FAR", "NEAR"].iter().position(|t| *t == "B").unwrap() as f64
    );
}

#[test]
fn at_and_after_entries_fire_at_their_times_and_the_force_reacts_after_the_delay() {
    let inst = instance(&scenario(
        "    reaction_delay: 200 ms\n    intent:\n      - { at: 0 s, hold: true }\n      - { at: 0.5 s, goal: B }\n      - { after: 1 s, goal: E }",
        "    controller: { kind: passive }",
        "",
    ));
    let r = run(&inst);
    let changed = col(&r, "human.intent_changed");
    let fired: Vec<usize> = (0..changed.len()).filter(|&k| changed[k] == 1.0).collect();
    assert_eq!(fired, vec![500, 1500]);
    let fy = col(&r, "human.force.y");
    assert!(
        fy[690].abs() < 0.05,
        "no reaction before the 200 ms dead time: {}",
        fy[690]
    );
    assert!(fy[1300] > 0.1, "pushes toward B after it: {}", fy[1300]);
}

#[test]
fn scripted_roles_override_the_controller_and_the_apf_fades_out() {
    let inst = instance(&scenario(
        "    intent:\n      - { at: 0 s, goal: B }",
        "    controller: { kind: apf, target: B }\n    roles:\n      - { at: 1 s, role: follower }\n      - { at: 2 s, role: proactive }",
        "",
    ));
    let r = run(&inst);
    assert_eq!(r.trace.label("robot.role", 999), Some("proactive"));
    assert_eq!(r.trace.label("robot.role", 1000), Some("follower"));
    assert_eq!(r.trace.label("robot.role", 2000), Some("proactive"));
    let s = col(&r, "robot.apf.scale");
    // docs/algorithms.md §8.1: s falls linearly to 0 over T_fade = 0.5 s after the switch.
    assert_eq!(s[999], 1.0);
    assert!((s[1250] - 0.498).abs() < 1e-9, "{}", s[1250]);
    assert_eq!(s[1500], 0.0);
    assert_eq!(s[2000], 1.0);
    let f = col(&r, "robot.apf.force.y");
    assert_eq!(f[1700], 0.0, "no pull while follower");
}
