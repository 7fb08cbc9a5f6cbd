//! `dyad report conflict`: S3's evaluation (C1–C3 × ES1–ES3 × simulated subjects) as the
//! table the README shows, with S3's summary percentages beside the simulated ones.
//! `dyad report maze`: S0's study (conditions a–e × simulated participants × five assisted
//! trials) as the README's table, per trial as S0's Figure 9 plots it. `dyad report
//! transport` (S2) is `crate::cli::report_transport`.

use super::Outcome;
use crate::cli::out::{errln, out, outln};
use dyad_explore::studies::conflict::{self as experiment, TrialResult, mean_sem};
use dyad_explore::studies::{claims, maze};
use std::path::PathBuf;

/// Arguments of `dyad report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which experiment.
    #[command(subcommand)]
    pub command: ReportCommand,
}

/// The experiments `dyad report` runs.
#[derive(clap::Subcommand, Debug)]
pub enum ReportCommand {
    /// S3: conditions C1–C3 × scenarios ES1–ES3 (`es<k>-c<j>.yaml`) over simulated subjects.
    Conflict(ConflictArgs),
    /// S0: the maze under conditions a)–e) (`sng`, `thmm`, `plan-init`, `homotopy`, `mcdm`
    /// .yaml) over simulated participants, per assisted trial.
    Maze(MazeArgs),
    /// S2: the five demonstrations and the three reproduction tests (nominal, pushed high
    /// then low, released), measured as S2 §V-B describes them, with Fig. 5's plot.
    Transport(super::report_transport::TransportArgs),
    /// S4: simulated operators × manual and guided mode × three trials, S4's measures and
    /// paired tests.
    Teleop(super::report_teleop::TeleopArgs),
}

