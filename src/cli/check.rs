//! `dyad check [FILE…]`: explore each scenario family for counterexamples, shrink them, and
//! save each as a concrete scenario and an MCAP trace.

use super::{Outcome, exec, load, report_load_error};
use dyad_engine::controllers::resolver::roles::RoleParams;
use dyad_properties::explore::report::{CheckResult, ScenarioResult, worse};
use dyad_properties::explore::{self, Config, Method, Progress, Shard, family, files};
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
    /// `sweep`, `random` (proptest) or `search` (robustness-guided falsification).
    #[arg(long, default_value = "auto", value_parser = parse_method)]
    pub method: Method,
    /// Seed of the explorer's random choices (instances always run with the file's seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Folder for counterexamples: DIR/<scenario>/<property>/{instance.yaml,trace.mcap,summary.json}.
    #[arg(long, value_name = "DIR", default_value = "counterexamples")]
    pub out: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also write the result as JUnit XML.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Run only slice K of N (1-based) of each exploration; `dyad merge` joins the results.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Worker threads (default: every core). Results do not depend on it.
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Simulations each counterexample's shrinking may spend.
    #[arg(long, default_value_t = 64)]
    pub shrink_budget: usize,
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
        _ => Err(format!("`{s}` is not a method: use auto, sweep, random or search")),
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

/// The exit code of an outcome word.
pub(crate) fn outcome_of(word: &str) -> Outcome {
    match word {
        "invalid" => Outcome::Invalid,
        "fault" => Outcome::SimFault,
        "violated" => Outcome::Violated,
        _ => Outcome::Ok,
    }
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
                eprintln!(
                    "check {}: {}/{} runs, best normalised robustness {best}, {} properties violated",
                    self.label, p.runs, p.budget, p.violated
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

/// Checks one loaded family and writes its counterexamples.
pub(crate) fn check_one(
    loaded: &dyad_dsl::Loaded,
    file: &str,
    cfg: &Config,
    out: &Path,
    quiet: bool,
) -> Result<ScenarioResult, String> {
    let scenario = &loaded.scenario;
    let mut reporter = Reporter::new(&scenario.id, cfg.budget, quiet);
    let checked = family::check(scenario, file, &explore::simulate, cfg, &mut |p| reporter.update(p));
    reporter.done();
    let mut checked = checked.map_err(|e| e.to_string())?;
    let record = |inst: &dyad_dsl::Instance, path: &Path| -> Result<(), String> {
        if inst.trials.is_multi() {
            // The first assisted trial that breaks a property is the counterexample's trace.
            let mut session = dyad_engine::session::Session::new(inst);
            let mut k = 1;
            while let Some(next) = session.run_next(&mut |_, _| {}) {
                let run = next.map_err(|e| e.message)?;
                let bad = run.trial.assisted
                    && (!run.result.end.is_completed()
                        || dyad_properties::check(inst, &run.result.trace)
                            .map(|r| r.outcome() == dyad_properties::Outcome::Violated)
                            .unwrap_or(true));
                if bad {
                    k = run.trial.index;
                    break;
                }
            }
            let mut session = dyad_engine::session::Session::new(inst);
            session.skip_to(k)?;
            return exec::record_file(inst, exec::next_trial(&mut session), path, k).map(|_| ());
        }
        let sim = dyad_engine::Sim::new(inst).map_err(|e| e.message)?;
        exec::record_file(inst, exec::single(sim), path, 1).map(|_| ())
    };
    if !checked.result.counterexamples.is_empty() {
        files::write(out, &mut checked.result, &checked.instances, &record)?;
    }
    Ok(checked.result)
}

/// The role machine's timers for a scenario: its resolver's fade at its sensor rate.
fn role_params(s: Option<&dyad_dsl::Scenario>) -> RoleParams {
    match s.map(|s| (&s.robot.controller, s.robot.sensor_rate.value())) {
        Some((dyad_dsl::controllers::Controller::ConflictResolver(c), hz)) => RoleParams::at_rate(c.fade.value(), hz),
        _ => RoleParams::at_rate(0.5, 125.0),
    }
}

fn model_check(args: &Args, targets: &[Option<PathBuf>], jobs: usize) -> anyhow::Result<Outcome> {
    let mut reports = Vec::new();
    let mut outcome = Outcome::Ok;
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
        let params = role_params(loaded.as_ref().map(|l| &l.scenario));
        let r = dyad_properties::model::check_roles(params, args.model_depth, jobs);
        if !r.passed() {
            outcome = Outcome::Violated;
        }
        if !args.json {
            let from = loaded
                .as_ref()
                .map_or("S3 defaults".to_string(), |l| l.scenario.id.clone());
            println!("model     {} ({from})", r.machine);
            println!(
                "timers    fade {} ticks, re-arm {} ticks (sensor ticks); latency bound {} ticks",
                r.fade_ticks, r.rearm_ticks, r.latency_ticks
            );
            println!(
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
                println!("  {:<9} {:<50} {word}{path}", p.kind, p.name);
                if !p.holds && p.kind == "always" {
                    for (k, a) in p.path.iter().flatten().enumerate() {
                        println!("    tick {k}: {a}");
                    }
                }
            }
            println!();
        }
        reports.push(r);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&reports)?);
    }
    Ok(outcome)
}

