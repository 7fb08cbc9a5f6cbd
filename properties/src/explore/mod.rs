//! The explorer: hunts through a scenario family for a run that breaks a property, shrinks
//! what it finds, and says how hard it looked.
//!
//! # How it works
//! The family's distributions become a [`space::Space`] (continuous coordinates in [-1, 1]
//! with 0 at nominal, discrete indices with 0 at nominal). Every explored instance runs with
//! the file's `seed`, so the only things that vary are the declared parameters, and an
//! instance is fully named by its parameter values. Three methods choose the points:
//! - [`sweep`]: the exhaustive product of the discrete dimensions (continuous ones nominal);
//! - [`random`]: proptest strategies built from the distributions, one seeded `TestRunner`
//!   per case, so a counterexample is shrunk by proptest's own value trees;
//! - [`search`]: robustness-guided falsification (cross-entropy method with restarts)
//!   minimising the smallest normalised property robustness.
//!
//! Every violated property's first counterexample is then [`shrink`]ed toward nominal and to
//! simpler schedules. Points are evaluated in fixed-size batches on a rayon pool; what is
//! evaluated and in which order never depends on the number of threads, so the same seed
//! gives the same counterexamples whatever `jobs` is.
//!
//! The explorer reaches the simulation only through a [`Runner`]: "run this instance and
//! tell me its verdicts" ([`simulate`] is the engine's).

pub mod family;
pub mod files;
pub mod random;
pub mod report;
pub mod search;
pub mod shrink;
pub mod space;
pub mod sweep;

use crate::verdict::Outcome;
use dyad_dsl::Instance;
use dyad_dsl::model::Scenario;
use space::{Point, Space};
use std::time::Instant;

/// How to choose the points to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Sweep when the family is discrete and small enough, else search.
    Auto,
    /// Every combination of the discrete parameters.
    Sweep,
    /// proptest random sampling with shrinking.
    Random,
    /// Robustness-guided falsification.
    Search,
}

impl Method {
    /// The method's name on the command line and in results.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Sweep => "sweep",
            Method::Random => "random",
            Method::Search => "search",
        }
    }
}

/// A deterministic slice of the work: shard `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1..=count.
    pub index: u32,
    /// Number of shards.
    pub count: u32,
}

impl Shard {
    /// The whole job.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether the `i`-th unit of work (0-based) belongs to this shard.
    pub fn owns(&self, i: u64) -> bool {
        i % self.count as u64 == (self.index - 1) as u64
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// What to explore and how hard.
#[derive(Clone, Debug)]
pub struct Config {
    /// Simulations to spend on exploration (the nominal run and shrinking not included).
    pub budget: usize,
    /// The method.
    pub method: Method,
    /// Seed of the explorer's own random choices.
    pub seed: u64,
    /// The slice of the work this process does.
    pub shard: Shard,
    /// Worker threads.
    pub jobs: usize,
    /// Simulations each counterexample's shrinking may spend.
    pub shrink_budget: usize,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            budget: 100,
            method: Method::Auto,
            seed: 0,
            shard: Shard::ALL,
            jobs: 1,
            shrink_budget: 64,
        }
    }
}

/// One property's margin in one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin {
    /// Whether it holds.
    pub holds: bool,
    /// Robustness (the formula's unit).
    pub robustness: f64,
    /// Time of the first violation or tightest margin (s).
    pub at_s: f64,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunKind {
    /// Simulated to the end and checked.
    Checked(Outcome),
    /// The simulation failed (divergence, NaN, solver fault).
    Fault(String),
    /// The instance could not be set up or checked (e.g. the object starts inside an
    /// obstacle for these parameter values).
    Invalid(String),
}

/// What running one instance gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// How it ended.
    pub kind: RunKind,
    /// Each property's margin, in file order (empty unless checked).
    pub margins: Vec<Margin>,
    /// Wall time of the run itself (s): simulation and monitoring.
    pub run_s: f64,
}

