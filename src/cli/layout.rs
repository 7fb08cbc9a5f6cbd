//! `dyad layout [FILE] [--out FILE.json]`: the Foxglove layout for a scenario's traces (the
//! 3-D scene, forces, each property's robustness, role and intent, the log); no file: the
//! embedded default scenario. `dyad check --out` writes one beside every counterexample.

use super::Outcome;
use crate::cli::out::{errln, out, outln};
use std::path::PathBuf;

/// Arguments of `dyad layout`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario (default: the embedded default scenario).
    pub file: Option<PathBuf>,
    /// Write the layout here instead of printing it.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `dyad layout`.
pub fn run(a: Args) -> anyhow::Result<Outcome> {
    let loaded = match super::load(a.file.as_deref()) {
        Ok(l) => l,
        Err(e) => {
            super::report_load_error(&e);
            return Ok(Outcome::Invalid);
        }
    };
    let text = dyad_engine::record::layout::for_instance(&loaded.scenario.nominal());
    match &a.out {
        Some(path) => {
            if let Err(e) = dyad_dsl::files::write_atomic(path, text.as_bytes(), "a Foxglove layout") {
                errln!("error: {e}");
                return Ok(Outcome::Invalid);
            }
            outln!("layout {}", path.display());
        }
        None => out!("{text}"),
    }
    Ok(Outcome::Holds)
}