/// Options of `dyad report maze`.
#[derive(clap::Args, Debug)]
pub struct MazeArgs {
    /// Folder holding the condition files.
    #[arg(long, default_value = "scenarios/maze")]
    pub dir: PathBuf,
    /// Simulated participants (S0: 7).
    #[arg(long, default_value_t = 7)]
    pub subjects: usize,
    /// Seed of the participants' draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The simulated participants (docs/human-models.md).
    #[arg(long, value_enum, default_value_t = super::Partner::Person)]
    pub partner: super::Partner,
    /// Worker threads.
    #[arg(long, default_value_t = super::cores(), value_parser = super::parse_jobs)]
    pub jobs: usize,
    /// Print every trial as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also draw the tables as bar charts (mean ± s.e.m. per assisted trial) in an SVG at this
    /// path.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// S0's conditions in its order, with its letters.
const CONDITIONS: [(&str, &str); 5] = [
    ("sng", "a) planning"),
    ("thmm", "b) learning"),
    ("plan-init", "c) plan-initialised learning"),
    ("homotopy", "d) homotopy"),
    ("mcdm", "e) MCDM"),
];

/// The maze report as Markdown: per condition and assisted trial, the mean of x_RMS, u_D and
/// completion time over the participants (completion over those who reached the goal).
pub fn maze_table(trials: &[maze::StudyTrial], subjects: usize) -> String {
    let mut s = format!(
        "{subjects} simulated participants, mean ± s.e.m. per assisted trial (after 5 unassisted training trials); completion time over the trials that reached the goal, with their count\n\n"
    );
    let n = trials.iter().map(|t| t.trial).max().unwrap_or(0);
    for (measure, unit) in [("x_RMS", "mm"), ("u_D", "N"), ("completion time", "s")] {
        s.push_str(&format!("**{measure} ({unit})**\n\n| condition |"));
        for k in 1..=n {
            s.push_str(&format!(" trial {k} |"));
        }
        s.push_str("\n|---|");
        for _ in 1..=n {
            s.push_str("---:|");
        }
        s.push('\n');
        for (kind, label) in CONDITIONS {
            if !trials.iter().any(|t| t.condition == kind) {
                continue;
            }
            s.push_str(&format!("| {label} |"));
            for k in 1..=n {
                let mine: Vec<&maze::StudyTrial> =
                    trials.iter().filter(|t| t.condition == kind && t.trial == k).collect();
                let cell = match measure {
                    "x_RMS" => {
                        let (m, e) = mean_sem(&mine.iter().map(|t| 1000.0 * t.x_rms).collect::<Vec<_>>());
                        format!("{m:.1} ± {e:.1}")
                    }
                    "u_D" => {
                        let (m, e) = mean_sem(&mine.iter().map(|t| t.u_d).collect::<Vec<_>>());
                        format!("{m:.2} ± {e:.2}")
                    }
                    _ => {
                        let done: Vec<f64> = mine.iter().filter_map(|t| t.completion_s).collect();
                        if done.is_empty() {
                            format!("never (0/{})", mine.len())
                        } else {
                            let (m, e) = mean_sem(&done);
                            format!("{m:.2} ± {e:.2} ({}/{})", done.len(), mine.len())
                        }
                    }
                };
                s.push_str(&format!(" {cell} |"));
            }
            s.push('\n');
        }
        s.push('\n');
    }
    let broke: Vec<String> = CONDITIONS
        .iter()
        .map(|(kind, label)| {
            let mine: Vec<&maze::StudyTrial> = trials.iter().filter(|t| t.condition == *kind).collect();
            let bad = mine.iter().filter(|t| !t.properties_hold).count();
            format!("{label} {bad}/{}", mine.len())
        })
        .collect();
    s.push_str(&format!(
        "Trials breaking a property of their file: {}\n",
        broke.join(", ")
    ));
    s
}

fn run_maze(a: MazeArgs) -> anyhow::Result<Outcome> {
    let mut scenarios = Vec::new();
    for (kind, _) in CONDITIONS {
        let f = a.dir.join(format!("{kind}.yaml"));
        if !f.exists() {
            continue;
        }
        match dyad_dsl::load_file(&f) {
            Ok(l) => scenarios.push(l.scenario),
            Err(e) => {
                super::report_load_error(&e);
                return Ok(Outcome::Invalid);
            }
        }
    }
    if scenarios.is_empty() {
        errln!("error: no sng/thmm/plan-init/homotopy/mcdm.yaml in {}", a.dir.display());
        return Ok(Outcome::Invalid);
    }
    if a.subjects == 0 {
        errln!("error: --subjects must be at least 1");
        return Ok(Outcome::Invalid);
    }
    if !super::figure::can_write(a.plot.as_deref()) {
        return Ok(Outcome::Invalid);
    }
    errln!(
        "simulating {} sessions ({} conditions × {} participants, {} trials each)…",
        scenarios.len() * a.subjects,
        scenarios.len(),
        a.subjects,
        scenarios[0].trials.total()
    );
    let trials = match maze::run(
        &scenarios,
        a.partner.model(),
        a.subjects,
        a.seed,
        a.jobs,
        &super::context().resources,
    ) {
        Ok(t) => t,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Fault);
        }
    };
    if let Some(p) = &a.plot {
        maze_plot(&trials, p)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&trials)?);
    } else {
        out!("{}", maze_table(&trials, a.subjects));
        out!(
            "\nS0's claims (§IV-B) against these numbers:\n\n{}",
            claims::table(&claims::maze(&trials))
        );
    }
    Ok(Outcome::Holds)
}