impl Evaluation {
    /// Whether property `p` is violated in a run that counts (assumptions held).
    pub fn violates(&self, p: usize) -> bool {
        matches!(self.kind, RunKind::Checked(Outcome::Violated)) && self.margins.get(p).is_some_and(|m| !m.holds)
    }

    /// Whether the run failed in the simulation itself.
    pub fn is_fault(&self) -> bool {
        matches!(self.kind, RunKind::Fault(_))
    }
}

/// "Run this instance and tell me its verdicts."
pub type Runner<'a> = dyn Fn(&Instance) -> Evaluation + Sync + 'a;

/// The engine's runner: simulate, then check assumptions and properties.
pub fn simulate(inst: &Instance) -> Evaluation {
    let start = Instant::now();
    // The controller is built even when the first trial is a training trial, so a scenario
    // it cannot run is refused before any trial.
    let setup = dyad_engine::Sim::trial(
        inst,
        &dyad_engine::Trial::FIRST,
        dyad_engine::controllers::Memory::default(),
    );
    let sim = match setup {
        Ok(s) => s,
        Err(e) => {
            return Evaluation {
                kind: RunKind::Invalid(e.message),
                margins: vec![],
                run_s: start.elapsed().as_secs_f64(),
            };
        }
    };
    let (end, checked) = if inst.trials.is_multi() {
        check_trials(inst)
    } else {
        let result = sim.run();
        let checked = crate::check(inst, &result.trace);
        (result.end, checked)
    };
    let (kind, margins) = match (&end, checked) {
        (dyad_engine::RunEnd::Fault { tick, t, what }, _) => {
            (RunKind::Fault(format!("at tick {tick} (t = {t:.3} s): {what}")), vec![])
        }
        (_, Err(e)) => (RunKind::Invalid(e.to_string()), vec![]),
        (_, Ok(report)) => (
            RunKind::Checked(report.outcome()),
            report
                .properties
                .iter()
                .map(|v| Margin {
                    holds: v.holds,
                    robustness: v.robustness,
                    at_s: v.at_s,
                })
                .collect(),
        ),
    };
    Evaluation {
        kind,
        margins,
        run_s: start.elapsed().as_secs_f64(),
    }
}

/// Every trial of a multi-trial instance, checked; the properties by their worst assisted
/// trial (training trials show the human alone and do not test the robot), and how the
/// session ended (a fault ends it).
pub fn check_trials(inst: &Instance) -> (dyad_engine::RunEnd, Result<crate::Report, crate::verdict::CheckError>) {
    let mut session = dyad_engine::session::Session::new(inst);
    let mut reports = Vec::new();
    while let Some(next) = session.run_next(&mut |_, _| {}) {
        let run = match next {
            Ok(r) => r,
            Err(e) => {
                return (
                    dyad_engine::RunEnd::Fault {
                        tick: 0,
                        t: 0.0,
                        what: e.message,
                    },
                    Ok(crate::Report {
                        assumptions: vec![],
                        properties: vec![],
                    }),
                );
            }
        };
        if !run.result.end.is_completed() {
            let checked = crate::check(inst, &run.result.trace);
            return (run.result.end, checked);
        }
        if run.trial.assisted {
            match crate::check(inst, &run.result.trace) {
                Ok(r) => reports.push(r),
                Err(e) => return (run.result.end, Err(e)),
            }
        }
    }
    let report = crate::Report::worst(&reports).unwrap_or(crate::Report {
        assumptions: vec![],
        properties: vec![],
    });
    (dyad_engine::RunEnd::Completed, Ok(report))
}

/// Where an exploration stands (for progress bars).
#[derive(Clone, Debug)]
pub struct Progress {
    /// Runs so far.
    pub runs: usize,
    /// Runs this exploration may spend.
    pub budget: usize,
    /// Smallest normalised robustness so far.
    pub best: f64,
    /// Properties violated so far.
    pub violated: usize,
}

