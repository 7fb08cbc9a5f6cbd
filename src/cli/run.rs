//! `dyad run FILE [--seed N] [--json] [--record OUT.mcap] [--live [--port P] [--speed S]]`:
//! simulate one instance, check its assumptions and properties, print its metrics and
//! verdicts, optionally record it and serve it live to Foxglove (`super::live`).

use super::print::{num, robustness, unit, verdict_json, verdicts};
use super::{Outcome, load, report_load_error, report_setup_error};
use crate::cli::out::{errln, outln};
use dyad_explore::pipeline::{self, Executed, PipelineError};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `dyad run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (default: the embedded default scenario).
    pub file: Option<PathBuf>,
    /// Draw the instance with this seed instead of taking the nominal one.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Record the run as an MCAP trace at this path.
    #[arg(long, value_name = "OUT.mcap")]
    pub record: Option<PathBuf>,
    /// Serving the run live.
    #[command(flatten)]
    pub live: super::live::Args,
}

/// Runs `dyad run`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let loaded = match load(args.file.as_deref()) {
        Ok(l) => l,
        Err(e) => {
            report_load_error(&e);
            return Ok(Outcome::Invalid);
        }
    };
    let inst = match args.seed {
        Some(s) => loaded.scenario.instantiate(s),
        None => loaded.scenario.nominal(),
    };
    if let Some((_, span, message)) = dyad_properties::verdict::horizon_problem(&inst) {
        let d = dyad_dsl::Diagnostic::new(dyad_dsl::ErrorKind::OutOfRange, span, message)
            .help("lengthen `duration` or shorten the formula's time bounds");
        report_load_error(&dyad_dsl::Error::single(loaded.sources.clone(), d));
        return Ok(Outcome::Invalid);
    }
    let cx = super::context();
    let setup = dyad_engine::Sim::trial(
        &inst,
        &dyad_engine::Trial::FIRST,
        dyad_engine::controllers::Memory::default(),
        dyad_engine::humans::Adaptation::default(),
        &cx.resources,
    );
    let sim = match setup {
        Ok(s) => s,
        Err(e) => {
            report_setup_error(&loaded, &e);
            return Ok(Outcome::Invalid);
        }
    };
    if inst.trials.is_multi() {
        drop(sim);
        if args.live.live {
            errln!(
                "error: --live serves one run, and `{}` is a session of {} trials: record them with --record DIR, then serve one with `dyad replay TRACE --live`",
                inst.id,
                inst.trials.total()
            );
            return Ok(Outcome::Invalid);
        }
        return super::trials::run(args.record.as_deref(), args.json, &inst, &cx);
    }
    let start = Instant::now();
    let mut live_bytes = None;
    let executed: Result<Executed, PipelineError> = match (&args.record, args.live.live) {
        (None, false) => pipeline::execute(&inst, pipeline::single(sim), &mut |_, _| {}),
        (Some(path), _) => pipeline::record_file(&inst, pipeline::single(sim), path, 1, &cx.build),
        // Served live: recorded in memory (the simulation runs faster than real time, then
        // the recording is played out at its own times).
        (None, true) => {
            drop(sim);
            pipeline::record_in_memory(&inst, 1, &cx).map(|(ex, bytes)| {
                live_bytes = Some(bytes);
                ex
            })
        }
    };
    let ex = match executed {
        Ok(ex) => ex,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let wall = start.elapsed().as_secs_f64();
    let result = &ex.result;
    let metrics = dyad_engine::metrics::of_instance(&inst, &result.trace);
    let status = pipeline::outcome_word(&result.end, &ex.report);
    // Holds, or discarded by an assumption: neither is a failure of the robot (exit 0).
    let outcome = pipeline::run_outcome(&result.end, &ex.report);
    let verdicts = verdicts(&ex.report);
    let simulated = (result.trace.len().saturating_sub(1)) as f64 * result.trace.dt;
    if args.json {
        let m: serde_json::Map<String, serde_json::Value> = metrics.iter().map(|(k, v)| (k.clone(), num(*v))).collect();
        let j = serde_json::json!({
            "scenario": inst.id,
            "instance_sha256": inst.sha256(),
            "seed": inst.seed,
            "ticks": result.trace.len(),
            "duration_s": simulated,
            "wall_s": wall,
            "outcome": status,
            "metrics": m,
            "properties": verdicts.iter().map(|(kind, v)| verdict_json(kind, v)).collect::<Vec<_>>(),
            "trace": args.record.as_ref().map(|p| p.display().to_string()),
        });
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        outln!(
            "scenario  {} (seed {}, instance {})",
            inst.id,
            inst.seed,
            &inst.sha256()[..12]
        );
        outln!(
            "simulated {simulated:.3} s in {} ticks at {} Hz",
            result.trace.len(),
            inst.rate.value()
        );
        outln!("wall      {wall:.3} s ({:.0}× real time)", simulated / wall.max(1e-9));
        outln!("outcome   {status}");
        if let Some(p) = &args.record {
            outln!("trace     {}", p.display());
        }
        for (k, v) in &metrics {
            outln!("  {k:<16} {v:>10.4} {}", unit(k));
        }
        outln!();
        outln!(
            "  {:<11} {:<22} {:<6} {:>12} {:>9}  note",
            "kind",
            "name",
            "holds",
            "robustness",
            "at (s)"
        );
        for (kind, v) in &verdicts {
            let holds = if v.holds { "yes" } else { "NO" };
            let mut note = String::new();
            if v.window_cut {
                note.push_str("window cut by the end of the run; ");
            }
            if let Some(l) = v.latency_s {
                note.push_str(&format!("latency {} s; ", super::print::number(l)));
            }
            let rob = robustness(v.robustness);
            outln!(
                "  {kind:<11} {:<22} {holds:<6} {rob:>12} {:>9.3}  {}",
                v.name,
                v.at_s,
                note.trim_end_matches("; ")
            );
        }
    }
    if args.live.live {
        let bytes = match (live_bytes, &args.record) {
            (Some(b), _) => b,
            (None, Some(path)) => match super::inspect::read(path) {
                Ok(b) => b,
                Err(e) => {
                    errln!("error: {e}");
                    return Ok(Outcome::Invalid);
                }
            },
            (None, None) => Vec::new(),
        };
        if let Err(e) = super::live::serve(&bytes, "dyad run", &args.live) {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    }
    Ok(outcome)
}
