//! Recording to a file: written to `NAME.mcap.tmp`, renamed into place after a checked
//! `finish()`.

use super::{Build, RecordError, Recorder, RunSummary, VerdictRecord};
use dyad_dsl::Instance;
use dyad_trace::Layout;
use std::io::Write;

/// Records a run of `inst` to `path` (through `path.tmp`, renamed after a checked finish).
/// `run` gets a per-tick sink and returns the summary and verdicts of the run.
pub fn record_to_file(
    path: &std::path::Path,
    inst: &Instance,
    layout: &Layout,
    build: &Build,
    run: impl FnOnce(&mut dyn FnMut(u64, &[f64])) -> (RunSummary, Vec<VerdictRecord>, u64),
) -> Result<(RunSummary, Vec<VerdictRecord>), RecordError> {
    record_trial_to_file(path, inst, layout, build, 1, run)
}

/// [`record_to_file`] for trial `trial` of a multi-trial instance.
pub fn record_trial_to_file(
    path: &std::path::Path,
    inst: &Instance,
    layout: &Layout,
    build: &Build,
    trial: u32,
    run: impl FnOnce(&mut dyn FnMut(u64, &[f64])) -> (RunSummary, Vec<VerdictRecord>, u64),
) -> Result<(RunSummary, Vec<VerdictRecord>), RecordError> {
    let tmp = path.with_extension("mcap.tmp");
    let file = std::fs::File::create(&tmp).map_err(|error| RecordError::File {
        action: "create",
        path: tmp.clone(),
        to: None,
        error,
    })?;
    let mut rec = Recorder::for_trial(std::io::BufWriter::new(file), inst, layout, build, trial)?;
    let mut error: Option<RecordError> = None;
    let (summary, verdicts, end_ns) = run(&mut |k, row| {
        if error.is_none()
            && let Err(e) = rec.tick(k, row)
        {
            error = Some(e);
        }
    });
    if let Some(e) = error {
        return Err(e);
    }
    let mut w = rec.finish(&summary, &verdicts, end_ns)?;
    w.flush().map_err(|error| RecordError::File {
        action: "write",
        path: tmp.clone(),
        to: None,
        error,
    })?;
    drop(w);
    std::fs::rename(&tmp, path).map_err(|error| RecordError::File {
        action: "rename",
        path: tmp.clone(),
        to: Some(path.to_path_buf()),
        error,
    })?;
    Ok((summary, verdicts))
}
