//! `dyad train conflict-classifier`: run S3's training experiment (TS1–TS16 × simulated
//! subjects), grow the random forest, score it on the held-out trials, write the model and
//! its report. The shipped models are this command's output with the defaults:
//! `dyad train conflict-classifier --out engine/models/conflict-classifier-person.rf` (the
//! `person` partner) and `dyad train conflict-classifier --partner intent-driven --out
//! engine/models/conflict-classifier.rf` (v1's partner, the `conflict-resolver` default).

use super::Outcome;
use crate::cli::out::{err, errln, out, outln};
use dyad_engine::controllers::resolver::train::{self, LABEL_NAMES, TrainConfig, TrainReport};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Arguments of `dyad train`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// What to train.
    #[command(subcommand)]
    pub command: TrainCommand,
}

/// The learners `dyad train` can train.
#[derive(clap::Subcommand, Debug)]
pub enum TrainCommand {
    /// S3's random-forest interaction classifier (WH / CD / CP) for `conflict-resolver`.
    ConflictClassifier(ClassifierArgs),
    /// S2's task-parameterised GMM of the attractor path, from demonstrations, for
    /// `tp-gmm-attractor`.
    TpGmm(super::train_tpgmm::TpGmmArgs),
    /// S4's ProMPs of a teleoperation scene (one per object and per tray), from the
    /// demonstrator's runs, for `teleop.guidance.primitives`.
    Promp(super::train_promp::PrompArgs),
    /// S4's DQN intent detector of a teleoperation scene (reach and carry networks), for
    /// `teleop.guidance.intent`.
    IntentDqn(super::train_intent::IntentArgs),
}

/// Options of `dyad train conflict-classifier`.
#[derive(clap::Args, Debug)]
pub struct ClassifierArgs {
    /// Folder of training scenarios (S3 Table 1), each with a fixed-target `apf` robot.
    #[arg(long, default_value = "scenarios/conflict/training")]
    pub scenarios: PathBuf,
    /// Training seed: subjects' parameters, the train/test split, the trees.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated subjects (S3: 8).
    #[arg(long, default_value_t = 8)]
    pub subjects: usize,
    /// Runs of each scenario per subject (S3: 2).
    #[arg(long, default_value_t = 2)]
    pub repetitions: usize,
    /// Held-out trials per subject (S3: 8 of 32, i.e. 25 %).
    #[arg(long, default_value_t = 8)]
    pub test_per_subject: usize,
    /// Trees in the forest (S3: 100).
    #[arg(long, default_value_t = 100)]
    pub trees: usize,
    /// Grow the trees on every N-th training sample (all samples are scored).
    #[arg(long, default_value_t = 8)]
    pub stride: usize,
    /// The simulated subjects (docs/human-models.md).
    #[arg(long, value_enum, default_value_t = super::Partner::Person)]
    pub partner: super::Partner,
    /// Worker threads (the model does not depend on it).
    #[arg(long, default_value_t = super::cores(), value_parser = super::parse_jobs)]
    pub jobs: usize,
    /// The model file to write.
    #[arg(long, default_value = "conflict-classifier.rf")]
    pub out: PathBuf,
    /// The report to write (default: the model's name with `.report.json`).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The report as a Markdown table (the README shows this output).
pub fn table(r: &TrainReport) -> String {
    let mut s = String::new();
    let t = &r.test;
    s.push_str(&format!(
        "trials {} ({} held out), samples: {} training ({} grown on), {} held out; nodes {}\n",
        r.trials, r.test_trials, r.train_samples, r.fit_samples, r.test_samples, r.nodes
    ));
    s.push_str(&format!(
        "held-out accuracy {:.2} %, balanced error rate {:.3} (S3: 88.82 %, 0.11)\n\n",
        100.0 * t.accuracy,
        t.balanced_error_rate
    ));
    s.push_str("| true \\ predicted | WH | CD | CP | recall |\n|---|---:|---:|---:|---:|\n");
    for (i, row) in t.confusion.iter().enumerate() {
        let n: u64 = row.iter().sum();
        let recall = if n > 0 { row[i] as f64 / n as f64 } else { 0.0 };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {:.1} % |\n",
            LABEL_NAMES[i],
            row[0],
            row[1],
            row[2],
            100.0 * recall
        ));
    }
    s
}

/// Runs `dyad train`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let a = match args.command {
        TrainCommand::ConflictClassifier(a) => a,
        TrainCommand::TpGmm(a) => return super::train_tpgmm::run(a),
        TrainCommand::Promp(a) => return super::train_promp::run(a),
        TrainCommand::IntentDqn(a) => return super::train_intent::run(a),
    };
    let files = dyad_dsl::load::scenario_files(&a.scenarios);
    if files.is_empty() {
        errln!(
            "error: no training scenarios in {} (expected S3's TS1–TS16 as YAML files, e.g. scenarios/conflict/training)",
            a.scenarios.display()
        );
        return Ok(Outcome::Invalid);
    }
    let mut scenarios = Vec::new();
    for f in &files {
        match dyad_dsl::load_file(f) {
            Ok(l) => scenarios.push(l.scenario),
            Err(e) => {
                super::report_load_error(&e);
                return Ok(Outcome::Invalid);
            }
        }
    }
    if a.subjects == 0 || a.repetitions == 0 || a.trees == 0 || a.stride == 0 {
        errln!("error: --subjects, --repetitions, --trees and --stride must be at least 1");
        return Ok(Outcome::Invalid);
    }
    if a.test_per_subject >= scenarios.len() * a.repetitions {
        errln!(
            "error: --test-per-subject {} leaves no training trial ({} per subject)",
            a.test_per_subject,
            scenarios.len() * a.repetitions
        );
        return Ok(Outcome::Invalid);
    }
    // Both files are checked before the minute of training, not after.
    let report_file = a.report.clone().unwrap_or_else(|| super::report_path(&a.out));
    for (path, what) in [(&a.out, "a classifier model"), (&report_file, "a training report")] {
        if let Err(e) = dyad_dsl::files::writable(path, what) {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    }
    let cfg = TrainConfig {
        seed: a.seed,
        subjects: a.subjects,
        repetitions: a.repetitions,
        test_per_subject: a.test_per_subject,
        trees: a.trees,
        stride: a.stride,
        partner: a.partner.model(),
        threads: a.jobs.max(1),
    };
    let tty = std::io::stderr().is_terminal();
    let progress = move |done: usize, total: usize| {
        if tty || done == total || done.is_multiple_of((total / 8).max(1)) {
            err!(
                "{}simulating trials: {done}/{total}{}",
                if tty { "\r" } else { "" },
                if tty { "" } else { "\n" }
            );
        }
    };
    let trials = match train::dataset(&scenarios, &cfg, &super::context().resources, &progress) {
        Ok(t) => t,
        Err(e) => {
            errln!("\nerror: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    if tty {
        errln!();
    }
    errln!("growing {} trees…", cfg.trees);
    let ids = scenarios.iter().map(|s| s.id.clone()).collect();
    let (forest, report) = match train::fit(&trials, &cfg, ids) {
        Ok(x) => x,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    dyad_dsl::files::write_atomic(&a.out, &forest.to_bytes(), "a classifier model")?;
    dyad_dsl::files::write_atomic(
        &report_file,
        serde_json::to_string_pretty(&report)?.as_bytes(),
        "a training report",
    )?;
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        out!("{}", table(&report));
        outln!("\nmodel  {}\nreport {}", a.out.display(), report_file.display());
    }
    Ok(Outcome::Holds)
}
