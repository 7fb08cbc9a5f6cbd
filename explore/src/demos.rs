//! S2's demonstrations read from files and learned (`dyad train tp-gmm`).
//!
//! A demonstration is either a recorded run (an MCAP trace of a scenario whose robot runs an
//! S2 controller, read back through the project's reader: the end effector's
//! `robot.ee.pose` and `robot.ee.vel`, the wrist's `robot.wrench.force` as F_e, and the start
//! and target frames from the attached instance's controller) or a CSV (docs/algorithms.md §3.5:
//! `t` then `x y z vx vy vz fx fy fz` and optionally `ax ay az`, and the frames as
//! `start.x start.y start.z start.yaw target.x target.y target.z target.yaw`, constant down
//! the file; SI units). Each becomes S2's attractor path (S2 eq. 2) and the TP-GMM is fitted
//! on all of them (`dyad_engine::learning::tpgmm`).

use dyad_engine::learning::tpgmm::demo::{DAMPING, Pose2, Recording, STIFFNESS};
use dyad_engine::learning::tpgmm::file::{DemoInfo, ModelFile};
use dyad_engine::learning::tpgmm::{Fit, FitConfig, fit};
use dyad_properties::stl::Columns;
use std::path::{Path, PathBuf};

/// Largest demonstration CSV read (an hour at 1 kHz of 20 columns is ~1 GB; demonstrations
/// are seconds).
pub const MAX_DEMO_CSV_BYTES: u64 = 256 << 20;

/// Why a demonstration or a training set is unusable.
#[derive(Debug)]
pub struct DemoError {
    /// The file, when one is to blame.
    pub path: Option<PathBuf>,
    /// What is wrong, and the fix.
    pub message: String,
}

impl std::fmt::Display for DemoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.path {
            Some(p) => write!(f, "{}: {}", p.display(), self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for DemoError {}

fn bad<T>(path: &Path, message: impl Into<String>) -> Result<T, DemoError> {
    Err(DemoError {
        path: Some(path.to_path_buf()),
        message: message.into(),
    })
}

/// The demonstration files named: files as given, folders by their `*.mcap` and `*.csv`
/// entries in name order.
pub fn demo_files(args: &[PathBuf]) -> Result<Vec<PathBuf>, DemoError> {
    let mut out = Vec::new();
    for a in args {
        if a.is_dir() {
            let entries = std::fs::read_dir(a).map_err(|e| DemoError {
                path: Some(a.clone()),
                message: e.to_string(),
            })?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("mcap" | "csv")))
                .collect();
            found.sort();
            if found.is_empty() {
                return bad(a, "holds no demonstrations (`*.mcap` traces or `*.csv` files)");
            }
            out.extend(found);
        } else {
            out.push(a.clone());
        }
    }
    Ok(out)
}

/// Reads one demonstration (MCAP trace or CSV, by extension).
pub fn read_demo(path: &Path) -> Result<(Recording, String), DemoError> {
    let is_csv = path.extension().and_then(|e| e.to_str()) == Some("csv");
    let limit = if is_csv {
        MAX_DEMO_CSV_BYTES
    } else {
        dyad_engine::record::read::MAX_TRACE_BYTES
    };
    let what = if is_csv { "a demonstration CSV" } else { "a trace" };
    let bytes = dyad_dsl::files::read_bounded(path, limit, what).map_err(|e| DemoError {
        path: None,
        message: e.to_string(),
    })?;
    let sha = dyad_dsl::files::sha256_hex(&bytes);
    let rec = if is_csv {
        from_csv(path, &bytes)?
    } else {
        from_trace(path, &bytes)?
    };
    Ok((rec, sha))
}

fn frame_of(
    inst: &dyad_dsl::Instance,
    name: Option<&dyad_dsl::values::Name>,
    yaw: &dyad_dsl::values::Num,
) -> Option<Pose2> {
    let at = match name {
        Some(n) => dyad_dsl::model::values(&inst.environment.target(n.value())?.at),
        None => dyad_dsl::model::values(&inst.object.at),
    };
    Some(Pose2 {
        origin: at,
        yaw: yaw.value(),
    })
}

