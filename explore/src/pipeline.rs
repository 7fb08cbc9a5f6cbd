//! The run pipeline: simulate an instance, check it, summarise it, record it.
//!
//! Every command that runs something goes through here: `dyad run` ([`execute`],
//! [`record_file`]), `dyad replay` ([`record_in_memory`]), the explorer ([`evaluate`], the
//! runner it hands to [`crate::family::check`], with the process's [`Context`]) and the
//! counterexample files
//! ([`record_counterexample`]). A multi-trial instance is a session of trials
//! (`dyad_engine::session`); [`TrialChecked`] is one of them, run and checked, and
//! [`worst_assisted`] and [`TrialChecked::breaks`] are the two judgements every caller makes
//! of a session: the verdict of each property is its worst assisted trial, and the trial
//! that represents a failing session is the first assisted one that breaks something.

use crate::evaluation::{Evaluation, Margin};
use dyad_dsl::Instance;
use dyad_engine::Resources;
use dyad_engine::record::{Build, Recorder, RunSummary, VerdictRecord};
use dyad_engine::session::{Session, SessionError};
use dyad_engine::{RunEnd, RunResult, SetupError, Sim, Trial};
use dyad_properties::verdict::CheckError;
use dyad_properties::{Outcome, Report};
use std::path::Path;
use std::time::Instant;

/// What every run of a process shares: the build that records traces, and the resources
/// simulations keep their work in (plans, classifiers; `dyad_engine::Resources`).
pub struct Context {
    /// This build, as recordings name it.
    pub build: Build,
    /// What runs share.
    pub resources: Resources,
}

/// A simulated and checked run.
pub struct Executed {
    /// The run.
    pub result: RunResult,
    /// Its verdicts.
    pub report: Report,
    /// What a recording says about it (`dyad.result`).
    pub summary: RunSummary,
    /// The verdicts as a recording stores them.
    pub verdicts: Vec<VerdictRecord>,
}

/// How a run ended, in the words recordings and `--json` use: `holds`, `violated`,
/// `discarded`, or `simulation fault at tick K (t = T s): WHAT`.
pub fn outcome_word(end: &RunEnd, report: &Report) -> String {
    match end {
        RunEnd::Fault { tick, t, what } => format!("simulation fault at tick {tick} (t = {t:.3} s): {what}"),
        RunEnd::Completed => report.outcome().word().to_string(),
    }
}

/// The outcome of a checked run: a fault whatever the verdicts, else the report's.
pub fn run_outcome(end: &RunEnd, report: &Report) -> Outcome {
    match end {
        RunEnd::Fault { .. } => Outcome::Fault,
        RunEnd::Completed => report.outcome(),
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
            body: Vec::new(),
        })
        .collect();
    let failed: Vec<&dyad_properties::Verdict> = report.properties.iter().filter(|v| !v.holds).collect();
    let summary = RunSummary {
        outcome: outcome_word(&result.end, report),
        fault: !result.end.is_completed(),
        ticks: result.trace.len() as u64,
        failed: failed.iter().map(|v| v.name.clone()).collect(),
        first_failure_ns: failed.iter().map(|v| (v.at_s * 1e9).round() as u64).min(),
    };
    (summary, verdicts)
}

/// Why a run could not be executed.
#[derive(Clone, Debug, PartialEq)]
pub enum PipelineError {
    /// The instance (or one of its trials) cannot be set up by this build.
    Setup(SetupError),
    /// A formula could not be checked on the run.
    Check(CheckError),
    /// The trace could not be written.
    Record(String),
    /// A multi-trial instance has no such trial.
    NoTrial {
        /// The trial asked for (1-based).
        trial: u32,
        /// Trials in the instance.
        total: u32,
    },
}

impl std::fmt::Display for PipelineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PipelineError::Setup(e) => write!(f, "{e}"),
            PipelineError::Check(e) => write!(f, "{e}"),
            PipelineError::Record(e) => f.write_str(e),
            PipelineError::NoTrial { trial, total } => write!(f, "trial {trial} of {total} cannot be reached"),
        }
    }
}

impl std::error::Error for PipelineError {}

/// A run waiting for its per-tick sink (a built simulation, or the next trial of a session).
pub type Run<'a> = Box<dyn FnOnce(&mut dyn FnMut(u64, &[f64])) -> Result<RunResult, PipelineError> + 'a>;

