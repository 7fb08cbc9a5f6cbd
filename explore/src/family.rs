//! Checking one scenario family end to end: the nominal run, the exploration, the shrinking
//! of every counterexample, and the result.

use crate::config::{Config, Method};
use crate::evaluation::{Evaluation, Runner};
use crate::explorer::{ExploreError, Explorer};
use crate::random;
use crate::report::{
    Bin, Counterexample, CounterexampleKind, Coverage, PropertyResult, ScenarioResult, Spread, finite,
};
use crate::shrink::{Shrunk, shrink};
use crate::space::{Kind, Point, show};
use crate::tally::Progress;
use dyad_dsl::Instance;
use dyad_dsl::model::Scenario;
use dyad_properties::Outcome;
use std::collections::BTreeMap;
use std::time::Instant;

/// A checked family: its result and the concrete instance of each counterexample (same
/// order as `result.counterexamples`).
pub struct Checked {
    /// The result.
    pub result: ScenarioResult,
    /// The shrunk instances.
    pub instances: Vec<Instance>,
    /// Each counterexample's instance as first found, where shrinking changed it (same order).
    pub found: Vec<Option<Instance>>,
}

/// What a counterexample must keep failing.
enum Failure {
    Property(usize),
    Fault,
}

impl Failure {
    fn fails(&self, e: &Evaluation) -> bool {
        match self {
            Failure::Property(p) => e.violates(*p),
            Failure::Fault => e.is_fault(),
        }
    }
}

fn values(explorer: &Explorer<'_>, p: &Point) -> BTreeMap<String, String> {
    explorer
        .space
        .values(p)
        .iter()
        .map(|(k, v)| (k.clone(), show(v)))
        .collect()
}