/// Why an exploration could not start.
#[derive(Clone, Debug, PartialEq)]
pub enum ExploreError {
    /// The sweep has more points than the budget.
    SweepTooLarge {
        /// Points in the product.
        points: u64,
        /// The budget.
        budget: usize,
    },
    /// The method needs something the family does not have.
    Unsuitable(String),
}

impl std::fmt::Display for ExploreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExploreError::SweepTooLarge { points, budget } => write!(
                f,
                "the sweep has {points} combinations but the budget is {budget} runs: raise --budget to {points} or use --method random/search"
            ),
            ExploreError::Unsuitable(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for ExploreError {}

/// Per-property statistics over the explored runs.
#[derive(Clone, Debug, PartialEq)]
pub struct PropertyStats {
    /// The property's name.
    pub name: String,
    /// Runs that counted for it (checked, assumptions held).
    pub runs: usize,
    /// Runs that violated it.
    pub violations: usize,
    /// Smallest robustness seen.
    pub min_robustness: f64,
    /// Time of that margin (s).
    pub min_at_s: f64,
    /// The run (1-based, in exploration order; 0 = nominal) where it was seen.
    pub min_run: usize,
    /// The point where it was seen.
    pub min_point: Option<Point>,
    /// The first run (1-based) that violated it, and its point.
    pub first_violation: Option<(usize, Point)>,
    /// The scale that normalises its robustness in the search objective.
    pub scale: f64,
}

/// A run the explorer will keep: its point and how it ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// The run number (1-based).
    pub run: usize,
    /// Its point.
    pub point: Point,
    /// Why it is kept.
    pub what: String,
}

/// Everything an exploration saw.
#[derive(Clone, Debug)]
pub struct Tally {
    /// Runs evaluated.
    pub runs: usize,
    /// Runs discarded because an assumption broke.
    pub discarded: usize,
    /// Runs whose instance could not be set up or checked.
    pub invalid: usize,
    /// Runs whose simulation failed.
    pub faults: usize,
    /// The first simulation fault.
    pub first_fault: Option<Finding>,
    /// The first invalid instance.
    pub first_invalid: Option<Finding>,
    /// Per property.
    pub properties: Vec<PropertyStats>,
    /// Runs per value of each discrete dimension: `coverage[dim][index]`.
    pub coverage: Vec<Vec<usize>>,
    /// Sum of the runs' own wall times (s).
    pub run_s: f64,
}

impl Tally {
    fn new(space: &Space, scenario: &Scenario, scales: &[f64]) -> Tally {
        Tally {
            runs: 0,
            discarded: 0,
            invalid: 0,
            faults: 0,
            first_fault: None,
            first_invalid: None,
            properties: scenario
                .properties
                .iter()
                .enumerate()
                .map(|(i, p)| PropertyStats {
                    name: p.name.clone(),
                    runs: 0,
                    violations: 0,
                    min_robustness: f64::INFINITY,
                    min_at_s: 0.0,
                    min_run: 0,
                    min_point: None,
                    first_violation: None,
                    scale: scales.get(i).copied().unwrap_or(1.0),
                })
                .collect(),
            coverage: space
                .dims
                .iter()
                .map(|d| match &d.kind {
                    space::Kind::Discrete(v) => vec![0; v.len()],
                    space::Kind::Continuous(_) => vec![],
                })
                .collect(),
            run_s: 0.0,
        }
    }