/// Options of `dyad report conflict`.
#[derive(clap::Args, Debug)]
pub struct ConflictArgs {
    /// Folder holding `es<k>-c<j>.yaml`.
    #[arg(long, default_value = "scenarios/conflict")]
    pub dir: PathBuf,
    /// Simulated subjects (S3: 6).
    #[arg(long, default_value_t = 6)]
    pub subjects: usize,
    /// Trials per subject, condition and scenario (S3: 2).
    #[arg(long, default_value_t = 2)]
    pub repetitions: usize,
    /// Seed of the subjects' draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The simulated subjects (docs/human-models.md).
    #[arg(long, value_enum, default_value_t = super::Partner::Person)]
    pub partner: super::Partner,
    /// Worker threads.
    #[arg(long, default_value_t = super::cores(), value_parser = super::parse_jobs)]
    pub jobs: usize,
    /// Print every trial as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also draw the table as bar charts (mean ± s.e.m.) in an SVG at this path.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Measure, column heading, decimals.
const MEASURES: [(&str, &str, usize); 4] = [
    ("V_AVE", "V_AVE (m/s)", 3),
    ("F_H_AVE", "F_H_AVE (N)", 2),
    ("P_AVE", "P_AVE (W)", 3),
    ("TCT", "TCT (s)", 2),
];

fn cell(trials: &[TrialResult], id: &str, m: &str, digits: usize) -> String {
    let (mean, sem) = mean_sem(&experiment::values(trials, |t| t.scenario == id, m));
    format!("{mean:.digits$} ± {sem:.digits$}")
}

/// The report as Markdown.
pub fn table(trials: &[TrialResult], ids: &[String], subjects: usize, repetitions: usize) -> String {
    let mut s = format!(
        "{subjects} simulated subjects × {repetitions} trials per cell; mean ± s.e.m.; TCT with S3's 2 % start rule\n\n"
    );
    s.push_str("| scenario | condition |");
    for (_, h, _) in MEASURES {
        s.push_str(&format!(" {h} |"));
    }
    s.push_str(" parked | latency (s) |\n|---|---|---:|---:|---:|---:|---:|---:|\n");
    for id in ids {
        let (es, c) = id.split_once('-').unwrap_or((id, ""));
        s.push_str(&format!("| {} | {} |", es.to_uppercase(), c.to_uppercase()));
        for (m, _, digits) in MEASURES {
            s.push_str(&format!(" {} |", cell(trials, id, m, digits)));
        }
        let mine: Vec<&TrialResult> = trials.iter().filter(|t| &t.scenario == id).collect();
        let parked = mine
            .iter()
            .filter(|t| t.metrics.get("reached").copied().unwrap_or(0.0) > 0.5)
            .count();
        s.push_str(&format!(" {parked}/{} |", mine.len()));
        let lat: Vec<f64> = mine.iter().filter_map(|t| t.latency_s).collect();
        if es == "es1" {
            s.push_str(" – |\n");
        } else if lat.is_empty() {
            s.push_str(" never |\n");
        } else {
            let (m, e) = mean_sem(&lat);
            s.push_str(&format!(" {m:.2} ± {e:.2} ({}/{}) |\n", lat.len(), mine.len()));
        }
    }
    s.push_str("\nC3 against the other conditions, all scenarios pooled (S3's figures in brackets):\n\n");
    for (m, s3) in [("F_H_AVE", ["−42.65 %", "−30.6 %"]), ("P_AVE", ["−46.27 %", "−4.94 %"])] {
        s.push_str(&format!(
            "- {m}: vs C1 {:+.1} % [{}], vs C2 {:+.1} % [{}]\n",
            experiment::change_percent(trials, m, "c1"),
            s3[0],
            experiment::change_percent(trials, m, "c2"),
            s3[1]
        ));
    }
    s
}

/// Runs `dyad report`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let a = match args.command {
        ReportCommand::Conflict(a) => a,
        ReportCommand::Maze(m) => return run_maze(m),
        ReportCommand::Transport(t) => return super::report_transport::run(t),
        ReportCommand::Teleop(t) => return super::report_teleop::run(t),
    };
    let mut scenarios = Vec::new();
    for f in dyad_dsl::load::scenario_files(&a.dir) {
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let is_cell =
            matches!(name.as_bytes(), [b'e', b's', k, b'-', b'c', j] if k.is_ascii_digit() && j.is_ascii_digit());
        if !is_cell || f.parent() != Some(a.dir.as_path()) {
            continue;
        }
        match dyad_dsl::load_file(&f) {
            Ok(l) => scenarios.push(l.scenario),
            Err(e) => {
                super::report_load_error(&e);
                return Ok(Outcome::Invalid);
            }
        }
    }
    if scenarios.is_empty() {
        errln!("error: no es<k>-c<j>.yaml files in {}", a.dir.display());
        return Ok(Outcome::Invalid);
    }
    if a.subjects == 0 || a.repetitions == 0 {
        errln!("error: --subjects and --repetitions must be at least 1");
        return Ok(Outcome::Invalid);
    }
    if !super::figure::can_write(a.plot.as_deref()) {
        return Ok(Outcome::Invalid);
    }
    scenarios.sort_by(|x, y| x.id.cmp(&y.id));
    errln!(
        "simulating {} trials ({} files × {} subjects × {})…",
        scenarios.len() * a.subjects * a.repetitions,
        scenarios.len(),
        a.subjects,
        a.repetitions
    );
    let trials = match experiment::run(
        &scenarios,
        a.partner.model(),
        a.subjects,
        a.repetitions,
        a.seed,
        a.jobs,
        &super::context().resources,
    ) {
        Ok(t) => t,
        Err(e) => {
            errln!("error: {e}");
            return Ok(match e {
                experiment::ExperimentError::Setup(_) => Outcome::Invalid,
                experiment::ExperimentError::Fault(_) => Outcome::Fault,
            });
        }
    };
    let ids: Vec<String> = scenarios.iter().map(|s| s.id.clone()).collect();
    if let Some(p) = &a.plot {
        conflict_plot(&trials, &ids, p)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&trials)?);
    } else {
        out!("{}", table(&trials, &ids, a.subjects, a.repetitions));
        let mut found = claims::conflict(&trials);
        found.extend(claims::shipped_classifier(
            a.partner.model(),
            &super::context().resources,
        ));
        out!("\nS3's claims against these numbers:\n\n{}", claims::table(&found));
    }
    Ok(Outcome::Holds)
}