/// The run of a built simulation.
pub fn single(sim: Sim) -> Run<'static> {
    Box::new(move |sink| Ok(sim.run_with(sink)))
}

/// The next trial of a session.
pub fn next_trial<'a, 'b>(session: &'a mut Session<'b>) -> Run<'a> {
    Box::new(move |sink| match session.run_next(sink) {
        Some(Ok(t)) => Ok(t.result),
        Some(Err(e)) => Err(PipelineError::Setup(e)),
        None => Err(PipelineError::NoTrial {
            trial: session.total() + 1,
            total: session.total(),
        }),
    })
}

/// Runs `run` and checks it against `inst`, handing every row to `sink`.
pub fn execute(inst: &Instance, run: Run<'_>, sink: &mut dyn FnMut(u64, &[f64])) -> Result<Executed, PipelineError> {
    let result = run(sink)?;
    let report = match dyad_properties::check(inst, &result.trace) {
        Ok(r) => r,
        // A faulted run's last sample is the non-finite one that ended it (a mass of
        // 5e-324 kg gives NaN at tick 0): the run is a fault, exit 3, and its verdicts are
        // those of the samples before it — none, if it faulted at once.
        Err(_) if !result.end.is_completed() => match result.trace.len() {
            0 | 1 => Report {
                assumptions: Vec::new(),
                properties: Vec::new(),
            },
            n => dyad_properties::check(inst, &result.trace.prefix(n - 1)).map_err(PipelineError::Check)?,
        },
        Err(e) => return Err(PipelineError::Check(e)),
    };
    let (summary, verdicts) = summarize(&result, &report);
    Ok(Executed {
        result,
        report,
        summary,
        verdicts,
    })
}

/// The verdicts with each formula's body robustness over the run (the trace's
/// `/robustness` channel): computed only for a recording, not for every explored run. A
/// body that cannot be evaluated (a faulted run's non-finite last sample) is left empty.
pub fn with_bodies(inst: &Instance, result: &RunResult, verdicts: &[VerdictRecord]) -> Vec<VerdictRecord> {
    let formulas = inst.assume.iter().chain(&inst.properties);
    let prefix;
    let trace = match result.trace.len() {
        n if !result.end.is_completed() && n > 1 => {
            prefix = result.trace.prefix(n - 1);
            &prefix
        }
        _ => &result.trace,
    };
    verdicts
        .iter()
        .map(|v| {
            let body = formulas
                .clone()
                .find(|p| p.name == v.name)
                .and_then(|p| dyad_properties::stl::robustness::robustness_and_body(&p.formula, trace).ok())
                .map(|(_, b)| b)
                .unwrap_or_default();
            VerdictRecord { body, ..v.clone() }
        })
        .collect()
}

/// The end time of a run (ns), where verdicts and logs are stamped.
pub fn end_ns(inst: &Instance, result: &RunResult) -> u64 {
    result.trace.len().saturating_sub(1) as u64 * inst.dt_ns()
}

/// A session advanced to trial `trial` (the trials before it run, unrecorded), ready to run it.
pub fn session_at<'a>(inst: &'a Instance, trial: u32, resources: &'a Resources) -> Result<Session<'a>, PipelineError> {
    let mut session = Session::new(inst, resources);
    session.skip_to(trial).map_err(|e| match e {
        SessionError::Setup(e) => PipelineError::Setup(e),
        SessionError::Unreachable { trial, total } => PipelineError::NoTrial { trial, total },
    })?;
    Ok(session)
}

/// Simulates, checks and records trial `trial` of an instance (1 for an ordinary scenario)
/// into an in-memory MCAP file; the trials before it are simulated first, unrecorded.
pub fn record_in_memory(inst: &Instance, trial: u32, cx: &Context) -> Result<(Executed, Vec<u8>), PipelineError> {
    let layout = dyad_trace::Layout::for_instance(inst);
    let mut rec = Recorder::for_trial(std::io::Cursor::new(Vec::new()), inst, &layout, &cx.build, trial)
        .map_err(|e| PipelineError::Record(e.to_string()))?;
    let mut session;
    let run: Run<'_> = if inst.trials.is_multi() {
        session = session_at(inst, trial, &cx.resources)?;
        next_trial(&mut session)
    } else {
        single(Sim::new(inst, &cx.resources).map_err(PipelineError::Setup)?)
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
        return Err(PipelineError::Record(e));
    }
    if let Some(path) = &ex.result.planned_path {
        rec.draw_plan(path).map_err(|e| PipelineError::Record(e.to_string()))?;
    }
    let verdicts = with_bodies(inst, &ex.result, &ex.verdicts);
    let bytes = rec
        .finish(&ex.summary, &verdicts, end_ns(inst, &ex.result))
        .map_err(|e| PipelineError::Record(e.to_string()))?
        .into_inner();
    Ok((ex, bytes))
}

