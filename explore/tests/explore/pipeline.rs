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

/// A run of the default scenario cut after `keep` samples and ended by a fault whose sample
/// is NaN everywhere, as the engine hands a diverged run over.
fn faulted(keep: usize) -> (dyad_dsl::Instance, dyad_engine::RunResult) {
    let inst = dyad_dsl::load_str("d", dyad_dsl::DEFAULT_SCENARIO)
        .unwrap()
        .scenario
        .nominal();
    let whole = dyad_engine::Sim::new(&inst, res()).unwrap().run().trace;
    let mut trace = whole.prefix(keep);
    trace.push(&vec![f64::NAN; whole.layout.width()]);
    let end = dyad_engine::RunEnd::Fault {
        tick: keep as u64,
        t: keep as f64 * whole.dt,
        what: "`robot.wrench.force.x` became NaN".into(),
    };
    (
        inst,
        dyad_engine::RunResult {
            trace,
            end,
            planned_path: None,
        },
    )
}

#[test]
fn a_fault_is_a_fault_even_when_its_last_sample_cannot_be_checked() {
    // The NaN sample that ended the run is not a formula the monitor can judge: the run is
    // a simulation fault (exit 3), not an invalid scenario (exit 2), and the verdicts are
    // those of the samples before it.
    for keep in [0, 500] {
        let (inst, result) = faulted(keep);
        let e = dyad_explore::pipeline::execute(&inst, Box::new(move |_| Ok(result)), &mut |_, _| {}).unwrap();
        assert!(
            e.summary.fault && e.summary.outcome.starts_with("simulation fault at tick"),
            "{:?}",
            e.summary
        );
        assert_eq!(
            dyad_explore::pipeline::run_outcome(&e.result.end, &e.report),
            dyad_properties::Outcome::Fault
        );
        let expected = if keep == 0 { 0 } else { inst.properties.len() };
        assert_eq!(e.report.properties.len(), expected);
    }
}
