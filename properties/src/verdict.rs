//! Verdicts: what a run says about each assumption and property.
//!
//! The verdict of a formula is ρ(φ, 0), with one refinement for the most common shape: a
//! top-level unbounded `always ψ` whose body looks h ahead is evaluated on the samples whose
//! windows the run covers, [0, T − h] — the last h seconds are not judged on cut windows
//! (docs/monitor.md §3: truncation must never decide a safety verdict). Any other formula whose
//! bounded horizon passes the end of the run is reported with `window_cut: true`, and a cut
//! verdict never counts as holding. A formula holds when its robustness is > 0 and no
//! window was cut.
//!
//! `at_s` is the first violation of a top-level `always` (or its tightest margin when it
//! holds), the best witness of a top-level `eventually`, and 0 otherwise; `values` are the
//! formula's signals at that sample.

use crate::stl::robustness::robustness_and_body;
use crate::stl::{Columns, MonitorError, horizon, robustness};
use dyad_dsl::Instance;
use dyad_dsl::formula::Formula;
use std::collections::BTreeMap;

/// The verdict on one formula.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The property's or assumption's name.
    pub name: String,
    /// Whether it holds (robustness > 0 and no window cut).
    pub holds: bool,
    /// Robustness, in the unit of the formula's atoms.
    pub robustness: f64,
    /// Time of the first violation or tightest margin (s).
    pub at_s: f64,
    /// The formula's signals at `at_s`.
    pub values: BTreeMap<String, f64>,
    /// Whether a window ran past the end of the trace.
    pub window_cut: bool,
    /// For `response_latency`: the longest trigger-to-response time measured (s); `None`
    /// when nothing triggered; `+∞` when a trigger was never answered.
    pub latency_s: Option<f64>,
}

/// How a run, a family's exploration or a whole command came out: one type for every
/// result Dyad reports, ordered so that the worst is the maximum (holds < discarded <
/// violated < fault < invalid), serialised in kebab-case (`"holds"`, `"violated"`, …) as the
/// JSON results write it, and mapped to the process's exit code in one place
/// ([`Outcome::exit_code`], DESIGN's "Results and exit codes").
///
/// A check yields `holds`, `violated` or `discarded`; `fault` and `invalid` come from the
/// pipeline that runs it (a diverged simulation, an instance or command line that cannot be
/// run). A command that checks nothing (`dyad validate`, `dyad schema`) ends `holds` when it
/// succeeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// Every assumption and property holds (or the command succeeded).
    Holds,
    /// An assumption broke: the run says nothing about the properties. It ranks above
    /// `holds` because such a run proved nothing, and below every failure.
    Discarded,
    /// Every assumption holds and a property is violated.
    Violated,
    /// The simulation itself failed (divergence, NaN, solver fault).
    Fault,
    /// The scenario, an instance of it, or the command line is invalid.
    Invalid,
}

impl Outcome {
    /// The word the results use (`holds`, `discarded`, `violated`, `fault`, `invalid`).
    pub fn word(self) -> &'static str {
        match self {
            Outcome::Holds => "holds",
            Outcome::Discarded => "discarded",
            Outcome::Violated => "violated",
            Outcome::Fault => "fault",
            Outcome::Invalid => "invalid",
        }
    }

    /// The process exit code: 0 holds or discarded (neither is a failure of the robot),
    /// 1 violated, 2 invalid, 3 simulation fault.
    pub fn exit_code(self) -> u8 {
        match self {
            Outcome::Holds | Outcome::Discarded => 0,
            Outcome::Violated => 1,
            Outcome::Invalid => 2,
            Outcome::Fault => 3,
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.word())
    }
}

/// The verdicts of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Assumptions, in file order.
    pub assumptions: Vec<Verdict>,
    /// Properties, in file order.
    pub properties: Vec<Verdict>,
}

impl Report {
    /// The verdicts of several runs of one instance (the trials of a multi-trial scenario)
    /// as one: each assumption and property by its worst run (smallest robustness; the
    /// earliest of equals), so it holds only if it held in every run. `None` for no runs.
    pub fn worst(reports: &[Report]) -> Option<Report> {
        let first = reports.first()?;
        let pick = |get: fn(&Report) -> &Vec<Verdict>| -> Vec<Verdict> {
            (0..get(first).len())
                .map(|i| {
                    reports
                        .iter()
                        .filter_map(|r| get(r).get(i))
                        .fold(None::<&Verdict>, |best, v| match best {
                            Some(b) if (b.holds && !v.holds) || (b.holds == v.holds && v.robustness < b.robustness) => {
                                Some(v)
                            }
                            None => Some(v),
                            keep => keep,
                        })
                        .cloned()
                        .unwrap_or_else(|| get(first)[i].clone())
                })
                .collect()
        };
        Some(Report {
            assumptions: pick(|r| &r.assumptions),
            properties: pick(|r| &r.properties),
        })
    }

