//! `dyad inspect TRACE.mcap [--json]`: topics, counts, duration, scenario, seed, verdicts;
//! for a damaged file, what is readable and where it breaks.

use super::Outcome;
use crate::cli::out::{errln, outln};
use dyad_engine::record::read::{Inspection, inspect};
use std::path::PathBuf;

/// Arguments of `dyad inspect`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The trace.
    pub trace: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Reads a trace file, or says why it cannot.
pub(crate) fn read(path: &std::path::Path) -> Result<Vec<u8>, String> {
    dyad_dsl::files::read_bounded(path, dyad_engine::record::read::MAX_TRACE_BYTES, "a trace")
        .map_err(|e| e.to_string())
}

fn verdicts(i: &Inspection) -> Vec<serde_json::Value> {
    i.messages
        .iter()
        .filter(|m| m.topic == "/verdicts")
        .filter_map(|m| m.json().ok())
        .collect()
}

/// Runs `dyad inspect`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let bytes = match read(&args.trace) {
        Ok(b) => b,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let i = inspect(&bytes);
    let run = i.metadata.get("dyad.run").cloned().unwrap_or_default();
    let result = i.metadata.get("dyad.result").cloned();
    let duration = i.time_range.map(|(a, b)| (b - a) as f64 * 1e-9);
    let vs = verdicts(&i);
    if args.json {
        let topics: serde_json::Map<String, serde_json::Value> = i
            .topics
            .iter()
            .map(|(t, (schema, n))| (t.clone(), serde_json::json!({"schema": schema, "messages": n})))
            .collect();
        let j = serde_json::json!({
            "file": args.trace.display().to_string(),
            "complete": i.complete,
            "error": i.error,
            "messages": i.messages.len(),
            "duration_s": duration,
            "topics": topics,
            "run": run,
            "result": result,
            "attachments": i.attachments.keys().collect::<Vec<_>>(),
            "verdicts": vs,
        });
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        outln!("file      {}", args.trace.display());
        outln!(
            "scenario  {} (seed {})",
            run.get("scenario_id").map_or("?", |s| s),
            run.get("seed").map_or("?", |s| s)
        );
        if let (Some(k), Some(n)) = (run.get("trial"), run.get("trials")) {
            outln!("trial     {k} of {n}");
        }
        outln!(
            "recorded  by dyad {} ({})",
            run.get("dyad_version").map_or("?", |s| s),
            run.get("git_commit").map_or("?", |s| s)
        );
        outln!(
            "messages  {}{}",
            i.messages.len(),
            duration.map(|d| format!(" over {d:.3} s")).unwrap_or_default()
        );
        if let Some(r) = &result {
            outln!("outcome   {}", r.get("outcome").map_or("?", |s| s));
        }
        if !i.attachments.is_empty() {
            let names: Vec<&str> = i.attachments.keys().map(String::as_str).collect();
            outln!("attached  {}", names.join(", "));
        }
        for (t, (schema, n)) in &i.topics {
            outln!("  {t:<20} {n:>8}  {schema}");
        }
        for v in &vs {
            outln!(
                "  verdict {:<24} holds={} robustness={}",
                v["property"].as_str().unwrap_or(""),
                v["holds"],
                v["robustness"]
            );
        }
        match &i.error {
            Some(e) => outln!("damaged   {e}"),
            None if !i.complete => outln!("damaged   no summary"),
            None => outln!("complete  summary and CRCs check out"),
        }
    }
    Ok(if i.error.is_some() && i.messages.is_empty() && i.metadata.is_empty() {
        Outcome::Invalid
    } else if i.error.is_some() {
        // Readable in part: reported above; the file is still damaged.
        Outcome::Invalid
    } else {
        Outcome::Holds
    })
}
