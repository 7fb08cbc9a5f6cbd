//! Recording to a file: refused before the run if the target is not a regular file (a
//! folder, or a device that the rename would replace), written to a temporary name beside
//! it that no other command shares (`dyad_dsl::files::temporary_beside`), renamed into place
//! after a checked `finish()`. A run that fails midway leaves the temporary file, a
//! readable trace up to where it failed, and the error names it.

use super::{Build, RecordError, Recorder, RunSummary, VerdictRecord};
use dyad_dsl::Instance;
use dyad_trace::Layout;
use std::io::Write;

/// What a run gives its recording to close with: the summary, the verdicts, the end time
/// (ns) and the controller's planned path, if it planned one (`/robot/plan`).
pub type Closing = (
    RunSummary,
    Vec<VerdictRecord>,
    u64,
    Option<std::sync::Arc<crate::PlannedPath>>,
);

/// Records a run of `inst` to `path` (through `path.tmp`, renamed after a checked finish).
/// `run` gets a per-tick sink and returns what the recording closes with.
pub fn record_to_file(
    path: &std::path::Path,
    inst: &Instance,
    layout: &Layout,
    build: &Build,
    run: impl FnOnce(&mut dyn FnMut(u64, &[f64])) -> Closing,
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
    run: impl FnOnce(&mut dyn FnMut(u64, &[f64])) -> Closing,
) -> Result<(RunSummary, Vec<VerdictRecord>), RecordError> {
    dyad_dsl::files::writable(path, "a trace").map_err(RecordError::Target)?;
    let tmp = dyad_dsl::files::temporary_beside(path);
    let file = std::fs::File::create(&tmp).map_err(|error| RecordError::File {
        action: "create",
        path: tmp.clone(),
        to: None,
        error,
    })?;
    let mut rec = Recorder::for_trial(std::io::BufWriter::new(file), inst, layout, build, trial)?;
    let mut error: Option<RecordError> = None;
    let (summary, verdicts, end_ns, plan) = run(&mut |k, row| {
        if error.is_none()
            && let Err(e) = rec.tick(k, row)
        {
            error = Some(e);
        }
    });
    if let Some(e) = error {
        return Err(e);
    }
    if let Some(p) = &plan {
        rec.draw_plan(p)?;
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
