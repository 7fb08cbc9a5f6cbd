//! Counterexample files: `DIR/<scenario>/<property>/instance.yaml` (a concrete scenario
//! that `dyad run` reproduces), `trace.mcap` (recorded by re-running that instance) and
//! `summary.json` (the counterexample's entry of the result).
//!
//! Recording is the caller's: this crate never writes traces itself, so the writer is
//! handed in as `record`.

use crate::report::ScenarioResult;
use dyad_dsl::Instance;
use std::path::{Path, PathBuf};

/// A name made safe as one path component (`[A-Za-z0-9_.-]`, others become `_`).
pub fn component(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    match s.as_str() {
        "" | "." | ".." => "_".into(),
        _ => s,
    }
}

/// The folder of one counterexample.
pub fn folder(dir: &Path, scenario: &str, property: &str) -> PathBuf {
    dir.join(component(scenario)).join(component(property))
}

/// Writes every counterexample of `result` (with its instance from `instances`, same
/// order) under `dir`, filling in the `instance` and `trace` paths. `record(inst, path)`
/// records a trace of `inst` at `path`.
pub fn write(
    dir: &Path,
    result: &mut ScenarioResult,
    instances: &[Instance],
    record: &dyn Fn(&Instance, &Path) -> Result<(), String>,
) -> Result<(), String> {
    let (method, seed) = (result.method.clone(), result.seed);
    for (c, inst) in result.counterexamples.iter_mut().zip(instances) {
        let d = folder(dir, &result.scenario, &c.property);
        std::fs::create_dir_all(&d).map_err(|e| format!("creating {}: {e}", d.display()))?;
        let yaml = d.join("instance.yaml");
        let header = format!(
            "# Counterexample of `{}` ({}) in scenario `{}`, found by `dyad check --method {method} --seed {seed}`\n\
             # at explored run {} and shrunk in {} simulations. `dyad run` on this file reproduces it.\n",
            c.property, c.kind, result.scenario, c.found_at_run, c.shrink_runs
        );
        std::fs::write(&yaml, format!("{header}{}", inst.to_yaml()))
            .map_err(|e| format!("writing {}: {e}", yaml.display()))?;
        c.instance = Some(yaml.display().to_string());
        if c.kind != crate::report::CounterexampleKind::Invalid {
            let trace = d.join("trace.mcap");
            record(inst, &trace)?;
            c.trace = Some(trace.display().to_string());
        }
        let summary = d.join("summary.json");
        let text = serde_json::to_string_pretty(&*c).map_err(|e| e.to_string())?;
        std::fs::write(&summary, text + "\n").map_err(|e| format!("writing {}: {e}", summary.display()))?;
    }
    Ok(())
}
