//! `dyad replay TRACE.mcap [--json] [--live [--port P] [--speed S]]`: re-simulate the attached
//! instance and compare every message with the recording (exit 0 identical, 1 divergence, 2 bad
//! file), and optionally serve the recording live to Foxglove (`super::live`).

use super::Outcome;
use crate::cli::out::{errln, outln};
use std::path::PathBuf;

/// Arguments of `dyad replay`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The trace.
    pub trace: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Serving the trace live.
    #[command(flatten)]
    pub live: super::live::Args,
}

fn bad(json: bool, msg: String) -> anyhow::Result<Outcome> {
    if json {
        outln!("{}", serde_json::json!({"status": "bad-file", "error": msg}));
    } else {
        errln!("error: {msg}");
    }
    Ok(Outcome::Invalid)
}

/// Runs `dyad replay`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let bytes = match super::inspect::read(&args.trace) {
        Ok(b) => b,
        Err(e) => return bad(args.json, e),
    };
    let r = match dyad_explore::replay::replay(&args.trace.display().to_string(), &bytes, &super::context()) {
        Ok(r) => r,
        Err(e) => return bad(args.json, e.0),
    };
    let (diff, total, verdicts, dt_ns) = (&r.difference, r.messages, r.verdicts, r.dt_ns);
    if args.json {
        let j = serde_json::json!({
            "status": if diff.is_none() { "identical" } else { "diverged" },
            "compared": if r.by_value { "values" } else { "bytes" },
            "messages": total,
            "verdicts_confirmed": if diff.is_none() { verdicts } else { 0 },
            "warnings": r.warnings,
            "difference": diff.as_ref().map(|d| serde_json::json!({
                "index": d.index, "topic": d.topic, "tick": d.log_time / dt_ns, "log_time_ns": d.log_time,
                "field": d.field, "recorded": d.recorded, "replayed": d.replayed,
                "in": if d.record { "record" } else { "message" },
            })),
        });
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        for w in &r.warnings {
            errln!("warning: {w}");
        }
        match diff {
            None if r.by_value => outln!(
                "identical: {total} messages re-simulated, equal value for value (another trace layout); \
                 {verdicts} recorded verdicts confirmed"
            ),
            None => {
                outln!("identical: {total} messages re-simulated bit for bit; {verdicts} recorded verdicts confirmed")
            }
            Some(d) if d.record => outln!(
                "diverged in {} (record {}): `{}` recorded {} but replayed {}",
                d.topic,
                d.index,
                d.field,
                d.recorded,
                d.replayed
            ),
            Some(d) => outln!(
                "diverged at message {} ({} at tick {}, t = {:.3} s): `{}` recorded {} but replayed {}",
                d.index,
                d.topic,
                d.log_time / dt_ns,
                d.log_time as f64 * 1e-9,
                d.field,
                d.recorded,
                d.replayed
            ),
        }
    }
    // The recorded run, served as recorded (after the comparison says whether it still
    // re-simulates to the same bytes).
    if args.live.live
        && let Err(e) = super::live::serve(&bytes, "dyad replay", &args.live)
    {
        errln!("error: {e}");
        return Ok(Outcome::Invalid);
    }
    Ok(if diff.is_none() {
        Outcome::Holds
    } else {
        Outcome::Violated
    })
}
