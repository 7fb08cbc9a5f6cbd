//! The values a scenario's parameters hold: a fixed number or a distribution ([`Num`]), three
//! of them ([`Vec3`]), a target name or a choice of names ([`Name`]) — each with where it was
//! written. They sit below everything else in the language: a family is a scenario whose
//! values are distributions.

use crate::source::Span;
use crate::units::Dim;

/// A distribution over one scalar (SI units).
#[derive(Clone, Debug, PartialEq)]
pub enum Dist {
    /// Uniform on [lo, hi].
    Uniform {
        /// Low end.
        lo: f64,
        /// High end.
        hi: f64,
    },
    /// Normal with mean and standard deviation, truncated at ±3σ so that every draw lies
    /// in a range the validator has checked.
    Normal {
        /// Mean.
        mu: f64,
        /// Standard deviation.
        sigma: f64,
    },
    /// One of these values, equally likely.
    Choice(Vec<f64>),
    /// One of `n` evenly spaced points from lo to hi inclusive.
    Grid {
        /// First point.
        lo: f64,
        /// Last point.
        hi: f64,
        /// Number of points (≥ 2).
        n: u32,
    },
}

/// How far a normal distribution reaches (in σ) before it is truncated.
pub const NORMAL_TRUNCATION: f64 = 3.0;

impl Dist {
    /// The nominal value: midpoint of a range, mean of a normal, first choice, middle grid
    /// point (the lower of the two middle points when `n` is even).
    pub fn nominal(&self) -> f64 {
        match self {
            Dist::Uniform { lo, hi } => lo + (hi - lo) / 2.0,
            Dist::Normal { mu, .. } => *mu,
            Dist::Choice(v) => v.first().copied().unwrap_or(0.0),
            Dist::Grid { .. } => self.grid_point((self.discrete_len() - 1) / 2),
        }
    }

    /// Smallest and largest value a draw can take.
    pub fn support(&self) -> (f64, f64) {
        match self {
            Dist::Uniform { lo, hi } | Dist::Grid { lo, hi, .. } => (*lo, *hi),
            Dist::Normal { mu, sigma } => (mu - NORMAL_TRUNCATION * sigma, mu + NORMAL_TRUNCATION * sigma),
            Dist::Choice(v) => (
                v.iter().copied().fold(f64::INFINITY, f64::min),
                v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ),
        }
    }

    /// Number of values of a discrete distribution (0 for continuous ones).
    pub fn discrete_len(&self) -> usize {
        match self {
            Dist::Choice(v) => v.len(),
            Dist::Grid { n, .. } => *n as usize,
            _ => 0,
        }
    }

    /// The `i`-th value of a discrete distribution.
    pub fn discrete_value(&self, i: usize) -> f64 {
        match self {
            Dist::Choice(v) => v.get(i).copied().unwrap_or(f64::NAN),
            Dist::Grid { .. } => self.grid_point(i),
            _ => f64::NAN,
        }
    }

    fn grid_point(&self, i: usize) -> f64 {
        match self {
            Dist::Grid { lo, hi, n } => {
                if i + 1 >= *n as usize {
                    *hi
                } else {
                    lo + (hi - lo) * (i as f64) / ((*n - 1) as f64)
                }
            }
            _ => f64::NAN,
        }
    }
}

/// A scalar parameter: fixed, or drawn from a distribution.
#[derive(Clone, Debug, PartialEq)]
pub enum Param {
    /// A value.
    Fixed(f64),
    /// A family of values.
    Dist(Dist),
}

/// A physical scalar: its parameter, its dimension and where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Num {
    /// Value or distribution, SI.
    pub param: Param,
    /// The field's dimension.
    pub dim: Dim,
    /// Where it was written (or the field's parent, for a default).
    pub span: Span,
}

impl Num {
    /// A fixed value.
    pub fn fixed(v: f64, dim: Dim, span: Span) -> Num {
        Num {
            param: Param::Fixed(v),
            dim,
            span,
        }
    }

    /// The value (for a distribution, its nominal value).
    pub fn value(&self) -> f64 {
        match &self.param {
            Param::Fixed(v) => *v,
            Param::Dist(d) => d.nominal(),
        }
    }

    /// Whether this is a distribution.
    pub fn is_dist(&self) -> bool {
        matches!(self.param, Param::Dist(_))
    }
}

/// Three physical scalars.
pub type Vec3 = [Num; 3];

/// The values of a [`Vec3`].
pub fn values(v: &Vec3) -> [f64; 3] {
    [v[0].value(), v[1].value(), v[2].value()]
}

/// A name parameter: fixed or `choice(…)`.
#[derive(Clone, Debug, PartialEq)]
pub enum NameParam {
    /// One name.
    Fixed(String),
    /// One of these names.
    Choice(Vec<String>),
}

/// A reference to a target, with its source span.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    /// Name or choice.
    pub param: NameParam,
    /// Where it was written.
    pub span: Span,
}

impl Name {
    /// The name (for a choice, the first one).
    pub fn value(&self) -> &str {
        match &self.param {
            NameParam::Fixed(s) => s,
            NameParam::Choice(v) => v.first().map(String::as_str).unwrap_or(""),
        }
    }
}