fn from_trace(path: &Path, bytes: &[u8]) -> Result<Recording, DemoError> {
    let rec = dyad_engine::record::read::inspect(bytes);
    let inst = match crate::pipeline::attached_instance(&rec) {
        Some(Ok(l)) => l.scenario.nominal(),
        None => {
            return bad(
                path,
                "has no `instance.yaml` attachment: record demonstrations with `dyad run SCENARIO --record OUT.mcap`",
            );
        }
        Some(Err(e)) => {
            return bad(
                path,
                format!("its attached instance does not load:\n{}", e.render(false)),
            );
        }
    };
    use dyad_dsl::controllers::Controller as C;
    let frames = match &inst.robot.controller {
        C::Demonstrator(p) => {
            frame_of(&inst, p.start.as_ref(), &p.start_yaw).zip(frame_of(&inst, Some(&p.target), &p.target_yaw))
        }
        C::TpGmmAttractor(p) => {
            frame_of(&inst, p.start.as_ref(), &p.start_yaw).zip(frame_of(&inst, Some(&p.target), &p.target_yaw))
        }
        other => {
            return bad(
                path,
                format!(
                    "was recorded with a `{}` controller, which has no start and target frames: record a `demonstrator` (or `tp-gmm-attractor`) run",
                    other.kind()
                ),
            );
        }
    };
    let Some((start, target)) = frames else {
        return bad(path, "its controller names a frame its instance does not define");
    };
    let (names, cols, period) = dyad_engine::record::read::signal_columns(bytes).map_err(|e| DemoError {
        path: Some(path.to_path_buf()),
        message: e.to_string(),
    })?;
    let col = |n: &str| -> Result<&Vec<f64>, DemoError> {
        match names.iter().position(|x| x == n) {
            Some(i) => Ok(&cols[i]),
            None => bad(path, format!("has no `{n}` column in /signals")),
        }
    };
    let v3 = |base: &str| -> Result<Vec<[f64; 3]>, DemoError> {
        let (x, y, z) = (
            col(&format!("{base}.x"))?,
            col(&format!("{base}.y"))?,
            col(&format!("{base}.z"))?,
        );
        Ok((0..x.len()).map(|k| [x[k], y[k], z[k]]).collect())
    };
    let rec = Recording {
        period,
        x: v3("robot.ee.pose")?,
        xd: v3("robot.ee.vel")?,
        xdd: None,
        fe: v3("robot.wrench.force")?,
        start,
        target,
    };
    check_finite(path, &rec)?;
    Ok(rec)
}

/// The CSV's columns, in this order after `t` (docs/algorithms.md §3.5).
pub const CSV_COLUMNS: [&str; 17] = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "fx",
    "fy",
    "fz",
    "start.x",
    "start.y",
    "start.z",
    "start.yaw",
    "target.x",
    "target.y",
    "target.z",
    "target.yaw",
];