/// Simulates, checks and records a run (trial `trial`) of an instance to `path` (through
/// `path.tmp`).
pub fn record_file(
    inst: &Instance,
    run: Run<'_>,
    path: &Path,
    trial: u32,
    build: &Build,
) -> Result<Executed, PipelineError> {
    let layout = dyad_trace::Layout::for_instance(inst);
    let mut out = None;
    let recorded = dyad_engine::record::record_trial_to_file(path, inst, &layout, build, trial, |sink| {
        match execute(inst, run, sink) {
            Ok(ex) => {
                let r = (
                    ex.summary.clone(),
                    with_bodies(inst, &ex.result, &ex.verdicts),
                    end_ns(inst, &ex.result),
                    ex.result.planned_path.clone(),
                );
                out = Some(Ok(ex));
                r
            }
            Err(e) => {
                let summary = RunSummary {
                    outcome: format!("error: {e}"),
                    fault: false,
                    ticks: 0,
                    failed: vec![],
                    first_failure_ns: None,
                };
                out = Some(Err(e));
                (summary, vec![], 0, None)
            }
        }
    });
    match (recorded, out) {
        (_, Some(Err(e))) => Err(e),
        (Ok(_), Some(Ok(ex))) => Ok(ex),
        (Err(e), _) => Err(PipelineError::Record(format!("recording {}: {e}", path.display()))),
        (Ok(_), None) => Err(PipelineError::Record(
            "the run failed before it could be recorded".into(),
        )),
    }
}

/// The concrete instance a trace carries (`instance.yaml`), loaded with the URDF it ran
/// (`robot.urdf`, when the robot is the user's own) and its collision meshes
/// (`robot.mesh:FILENAME`) instead of whatever the paths now hold.
/// `None` when the trace has no instance.
pub fn attached_instance(
    rec: &dyad_engine::record::read::Inspection,
) -> Option<Result<dyad_dsl::load::Loaded, dyad_dsl::diag::Error>> {
    let yaml = rec.attachments.get("instance.yaml")?;
    let urdf = rec
        .attachments
        .get("robot.urdf")
        .map(|u| String::from_utf8_lossy(u).into_owned());
    let classifier = rec.attachments.get(dyad_engine::record::CLASSIFIER);
    let intent = rec.attachments.get(dyad_engine::record::INTENT);
    let meshes: std::collections::BTreeMap<String, Vec<u8>> = rec
        .attachments
        .iter()
        .filter_map(|(name, bytes)| {
            name.strip_prefix(dyad_engine::record::MESH_PREFIX)
                .map(|uri| (uri.to_string(), bytes.clone()))
        })
        .collect();
    Some(dyad_dsl::load::load_carried(
        "instance.yaml (attached)",
        &String::from_utf8_lossy(yaml),
        &dyad_dsl::load::Carried {
            urdf: urdf.as_deref(),
            meshes: urdf.as_ref().map(|_| &meshes),
            classifier: classifier.map(Vec::as_slice),
            intent: intent.map(Vec::as_slice),
        },
    ))
}

/// One trial of a session, run and checked.
pub struct TrialChecked {
    /// Which trial.
    pub trial: Trial,
    /// Its run.
    pub result: RunResult,
    /// Its verdicts, or why they could not be computed.
    pub report: Result<Report, CheckError>,
}

impl TrialChecked {
    /// Whether this trial is the one a failing session is shown by: an assisted trial that
    /// faults, breaks a property, or cannot be checked.
    pub fn breaks(&self) -> bool {
        self.trial.assisted
            && (!self.result.end.is_completed()
                || self
                    .report
                    .as_ref()
                    .map(|r| r.outcome() == Outcome::Violated)
                    .unwrap_or(true))
    }
}

