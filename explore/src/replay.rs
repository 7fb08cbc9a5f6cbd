//! Replaying a trace: re-simulate the instance it carries and compare every message with
//! the recording (topic, sequence, times, payload bytes), naming the first field that differs,
//! then every other record it re-creates (`dyad_engine::record::compare`).
//!
//! A re-recording whose bytes equal the file's needs no decoding: every message is the
//! same. Otherwise both are decoded and compared message by message
//! (`dyad_engine::record::read::first_difference`).

use crate::pipeline::{Context, PipelineError, attached_instance, record_in_memory};
use dyad_engine::record::compare::first_record_difference;
use dyad_engine::record::read::{Difference, first_difference, headers, inspect};
use sha2::{Digest, Sha256};

/// What a replay found.
#[derive(Clone, Debug, PartialEq)]
pub struct Replayed {
    /// The first difference, or `None` when every message is the same.
    pub difference: Option<Difference>,
    /// Messages compared.
    pub messages: usize,
    /// Recorded verdicts (confirmed when nothing differs).
    pub verdicts: usize,
    /// Things worth knowing that do not change the result (another build recorded it).
    pub warnings: Vec<String>,
    /// The instance's control period (ns), for ticks.
    pub dt_ns: u64,
    /// Whether the recording has another trace layout than this build writes (a
    /// `dyad-trace/1` JSON trace): its messages were compared by value, not by bytes.
    pub by_value: bool,
}

/// Why a trace cannot be replayed: a message for the user.
#[derive(Clone, Debug, PartialEq)]
pub struct BadTrace(pub String);

impl std::fmt::Display for BadTrace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadTrace {}

/// Replays the trace `bytes` (named `name` in messages) in the process's context `cx`.
pub fn replay(name: &str, bytes: &[u8], cx: &Context) -> Result<Replayed, BadTrace> {
    let build = &cx.build;
    let bad = |m: String| Err(BadTrace(m));
    // Metadata and attachment first (no message decoded): a byte-identical re-recording
    // needs nothing more.
    let rec = headers(bytes);
    if let Some(e) = &rec.error {
        return bad(format!("{name} is damaged: {e}"));
    }
    let Some(run) = rec.metadata.get("dyad.run") else {
        return bad(format!("{name} has no `dyad.run` metadata: not a dyad trace"));
    };
    let Some(yaml) = rec.attachments.get("instance.yaml") else {
        return bad(format!("{name} has no `instance.yaml` attachment"));
    };
    let sha: String = Sha256::digest(yaml).iter().map(|b| format!("{b:02x}")).collect();
    if run.get("instance_sha256") != Some(&sha) {
        return bad(format!(
            "the attached instance does not match the recording: its SHA-256 is {sha}, dyad.run says {}",
            run.get("instance_sha256").map_or("nothing", |s| s)
        ));
    }
    let inst = match attached_instance(&rec) {
        Some(Ok(l)) => l.scenario.nominal(),
        None => return bad(format!("{name} has no `instance.yaml` attachment")),
        Some(Err(e)) => return bad(format!("the attached instance does not load:\n{}", e.render(false))),
    };
    let mut warnings = Vec::new();
    let (v, c) = (
        run.get("dyad_version").cloned().unwrap_or_default(),
        run.get("git_commit").cloned().unwrap_or_default(),
    );
    let same_build = v == build.version && c == build.commit;
    if !same_build {
        warnings.push(format!(
            "recorded by dyad {v} ({c}), replayed by dyad {} ({}): bit-exact replay is only promised within one build",
            build.version, build.commit
        ));
    }
    let layout = run.get("layout").map_or("", String::as_str);
    let same_layout = layout == dyad_engine::record::LAYOUT_VERSION;
    if !same_layout {
        warnings.push(format!(
            "recorded in trace layout `{layout}`, replayed in `{}`: messages are compared by value, not by bytes, \
             and the schemas' and channels' encodings are not compared",
            dyad_engine::record::LAYOUT_VERSION
        ));
    }
    let trial: u32 = match run.get("trial").map(|t| t.parse::<u32>()) {
        None => 1,
        Some(Ok(k)) if k >= 1 && k <= inst.trials.total() => k,
        Some(_) => {
            return bad(format!(
                "`dyad.run` names trial {} but the instance has {} trials",
                run.get("trial").map_or("", |s| s),
                inst.trials.total()
            ));
        }
    };
    let (_, replayed) = match record_in_memory(&inst, trial, cx) {
        Ok(r) => r,
        Err(e) => return bad(format!("cannot re-simulate the attached instance: {}", cause(&e))),
    };
    let (difference, messages, verdicts) = if replayed == bytes {
        // Same bytes: every message (topic, sequence, time, payload) is the same.
        let counts = rec.summary_counts.clone().unwrap_or_default();
        (
            None,
            counts.values().sum::<u64>() as usize,
            counts.get("/verdicts").copied().unwrap_or(0) as usize,
        )
    } else {
        let full = inspect(bytes);
        if let Some(e) = &full.error {
            return bad(format!("{name} is damaged: {e}"));
        }
        let again = inspect(&replayed);
        let verdicts = full.messages.iter().filter(|m| m.topic == "/verdicts").count();
        let difference = match first_difference(&full.messages, &again.messages) {
            Some(d) => Some(d),
            // Same messages: the rest must be the same too (metadata, attachments, schemas,
            // channels, statistics), or the file says something the run did not.
            None => match first_record_difference(bytes, &replayed, same_build, same_layout) {
                Ok(d) => d,
                Err(e) => return bad(format!("{name} is damaged: {e}")),
            },
        };
        (difference, full.messages.len(), verdicts)
    };
    Ok(Replayed {
        difference,
        messages,
        verdicts,
        warnings,
        dt_ns: inst.dt_ns().max(1),
        by_value: !same_layout,
    })
}

fn cause(e: &PipelineError) -> String {
    e.to_string()
}
