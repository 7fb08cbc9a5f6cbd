//! `dyad replay TRACE.mcap [--json]`: re-simulate the attached instance and compare every
//! message with the recording. Exit 0 identical, 1 divergence, 2 bad file.

use super::Outcome;
use super::exec;
use dyad_engine::record::read::{first_difference, headers, inspect};
use sha2::{Digest, Sha256};
use std::path::PathBuf;

/// Arguments of `dyad replay`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The trace.
    pub trace: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

fn bad(json: bool, msg: String) -> anyhow::Result<Outcome> {
    if json {
        println!("{}", serde_json::json!({"status": "bad-file", "error": msg}));
    } else {
        eprintln!("error: {msg}");
    }
    Ok(Outcome::Invalid)
}

/// Runs `dyad replay`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let bytes = match super::inspect::read(&args.trace) {
        Ok(b) => b,
        Err(e) => return bad(args.json, e),
    };
    // Metadata and attachment first (no message decoded): a byte-identical re-recording
    // needs nothing more.
    let rec = headers(&bytes);
    if let Some(e) = &rec.error {
        return bad(args.json, format!("{} is damaged: {e}", args.trace.display()));
    }
    let Some(run) = rec.metadata.get("dyad.run") else {
        return bad(
            args.json,
            format!("{} has no `dyad.run` metadata: not a dyad trace", args.trace.display()),
        );
    };
    let Some(yaml) = rec.attachments.get("instance.yaml") else {
        return bad(
            args.json,
            format!("{} has no `instance.yaml` attachment", args.trace.display()),
        );
    };
    let sha: String = Sha256::digest(yaml).iter().map(|b| format!("{b:02x}")).collect();
    if run.get("instance_sha256") != Some(&sha) {
        return bad(
            args.json,
            format!(
                "the attached instance does not match the recording: its SHA-256 is {sha}, dyad.run says {}",
                run.get("instance_sha256").map_or("nothing", |s| s)
            ),
        );
    }
    let inst = match exec::attached_instance(&rec) {
        Some(Ok(l)) => l.scenario.nominal(),
        None => {
            return bad(
                args.json,
                format!("{} has no `instance.yaml` attachment", args.trace.display()),
            );
        }
        Some(Err(e)) => {
            return bad(
                args.json,
                format!("the attached instance does not load:\n{}", e.render(false)),
            );
        }
    };
    let here = exec::build();
    let mut warnings = Vec::new();
    let (v, c) = (
        run.get("dyad_version").cloned().unwrap_or_default(),
        run.get("git_commit").cloned().unwrap_or_default(),
    );
    if v != here.version || c != here.commit {
        warnings.push(format!(
            "recorded by dyad {v} ({c}), replayed by dyad {} ({}): bit-exact replay is only promised within one build",
            here.version, here.commit
        ));
    }
    let trial: u32 = match run.get("trial").map(|t| t.parse::<u32>()) {
        None => 1,
        Some(Ok(k)) if k >= 1 && k <= inst.trials.total() => k,
        Some(_) => {
            return bad(
                args.json,
                format!(
                    "`dyad.run` names trial {} but the instance has {} trials",
                    run.get("trial").map_or("", |s| s),
                    inst.trials.total()
                ),
            );
        }
    };
    let (_, replayed) = match exec::record_in_memory(&inst, trial) {
        Ok(r) => r,
        Err(e) => return bad(args.json, format!("cannot re-simulate the attached instance: {e}")),
    };
    let (diff, total, verdicts) = if replayed == bytes {
        // Same bytes: every message (topic, sequence, time, payload) is the same.
        let counts = rec.summary_counts.clone().unwrap_or_default();
        (
            None,
            counts.values().sum::<u64>() as usize,
            counts.get("/verdicts").copied().unwrap_or(0) as usize,
        )
    } else {
        let full = inspect(&bytes);
        if let Some(e) = &full.error {
            return bad(args.json, format!("{} is damaged: {e}", args.trace.display()));
        }
        let again = inspect(&replayed);
        let verdicts = full.messages.iter().filter(|m| m.topic == "/verdicts").count();
        (
            first_difference(&full.messages, &again.messages),
            full.messages.len(),
            verdicts,
        )
    };
    let dt_ns = inst.dt_ns().max(1);
    if args.json {
        let j = serde_json::json!({
            "status": if diff.is_none() { "identical" } else { "diverged" },
            "messages": total,
            "verdicts_confirmed": if diff.is_none() { verdicts } else { 0 },
            "warnings": warnings,
            "difference": diff.as_ref().map(|d| serde_json::json!({
                "index": d.index, "topic": d.topic, "tick": d.log_time / dt_ns, "log_time_ns": d.log_time,
                "field": d.field, "recorded": d.recorded, "replayed": d.replayed,
            })),
        });
        println!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        for w in &warnings {
            eprintln!("warning: {w}");
        }
        match &diff {
            None => {
                println!("identical: {total} messages re-simulated bit for bit; {verdicts} recorded verdicts confirmed")
            }
            Some(d) => println!(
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
    Ok(if diff.is_none() { Outcome::Ok } else { Outcome::Violated })
}
