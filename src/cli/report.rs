//! `dyad report conflict`: S3's evaluation (C1–C3 × ES1–ES3 × simulated subjects) as the
//! table the README shows, with S3's summary percentages beside the simulated ones.

use super::Outcome;
use dyad_engine::experiment::{self, TrialResult, mean_sem};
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
    /// Worker threads.
    #[arg(long, default_value_t = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1))]
    pub jobs: usize,
    /// Print every trial as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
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
    let ReportCommand::Conflict(a) = args.command;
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
        eprintln!("error: no es<k>-c<j>.yaml files in {}", a.dir.display());
        return Ok(Outcome::Invalid);
    }
    if a.subjects == 0 || a.repetitions == 0 {
        eprintln!("error: --subjects and --repetitions must be at least 1");
        return Ok(Outcome::Invalid);
    }
    scenarios.sort_by(|x, y| x.id.cmp(&y.id));
    eprintln!(
        "simulating {} trials ({} files × {} subjects × {})…",
        scenarios.len() * a.subjects * a.repetitions,
        scenarios.len(),
        a.subjects,
        a.repetitions
    );
    let trials = match experiment::run(&scenarios, a.subjects, a.repetitions, a.seed, a.jobs) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(match e {
                experiment::ExperimentError::Setup(_) => Outcome::Invalid,
                experiment::ExperimentError::Fault(_) => Outcome::SimFault,
            });
        }
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&trials)?);
    } else {
        let ids: Vec<String> = scenarios.iter().map(|s| s.id.clone()).collect();
        print!("{}", table(&trials, &ids, a.subjects, a.repetitions));
    }
    Ok(Outcome::Ok)
}