/// Runs the next trial of `session` and checks it; `None` when every trial ran or the
/// session stopped at a fault.
pub fn next_checked(
    inst: &Instance,
    session: &mut Session<'_>,
    sink: &mut dyn FnMut(u64, &[f64]),
) -> Option<Result<TrialChecked, SetupError>> {
    Some(session.run_next(sink)?.map(|run| TrialChecked {
        report: dyad_properties::check(inst, &run.result.trace),
        trial: run.trial,
        result: run.result,
    }))
}

/// The verdicts of a session: each property by its worst assisted trial (training trials
/// show the human alone and do not test the robot); no verdicts when no assisted trial ran.
pub fn worst_assisted(assisted: &[Report]) -> Report {
    Report::worst(assisted).unwrap_or(Report {
        assumptions: vec![],
        properties: vec![],
    })
}

/// Every trial of a multi-trial instance, checked; the properties by their worst assisted
/// trial, and how the session ended (a fault ends it; a trial that cannot be set up is a
/// fault at tick 0).
pub fn check_trials(inst: &Instance, resources: &Resources) -> (RunEnd, Result<Report, CheckError>) {
    let mut session = Session::new(inst, resources);
    let mut reports = Vec::new();
    while let Some(next) = next_checked(inst, &mut session, &mut |_, _| {}) {
        let run = match next {
            Ok(r) => r,
            Err(e) => {
                let end = RunEnd::Fault {
                    tick: 0,
                    t: 0.0,
                    what: e.message(),
                };
                return (end, Ok(worst_assisted(&[])));
            }
        };
        if !run.result.end.is_completed() {
            return (run.result.end, run.report);
        }
        if run.trial.assisted {
            match run.report {
                Ok(r) => reports.push(r),
                Err(e) => return (run.result.end, Err(e)),
            }
        }
    }
    (RunEnd::Completed, Ok(worst_assisted(&reports)))
}

/// The explorer's runner: simulate, then check assumptions and properties.
pub fn evaluate(inst: &Instance, resources: &Resources) -> Evaluation {
    let start = Instant::now();
    // The controller is built even when the first trial is a training trial, so a scenario
    // it cannot run is refused before any trial.
    let setup = Sim::trial(
        inst,
        &Trial::FIRST,
        dyad_engine::controllers::Memory::default(),
        dyad_engine::humans::Adaptation::default(),
        resources,
    );
    let sim = match setup {
        Ok(s) => s,
        Err(e) => return Evaluation::failed(Outcome::Invalid, e.message(), start.elapsed().as_secs_f64()),
    };
    let (end, checked) = if inst.trials.is_multi() {
        check_trials(inst, resources)
    } else {
        let result = sim.run();
        let checked = dyad_properties::check(inst, &result.trace);
        (result.end, checked)
    };
    let run_s = start.elapsed().as_secs_f64();
    match (&end, checked) {
        (RunEnd::Fault { tick, t, what }, _) => {
            Evaluation::failed(Outcome::Fault, format!("at tick {tick} (t = {t:.3} s): {what}"), run_s)
        }
        (_, Err(e)) => Evaluation::failed(Outcome::Invalid, e.to_string(), run_s),
        (_, Ok(report)) => Evaluation::checked(
            report.outcome(),
            report
                .properties
                .iter()
                .map(|v| Margin {
                    holds: v.holds,
                    robustness: v.robustness,
                    at_s: v.at_s,
                })
                .collect(),
            run_s,
        ),
    }
}

/// Records a counterexample's trace at `path`: the run itself, or for a multi-trial
/// instance its first assisted trial that breaks something ([`TrialChecked::breaks`];
/// trial 1 when none does).
pub fn record_counterexample(inst: &Instance, path: &Path, cx: &Context) -> Result<(), PipelineError> {
    if !inst.trials.is_multi() {
        let sim = Sim::new(inst, &cx.resources).map_err(PipelineError::Setup)?;
        return record_file(inst, single(sim), path, 1, &cx.build).map(|_| ());
    }
    let mut session = Session::new(inst, &cx.resources);
    let mut k = 1;
    while let Some(next) = next_checked(inst, &mut session, &mut |_, _| {}) {
        let run = next.map_err(PipelineError::Setup)?;
        if run.breaks() {
            k = run.trial.index;
            break;
        }
    }
    let mut session = session_at(inst, k, &cx.resources)?;
    record_file(inst, next_trial(&mut session), path, k, &cx.build).map(|_| ())
}
