//! `dyad run` on a multi-trial scenario (`trials:`, `training_trials:`): every trial in order,
//! the learner carried over, each checked and measured (S0's x_RMS against the last
//! training trial's path, u_D, completion time), optionally each recorded as
//! `OUT.trial-NN.mcap`. The verdict is each property's worst assisted trial.

use super::Outcome;
use super::print::{num, robustness, unit, verdict_json, verdicts};
use crate::cli::out::{err, errln, out, outln};
use dyad_dsl::Instance;
use dyad_engine::session::Session;
use dyad_engine::{RunEnd, Trial};
use dyad_explore::pipeline::{self, Context, Executed};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where trial `k` of a recording to `out` goes: `out` with `.trial-NN` before `.mcap`.
pub(crate) fn trial_path(out: &Path, k: u32) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(|| "trace".into(), |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}.trial-{k:02}.mcap"))
}

struct Done {
    trial: Trial,
    ex: Executed,
    metrics: std::collections::BTreeMap<String, f64>,
    trace: Option<PathBuf>,
}

/// Runs every trial of `inst`, recording each to `record` (as `trial_path` names them)
/// when given.
pub(crate) fn run(record: Option<&Path>, json: bool, inst: &Instance, cx: &Context) -> anyhow::Result<Outcome> {
    let start = Instant::now();
    let goal = dyad_engine::metrics::final_goal(inst);
    let mut session = Session::new(inst, &cx.resources);
    let mut done: Vec<Done> = Vec::new();
    // On a terminal the progress line is rewritten in place; in a log, one line per trial.
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    for k in 1..=inst.trials.total() {
        let trial = Trial::of(inst, k);
        let reference = session.reference().map(|r| r.to_vec());
        let path = record.map(|p| trial_path(p, k));
        let run = pipeline::next_trial(&mut session);
        let executed = match &path {
            None => pipeline::execute(inst, run, &mut |_, _| {}),
            Some(p) => pipeline::record_file(inst, run, p, k, &cx.build),
        };
        let ex = match executed {
            Ok(ex) => ex,
            Err(e) => {
                errln!("error: trial {k}: {e}");
                return Ok(Outcome::Invalid);
            }
        };
        if !json && tty {
            err!("\rtrial {k}/{} done", inst.trials.total());
        } else if !json {
            errln!("trial {k}/{} done", inst.trials.total());
        }
        let metrics = dyad_engine::metrics::metrics_with(&ex.result.trace, goal, reference.as_deref());
        let fault = !ex.result.end.is_completed();
        done.push(Done {
            trial,
            ex,
            metrics,
            trace: path,
        });
        if fault {
            break;
        }
    }
    if !json && tty {
        errln!();
    }
    let wall = start.elapsed().as_secs_f64();
    let assisted: Vec<dyad_properties::Report> = done
        .iter()
        .filter(|d| d.trial.assisted)
        .map(|d| d.ex.report.clone())
        .collect();
    let worst = pipeline::worst_assisted(&assisted);
    let fault = done.iter().find_map(|d| match &d.ex.result.end {
        RunEnd::Completed => None,
        end => Some((d.trial.index, pipeline::outcome_word(end, &d.ex.report))),
    });
    let (outcome, status) = match &fault {
        Some((k, w)) => (Outcome::Fault, format!("trial {k}: {w}")),
        None => (worst.outcome(), worst.outcome().word().to_string()),
    };
    let trial_word = |t: &Trial| if t.assisted { "assisted" } else { "training" };
    if json {
        let trials: Vec<serde_json::Value> = done
            .iter()
            .map(|d| {
                let verdicts: Vec<serde_json::Value> = verdicts(&d.ex.report)
                    .into_iter()
                    .map(|(k, v)| verdict_json(k, v))
                    .collect();
                serde_json::json!({
                    "trial": d.trial.index,
                    "kind": trial_word(&d.trial),
                    "outcome": pipeline::outcome_word(&d.ex.result.end, &d.ex.report),
                    "metrics": d.metrics.iter().map(|(k, v)| (k.clone(), num(*v))).collect::<serde_json::Map<_, _>>(),
                    "properties": verdicts,
                    "trace": d.trace.as_ref().map(|p| p.display().to_string()),
                })
            })
            .collect();
        let j = serde_json::json!({
            "scenario": inst.id,
            "instance_sha256": inst.sha256(),
            "seed": inst.seed,
            "trials_run": done.len(),
            "training_trials": inst.trials.training,
            "wall_s": wall,
            "outcome": status,
            "properties": verdicts(&worst).into_iter().map(|(k, v)| verdict_json(k, v)).collect::<Vec<_>>(),
            "trials": trials,
        });
        outln!("{}", serde_json::to_string_pretty(&j)?);
        return Ok(outcome);
    }
    outln!(
        "scenario  {} (seed {}, instance {}): {} trials, the first {} unassisted training",
        inst.id,
        inst.seed,
        &inst.sha256()[..12],
        inst.trials.total(),
        inst.trials.training
    );
    outln!("wall      {wall:.3} s");
    outln!("outcome   {status} (each property by its worst assisted trial)");
    let keys = ["x_RMS", "u_D", "completion_time", "F_H_AVE"];
    out!("\n  {:>5} {:<9}", "trial", "kind");
    for k in keys {
        out!(" {:>18}", format!("{k} ({})", unit(k)));
    }
    outln!("  outcome");
    for d in &done {
        out!("  {:>5} {:<9}", d.trial.index, trial_word(&d.trial));
        for k in keys {
            let v = d.metrics.get(k).copied().unwrap_or(f64::NAN);
            out!(" {:>18}", if v.is_finite() { format!("{v:.4}") } else { "—".into() });
        }
        let failed: Vec<&str> =
            d.ex.report
                .properties
                .iter()
                .filter(|v| !v.holds)
                .map(|v| v.name.as_str())
                .collect();
        let word = pipeline::outcome_word(&d.ex.result.end, &d.ex.report);
        if failed.is_empty() {
            outln!("  {word}");
        } else {
            outln!("  {word}: {}", failed.join(", "));
        }
        if let Some(p) = &d.trace {
            outln!("  {:>5} trace {}", "", p.display());
        }
    }
    outln!();
    outln!(
        "  {:<11} {:<22} {:<6} {:>12} {:>9}",
        "kind",
        "name",
        "holds",
        "robustness",
        "at (s)"
    );
    for (kind, v) in verdicts(&worst) {
        outln!(
            "  {kind:<11} {:<22} {:<6} {:>12} {:>9.3}",
            v.name,
            if v.holds { "yes" } else { "NO" },
            robustness(v.robustness),
            v.at_s
        );
    }
    Ok(outcome)
}