    fn add(&mut self, point: &Point, e: &Evaluation) {
        self.runs += 1;
        let run = self.runs;
        self.run_s += e.run_s;
        for (d, c) in point.iter().enumerate() {
            if let space::Coord::I(i) = c
                && let Some(slot) = self.coverage.get_mut(d).and_then(|v| v.get_mut(*i))
            {
                *slot += 1;
            }
        }
        match &e.kind {
            RunKind::Fault(what) => {
                self.faults += 1;
                if self.first_fault.is_none() {
                    self.first_fault = Some(Finding {
                        run,
                        point: point.clone(),
                        what: what.clone(),
                    });
                }
            }
            RunKind::Invalid(what) => {
                self.invalid += 1;
                if self.first_invalid.is_none() {
                    self.first_invalid = Some(Finding {
                        run,
                        point: point.clone(),
                        what: what.clone(),
                    });
                }
            }
            RunKind::Checked(Outcome::Discarded) => self.discarded += 1,
            RunKind::Checked(_) => {
                for (i, s) in self.properties.iter_mut().enumerate() {
                    let Some(m) = e.margins.get(i) else { continue };
                    s.runs += 1;
                    if !m.holds {
                        s.violations += 1;
                        if s.first_violation.is_none() {
                            s.first_violation = Some((run, point.clone()));
                        }
                    }
                    if m.robustness < s.min_robustness || s.min_point.is_none() {
                        s.min_robustness = m.robustness;
                        s.min_at_s = m.at_s;
                        s.min_run = run;
                        s.min_point = Some(point.clone());
                    }
                }
            }
        }
    }

    /// Counts the nominal run as run 0: its margins start the minima, and a property it
    /// violates needs no search (the nominal instance is its counterexample). It is not
    /// counted in `runs`.
    pub fn seed_nominal(&mut self, point: &Point, e: &Evaluation) {
        if !matches!(
            e.kind,
            RunKind::Checked(Outcome::Holds) | RunKind::Checked(Outcome::Violated)
        ) {
            return;
        }
        for (s, m) in self.properties.iter_mut().zip(&e.margins) {
            s.min_robustness = m.robustness;
            s.min_at_s = m.at_s;
            s.min_run = 0;
            s.min_point = Some(point.clone());
            if !m.holds {
                s.first_violation = Some((0, point.clone()));
            }
        }
    }

    /// Whether every property has been violated (nothing left to look for).
    pub fn all_violated(&self) -> bool {
        !self.properties.is_empty() && self.properties.iter().all(|p| p.first_violation.is_some())
    }

    /// The property the search pushes on: of those not yet violated, the one with the
    /// lowest normalised robustness seen so far (file order breaks ties).
    pub fn target(&self) -> Option<usize> {
        self.properties
            .iter()
            .enumerate()
            .filter(|(_, s)| s.first_violation.is_none())
            .min_by(|(i, a), (j, b)| {
                (a.min_robustness / a.scale)
                    .total_cmp(&(b.min_robustness / b.scale))
                    .then(i.cmp(j))
            })
            .map(|(i, _)| i)
    }

    /// A run's normalised robustness of the [`Tally::target`] property (+∞ when the run
    /// says nothing about it).
    pub fn objective(&self, e: &Evaluation) -> f64 {
        let Some(t) = self.target() else {
            return f64::INFINITY;
        };
        match (&e.kind, e.margins.get(t)) {
            (RunKind::Checked(Outcome::Holds) | RunKind::Checked(Outcome::Violated), Some(m))
                if !m.robustness.is_nan() =>
            {
                m.robustness / self.properties[t].scale
            }
            // A discarded, invalid or failed run says nothing about the properties.
            _ => f64::INFINITY,
        }
    }

    /// Smallest normalised robustness seen over all properties.
    pub fn best(&self) -> f64 {
        self.properties
            .iter()
            .map(|p| p.min_robustness / p.scale)
            .fold(f64::INFINITY, f64::min)
    }
}

/// The scale of each property: its robustness at the nominal run when that is a finite,
/// non-zero number (so the search compares "fraction of the nominal margin"), else 1.
pub fn scales(nominal: &Evaluation, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| match nominal.margins.get(i) {
            Some(m) if m.robustness.is_finite() && m.robustness.abs() > 1e-12 => m.robustness.abs(),
            _ => 1.0,
        })
        .collect()
}

