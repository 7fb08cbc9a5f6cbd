//! The pipeline end to end: an instance simulated on the engine and judged by the
//! property checker.

use crate::util::res;

#[test]
fn a_broken_assumption_discards_the_run() {
    let text =
        dyad_dsl::DEFAULT_SCENARIO.replace("always norm(human.force) <= 60 N", "always norm(human.force) <= 1 N");
    let inst = dyad_dsl::load_str("d", &text).unwrap().scenario.nominal();
    let run = dyad_engine::Sim::new(&inst, res()).unwrap().run();
    let report = dyad_properties::check(&inst, &run.trace).unwrap();
    assert_eq!(report.outcome(), dyad_properties::Outcome::Discarded);
}

#[test]
fn a_response_latency_template_measures_its_latency_in_a_run() {
    let text = dyad_dsl::DEFAULT_SCENARIO.replace(
        "properties:\n",
        "properties:
  - { name: t-force, template: max_force, limit: 40 N }
  - { name: t-latency, template: response_latency, trigger: human.intent_changed, response: \"robot.role == follower\", within: 1.5 s }
",
    );
    let inst = dyad_dsl::load_str("d", &text).unwrap().scenario.nominal();
    let run = dyad_engine::Sim::new(&inst, res()).unwrap().run();
    let report = dyad_properties::check(&inst, &run.trace).unwrap();
    let lat = &report.properties[1];
    assert!(lat.latency_s.is_some(), "{lat:?}");
}
