//! Subcommands. Raw clap arguments become checked options, then each subcommand's `run`
//! calls the crates and returns an [`Outcome`]; `main` turns it into the exit code.

use crate::cli::out::err;
use clap::{Parser, Subcommand};

mod check;
mod explain;
mod figure;
mod inspect;
mod layout;
mod live;
mod merge;
mod monitor;
pub mod out;
mod plot;
mod print;
mod replay;
mod report;
mod report_teleop;
mod report_transport;
mod robot;
mod run;
mod schema;
mod train;
mod train_intent;
mod train_promp;
mod train_tpgmm;
mod trials;
mod validate;

pub use dyad_properties::Outcome;

/// This build, as recordings name it (and replay compares).
pub fn build() -> dyad_engine::record::Build {
    dyad_engine::record::Build {
        version: env!("CARGO_PKG_VERSION").to_string(),
        commit: env!("DYAD_GIT_COMMIT").to_string(),
    }
}

/// Dyad: describe a pHRI scenario in YAML, simulate it, check its safety properties.
#[derive(Parser, Debug)]
#[command(name = "dyad", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check scenario files and report every problem with file:line:column.
    Validate(validate::Args),
    /// Print the resolved nominal instance of a scenario, with every default that applied.
    Explain(explain::Args),
    /// Print the JSON Schema of the scenario format (for editors).
    Schema(schema::Args),
    /// Simulate one instance of a scenario, check its properties, print its metrics.
    Run(run::Args),
    /// Evaluate a formula on recorded data (a CSV file or an MCAP trace) and print its robustness.
    Monitor(monitor::Args),
    /// Show what an MCAP trace holds, and where a damaged one breaks.
    Inspect(inspect::Args),
    /// Re-simulate a recorded run and compare it message by message.
    Replay(replay::Args),
    /// Draw a recorded run's properties (what they compare, their bound, their robustness)
    /// and chosen signals as an SVG figure.
    Plot(plot::Args),
    /// Print the Foxglove layout for a scenario's traces (scene, forces, robustness, role, log).
    Layout(layout::Args),
    /// Explore scenario families for counterexamples, shrink them, save them as files.
    Check(check::Args),
    /// Join the `--json` results of sharded `dyad check` runs.
    Merge(merge::Args),
    /// Inspect a robot model: `show` its joints and masses, `fk` its end-effector pose.
    Robot(robot::Args),
    /// Run a seed paper's evaluation experiment over simulated subjects and print its table.
    Report(report::Args),
    /// Train a learner from simulated training experiments (S3's interaction classifier).
    Train(train::Args),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<Outcome> {
    match cli.command {
        Command::Validate(a) => validate::run(a),
        Command::Explain(a) => explain::run(a),
        Command::Schema(a) => schema::run(a),
        Command::Run(a) => run::run(a),
        Command::Monitor(a) => monitor::run(a),
        Command::Inspect(a) => inspect::run(a),
        Command::Replay(a) => replay::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Layout(a) => layout::run(a),
        Command::Check(a) => check::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Robot(a) => robot::run(a),
        Command::Train(a) => train::run(a),
        Command::Report(a) => report::run(a),
    }
}

/// The simulated subjects of a study or a training run (`--partner`), docs/human-models.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Partner {
    /// Variable, insisting, adapting people (the default).
    Person,
    /// v1's spring-like partner, whose tables the README keeps.
    IntentDriven,
}

impl Partner {
    /// The scenario language's model.
    pub(crate) fn model(self) -> dyad_dsl::model::HumanModel {
        match self {
            Partner::Person => dyad_dsl::model::HumanModel::Person,
            Partner::IntentDriven => dyad_dsl::model::HumanModel::IntentDriven,
        }
    }
}

/// Cores this machine has (1 when it cannot tell).
pub(crate) fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Most worker threads `--jobs` may ask for, as a multiple of the cores: more threads than
/// that only cost memory (each holds a simulation), and `--jobs 1000000` would spawn a
/// million of them.
pub(crate) const JOBS_PER_CORE: usize = 8;

/// Parses `--jobs J`: 1 ≤ J ≤ [`JOBS_PER_CORE`] × the cores.
pub(crate) fn parse_jobs(s: &str) -> Result<usize, String> {
    let most = JOBS_PER_CORE * cores();
    match s.parse::<usize>() {
        Ok(j) if (1..=most).contains(&j) => Ok(j),
        _ => Err(format!(
            "`{s}` is not a number of worker threads: give 1 to {most} ({JOBS_PER_CORE} per core on this machine's {})",
            cores()
        )),
    }
}

/// Loads a scenario file, or the embedded default when `file` is `None`.
pub(crate) fn load(file: Option<&std::path::Path>) -> Result<dyad_dsl::Loaded, dyad_dsl::Error> {
    match file {
        Some(f) => dyad_dsl::load_file(f),
        None => dyad_dsl::load_str("<embedded default>", dyad_dsl::DEFAULT_SCENARIO),
    }
}

/// Renders an engine setup error against the scenario's sources.
pub(crate) fn report_setup_error(loaded: &dyad_dsl::Loaded, e: &dyad_engine::SetupError) {
    report_load_error(&setup_error(loaded, e));
}

/// An engine setup error as a diagnostic of the scenario's sources.
pub(crate) fn setup_error(loaded: &dyad_dsl::Loaded, e: &dyad_engine::SetupError) -> dyad_dsl::Error {
    let d = dyad_dsl::Diagnostic::new(e.kind(), e.span, e.message()).help(e.help());
    dyad_dsl::Error::single(loaded.sources.clone(), d)
}

/// Where SNG covers are kept between runs: `DYAD_CACHE_DIR`, else `$XDG_CACHE_HOME/dyad`,
/// else `$HOME/.cache/dyad`; none when neither is set (the cover is then rebuilt per process).
pub fn cache_dir() -> Option<std::path::PathBuf> {
    let env = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(std::path::PathBuf::from)
    };
    env("DYAD_CACHE_DIR")
        .or_else(|| env("XDG_CACHE_HOME").map(|p| p.join("dyad")))
        .or_else(|| env("HOME").map(|p| p.join(".cache").join("dyad")))
}

/// What every run of this process shares: this build, and resources whose covers are kept
/// in [`cache_dir`].
pub fn context() -> dyad_explore::pipeline::Context {
    let resources = match cache_dir() {
        Some(dir) => dyad_engine::Resources::with_store(Box::new(dyad_explore::covers::DiskCovers::new(&dir))),
        None => dyad_engine::Resources::new(),
    };
    dyad_explore::pipeline::Context {
        build: build(),
        resources,
    }
}

/// Prints a load error to stderr (with colour on a terminal) or as JSON.
pub(crate) fn report_load_error(e: &dyad_dsl::Error) {
    use std::io::IsTerminal;
    err!("{}", e.render(std::io::stderr().is_terminal()));
}

/// The report beside a model: its name with `.report.json`.
pub(crate) fn report_path(out: &std::path::Path) -> std::path::PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_default();
    out.with_file_name(format!("{stem}.report.json"))
}
