//! `dyad check` as a library call: one family explored, its counterexamples shrunk and
//! written as folders with their traces; and the timers the role-machine model check takes
//! from a scenario.

use crate::config::Config;
use crate::files;
use crate::pipeline::{Context, evaluate, record_counterexample};
use crate::report::ScenarioResult;
use crate::tally::Progress;
use dyad_dsl::controllers::Controller;
use dyad_dsl::model::Scenario;
use dyad_engine::controllers::resolver::roles::RoleParams;
use std::path::Path;

/// Checks one family (read from `file`, a label for the result) and writes its
/// counterexamples under `out` (`out/<scenario>/<property>/…`), recording their traces in
/// the process's context `cx`. `progress` hears about every batch. `out` is checked for
/// writing before the exploration; an unsharded check removes the scenario's earlier
/// counterexample folders it did not find again (`files`).
pub fn check_family(
    scenario: &Scenario,
    file: &str,
    cfg: &Config,
    out: &Path,
    cx: &Context,
    progress: &mut dyn FnMut(&Progress),
) -> Result<ScenarioResult, String> {
    files::prepare(out)?;
    let runner = |inst: &dyad_dsl::Instance| evaluate(inst, &cx.resources);
    let mut checked = crate::family::check(scenario, file, &runner, cfg, progress).map_err(|e| e.to_string())?;
    if !checked.result.counterexamples.is_empty() {
        let record = |inst: &dyad_dsl::Instance, path: &Path| -> Result<(), String> {
            record_counterexample(inst, path, cx).map_err(|e| e.to_string())
        };
        files::write(out, &mut checked.result, &checked.instances, &checked.found, &record)?;
    }
    // A shard sees part of the family: what it did not find, another shard may have.
    if cfg.shard == crate::config::Shard::ALL {
        let found: Vec<String> = checked
            .result
            .counterexamples
            .iter()
            .map(|c| c.property.clone())
            .collect();
        files::clear_stale(out, &checked.result.scenario, &found)?;
    }
    Ok(checked.result)
}

/// The role machine's timers for a scenario: its conflict resolver's fade at its sensor
/// rate; S3's 0.5 s at 125 Hz for any other scenario (or none).
pub fn role_params(s: Option<&Scenario>) -> RoleParams {
    match s.map(|s| (&s.robot.controller, s.robot.sensor_rate.value())) {
        Some((Controller::ConflictResolver(c), hz)) => RoleParams::at_rate(c.fade.value(), hz),
        _ => RoleParams::at_rate(0.5, 125.0),
    }
}
