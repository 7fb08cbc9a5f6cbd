//! `dyad check [FILE…]`: explore each scenario family for counterexamples, shrink them, and
//! save each as a concrete scenario and an MCAP trace.

use super::{Outcome, load, report_load_error};
use crate::cli::out::{errln, outln};
use dyad_explore::pipeline::Context;
use dyad_explore::report::{CheckResult, ScenarioResult};
use dyad_explore::{Config, Method, Progress, Sampler, Shard};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Arguments of `dyad check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario files or folders (default: the embedded default family).
    pub files: Vec<PathBuf>,
    /// Simulations to spend exploring each family (the nominal run and shrinking are extra).
    #[arg(long, default_value_t = 100)]
    pub budget: usize,
    /// How to choose instances: `auto` (sweep a small discrete family, else search),
    /// `sweep`, `random` (proptest), `search` (robustness-guided falsification, cross-entropy),
    /// `cma` (a Latin-hypercube start, then CMA-ES with full covariance) or
    /// `estimate` (every run of the budget drawn from the family's distributions: each
    /// property's violation probability with a Clopper–Pearson interval).
    #[arg(long, default_value = "auto", value_parser = parse_method)]
    pub method: Method,
    /// Seed of the explorer's random choices (instances always run with the file's seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Folder for counterexamples, DIR/<scenario>/<property>/{instance.yaml,trace.mcap,summary.json,plot.svg}
    /// (and found.{yaml,mcap}, the instance before shrinking), and the report page DIR/index.html.
    #[arg(long, value_name = "DIR", default_value = "counterexamples")]
    pub out: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Serving the first counterexample live once it is written (Foxglove WebSocket).
    #[command(flatten)]
    pub live: super::live::Args,
    /// Also write the result as JUnit XML.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Run only slice K of N (1-based) of each exploration; `dyad merge` joins the results.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Worker threads (default: every core). Results do not depend on it.
    #[arg(long, value_name = "J", value_parser = super::parse_jobs)]
    pub jobs: Option<usize>,
    /// Simulations each counterexample's shrinking may spend.
    #[arg(long, default_value_t = 64)]
    pub shrink_budget: usize,
    /// How `--method estimate` draws its runs: `monte-carlo` (from the family's
    /// distributions; Clopper–Pearson intervals) or `importance` (cross-entropy importance
    /// sampling per property, for rare failures; normal intervals).
    #[arg(long, default_value = "monte-carlo", value_parser = parse_sampler)]
    pub sampler: Sampler,
    /// The two-sided confidence of `--method estimate`'s intervals, in (0, 1).
    #[arg(long, default_value_t = dyad_explore::estimate::CONFIDENCE, value_parser = parse_confidence)]
    pub confidence: f64,
    /// Instead of exploring, model-check the conflict resolver's role machine exhaustively
    /// (with the file's fade and sensor rate when its controller is `conflict-resolver`,
    /// else S3's 0.5 s at 125 Hz).
    #[arg(long)]
    pub model: bool,
    /// Stop the model check at this many ticks (default: explore every reachable state).
    #[arg(long, value_name = "TICKS", requires = "model")]
    pub model_depth: Option<usize>,
}

fn parse_method(s: &str) -> Result<Method, String> {
    match s {
        "auto" => Ok(Method::Auto),
        "sweep" => Ok(Method::Sweep),
        "random" => Ok(Method::Random),
        "search" => Ok(Method::Search),
        "cma" => Ok(Method::Cma),
        "estimate" => Ok(Method::Estimate),
        _ => Err(format!(
            "`{s}` is not a method: use auto, sweep, random, search, cma or estimate"
        )),
    }
}

fn parse_sampler(s: &str) -> Result<Sampler, String> {
    match s {
        "monte-carlo" => Ok(Sampler::MonteCarlo),
        "importance" => Ok(Sampler::Importance),
        _ => Err(format!("`{s}` is not a sampler: use monte-carlo or importance")),
    }
}

/// Parses a confidence: a number strictly between 0 and 1 (0.95, 0.99).
fn parse_confidence(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(c) if c > 0.0 && c < 1.0 => Ok(c),
        _ => Err(format!(
            "`{s}` is not a confidence: give a number between 0 and 1, e.g. 0.95"
        )),
    }
}

/// Parses `K/N` with 1 ≤ K ≤ N.
pub(crate) fn parse_shard(s: &str) -> Result<Shard, String> {
    let bad = || format!("`{s}` is not a shard: write K/N with 1 <= K <= N, e.g. 2/4");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (u32, u32) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok(Shard { index: k, count: n })
}

/// Progress on stderr: a bar on a terminal, a line per tenth of the budget otherwise.
struct Reporter {
    bar: Option<indicatif::ProgressBar>,
    label: String,
    next_line: usize,
}

impl Reporter {
    fn new(label: &str, budget: usize, quiet: bool) -> Reporter {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(budget as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} runs, {per_sec}, {msg}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b.set_prefix(label.to_string());
            b
        });
        Reporter {
            bar,
            label: label.to_string(),
            next_line: if quiet { usize::MAX } else { (budget / 10).max(1) },
        }
    }

    fn update(&mut self, p: &Progress) {
        let best = if p.best.is_finite() {
            format!("{:.3}", p.best)
        } else {
            "-".into()
        };
        match &self.bar {
            Some(b) => {
                b.set_position(p.runs as u64);
                b.set_message(format!("best normalised robustness {best}, {} violated", p.violated));
            }
            None if p.runs >= self.next_line => {
                errln!(
                    "check {}: {}/{} runs, best normalised robustness {best}, {} properties violated",
                    self.label,
                    p.runs,
                    p.budget,
                    p.violated
                );
                self.next_line = p.runs + (p.budget / 10).max(1);
            }
            None => {}
        }
    }

    fn done(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }
}

/// Checks one loaded family and writes its counterexamples, with progress on stderr
/// unless `quiet`.
pub(crate) fn check_one(
    loaded: &dyad_dsl::Loaded,
    file: &str,
    cfg: &Config,
    out: &Path,
    quiet: bool,
    cx: &Context,
) -> Result<ScenarioResult, String> {
    let scenario = &loaded.scenario;
    let mut reporter = Reporter::new(&scenario.id, cfg.budget, quiet);
    let checked = dyad_explore::check::check_family(scenario, file, cfg, out, cx, &mut |p| reporter.update(p));
    reporter.done();
    if let Ok(r) = &checked {
        // A picture beside each counterexample's trace: the property it breaks (a fault's:
        // whatever the run violated), its bound and its robustness (`dyad plot`), the run
        // that first found it dashed beside the shrunk one.
        for c in &r.counterexamples {
            let Some(trace) = c.trace.as_deref().map(Path::new) else {
                continue;
            };
            let props = match c.kind {
                dyad_explore::report::CounterexampleKind::Violation => vec![c.property.clone()],
                _ => Vec::new(),
            };
            let figure = trace.with_file_name("plot.svg");
            let found = c.found_trace.as_deref().map(|f| (Path::new(f), ["shrunk", "found"]));
            if let Err(e) = super::plot::draw(trace, found, &props, &[], &figure)
                && !quiet
            {
                errln!("warning: no plot for {}: {e}", trace.display());
            }
        }
    }
    checked
}

fn model_check(args: &Args, targets: &[Option<PathBuf>], jobs: usize) -> anyhow::Result<Outcome> {
    let mut reports = Vec::new();
    let mut outcome = Outcome::Holds;
    for target in targets {
        let loaded = match target {
            None => None,
            Some(_) => match load(target.as_deref()) {
                Ok(l) => Some(l),
                Err(e) => {
                    report_load_error(&e);
                    return Ok(Outcome::Invalid);
                }
            },
        };
        let params = dyad_explore::check::role_params(loaded.as_ref().map(|l| &l.scenario));
        let r = dyad_explore::model::check_roles(params, args.model_depth, jobs);
        if !r.passed() {
            outcome = Outcome::Violated;
        }
        if !args.json {
            let from = loaded
                .as_ref()
                .map_or("S3 defaults".to_string(), |l| l.scenario.id.clone());
            outln!("model     {} ({from})", r.machine);
            outln!(
                "timers    fade {} ticks, re-arm {} ticks (sensor ticks); latency bound {} ticks",
                r.fade_ticks,
                r.rearm_ticks,
                r.latency_ticks
            );
            outln!(
                "explored  {} states to depth {}{}: {}",
                r.states,
                r.depth,
                r.depth_limit.map_or(String::new(), |d| format!(" (limit {d})")),
                if r.complete { "complete" } else { "NOT complete" }
            );
            for p in &r.properties {
                let word = match (p.kind.as_str(), p.holds) {
                    ("always", true) => "holds",
                    ("always", false) => "VIOLATED",
                    (_, true) => "reachable",
                    (_, false) => "NOT REACHABLE",
                };
                let path = p
                    .path
                    .as_ref()
                    .map_or(String::new(), |v| format!(" (path of {} ticks)", v.len()));
                outln!("  {:<9} {:<50} {word}{path}", p.kind, p.name);
                if !p.holds && p.kind == "always" {
                    for (k, a) in p.path.iter().flatten().enumerate() {
                        outln!("    tick {k}: {a}");
                    }
                }
            }
            outln!();
        }
        reports.push(r);
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&reports)?);
    }
    Ok(outcome)
}

/// Runs `dyad check`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let jobs = args.jobs.unwrap_or_else(super::cores).max(1);
    let cfg = Config {
        budget: args.budget,
        method: args.method,
        seed: args.seed,
        shard: args.shard.unwrap_or(Shard::ALL),
        jobs,
        shrink_budget: args.shrink_budget,
        confidence: args.confidence,
        sampler: args.sampler,
    };
    if args.sampler != Sampler::MonteCarlo && args.method != Method::Estimate {
        errln!(
            "error: --sampler {} is how `--method estimate` draws its runs: add --method estimate",
            args.sampler.name()
        );
        return Ok(Outcome::Invalid);
    }
    let targets: Vec<Option<PathBuf>> = if args.files.is_empty() {
        vec![None]
    } else {
        super::validate::expand(&args.files)
            .into_iter()
            .filter(|f| !dyad_dsl::load::is_fragment(f))
            .map(Some)
            .collect()
    };
    if args.model {
        return model_check(&args, &targets, jobs);
    }
    if let Some(path) = &args.junit
        && let Err(e) = dyad_dsl::files::writable(path, "a JUnit report")
    {
        errln!("error: {e}");
        return Ok(Outcome::Invalid);
    }
    let cx = super::context();
    let mut outcome = Outcome::Holds;
    let mut results = Vec::new();
    // Files that could not be checked at all: JUnit shows each as an errored case.
    let mut unchecked = Vec::new();
    let first_problem = |e: &dyad_dsl::Error, label: &str| dyad_explore::report::Unchecked {
        at: e.locations().first().cloned().unwrap_or_else(|| label.to_string()),
        file: label.to_string(),
        message: e.diagnostics.first().map_or_else(String::new, |d| d.message.clone()),
    };
    for target in &targets {
        let label = target
            .as_ref()
            .map_or("<embedded default>".to_string(), |p| p.display().to_string());
        let loaded = match load(target.as_deref()) {
            Ok(l) => l,
            Err(e) => {
                report_load_error(&e);
                unchecked.push(first_problem(&e, &label));
                outcome = outcome.max(Outcome::Invalid);
                continue;
            }
        };
        if let Some((_, span, message)) = dyad_properties::verdict::horizon_problem(&loaded.scenario.nominal()) {
            let d = dyad_dsl::Diagnostic::new(dyad_dsl::ErrorKind::OutOfRange, span, message)
                .help("lengthen `duration` or shorten the formula's time bounds");
            let e = dyad_dsl::Error::single(loaded.sources.clone(), d);
            report_load_error(&e);
            unchecked.push(first_problem(&e, &label));
            outcome = outcome.max(Outcome::Invalid);
            continue;
        }
        // What no instance of the family can be simulated with (the robot's description,
        // the longest run's memory), before exploring it.
        if let Err(e) = dyad_engine::preflight(&loaded.scenario) {
            let e = super::setup_error(&loaded, &e);
            report_load_error(&e);
            unchecked.push(first_problem(&e, &label));
            outcome = outcome.max(Outcome::Invalid);
            continue;
        }
        match check_one(&loaded, &label, &cfg, &args.out, args.json, &cx) {
            Ok(r) => {
                if !args.json {
                    print_table(&r);
                }
                outcome = outcome.max(r.outcome);
                results.push(r);
            }
            Err(e) => {
                errln!("error: {label}: {e}");
                unchecked.push(dyad_explore::report::Unchecked {
                    at: label.clone(),
                    file: label.clone(),
                    message: e.to_string(),
                });
                outcome = outcome.max(Outcome::Invalid);
            }
        }
    }
    let result = CheckResult {
        dyad_version: env!("CARGO_PKG_VERSION").to_string(),
        outcome,
        scenarios: results,
    };
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&result)?);
    }
    if let Some(path) = &args.junit {
        let xml = dyad_explore::report::junit(&result, &unchecked);
        dyad_dsl::files::write_atomic(path, xml.as_bytes(), "a JUnit report")?;
    }
    write_html(&args.out, &result, &unchecked)?;
    if args.live.live {
        let first = result
            .scenarios
            .iter()
            .flat_map(|s| &s.counterexamples)
            .find_map(|c| c.trace.as_deref());
        match first {
            None => errln!("live: no counterexample to serve"),
            Some(t) => {
                errln!("live: serving the counterexample {t}");
                let served =
                    super::inspect::read(Path::new(t)).and_then(|b| super::live::serve(&b, "dyad check", &args.live));
                if let Err(e) = served {
                    errln!("error: {e}");
                    return Ok(Outcome::Invalid);
                }
            }
        }
    }
    Ok(outcome)
}

/// Most bytes of a counterexample's figure the HTML report embeds.
const MAX_FIGURE_BYTES: u64 = 16 << 20;

/// Writes `DIR/index.html`, the check's report page (`dyad_explore::html`), embedding each
/// counterexample's `plot.svg`.
pub(crate) fn write_html(
    dir: &Path,
    result: &CheckResult,
    unchecked: &[dyad_explore::report::Unchecked],
) -> anyhow::Result<()> {
    let command: Vec<String> = std::env::args().collect();
    let figure = |c: &dyad_explore::report::Counterexample| {
        let plot = Path::new(c.trace.as_deref()?).with_file_name("plot.svg");
        dyad_dsl::files::read_bounded(&plot, MAX_FIGURE_BYTES, "a figure").ok()
    };
    let page = dyad_explore::html::page(result, unchecked, &command.join(" "), &figure);
    std::fs::create_dir_all(dir)?;
    dyad_dsl::files::write_atomic(&dir.join("index.html"), page.as_bytes(), "the HTML report")?;
    Ok(())
}

fn rob(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.4}"))
}

/// Prints one family's result as a table.
pub(crate) fn print_table(r: &ScenarioResult) {
    outln!("scenario  {} ({})", r.scenario, r.file);
    outln!(
        "method    {}, seed {}, budget {}, shard {}, {} job(s)",
        r.method,
        r.seed,
        r.budget,
        r.shards.join("+"),
        r.jobs
    );
    outln!("nominal   {}", r.nominal);
    outln!(
        "explored  {} runs in {:.2} s ({:.1} runs/s, harness overhead {:.1} %): {} discarded by assumptions, {} invalid, {} simulation faults",
        r.runs,
        r.wall_s,
        r.runs_per_s,
        100.0 * r.harness_overhead,
        r.discarded,
        r.invalid,
        r.faults
    );
    outln!(
        "  {:<24} {:>6} {:>10} {:>14} {:>8} {:>6}  first violation",
        "property",
        "runs",
        "violated",
        "min robustness",
        "at (s)",
        "run"
    );
    for p in &r.properties {
        outln!(
            "  {:<24} {:>6} {:>10} {:>14} {:>8.3} {:>6}  {}",
            p.name,
            p.runs,
            p.violations,
            rob(p.min_robustness),
            p.min_at_s,
            p.min_run,
            p.first_violation_run.map_or("-".into(), |r| format!("run {r}"))
        );
    }
    for p in &r.properties {
        if let Some(e) = &p.estimate {
            outln!("  P({} violated) = {e}", p.name);
        }
    }
    for c in &r.coverage {
        let vals: Vec<String> = c.values.iter().map(|(v, n)| format!("{v}: {n}")).collect();
        outln!("  coverage {}: {}", c.parameter, vals.join(", "));
    }
    for c in &r.spread {
        let runs: Vec<String> = c.bins.iter().map(|b| b.runs.to_string()).collect();
        let (lo, hi) = (
            c.bins.first().map_or(0.0, |b| b.from),
            c.bins.last().map_or(0.0, |b| b.to),
        );
        outln!(
            "  coverage {} ({} … {}, runs per tenth): {}",
            c.parameter,
            dyad_explore::report::short(lo),
            dyad_explore::report::short(hi),
            runs.join(" ")
        );
    }
    for c in &r.counterexamples {
        let what = match (&c.detail, c.robustness) {
            (Some(d), _) => d.clone(),
            (None, Some(x)) => format!("robustness {x:.4} at {:.3} s", c.at_s),
            (None, None) => "violated".into(),
        };
        let changed: Vec<String> = c.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        outln!(
            "counterexample {}: {what}; found at run {}, shrunk in {} simulations{}",
            c.property,
            c.found_at_run,
            c.shrink_runs,
            if c.dropped_switches.is_empty() {
                String::new()
            } else {
                format!(", intent switches {:?} dropped", c.dropped_switches)
            }
        );
        if !changed.is_empty() {
            outln!("  values   {}", changed.join(", "));
        }
        if let Some(i) = &c.instance {
            outln!("  instance {i}");
        }
        if let Some(t) = &c.trace {
            outln!("  trace    {t}");
        }
        if let Some(t) = &c.found_trace {
            outln!("  found    {t} (before shrinking)");
        }
    }
    outln!("outcome   {}", r.outcome);
    outln!();
}
