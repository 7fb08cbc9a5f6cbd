//! Everything an exploration saw, tallied in a fixed order: per-property minima and first
//! violations, discarded, invalid and failed runs, coverage of the discrete values, and the
//! search objective built from them.

use crate::evaluation::Evaluation;
use crate::space::{self, Point, Space};
use dyad_dsl::model::Scenario;
use dyad_properties::Outcome;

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
    /// Runs per value of each discrete dimension, and per tenth of each continuous one's
    /// coordinate ([`SPREAD_BINS`] bins of u ∈ [−1, 1]): `coverage[dim][index]`.
    pub coverage: Vec<Vec<usize>>,
    /// Sum of the runs' own wall times (s).
    pub run_s: f64,
}

/// Bins of a continuous dimension's coverage.
pub const SPREAD_BINS: usize = 10;

/// The bin of coordinate `u` ∈ [−1, 1] (u = 1 in the last).
pub fn spread_bin(u: f64) -> usize {
    let b = ((u + 1.0) / 2.0 * SPREAD_BINS as f64).floor();
    if b.is_nan() {
        0
    } else {
        (b.max(0.0) as usize).min(SPREAD_BINS - 1)
    }
}

impl Tally {
    pub(crate) fn new(space: &Space, scenario: &Scenario, scales: &[f64]) -> Tally {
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
                    space::Kind::Continuous(_) => vec![0; SPREAD_BINS],
                })
                .collect(),
            run_s: 0.0,
        }
    }

    pub(crate) fn add(&mut self, point: &Point, e: &Evaluation) {
        self.runs += 1;
        let run = self.runs;
        self.run_s += e.run_s;
        for (d, c) in point.iter().enumerate() {
            let slot = match *c {
                space::Coord::I(i) => i,
                space::Coord::U(u) => spread_bin(u),
            };
            if let Some(n) = self.coverage.get_mut(d).and_then(|v| v.get_mut(slot)) {
                *n += 1;
            }
        }
        let finding = || Finding {
            run,
            point: point.clone(),
            what: e.detail.clone().unwrap_or_default(),
        };
        match e.outcome {
            Outcome::Fault => {
                self.faults += 1;
                if self.first_fault.is_none() {
                    self.first_fault = Some(finding());
                }
            }
            Outcome::Invalid => {
                self.invalid += 1;
                if self.first_invalid.is_none() {
                    self.first_invalid = Some(finding());
                }
            }
            Outcome::Discarded => self.discarded += 1,
            Outcome::Holds | Outcome::Violated => {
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
        if !e.counts() {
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
        match (e.counts(), e.margins.get(t)) {
            (true, Some(m)) if !m.robustness.is_nan() => m.robustness / self.properties[t].scale,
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