/// Runs that share one thread pool and one tally.
pub struct Session<'a> {
    /// The family.
    pub scenario: &'a Scenario,
    /// Its coordinates.
    pub space: Space,
    runner: &'a Runner<'a>,
    pool: rayon::ThreadPool,
    /// What was seen.
    pub tally: Tally,
    budget: usize,
    progress: &'a mut dyn FnMut(&Progress),
    /// For the random method: which proptest case (index) each run number (1-based) was.
    pub random_cases: Vec<(usize, u64)>,
}

/// Points are evaluated in batches of this size whatever the number of threads, so that
/// what is run, and in which order results are tallied, does not depend on `jobs`.
pub const BATCH: usize = 16;

impl<'a> Session<'a> {
    /// A session over `scenario` whose nominal run gave `nominal`.
    pub fn new(
        scenario: &'a Scenario,
        runner: &'a Runner<'a>,
        nominal: &Evaluation,
        cfg: &Config,
        progress: &'a mut dyn FnMut(&Progress),
    ) -> Session<'a> {
        let space = Space::of(scenario);
        let scales = scales(nominal, scenario.properties.len());
        let tally = Tally::new(&space, scenario, &scales);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(cfg.jobs.max(1))
            .build()
            .unwrap_or_else(|_| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(1)
                    .build()
                    .expect("a one-thread pool can always be built")
            });
        Session {
            scenario,
            space,
            runner,
            pool,
            tally,
            budget: cfg.budget,
            progress,
            random_cases: Vec::new(),
        }
    }

    /// The instance at a point (the file's seed).
    pub fn instance(&self, p: &[space::Coord]) -> Instance {
        self.space.instance(self.scenario, self.scenario.seed, p)
    }

    /// Runs points in parallel without tallying them (shrinking uses this).
    pub fn evaluate(&self, points: &[Point]) -> Vec<Evaluation> {
        use rayon::prelude::*;
        let (run, space, scenario) = (self.runner, &self.space, self.scenario);
        self.pool.install(|| {
            points
                .par_iter()
                .map(|p| run(&space.instance(scenario, scenario.seed, p)))
                .collect()
        })
    }

    /// Runs one instance (shrinking's structural steps).
    pub fn evaluate_instance(&self, inst: &Instance) -> Evaluation {
        (self.runner)(inst)
    }

    /// Runs a batch of points, tallies them in order, reports progress; returns their
    /// evaluations.
    pub fn explore(&mut self, points: &[Point]) -> Vec<Evaluation> {
        let evals = self.evaluate(points);
        for (p, e) in points.iter().zip(&evals) {
            self.tally.add(p, e);
        }
        (self.progress)(&Progress {
            runs: self.tally.runs,
            budget: self.budget,
            best: self.tally.best(),
            violated: self
                .tally
                .properties
                .iter()
                .filter(|p| p.first_violation.is_some())
                .count(),
        });
        evals
    }
}

/// The method `auto` resolves to for a space and budget.
pub fn resolve(method: Method, space: &Space, budget: usize) -> Method {
    match method {
        Method::Auto if space.has_continuous() => Method::Search,
        Method::Auto if space.discrete_product() <= budget as u64 => Method::Sweep,
        Method::Auto => Method::Random,
        m => m,
    }
}

/// Explores the family within the budget with the configured method.
pub fn explore(session: &mut Session<'_>, cfg: &Config) -> Result<Method, ExploreError> {
    let method = resolve(cfg.method, &session.space, cfg.budget);
    if session.space.is_empty() {
        return Ok(method);
    }
    match method {
        Method::Sweep => sweep::run(session, cfg)?,
        Method::Random => random::run(session, cfg),
        Method::Search | Method::Auto => search::run(session, cfg)?,
    }
    Ok(method)
}
