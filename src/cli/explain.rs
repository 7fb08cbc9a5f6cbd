//! `dyad explain [FILE]`: the resolved nominal instance, every default written out.

use super::{Outcome, report_load_error};
use crate::cli::out::{out, outln};
use dyad_dsl::{Dist, Site};
use std::path::PathBuf;

/// Arguments of `dyad explain`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (default: the embedded default scenario).
    pub file: Option<PathBuf>,
}

fn describe(site: &Site) -> String {
    match site {
        Site::Num { path, dist, dim } => {
            let u = dim.si_unit();
            let d = match dist {
                Dist::Uniform { lo, hi } => format!("uniform({lo} {u}, {hi} {u})"),
                Dist::Normal { mu, sigma } => {
                    format!("normal({mu} {u}, {sigma} {u}), truncated at ±3σ")
                }
                Dist::Choice(v) => format!(
                    "choice({})",
                    v.iter().map(|x| format!("{x} {u}")).collect::<Vec<_>>().join(", ")
                ),
                Dist::Grid { lo, hi, n } => format!("grid({lo} {u}, {hi} {u}, {n})"),
            };
            format!("{path}: {d}; nominal {} {u}", dist.nominal())
        }
        Site::Name { path, choices } => format!("{path}: choice({}); nominal {}", choices.join(", "), choices[0]),
    }
}

/// Runs `dyad explain`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let loaded = match &args.file {
        Some(f) => dyad_dsl::load_file(f),
        None => dyad_dsl::load_str("<embedded default>", dyad_dsl::DEFAULT_SCENARIO),
    };
    let loaded = match loaded {
        Ok(l) => l,
        Err(e) => {
            report_load_error(&e);
            return Ok(Outcome::Invalid);
        }
    };
    let s = &loaded.scenario;
    let inst = s.nominal();
    outln!(
        "# dyad explain: the nominal instance of `{}`, every default resolved, SI units.",
        s.id
    );
    outln!(
        "# {} ticks at {} Hz ({} s).",
        inst.ticks(),
        inst.rate.value(),
        inst.duration.value()
    );
    let sites = s.sites();
    if sites.is_empty() {
        outln!("# The scenario is concrete (no distributions).");
    } else {
        outln!(
            "# Family parameters ({}), shown at their nominal values below:",
            sites.len()
        );
        for site in &sites {
            outln!("#   {}", describe(site));
        }
    }
    for p in s.assume.iter().chain(&s.properties) {
        outln!("# {}: {}", p.name, p.formula);
    }
    out!("{}", inst.to_yaml());
    Ok(Outcome::Holds)
}
