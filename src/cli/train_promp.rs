//! `dyad train promp`: make S4's demonstrations on a teleoperation scenario's scene (the
//! expert operator sorting it again and again in manual mode, the objects jittered;
//! `dyad_engine::teleop::demos`), learn one ProMP per object and per tray, and write the
//! versioned primitives file that `teleop.guidance.primitives` names. The shipped file is
//! `dyad train promp scenarios/teleop/s4-guided.yaml --out scenarios/teleop/s4.promp`.

use super::{Outcome, load, report_load_error};
use crate::cli::out::{errln, outln};
use dyad_engine::teleop::file::PrimitivesFile;
use dyad_engine::teleop::scenario;
use std::path::PathBuf;

/// Options of `dyad train promp`.
#[derive(clap::Args, Debug)]
pub struct PrompArgs {
    /// The teleoperation scenario whose scene is demonstrated (its nominal instance).
    pub scenario: PathBuf,
    /// Demonstrations per object and per tray (default: the scenario's
    /// `teleop.guidance.demonstrations`, S4's ten).
    #[arg(long, value_parser = clap::value_parser!(u64).range(2..=100))]
    pub demonstrations: Option<u64>,
    /// Seed of the demonstrations (the objects' jitter and the expert's stream).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The primitives file to write.
    #[arg(long, default_value = "s4.promp")]
    pub out: PathBuf,
}

/// The nominal instance of the teleoperation scenario at `scenario`, with `out` checked for
/// writing `what` first; `None` after printing why not (a bad file, not a teleoperation
/// task, an unwritable output). The train commands of S4 share it.
pub(super) fn teleop_instance(
    scenario: &std::path::Path,
    out: &std::path::Path,
    what: &'static str,
) -> Option<dyad_dsl::Instance> {
    if let Err(e) = dyad_dsl::files::writable(out, what) {
        errln!("error: {e}");
        return None;
    }
    let loaded = match load(Some(scenario)) {
        Ok(l) => l,
        Err(e) => {
            report_load_error(&e);
            return None;
        }
    };
    let inst = loaded.scenario.nominal();
    if inst.teleop.is_none() {
        errln!(
            "error: {} is not a teleoperation scenario (it has no `teleop:` block)",
            scenario.display()
        );
        return None;
    }
    Some(inst)
}

/// Runs `dyad train promp`.
pub fn run(a: PrompArgs) -> anyhow::Result<Outcome> {
    let Some(inst) = teleop_instance(&a.scenario, &a.out, "a primitives file") else {
        return Ok(Outcome::Invalid);
    };
    let Some(t) = inst.teleop.as_deref() else {
        return Ok(Outcome::Invalid);
    };
    let setup = match scenario::manual_setup(&inst, t) {
        Ok(s) => s,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let n = a
        .demonstrations
        .map_or_else(|| t.guidance.demonstrations.value().round() as usize, |n| n as usize);
    errln!(
        "demonstrating {} objects and {} trays {n} times ({} s of simulated sorting each)…",
        setup.layout.items.len(),
        setup.layout.trays.len(),
        setup.duration
    );
    let (prims, objects, trays) = match scenario::demonstrated(&setup, n, a.seed) {
        Ok(x) => x,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let names = scenario::names(&setup);
    let file = PrimitivesFile::new("panda", a.seed, &prims, (&names.0, &names.1), (&objects, &trays));
    dyad_dsl::files::write_atomic(&a.out, &file.to_bytes(), "a primitives file")?;
    for (name, k) in names.0.iter().zip(&objects).chain(names.1.iter().zip(&trays)) {
        outln!("  {name:<16} {k:>3} demonstrations");
    }
    outln!("primitives {}", a.out.display());
    Ok(Outcome::Holds)
}