/// S3's measures as bar charts: per measure, the scenarios ES1–ES3 along x, one bar per
/// condition C1–C3 (mean ± s.e.m. over the trials).
fn conflict_plot(trials: &[TrialResult], ids: &[String], path: &std::path::Path) -> anyhow::Result<()> {
    let scenarios: Vec<String> = (1..=3).map(|k| format!("ES{k}")).collect();
    super::figure::write_svg(path, (1100, 720), |root| {
        let areas = root.split_evenly((2, 2));
        for ((m, heading, _), area) in MEASURES.iter().zip(areas.iter()) {
            let series: Vec<super::figure::Bars> = (1..=3)
                .map(|j| super::figure::Bars {
                    label: format!("C{j}"),
                    color: super::figure::PALETTE[j - 1],
                    values: (1..=3)
                        .map(|k| {
                            let id = format!("es{k}-c{j}");
                            if !ids.contains(&id) {
                                return (f64::NAN, f64::NAN);
                            }
                            mean_sem(&experiment::values(trials, |t| t.scenario == id, m))
                        })
                        .collect(),
                })
                .collect();
            super::figure::bars(area, heading, heading, &scenarios, &series)?;
        }
        Ok(())
    })
    .map(drop)
}

/// S0's measures as bar charts: per measure, the assisted trials along x, one bar per
/// condition (mean ± s.e.m. over the participants; completion time over those who reached
/// the goal).
fn maze_plot(trials: &[maze::StudyTrial], path: &std::path::Path) -> anyhow::Result<()> {
    let n = trials.iter().map(|t| t.trial).max().unwrap_or(0);
    let groups: Vec<String> = (1..=n).map(|k| format!("trial {k}")).collect();
    type Pick = fn(&maze::StudyTrial) -> Option<f64>;
    let measures: [(&str, Pick); 3] = [
        ("x_RMS (mm)", |t| Some(1000.0 * t.x_rms)),
        ("u_D (N)", |t| Some(t.u_d)),
        ("completion time (s)", |t| t.completion_s),
    ];
    super::figure::write_svg(path, (1100, 1000), |root| {
        let areas = root.split_evenly((3, 1));
        for ((heading, pick), area) in measures.iter().zip(areas.iter()) {
            let series: Vec<super::figure::Bars> = CONDITIONS
                .iter()
                .enumerate()
                .filter(|(_, (kind, _))| trials.iter().any(|t| t.condition == *kind))
                .map(|(i, (kind, label))| super::figure::Bars {
                    label: label.to_string(),
                    color: super::figure::PALETTE[i % super::figure::PALETTE.len()],
                    values: (1..=n)
                        .map(|k| {
                            let v: Vec<f64> = trials
                                .iter()
                                .filter(|t| t.condition == *kind && t.trial == k)
                                .filter_map(pick)
                                .collect();
                            if v.is_empty() {
                                (f64::NAN, f64::NAN)
                            } else {
                                mean_sem(&v)
                            }
                        })
                        .collect(),
                })
                .collect();
            super::figure::bars(area, heading, heading, &groups, &series)?;
        }
        Ok(())
    })
    .map(drop)
}