fn from_csv(path: &Path, bytes: &[u8]) -> Result<Recording, DemoError> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return bad(path, "is not UTF-8 text");
    };
    let c = dyad_properties::csv::CsvColumns::parse(text).map_err(|e| DemoError {
        path: Some(path.to_path_buf()),
        message: e.to_string(),
    })?;
    for n in CSV_COLUMNS {
        if c.column(n).is_none() {
            return bad(
                path,
                format!(
                    "has no `{n}` column (a demonstration CSV has t, {}; ax ay az optional)",
                    CSV_COLUMNS.join(", ")
                ),
            );
        }
    }
    let col = |n: &str| c.column(n).unwrap_or(&[]);
    let v3 = |a: &str, b: &str, d: &str| -> Vec<[f64; 3]> {
        let (x, y, z) = (col(a), col(b), col(d));
        (0..x.len()).map(|k| [x[k], y[k], z[k]]).collect()
    };
    let pose = |p: &str| -> Result<Pose2, DemoError> {
        let vals: Vec<&[f64]> = ["x", "y", "z", "yaw"]
            .iter()
            .map(|a| col(&format!("{p}.{a}")))
            .collect();
        for (v, a) in vals.iter().zip(["x", "y", "z", "yaw"]) {
            if v.iter().any(|x| *x != v[0]) {
                return bad(
                    path,
                    format!("`{p}.{a}` changes down the file: a demonstration's frames are constant"),
                );
            }
        }
        Ok(Pose2 {
            origin: [vals[0][0], vals[1][0], vals[2][0]],
            yaw: vals[3][0],
        })
    };
    let xdd = match (c.column("ax"), c.column("ay"), c.column("az")) {
        (Some(_), Some(_), Some(_)) => Some(v3("ax", "ay", "az")),
        (None, None, None) => None,
        _ => return bad(path, "gives some of `ax`, `ay`, `az`: give all three or none"),
    };
    let rec = Recording {
        period: c.period(),
        x: v3("x", "y", "z"),
        xd: v3("vx", "vy", "vz"),
        xdd,
        fe: v3("fx", "fy", "fz"),
        start: pose("start")?,
        target: pose("target")?,
    };
    check_finite(path, &rec)?;
    Ok(rec)
}

fn check_finite(path: &Path, r: &Recording) -> Result<(), DemoError> {
    for (name, v) in [
        ("the end effector's position", &r.x),
        ("its velocity", &r.xd),
        ("the wrist force", &r.fe),
    ] {
        if let Some(k) = v.iter().position(|p| p.iter().any(|x| !x.is_finite())) {
            return bad(path, format!("{name} is not finite at sample {}", k + 1));
        }
    }
    if r.xdd
        .as_ref()
        .is_some_and(|a| a.iter().any(|p| p.iter().any(|x| !x.is_finite())))
    {
        return bad(path, "the acceleration is not finite");
    }
    if r.x.len() < 2 {
        return bad(path, "has fewer than two samples");
    }
    Ok(())
}

/// The trained model file and the fit behind it.
pub struct Trained {
    /// What `--out` receives.
    pub file: ModelFile,
    /// The fit (its log-likelihood trace, the model).
    pub fit: Fit,
}

/// Reads the demonstrations and fits a K-state TP-GMM on their attractor paths.
pub fn train(paths: &[PathBuf], states: usize, dyad: &str) -> Result<Trained, DemoError> {
    if paths.is_empty() {
        return Err(DemoError {
            path: None,
            message: "no demonstrations: pass `--demos DIR` or trace and CSV files".into(),
        });
    }
    let mut demos = Vec::new();
    let mut infos = Vec::new();
    let mut duration = 0.0;
    for p in paths {
        let (rec, sha) = read_demo(p)?;
        let Some(demo) = rec.to_demo(STIFFNESS, DAMPING) else {
            return bad(p, "has fewer than two samples");
        };
        duration += demo.data.last().map_or(0.0, |x| x[0]);
        infos.push(DemoInfo {
            name: p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            sha256: sha,
            samples: demo.data.len(),
        });
        demos.push(demo);
    }
    let cfg = FitConfig {
        states,
        ..FitConfig::default()
    };
    let f = fit(&demos, &cfg).map_err(|e| DemoError {
        path: None,
        message: e.to_string(),
    })?;
    let mut file = ModelFile {
        dyad: dyad.to_string(),
        frames: vec!["start".into(), "target".into()],
        stiffness: STIFFNESS,
        damping: DAMPING,
        duration: duration / demos.len() as f64,
        demos: infos,
        log_likelihood: f.log_likelihood.clone(),
        priors: vec![],
        mu: vec![],
        sigma: vec![],
    };
    file.set_model(&f.model);
    Ok(Trained { file, fit: f })
}
