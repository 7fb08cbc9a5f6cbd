//! `dyad run FILE [--seed N] [--json] [--record OUT.mcap]`: simulate one instance, check its
//! assumptions and properties, print its metrics and verdicts, optionally record it.

use super::exec::{self, Executed};
use super::{Outcome, load, report_load_error, report_setup_error};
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
    let setup = dyad_engine::Sim::trial(
        &inst,
        &dyad_engine::Trial::FIRST,
        dyad_engine::controllers::Memory::default(),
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
        return super::trials::run(&args, &loaded, &inst);
    }
    let start = Instant::now();
    let executed: Result<Executed, String> = match &args.record {
        None => exec::execute(&inst, exec::single(sim), &mut |_, _| {}),
        Some(path) => exec::record_file(&inst, exec::single(sim), path, 1),
    };
    let ex = match executed {
        Ok(ex) => ex,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let wall = start.elapsed().as_secs_f64();
    let result = &ex.result;
    let metrics = dyad_engine::metrics::metrics(&result.trace, dyad_engine::metrics::final_goal(&inst));
    let status = exec::outcome_word(&result.end, &ex.report);
    let outcome = match (&result.end, ex.report.outcome()) {
        (dyad_engine::RunEnd::Fault { .. }, _) => Outcome::SimFault,
        (_, dyad_properties::Outcome::Violated) => Outcome::Violated,
        // Holds, or discarded by an assumption: neither is a failure of the robot.
        _ => Outcome::Ok,
    };
    let verdicts: Vec<(&str, &dyad_properties::Verdict)> = ex
        .report
        .assumptions
        .iter()
        .map(|v| ("assumption", v))
        .chain(ex.report.properties.iter().map(|v| ("property", v)))
        .collect();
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
        println!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        println!(
            "scenario  {} (seed {}, instance {})",
            inst.id,
            inst.seed,
            &inst.sha256()[..12]
        );
        println!(
            "simulated {simulated:.3} s in {} ticks at {} Hz",
            result.trace.len(),
            inst.rate.value()
        );
        println!("wall      {wall:.3} s ({:.0}× real time)", simulated / wall.max(1e-9));
        println!("outcome   {status}");
        if let Some(p) = &args.record {
            println!("trace     {}", p.display());
        }
        for (k, v) in &metrics {
            println!("  {k:<16} {v:>10.4} {}", unit(k));
        }
        println!();
        println!(
            "  {:<11} {:<22} {:<6} {:>12} {:>9}  note",
            "kind", "name", "holds", "robustness", "at (s)"
        );
        for (kind, v) in &verdicts {
            let holds = if v.holds { "yes" } else { "NO" };
            let mut note = String::new();
            if v.window_cut {
                note.push_str("window cut by the end of the run; ");
            }
            if let Some(l) = v.latency_s {
                note.push_str(&format!("latency {} s; ", super::monitor::number(l)));
            }
            let rob = if v.robustness.is_finite() {
                format!("{:.4}", v.robustness)
            } else {
                super::monitor::number(v.robustness)
            };
            println!(
                "  {kind:<11} {:<22} {holds:<6} {rob:>12} {:>9.3}  {}",
                v.name,
                v.at_s,
                note.trim_end_matches("; ")
            );
        }
    }
    Ok(outcome)
}

pub(crate) fn num(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::json!(super::monitor::number(v))
    }
}

pub(crate) fn verdict_json(kind: &str, v: &dyad_properties::Verdict) -> serde_json::Value {
    serde_json::json!({
        "name": v.name,
        "kind": kind,
        "holds": v.holds,
        "robustness": num(v.robustness),
        "at_s": v.at_s,
        "values": v.values.iter().map(|(k, x)| (k.clone(), num(*x))).collect::<serde_json::Map<_, _>>(),
        "window_cut": v.window_cut,
        "latency_s": v.latency_s.map(num),
    })
}

/// The unit of a metric, for printing.
pub(crate) fn unit(k: &str) -> &'static str {
    match k {
        "V_AVE" => "m/s",
        "F_H_AVE" | "u_D" => "N",
        "P_AVE" => "W",
        "TCT" | "completion_time" => "s",
        "x_RMS" => "m",
        _ => "",
    }
}
