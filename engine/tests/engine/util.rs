//! Scenario snippets for the tests.

use dyad_dsl::{Instance, load_str};
use dyad_engine::{RunResult, Sim};

/// A box world with a passive robot; `human` and `extra` are spliced in.
pub fn scenario(human: &str, robot: &str, extra: &str) -> String {
    scenario_for(3.0, human, robot, extra)
}

/// [`scenario`] with a duration in seconds.
pub fn scenario_for(duration: f64, human: &str, robot: &str, extra: &str) -> String {
    format!(
        "scenario: t
duration: {duration} s
environment:
  targets: {{ B: [0.3, 0.4, 0.1], E: [0.3, -0.4, 0.1], FAR: [2.0, 0, 0.1], NEAR: [0.32, 0, 0.1] }}
{extra}
object: {{ box: [0.3 m, 0.25 m, 0.1 m], mass: 2.5 kg, at: [0.3, 0, 0.1] }}
partners:
  human:
    model: intent-driven
    grasp: [0.15, 0, 0]
    noise: {{ force: 0 N }}
{human}
  robot:
    model: cartesian
    grasp: [-0.15, 0, 0]
{robot}
"
    )
}

/// The nominal instance of a scenario text.
pub fn instance(text: &str) -> Instance {
    load_str("test.yaml", text)
        .unwrap_or_else(|e| panic!("{}", e.render(false)))
        .scenario
        .nominal()
}

/// Runs an instance.
pub fn run(inst: &Instance) -> RunResult {
    Sim::new(inst, res()).unwrap_or_else(|e| panic!("{e:?}")).run()
}

/// Column `name` of a run.
pub fn col<'a>(r: &'a RunResult, name: &str) -> &'a [f64] {
    r.trace.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

/// The resources the tests' runs share (every plan they keep is a function of its key).
pub fn res() -> &'static dyad_engine::Resources {
    static R: std::sync::OnceLock<dyad_engine::Resources> = std::sync::OnceLock::new();
    R.get_or_init(dyad_engine::Resources::new)
}