/// Runs `dyad check`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let cfg = Config {
        budget: args.budget,
        method: args.method,
        seed: args.seed,
        shard: args.shard.unwrap_or(Shard::ALL),
        jobs,
        shrink_budget: args.shrink_budget,
    };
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
    let mut outcome = "holds".to_string();
    let mut results = Vec::new();
    for target in &targets {
        let label = target
            .as_ref()
            .map_or("<embedded default>".to_string(), |p| p.display().to_string());
        let loaded = match load(target.as_deref()) {
            Ok(l) => l,
            Err(e) => {
                report_load_error(&e);
                outcome = worse(&outcome, "invalid").to_string();
                continue;
            }
        };
        if let Some((_, span, message)) = dyad_properties::verdict::horizon_problem(&loaded.scenario.nominal()) {
            let d = dyad_dsl::Diagnostic::new(dyad_dsl::ErrorKind::OutOfRange, span, message)
                .help("lengthen `duration` or shorten the formula's time bounds");
            report_load_error(&dyad_dsl::Error::single(loaded.sources.clone(), d));
            outcome = worse(&outcome, "invalid").to_string();
            continue;
        }
        match check_one(&loaded, &label, &cfg, &args.out, args.json) {
            Ok(r) => {
                if !args.json {
                    print_table(&r);
                }
                outcome = worse(&outcome, &r.outcome).to_string();
                results.push(r);
            }
            Err(e) => {
                eprintln!("error: {label}: {e}");
                outcome = worse(&outcome, "invalid").to_string();
            }
        }
    }
    let result = CheckResult {
        dyad_version: env!("CARGO_PKG_VERSION").to_string(),
        outcome: outcome.clone(),
        scenarios: results,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&result)?);
    }
    if let Some(path) = &args.junit {
        std::fs::write(path, junit(&result)).map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
    }
    Ok(outcome_of(&outcome))
}

fn rob(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.4}"))
}

/// Prints one family's result as a table.
pub(crate) fn print_table(r: &ScenarioResult) {
    println!("scenario  {} ({})", r.scenario, r.file);
    println!(
        "method    {}, seed {}, budget {}, shard {}, {} job(s)",
        r.method,
        r.seed,
        r.budget,
        r.shards.join("+"),
        r.jobs
    );
    println!("nominal   {}", r.nominal);
    println!(
        "explored  {} runs in {:.2} s ({:.1} runs/s, harness overhead {:.1} %): {} discarded by assumptions, {} invalid, {} simulation faults",
        r.runs,
        r.wall_s,
        r.runs_per_s,
        100.0 * r.harness_overhead,
        r.discarded,
        r.invalid,
        r.faults
    );
    println!(
        "  {:<24} {:>6} {:>10} {:>14} {:>8} {:>6}  first violation",
        "property", "runs", "violated", "min robustness", "at (s)", "run"
    );
    for p in &r.properties {
        println!(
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
    for c in &r.coverage {
        let vals: Vec<String> = c.values.iter().map(|(v, n)| format!("{v}: {n}")).collect();
        println!("  coverage {}: {}", c.parameter, vals.join(", "));
    }
    for c in &r.counterexamples {
        let what = match (&c.detail, c.robustness) {
            (Some(d), _) => d.clone(),
            (None, Some(x)) => format!("robustness {x:.4} at {:.3} s", c.at_s),
            (None, None) => "violated".into(),
        };
        let changed: Vec<String> = c.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        println!(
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
            println!("  values   {}", changed.join(", "));
        }
        if let Some(i) = &c.instance {
            println!("  instance {i}");
        }
        if let Some(t) = &c.trace {
            println!("  trace    {t}");
        }
    }
    println!("outcome   {}", r.outcome);
    println!();
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// The result as JUnit XML: a test suite per family, a test case per property (plus one
/// per simulation fault or invalid instance).
pub(crate) fn junit(r: &CheckResult) -> String {
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"dyad check\">\n");
    for sc in &r.scenarios {
        let extra: Vec<_> = sc.counterexamples.iter().filter(|c| c.kind != "violation").collect();
        let failures = sc.counterexamples.len();
        s.push_str(&format!(
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" time=\"{:.3}\">\n",
            xml(&sc.scenario),
            sc.properties.len() + extra.len(),
            sc.wall_s
        ));
        for p in &sc.properties {
            s.push_str(&format!(
                "    <testcase classname=\"{}\" name=\"{}\">\n",
                xml(&sc.scenario),
                xml(&p.name)
            ));
            if let Some(c) = sc.counterexamples.iter().find(|c| c.property == p.name) {
                let msg = format!(
                    "violated (robustness {}) in {} of {} runs; counterexample {}",
                    rob(c.robustness),
                    p.violations,
                    p.runs,
                    c.instance.as_deref().unwrap_or("(not written)")
                );
                s.push_str(&format!("      <failure message=\"{}\"/>\n", xml(&msg)));
            }
            s.push_str("    </testcase>\n");
        }
        for c in extra {
            s.push_str(&format!(
                "    <testcase classname=\"{}\" name=\"{}\">\n      <failure message=\"{}\"/>\n    </testcase>\n",
                xml(&sc.scenario),
                xml(&c.property),
                xml(c.detail.as_deref().unwrap_or(&c.kind))
            ));
        }
        s.push_str("  </testsuite>\n");
    }
    s.push_str("</testsuites>\n");
    s
}