    /// Discarded if an assumption broke, else violated if a property did, else holds.
    pub fn outcome(&self) -> Outcome {
        if self.assumptions.iter().any(|v| !v.holds) {
            Outcome::Discarded
        } else if self.properties.iter().any(|v| !v.holds) {
            Outcome::Violated
        } else {
            Outcome::Holds
        }
    }
}

/// A formula that could not be checked, with its name.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckError {
    /// The property or assumption.
    pub name: String,
    /// Why.
    pub error: MonitorError,
}

impl std::fmt::Display for CheckError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot check `{}`: {}", self.name, self.error)
    }
}

/// Checks an instance's assumptions and properties on a trace of its run.
pub fn check(inst: &Instance, trace: &dyad_trace::Trace) -> Result<Report, CheckError> {
    let one = |p: &dyad_dsl::model::Property| {
        verdict(&p.name, &p.formula, p.latency.as_ref(), trace).map_err(|error| CheckError {
            name: p.name.clone(),
            error,
        })
    };
    Ok(Report {
        assumptions: inst.assume.iter().map(one).collect::<Result<_, _>>()?,
        properties: inst.properties.iter().map(one).collect::<Result<_, _>>()?,
    })
}

/// The verdict on one formula over some columns.
pub fn verdict(
    name: &str,
    f: &Formula,
    latency: Option<&(Formula, Formula)>,
    c: &dyn Columns,
) -> Result<Verdict, MonitorError> {
    let n = c.samples();
    let p = c.period();
    let last = n.saturating_sub(1);
    let (rho, at, cut) = match f {
        Formula::Always(None, body) => {
            let h = horizon(body).samples(p) as usize;
            // The whole formula and its body from one evaluation.
            let (whole, r) = robustness_and_body(f, c)?;
            if h > last {
                (whole[0], 0, true)
            } else {
                let span = &r[..=last - h];
                let k = span
                    .iter()
                    .position(|v| *v <= 0.0)
                    .unwrap_or_else(|| argext(span, false));
                (span.iter().copied().fold(f64::INFINITY, f64::min), k, false)
            }
        }
        Formula::Eventually(iv, _) => {
            let (whole, r) = robustness_and_body(f, c)?;
            let h = horizon(f).samples(p) as usize;
            let hi = iv.map_or(last, |i| ((i.hi / p).round() as usize).min(last));
            let lo = iv.map_or(0, |i| ((i.lo / p).round() as usize).min(last));
            let k = if lo <= hi { lo + argext(&r[lo..=hi], true) } else { 0 };
            (whole[0], k, h > last)
        }
        _ => {
            let whole = robustness(f, c)?;
            (whole[0], 0, horizon(f).samples(p) as usize > last)
        }
    };
    let mut values = BTreeMap::new();
    for col in f.columns() {
        if let Some(v) = c.column(&col).and_then(|x| x.get(at)) {
            values.insert(col, *v);
        }
    }
    let latency_s = match latency {
        Some((trig, resp)) => measured_latency(trig, resp, c)?,
        None => None,
    };
    Ok(Verdict {
        name: name.to_string(),
        holds: rho > 0.0 && !cut,
        robustness: rho,
        at_s: at as f64 * p,
        values,
        window_cut: cut,
        latency_s,
    })
}

fn argext(x: &[f64], max: bool) -> usize {
    let mut best = 0;
    for (i, v) in x.iter().enumerate() {
        if (max && *v > x[best]) || (!max && *v < x[best]) {
            best = i;
        }
    }
    best
}

/// The longest time from a sample where the trigger holds to the first sample (at or after
/// it) where the response holds.
pub fn measured_latency(trigger: &Formula, response: &Formula, c: &dyn Columns) -> Result<Option<f64>, MonitorError> {
    let t = robustness(trigger, c)?;
    let r = robustness(response, c)?;
    let n = t.len();
    // next[k] = first j ≥ k with r_j > 0.
    let mut next = vec![usize::MAX; n + 1];
    for k in (0..n).rev() {
        next[k] = if r[k] > 0.0 { k } else { next[k + 1] };
    }
    let mut worst: Option<f64> = None;
    for k in (0..n).filter(|&k| t[k] > 0.0) {
        let l = if next[k] == usize::MAX {
            f64::INFINITY
        } else {
            (next[k] - k) as f64 * c.period()
        };
        worst = Some(worst.map_or(l, |w| w.max(l)));
    }
    Ok(worst)
}

/// The first property or assumption of an instance whose bounded look-ahead does not fit
/// in its run (`dyad_dsl::formula::horizon::horizon_problem`).
pub fn horizon_problem(inst: &Instance) -> Option<(String, dyad_dsl::source::Span, String)> {
    dyad_dsl::formula::horizon::horizon_problem(inst.duration.value(), inst.assume.iter().chain(&inst.properties))
}
