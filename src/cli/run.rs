//! `dyad run FILE [--seed N] [--json]`: simulate one instance and print its metrics.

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
    let sim = match dyad_engine::Sim::new(&inst) {
        Ok(s) => s,
        Err(e) => {
            report_setup_error(&loaded, &e);
            return Ok(Outcome::Invalid);
        }
    };
    let start = Instant::now();
    let result = sim.run();
    let wall = start.elapsed().as_secs_f64();
    let metrics = dyad_engine::metrics::metrics(&result.trace, dyad_engine::metrics::final_goal(&inst));
    let (outcome, status) = match &result.end {
        dyad_engine::RunEnd::Completed => (Outcome::Ok, "completed".to_string()),
        dyad_engine::RunEnd::Fault { tick, t, what } => (
            Outcome::SimFault,
            format!("simulation fault at tick {tick} (t = {t:.3} s): {what}"),
        ),
    };
    let simulated = (result.trace.len().saturating_sub(1)) as f64 * result.trace.dt;
    if args.json {
        let m: serde_json::Map<String, serde_json::Value> =
            metrics.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect();
        let j = serde_json::json!({
            "scenario": inst.id,
            "instance_sha256": inst.sha256(),
            "seed": inst.seed,
            "ticks": result.trace.len(),
            "duration_s": simulated,
            "wall_s": wall,
            "outcome": status,
            "metrics": m,
            "properties": [],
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
        let unit = |k: &str| match k {
            "V_AVE" => "m/s",
            "F_H_AVE" | "u_D" => "N",
            "P_AVE" => "W",
            "TCT" | "completion_time" => "s",
            "x_RMS" => "m",
            _ => "",
        };
        for (k, v) in &metrics {
            println!("  {k:<16} {v:>10.4} {}", unit(k));
        }
    }
    Ok(outcome)
}
