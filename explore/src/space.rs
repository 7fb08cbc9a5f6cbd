//! The parameter space of a scenario family, in coordinates the explorer can move in.
//!
//! Every continuous distribution becomes a coordinate `u ∈ [-1, 1]` with `u = 0` at the
//! nominal value, so "toward 0" is "toward nominal" for shrinking and for proptest's
//! float shrinking (which moves toward zero). The map is the distribution's own quantile
//! function: uniform `u` gives a draw from the declared distribution.
//! - `uniform(lo, hi)`: `v = mid + u·(hi − lo)/2`.
//! - `normal(μ, σ)` truncated at ±3σ (the DSL's truncation): `v = μ + σ·Φ⁻¹(½ + u·(Φ(3) − ½))`.
//!
//! Discrete distributions (`choice`, `grid`, a `choice` of target names) are an index into
//! their values, ordered by closeness to the nominal value (index 0 is nominal), so that a
//! smaller index is a simpler instance.

use dyad_dsl::model::{Dist, NORMAL_TRUNCATION, Scenario};
use dyad_dsl::{Instance, Site, Value};
use statrs::function::erf::{erf, erf_inv};
use std::collections::BTreeMap;

/// One coordinate of a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coord {
    /// A continuous coordinate in [-1, 1] (0 = nominal).
    U(f64),
    /// An index into a discrete dimension's values (0 = nominal).
    I(usize),
}

/// A point of the space: one coordinate per dimension, in [`Space::dims`] order.
pub type Point = Vec<Coord>;

/// A dimension of the space.
#[derive(Clone, Debug, PartialEq)]
pub struct Dimension {
    /// The parameter's YAML path.
    pub path: String,
    /// What values it takes.
    pub kind: Kind,
}

/// A continuous or a discrete dimension.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// `uniform(…)` or `normal(…)`.
    Continuous(Dist),
    /// The values, nominal first, then by closeness to it.
    Discrete(Vec<Value>),
}

/// The family's parameters as coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Space {
    /// The dimensions, in the order [`Scenario::sites`] gives.
    pub dims: Vec<Dimension>,
}

fn phi(x: f64) -> f64 {
    0.5 * (1.0 + erf(x / std::f64::consts::SQRT_2))
}

fn phi_inv(p: f64) -> f64 {
    std::f64::consts::SQRT_2 * erf_inv(2.0 * p - 1.0)
}

impl Space {
    /// The space of a scenario's distributions.
    pub fn of(scenario: &Scenario) -> Space {
        let dims = scenario
            .sites()
            .into_iter()
            .map(|site| match site {
                Site::Num { path, dist, .. } => {
                    let kind = match &dist {
                        Dist::Uniform { .. } | Dist::Normal { .. } => Kind::Continuous(dist.clone()),
                        Dist::Choice(_) | Dist::Grid { .. } => {
                            let nominal = dist.nominal();
                            let mut vals: Vec<f64> = (0..dist.discrete_len()).map(|i| dist.discrete_value(i)).collect();
                            // Stable: equal distances keep file order.
                            vals.sort_by(|a, b| (a - nominal).abs().total_cmp(&(b - nominal).abs()));
                            Kind::Discrete(vals.into_iter().map(Value::Num).collect())
                        }
                    };
                    Dimension { path, kind }
                }
                Site::Name { path, choices } => Dimension {
                    path,
                    kind: Kind::Discrete(choices.into_iter().map(Value::Name).collect()),
                },
            })
            .collect();
        Space { dims }
    }

    /// Number of dimensions.
    pub fn len(&self) -> usize {
        self.dims.len()
    }

    /// Whether the scenario is a single instance.
    pub fn is_empty(&self) -> bool {
        self.dims.is_empty()
    }

    /// Whether any dimension is continuous.
    pub fn has_continuous(&self) -> bool {
        self.dims.iter().any(|d| matches!(d.kind, Kind::Continuous(_)))
    }

    /// Size of the product of the discrete dimensions (saturating).
    pub fn discrete_product(&self) -> u64 {
        self.dims
            .iter()
            .filter_map(|d| match &d.kind {
                Kind::Discrete(v) => Some(v.len() as u64),
                Kind::Continuous(_) => None,
            })
            .fold(1u64, |a, n| a.saturating_mul(n))
    }

    /// The nominal point (every coordinate 0).
    pub fn nominal(&self) -> Point {
        self.dims
            .iter()
            .map(|d| match d.kind {
                Kind::Continuous(_) => Coord::U(0.0),
                Kind::Discrete(_) => Coord::I(0),
            })
            .collect()
    }

    /// The value of one coordinate.
    pub fn value(&self, dim: usize, c: Coord) -> Value {
        match (&self.dims[dim].kind, c) {
            (Kind::Continuous(d), Coord::U(u)) => Value::Num(continuous(d, u)),
            (Kind::Discrete(v), Coord::I(i)) => v[i.min(v.len() - 1)].clone(),
            (Kind::Continuous(d), Coord::I(_)) => Value::Num(d.nominal()),
            (Kind::Discrete(v), Coord::U(_)) => v[0].clone(),
        }
    }

    /// The parameter values of a point, by YAML path.
    pub fn values(&self, p: &[Coord]) -> BTreeMap<String, Value> {
        p.iter()
            .enumerate()
            .map(|(i, c)| (self.dims[i].path.clone(), self.value(i, *c)))
            .collect()
    }

    /// The concrete instance at a point, run with `seed`.
    pub fn instance(&self, scenario: &Scenario, seed: u64, p: &[Coord]) -> Instance {
        scenario.instantiate_with(seed, &self.values(p))
    }
}

/// The value of a continuous coordinate `u ∈ [-1, 1]` (clamped).
pub fn continuous(d: &Dist, u: f64) -> f64 {
    let u = if u.is_finite() { u.clamp(-1.0, 1.0) } else { 0.0 };
    match d {
        Dist::Uniform { lo, hi } => {
            let mid = lo + (hi - lo) / 2.0;
            (mid + u * (hi - lo) / 2.0).clamp(*lo, *hi)
        }
        Dist::Normal { mu, sigma } => {
            if u == 0.0 || *sigma == 0.0 {
                return *mu;
            }
            let half = phi(NORMAL_TRUNCATION) - 0.5;
            let z = phi_inv(0.5 + u * half).clamp(-NORMAL_TRUNCATION, NORMAL_TRUNCATION);
            mu + sigma * z
        }
        _ => d.nominal(),
    }
}

/// A value as text, for tables and JSON (`0.25`, `E`).
pub fn show(v: &Value) -> String {
    match v {
        Value::Num(x) => format!("{x}"),
        Value::Name(s) => s.clone(),
    }
}