/// Checks `scenario` (read from `file`) within `cfg`, running instances with `runner`.
pub fn check(
    scenario: &Scenario,
    file: &str,
    runner: &Runner<'_>,
    cfg: &Config,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Checked, ExploreError> {
    let start = Instant::now();
    let nominal_inst = scenario.nominal();
    let nominal = runner(&nominal_inst);
    let mut explorer = Explorer::new(scenario, runner, &nominal, cfg, progress);
    let nominal_point = explorer.space.nominal();
    explorer.tally.seed_nominal(&nominal_point, &nominal);
    let detail = nominal.detail.clone().unwrap_or_default();
    let nominal_word = match nominal.outcome {
        Outcome::Fault => format!("simulation fault {detail}"),
        Outcome::Invalid => format!("invalid: {detail}"),
        o => o.word().to_string(),
    };
    let method = if nominal.outcome == Outcome::Invalid {
        // An instance that cannot be set up says nothing; do not explore around it.
        "nominal"
    } else if explorer.space.is_empty() {
        "nominal"
    } else {
        crate::methods::explore(&mut explorer, cfg)?.name()
    };
    let explore_wall = start.elapsed().as_secs_f64();

    // Counterexamples: every violated property, then the first fault.
    let mut cexs = Vec::new();
    let mut instances = Vec::new();
    let mut found_instances = Vec::new();
    let nominal_values = values(&explorer, &nominal_point);
    let mut todo: Vec<(String, Failure, usize, Point)> = explorer
        .tally
        .properties
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            p.first_violation
                .as_ref()
                .map(|(run, pt)| (p.name.clone(), Failure::Property(i), *run, pt.clone()))
        })
        .collect();
    if nominal.is_fault() {
        todo.push(("simulation-fault".into(), Failure::Fault, 0, nominal_point.clone()));
    } else if let Some(f) = &explorer.tally.first_fault {
        todo.push(("simulation-fault".into(), Failure::Fault, f.run, f.point.clone()));
    }
    for (name, failure, run, found) in todo {
        let fails = |e: &Evaluation| failure.fails(e);
        let mut spent = 0;
        let mut from = found.clone();
        // The random method's cases are shrunk by proptest first.
        if (method == Method::Random.name() || method == Method::Estimate.name())
            && run > 0
            && let Some((_, case)) = explorer.random_cases.iter().find(|(r, _)| *r == run)
        {
            let (p, n) = random::shrink(&explorer, cfg.seed, *case, cfg.shrink_budget / 2, &fails);
            spent += n;
            if let Some(p) = p {
                from = p;
            }
        }
        let eval = if run == 0 && from == nominal_point {
            nominal.clone()
        } else {
            spent += 1;
            explorer.evaluate(std::slice::from_ref(&from)).remove(0)
        };
        let shrunk: Shrunk = if fails(&eval) {
            shrink(&explorer, from, eval, cfg.shrink_budget.saturating_sub(spent), &fails)
        } else {
            // Cannot happen with a deterministic runner; keep what was found.
            Shrunk {
                instance: explorer.instance(&found),
                point: found.clone(),
                evaluation: eval,
                runs: 0,
                dropped_switches: vec![],
            }
        };
        spent += shrunk.runs;
        let (robustness, at_s, detail, kind) = match failure {
            Failure::Property(p) => {
                let m = shrunk.evaluation.margins.get(p).copied();
                (
                    m.and_then(|m| finite(m.robustness)),
                    m.map_or(0.0, |m| m.at_s),
                    None,
                    CounterexampleKind::Violation,
                )
            }
            Failure::Fault => (
                None,
                0.0,
                match shrunk.evaluation.outcome {
                    Outcome::Fault => shrunk.evaluation.detail.clone(),
                    _ => None,
                },
                CounterexampleKind::Fault,
            ),
        };
        cexs.push(Counterexample {
            property: name,
            kind,
            found_at_run: run,
            nominal_values: nominal_values.clone(),
            found_values: values(&explorer, &found),
            values: values(&explorer, &shrunk.point),
            dropped_switches: shrunk.dropped_switches.clone(),
            robustness,
            at_s,
            detail,
            shrink_runs: spent,
            instance_sha256: shrunk.instance.sha256(),
            instance: None,
            trace: None,
            found_trace: None,
        });
        let first = explorer.instance(&found);
        found_instances.push((first.sha256() != shrunk.instance.sha256()).then_some(first));
        instances.push(shrunk.instance);
    }
    // An instance of the family that cannot be set up is a defect of the file: keep it.
    let invalid_found = if nominal.outcome == Outcome::Invalid {
        Some((0, nominal_point.clone(), detail.clone()))
    } else {
        explorer
            .tally
            .first_invalid
            .as_ref()
            .map(|f| (f.run, f.point.clone(), f.what.clone()))
    };
    if let Some((run, p, what)) = invalid_found {
        let inst = explorer.instance(&p);
        cexs.push(Counterexample {
            property: "invalid-instance".into(),
            kind: CounterexampleKind::Invalid,
            found_at_run: run,
            nominal_values: nominal_values.clone(),
            found_values: values(&explorer, &p),
            values: values(&explorer, &p),
            dropped_switches: vec![],
            robustness: None,
            at_s: 0.0,
            detail: Some(what),
            shrink_runs: 0,
            instance_sha256: inst.sha256(),
            instance: None,
            trace: None,
            found_trace: None,
        });
        found_instances.push(None);
        instances.push(inst);
    }

    let t = &explorer.tally;
    let outcome = cexs.iter().map(|c| c.kind.outcome()).max().unwrap_or(Outcome::Holds);
    let properties = t
        .properties
        .iter()
        .enumerate()
        .map(|(i, p)| PropertyResult {
            name: p.name.clone(),
            runs: p.runs,
            violations: p.violations,
            min_robustness: finite(p.min_robustness),
            min_at_s: p.min_at_s,
            min_run: p.min_run,
            min_values: p.min_point.as_ref().map(|pt| values(&explorer, pt)).unwrap_or_default(),
            first_violation_run: p.first_violation.as_ref().map(|(r, _)| *r),
            scale: p.scale,
            estimate: match explorer.estimates.get(i) {
                _ if method != Method::Estimate.name() => None,
                Some(e) => e.clone(),
                None => crate::estimate::monte_carlo(p.violations, p.runs, cfg.confidence),
            },
        })
        .collect();
    let coverage = explorer
        .space
        .dims
        .iter()
        .zip(&t.coverage)
        .filter_map(|(d, counts)| match &d.kind {
            Kind::Discrete(vals) => Some(Coverage {
                parameter: d.path.clone(),
                values: vals.iter().map(show).zip(counts.iter().copied()).collect(),
            }),
            Kind::Continuous(_) => None,
        })
        .collect();
    let spread = explorer
        .space
        .dims
        .iter()
        .enumerate()
        .zip(&t.coverage)
        .filter(|((_, d), _)| matches!(d.kind, Kind::Continuous(_)))
        .map(|((i, d), counts)| {
            let at = |k: usize| {
                let u = -1.0 + 2.0 * k as f64 / crate::tally::SPREAD_BINS as f64;
                match explorer.space.value(i, crate::space::Coord::U(u)) {
                    dyad_dsl::Value::Num(v) => v,
                    dyad_dsl::Value::Name(_) => f64::NAN,
                }
            };
            Spread {
                parameter: d.path.clone(),
                bins: counts
                    .iter()
                    .enumerate()
                    .map(|(k, n)| Bin {
                        from: at(k),
                        to: at(k + 1),
                        runs: *n,
                    })
                    .collect(),
            }
        })
        .collect();
    let jobs = cfg.jobs.max(1);
    let result = ScenarioResult {
        scenario: scenario.id.clone(),
        file: file.to_string(),
        outcome,
        method: method.into(),
        seed: cfg.seed,
        budget: cfg.budget,
        shards: vec![cfg.shard.to_string()],
        jobs,
        nominal: nominal_word,
        runs: t.runs,
        discarded: t.discarded,
        invalid: t.invalid,
        faults: t.faults,
        properties,
        coverage,
        spread,
        counterexamples: cexs,
        wall_s: explore_wall,
        run_s: t.run_s,
        runs_per_s: if explore_wall > 0.0 {
            t.runs as f64 / explore_wall
        } else {
            0.0
        },
        harness_overhead: if explore_wall > 0.0 && t.runs > 0 {
            (1.0 - (t.run_s + nominal.run_s) / (explore_wall * jobs as f64)).max(0.0)
        } else {
            0.0
        },
    };
    Ok(Checked {
        result,
        instances,
        found: found_instances,
    })
}
