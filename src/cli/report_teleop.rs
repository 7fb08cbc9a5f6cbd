//! `dyad report teleop`: S4's user study in simulation (`dyad_explore::studies::teleop`) —
//! simulated operators × manual and guided mode × three trials in a balanced order — with
//! S4's measures per condition (mean ± s.e.m. over the trials) and a paired test per measure
//! (t for the continuous ones, Wilcoxon signed-rank for the counts), and S4's findings set
//! against them by stated rules (significance at p < 0.05, the paper's level).

use super::Outcome;
use crate::cli::out::{errln, out, outln};
use dyad_explore::studies::teleop::{self, Comparison, TeleopTrial};
use std::path::PathBuf;

/// Options of `dyad report teleop`.
#[derive(clap::Args, Debug)]
pub struct TeleopArgs {
    /// The study family: S4's scene with the operators' ranges.
    #[arg(long, default_value = "scenarios/teleop/s4-study.yaml")]
    pub file: PathBuf,
    /// Simulated operators (S4: 12).
    #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub subjects: u64,
    /// Trials per operator and condition (S4: 3).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub trials: u32,
    /// Seed of the operators' draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (default: every core).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Print every trial and the comparisons as JSON.
    #[arg(long)]
    pub json: bool,
}

/// S4's findings (§IV-B) and how each is decided from a comparison.
fn findings(c: &[Comparison]) -> Vec<(String, String, bool)> {
    let get = |m: &str| c.iter().find(|x| x.measure == m);
    let mut out = Vec::new();
    let sig = |x: &Comparison| x.p < 0.05;
    for (m, better) in [
        ("trajectory length", "shorter"),
        ("SPARC", "smoother (closer to 0)"),
        ("grasping attempts", "fewer"),
    ] {
        if let Some(x) = get(m) {
            let guided_better = if m == "SPARC" {
                x.guided.0 > x.manual.0
            } else {
                x.guided.0 < x.manual.0
            };
            out.push((
                format!("guided mode gives {better} {m}, significantly (p < 0.05)"),
                format!("manual {:.3}, guided {:.3}, p = {:.3}", x.manual.0, x.guided.0, x.p),
                guided_better && sig(x),
            ));
        }
    }
    for m in ["completion time", "energy"] {
        if let Some(x) = get(m) {
            out.push((
                format!("{m} does not differ significantly between the modes"),
                format!("manual {:.3}, guided {:.3}, p = {:.3}", x.manual.0, x.guided.0, x.p),
                !sig(x),
            ));
        }
    }
    out
}

fn table(trials: &[TeleopTrial], subjects: u64, per: u32, c: &[Comparison]) -> String {
    let mut s = format!(
        "{subjects} simulated operators × manual and guided mode × {per} trials (balanced order: even operators manual first); mean ± s.e.m. over the trials; paired tests over the {} trial pairs\n\n| measure | manual | guided | test | p |\n|---|---:|---:|---|---:|\n",
        c.first().map_or(0.0, |x| if x.test == "t" { x.df + 1.0 } else { x.df })
    );
    for x in c {
        let unit = teleop::MEASURES
            .iter()
            .find(|m| m.name == x.measure)
            .map_or("", |m| m.unit);
        let name = if unit.is_empty() {
            x.measure.to_string()
        } else {
            format!("{} ({unit})", x.measure)
        };
        let stat = if x.test == "t" {
            format!("t({}) = {:.2}", x.df, x.statistic)
        } else {
            format!("W = {} (n = {})", x.statistic, x.df)
        };
        s.push_str(&format!(
            "| {name} | {:.3} ± {:.3} | {:.3} ± {:.3} | {stat} | {:.4} |\n",
            x.manual.0, x.manual.1, x.guided.0, x.guided.1, x.p
        ));
    }
    let broke = |cond: &str| {
        let mine: Vec<&TeleopTrial> = trials.iter().filter(|t| t.condition == cond).collect();
        let bad = mine.iter().filter(|t| !t.properties_hold).count();
        let unfinished = mine.iter().filter(|t| !t.measures.completed).count();
        format!("{cond}: {bad}/{} break a property, {unfinished} unfinished", mine.len())
    };
    s.push_str(&format!("\nTrials: {}; {}\n", broke("manual"), broke("guided")));
    s
}

/// Runs `dyad report teleop`.
pub fn run(a: TeleopArgs) -> anyhow::Result<Outcome> {
    let sc = match dyad_dsl::load_file(&a.file) {
        Ok(l) => l.scenario,
        Err(e) => {
            super::report_load_error(&e);
            return Ok(Outcome::Invalid);
        }
    };
    if sc.teleop.is_none() {
        errln!(
            "error: {} is not a teleoperation scenario (it has no `teleop:` block)",
            a.file.display()
        );
        return Ok(Outcome::Invalid);
    }
    let jobs = if a.jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        a.jobs
    };
    errln!(
        "simulating {} trials ({} operators × 2 modes × {} trials of {} s)…",
        a.subjects * 2 * u64::from(a.trials),
        a.subjects,
        a.trials,
        sc.duration.value()
    );
    let trials = match teleop::run(
        &sc,
        a.subjects as usize,
        a.trials,
        a.seed,
        jobs,
        &super::context().resources,
    ) {
        Ok(t) => t,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Fault);
        }
    };
    let c = teleop::compare(&trials);
    let f = findings(&c);
    if a.json {
        let j = serde_json::json!({
            "trials": trials,
            "comparisons": c,
            "findings": f.iter().map(|(claim, measured, holds)| serde_json::json!({"claim": claim, "measured": measured, "holds": holds})).collect::<Vec<_>>(),
        });
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        out!("{}", table(&trials, a.subjects, a.trials, &c));
        outln!("\nS4's findings (§IV-B) against these numbers:\n\n| finding | measured | holds |\n|---|---|---|");
        for (claim, measured, holds) in &f {
            outln!("| {claim} | {measured} | {} |", if *holds { "yes" } else { "no" });
        }
    }
    Ok(Outcome::Holds)
}
