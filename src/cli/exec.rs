//! Glue shared by `run`, `replay` and `monitor`: simulate an instance, check it, record it.

use dyad_dsl::Instance;
use dyad_engine::record::{Build, Recorder, RunSummary, VerdictRecord};
use dyad_engine::session::Session;
use dyad_engine::{RunEnd, RunResult, Sim};
use dyad_properties::Report;

/// This build, as recordings name it.
pub(crate) fn build() -> Build {
    Build {
        version: env!("CARGO_PKG_VERSION").to_string(),
        commit: env!("DYAD_GIT_COMMIT").to_string(),
    }
}

/// A simulated and checked run.
pub(crate) struct Executed {
    pub result: RunResult,
    pub report: Report,
    pub summary: RunSummary,
    pub verdicts: Vec<VerdictRecord>,
}

/// How a run ended, in the words recordings and `--json` use.
pub(crate) fn outcome_word(end: &RunEnd, report: &Report) -> String {
    match end {
        RunEnd::Fault { tick, t, what } => format!("simulation fault at tick {tick} (t = {t:.3} s): {what}"),
        RunEnd::Completed => match report.outcome() {
            dyad_properties::Outcome::Holds => "holds".into(),
            dyad_properties::Outcome::Violated => "violated".into(),
            dyad_properties::Outcome::Discarded => "discarded".into(),
        },
    }
}

fn summarize(result: &RunResult, report: &Report) -> (RunSummary, Vec<VerdictRecord>) {
    let verdicts: Vec<VerdictRecord> = report
        .assumptions
        .iter()
        .map(|v| ("assumption", v))
        .chain(report.properties.iter().map(|v| ("property", v)))
        .map(|(kind, v)| VerdictRecord {
            name: v.name.clone(),
            kind: kind.into(),
            holds: v.holds,
            robustness: v.robustness,
            at_s: v.at_s,
            window_cut: v.window_cut,
        })
        .collect();
    let failed: Vec<&dyad_properties::Verdict> = report.properties.iter().filter(|v| !v.holds).collect();
    let summary = RunSummary {
        outcome: outcome_word(&result.end, report),
        ticks: result.trace.len() as u64,
        failed: failed.iter().map(|v| v.name.clone()).collect(),
        first_failure_ns: failed.iter().map(|v| (v.at_s * 1e9).round() as u64).min(),
    };
    (summary, verdicts)
}

/// A run waiting for its per-tick sink (a built simulation, or the next trial of a session).
pub(crate) type Run<'a> = Box<dyn FnOnce(&mut dyn FnMut(u64, &[f64])) -> Result<RunResult, String> + 'a>;

/// The run of a built simulation.
pub(crate) fn single(sim: Sim) -> Run<'static> {
    Box::new(move |sink| Ok(sim.run_with(sink)))
}

/// The next trial of a session.
pub(crate) fn next_trial<'a, 'b>(session: &'a mut Session<'b>) -> Run<'a> {
    Box::new(move |sink| match session.run_next(sink) {
        Some(Ok(t)) => Ok(t.result),
        Some(Err(e)) => Err(e.message),
        None => Err("no trial left to run".into()),
    })
}

/// Runs `run` and checks it against `inst`, handing every row to `sink`.
pub(crate) fn execute(inst: &Instance, run: Run<'_>, sink: &mut dyn FnMut(u64, &[f64])) -> Result<Executed, String> {
    let result = run(sink)?;
    let report = dyad_properties::check(inst, &result.trace).map_err(|e| e.to_string())?;
    let (summary, verdicts) = summarize(&result, &report);
    Ok(Executed {
        result,
        report,
        summary,
        verdicts,
    })
}

/// The end time of a run (ns), where verdicts and logs are stamped.
pub(crate) fn end_ns(inst: &Instance, result: &RunResult) -> u64 {
    result.trace.len().saturating_sub(1) as u64 * inst.dt_ns()
}

/// Simulates, checks and records trial `trial` of an instance (1 for an ordinary scenario)
/// into an in-memory MCAP file; the trials before it are simulated first, unrecorded.
pub(crate) fn record_in_memory(inst: &Instance, trial: u32) -> Result<(Executed, Vec<u8>), String> {
    let layout = dyad_engine::Layout::for_instance(inst);
    let mut rec = Recorder::for_trial(std::io::Cursor::new(Vec::new()), inst, &layout, &build(), trial)
        .map_err(|e| e.to_string())?;
    let mut session = Session::new(inst);
    let run: Run<'_> = if inst.trials.is_multi() {
        session.skip_to(trial)?;
        next_trial(&mut session)
    } else {
        single(Sim::new(inst).map_err(|e| e.message)?)
    };
    let mut err = None;
    let ex = execute(inst, run, &mut |k, row| {
        if err.is_none()
            && let Err(e) = rec.tick(k, row)
        {
            err = Some(e.to_string());
        }
    })?;
    if let Some(e) = err {
        return Err(e);
    }
    let bytes = rec
        .finish(&ex.summary, &ex.verdicts, end_ns(inst, &ex.result))
        .map_err(|e| e.to_string())?
        .into_inner();
    Ok((ex, bytes))
}

/// Simulates, checks and records a run (trial `trial`) of an instance to `path` (through
/// `path.tmp`).
pub(crate) fn record_file(
    inst: &Instance,
    run: Run<'_>,
    path: &std::path::Path,
    trial: u32,
) -> Result<Executed, String> {
    let layout = dyad_engine::Layout::for_instance(inst);
    let mut out = None;
    let recorded =
        dyad_engine::record::record_trial_to_file(path, inst, &layout, &build(), trial, |sink| {
            match execute(inst, run, sink) {
                Ok(ex) => {
                    let r = (ex.summary.clone(), ex.verdicts.clone(), end_ns(inst, &ex.result));
                    out = Some(ex);
                    r
                }
                Err(e) => {
                    out = None;
                    (
                        RunSummary {
                            outcome: format!("error: {e}"),
                            ticks: 0,
                            failed: vec![],
                            first_failure_ns: None,
                        },
                        vec![],
                        0,
                    )
                }
            }
        });
    match (recorded, out) {
        (Ok(_), Some(ex)) => Ok(ex),
        (Err(e), _) => Err(format!("recording {}: {e}", path.display())),
        (Ok(_), None) => Err("the run failed before it could be recorded".into()),
    }
}

/// The concrete instance a trace carries (`instance.yaml`), loaded with the URDF it ran
/// (`robot.urdf`, when the robot is the user's own) and its collision meshes
/// (`robot.mesh:FILENAME`) instead of whatever the paths now hold.
/// `None` when the trace has no instance.
pub(crate) fn attached_instance(
    rec: &dyad_engine::record::read::Inspection,
) -> Option<Result<dyad_dsl::load::Loaded, dyad_dsl::diag::Error>> {
    let yaml = rec.attachments.get("instance.yaml")?;
    let urdf = rec
        .attachments
        .get("robot.urdf")
        .map(|u| String::from_utf8_lossy(u).into_owned());
    let meshes: std::collections::BTreeMap<String, Vec<u8>> = rec
        .attachments
        .iter()
        .filter_map(|(name, bytes)| {
            name.strip_prefix(dyad_engine::record::MESH_PREFIX)
                .map(|uri| (uri.to_string(), bytes.clone()))
        })
        .collect();
    Some(dyad_dsl::load::load_str_with_files(
        "instance.yaml (attached)",
        &String::from_utf8_lossy(yaml),
        urdf.as_deref(),
        &meshes,
    ))
}
