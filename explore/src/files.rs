//! Counterexample files: `DIR/<scenario>/<property>/instance.yaml` (a concrete scenario
//! that `dyad run` reproduces), `trace.mcap` (recorded by re-running that instance) and
//! `summary.json` (the counterexample's entry of the result); where shrinking changed the
//! instance, also `found.yaml` and `found.mcap`, the instance as the exploration first found
//! it, so a figure can show the two side by side.
//!
//! Recording is the caller's: this crate never writes traces itself, so the writer is
//! handed in as `record`.
//!
//! Each counterexample folder is written as a unit: built under a temporary name beside
//! its place, then renamed into it (an older folder of the same name is moved aside first
//! and removed after), so a `dyad check` killed midway never leaves a new `instance.yaml`
//! beside an old `trace.mcap`. Folders of a scenario's earlier counterexamples that the
//! latest unsharded check did not find again are removed ([`clear_stale`]); the output
//! folder is checked for writing before the exploration starts ([`prepare`]).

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

/// Writes every counterexample of `result` (with its shrunk instance from `instances` and
/// its first-found one from `found`, same order) under `dir`, filling in the `instance`,
/// `trace` and `found_trace` paths. `record(inst, path)` records a trace of `inst` at `path`.
pub fn write(
    dir: &Path,
    result: &mut ScenarioResult,
    instances: &[Instance],
    found: &[Option<Instance>],
    record: &dyn Fn(&Instance, &Path) -> Result<(), String>,
) -> Result<(), String> {
    let (method, seed) = (result.method.clone(), result.seed);
    let found = found.iter().map(Option::as_ref).chain(std::iter::repeat(None));
    for ((c, inst), first) in result.counterexamples.iter_mut().zip(instances).zip(found) {
        let place = folder(dir, &result.scenario, &c.property);
        let d = dyad_dsl::files::temporary_beside(&place);
        let parent = place.parent().unwrap_or(dir);
        std::fs::create_dir_all(parent).map_err(|e| format!("creating {}: {e}", parent.display()))?;
        std::fs::create_dir(&d).map_err(|e| format!("creating {}: {e}", d.display()))?;
        let staged = write_one(&d, &place, c, (inst, first), (&method, seed, &result.scenario), record);
        if let Err(e) = staged.and_then(|()| swap_into_place(&d, &place)) {
            let _ = std::fs::remove_dir_all(&d);
            return Err(e);
        }
    }
    Ok(())
}

/// Moves a built folder into its place, an older one aside first.
fn swap_into_place(built: &Path, place: &Path) -> Result<(), String> {
    let aside = dyad_dsl::files::temporary_beside(place).with_extension("old");
    let had = place.exists();
    if had {
        std::fs::rename(place, &aside).map_err(|e| format!("moving {} aside: {e}", place.display()))?;
    }
    std::fs::rename(built, place).map_err(|e| format!("renaming {} to {}: {e}", built.display(), place.display()))?;
    if had {
        let _ = std::fs::remove_dir_all(&aside);
    }
    Ok(())
}

/// Checks that `dir` can hold counterexamples: it is made if missing, and a file is
/// written and removed in it. Called before exploring, so an unwritable `--out` is found
/// before the work, not after it with the result lost.
pub fn prepare(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create the output folder {}: {e}", dir.display()))?;
    let probe = dyad_dsl::files::temporary_beside(&dir.join("probe"));
    std::fs::write(&probe, b"").map_err(|e| format!("cannot write in the output folder {}: {e}", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// How long a hidden staging folder (`.NAME.….tmp`, or a `.old` one moved aside) must have
/// been left untouched before a later check takes it for the remains of a killed one:
/// writing a counterexample takes seconds, and a shard writing into the same folder at the
/// moment touches its own staging folder as it writes.
pub const ABANDONED: std::time::Duration = std::time::Duration::from_secs(3600);

/// Removes the counterexample folders of `scenario` under `dir` (those holding a
/// `summary.json`) whose property is not in `keep`: what an earlier check found and this
/// one did not; and the hidden staging folders of a check killed while writing, once
/// untouched for [`ABANDONED`]. Anything else in the folder is left alone.
pub fn clear_stale(dir: &Path, scenario: &str, keep: &[String]) -> Result<(), String> {
    let sdir = dir.join(component(scenario));
    let Ok(entries) = std::fs::read_dir(&sdir) else {
        return Ok(());
    };
    let keep: Vec<String> = keep.iter().map(|p| component(p)).collect();
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let linked = e.file_type().is_ok_and(|t| t.is_symlink());
        let ours = e.path().join("summary.json").is_file();
        let staging = name.starts_with('.') && (name.ends_with(".tmp") || name.ends_with(".old"));
        let abandoned = || {
            e.metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age >= ABANDONED)
        };
        let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
        if !linked && ((ours && !name.starts_with('.') && !keep.contains(&name)) || (staging && is_dir && abandoned()))
        {
            std::fs::remove_dir_all(e.path()).map_err(|err| format!("removing {}: {err}", e.path().display()))?;
        }
    }
    Ok(())
}

/// Writes one counterexample's `instance.yaml`, trace, first-found instance and trace (when
/// given) and `summary.json` into the folder `d`, which will be renamed to `place` (the
/// summary names the files there).
fn write_one(
    d: &Path,
    place: &Path,
    c: &mut crate::report::Counterexample,
    (inst, first): (&Instance, Option<&Instance>),
    (method, seed, scenario): (&str, u64, &str),
    record: &dyn Fn(&Instance, &Path) -> Result<(), String>,
) -> Result<(), String> {
    let header = format!(
        "# Counterexample of `{}` ({}) in scenario `{scenario}`, found by `dyad check --method {method} --seed {seed}`\n\
         # at explored run {} and shrunk in {} simulations. `dyad run` on this file reproduces it.\n",
        c.property, c.kind, c.found_at_run, c.shrink_runs
    );
    let yaml = d.join("instance.yaml");
    std::fs::write(&yaml, format!("{header}{}", inst.to_yaml()))
        .map_err(|e| format!("writing {}: {e}", yaml.display()))?;
    c.instance = Some(place.join("instance.yaml").display().to_string());
    if c.kind != crate::report::CounterexampleKind::Invalid {
        record(inst, &d.join("trace.mcap"))?;
        c.trace = Some(place.join("trace.mcap").display().to_string());
        let layout = d.join("foxglove-layout.json");
        std::fs::write(&layout, dyad_engine::record::layout::for_instance(inst))
            .map_err(|e| format!("writing {}: {e}", layout.display()))?;
        if let Some(first) = first {
            let header = format!(
                "# The instance of `{}` in scenario `{scenario}` as explored run {} found it, before shrinking\n\
                 # (instance.yaml is the shrunk one). `dyad run` on this file reproduces it.\n",
                c.property, c.found_at_run
            );
            let path = d.join("found.yaml");
            std::fs::write(&path, format!("{header}{}", first.to_yaml()))
                .map_err(|e| format!("writing {}: {e}", path.display()))?;
            record(first, &d.join("found.mcap"))?;
            c.found_trace = Some(place.join("found.mcap").display().to_string());
        }
    }
    let summary = d.join("summary.json");
    let text = serde_json::to_string_pretty(&*c).map_err(|e| e.to_string())?;
    std::fs::write(&summary, text + "\n").map_err(|e| format!("writing {}: {e}", summary.display()))
}
