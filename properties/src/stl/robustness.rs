//! The offline robustness monitor: ρ(φ, k) for every sample k, in O(n) per operator.
//!
//! Discrete-time semantics exactly as RTAMT's offline evaluator (notes/stl.md §2–3): bounds
//! in seconds become sample counts (a bound that is not a multiple of the period is an
//! error); future windows are cut at the trace end and past windows at its start; an empty
//! window gives +∞ for `always`/`historically` and −∞ for `eventually`/`once`/`until`/`since`;
//! `prev` and `next` are weak (+∞ at the boundary); `φ until ψ` needs φ on [k, j) only.
//!
//! Linear time: the windowed operators use [`super::window::sliding`]; `until` and `since`
//! use the exact decompositions (for a ≤ b, indices in samples, U∞ the unbounded until)
//!
//!   φ U[a,b] ψ (k) = min( min_{k ≤ i < k+a} φ_i , U∞(k+a), max_{k+a ≤ j ≤ k+b} ψ_j )
//!   when k + a ≤ n−1 (else −∞), with U∞(m) = max(ψ_m, min(φ_m, U∞(m+1))), U∞(n) = −∞,
//!
//! and the mirror image for `since`. The bounded-window term is exact because the running
//! minimum of φ only decreases with j: a witness past the window can be swapped for the
//! window's largest ψ without lowering the minimum (proved in the module tests by the
//! brute-force evaluator under proptest).

use super::window::{Extreme, pick, sliding};
use dyad_dsl::formula::{CmpOp, Expr, Formula, Interval, cmp_robustness, iff};
use std::fmt;

/// Columns the monitor can read: a trace, a CSV file.
pub trait Columns {
    /// The column of a signal, if present.
    fn column(&self, name: &str) -> Option<&[f64]>;
    /// Number of samples.
    fn samples(&self) -> usize;
    /// Sample period (s).
    fn period(&self) -> f64;
}

impl Columns for dyad_trace::Trace {
    fn column(&self, name: &str) -> Option<&[f64]> {
        dyad_trace::Trace::column(self, name)
    }
    fn samples(&self) -> usize {
        self.len()
    }
    fn period(&self) -> f64 {
        self.dt
    }
}

/// Why a formula could not be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum MonitorError {
    /// A signal the formula reads is not in the trace.
    MissingSignal(String),
    /// A signal (or an expression over signals) is NaN.
    NotANumber {
        /// The signal or expression.
        what: String,
        /// Time of the first NaN (s).
        t: f64,
    },
    /// A time bound that is not a whole number of samples.
    Bound {
        /// The bound (s).
        bound: f64,
        /// The sample period (s).
        period: f64,
    },
    /// The trace has no samples.
    Empty,
}

impl fmt::Display for MonitorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MonitorError::MissingSignal(s) => write!(f, "the trace has no signal `{s}`"),
            MonitorError::NotANumber { what, t } => write!(f, "`{what}` is NaN at t = {t} s"),
            MonitorError::Bound { bound, period } => {
                write!(
                    f,
                    "the bound {bound} s is not a multiple of the sample period {period} s"
                )
            }
            MonitorError::Empty => write!(f, "the trace has no samples"),
        }
    }
}

impl std::error::Error for MonitorError {}

/// A bound in samples.
pub fn samples(t: f64, period: f64) -> Result<i64, MonitorError> {
    let x = t / period;
    let r = x.round();
    if (x - r).abs() > 1e-6 * r.abs().max(1.0) {
        return Err(MonitorError::Bound { bound: t, period });
    }
    Ok(r as i64)
}

fn bounds(iv: &Option<Interval>, period: f64) -> Result<(i64, Option<i64>), MonitorError> {
    match iv {
        Some(i) => Ok((samples(i.lo, period)?, Some(samples(i.hi, period)?))),
        None => Ok((0, None)),
    }
}

fn column<'a>(c: &'a dyn Columns, name: &str) -> Result<&'a [f64], MonitorError> {
    let col = c
        .column(name)
        .ok_or_else(|| MonitorError::MissingSignal(name.to_string()))?;
    if let Some(k) = col.iter().position(|v| v.is_nan()) {
        return Err(MonitorError::NotANumber {
            what: name.to_string(),
            t: k as f64 * c.period(),
        });
    }
    Ok(col)
}

/// An expression's values: a constant, a borrowed column, or computed values.
enum Val<'a> {
    C(f64),
    S(&'a [f64]),
    V(Vec<f64>),
}

impl Val<'_> {
    fn slice(&self) -> Option<&[f64]> {
        match self {
            Val::C(_) => None,
            Val::S(s) => Some(s),
            Val::V(v) => Some(v),
        }
    }
    fn into_vec(self, n: usize) -> Vec<f64> {
        match self {
            Val::C(c) => vec![c; n],
            Val::S(s) => s.to_vec(),
            Val::V(v) => v,
        }
    }
}

/// Combines two values elementwise (constants stay constants).
fn combine<'a>(a: Val<'a>, b: Val<'a>, f: impl Fn(f64, f64) -> f64) -> Val<'a> {
    match (&a, &b) {
        (Val::C(x), Val::C(y)) => Val::C(f(*x, *y)),
        (Val::C(x), _) => Val::V(b.slice().unwrap_or(&[]).iter().map(|v| f(*x, *v)).collect()),
        (_, Val::C(y)) => Val::V(a.slice().unwrap_or(&[]).iter().map(|v| f(*v, *y)).collect()),
        _ => {
            let (x, y) = (a.slice().unwrap_or(&[]), b.slice().unwrap_or(&[]));
            Val::V(x.iter().zip(y).map(|(p, q)| f(*p, *q)).collect())
        }
    }
}

fn map(a: Val<'_>, f: impl Fn(f64) -> f64) -> Val<'_> {
    match a {
        Val::C(c) => Val::C(f(c)),
        Val::S(s) => Val::V(s.iter().map(|v| f(*v)).collect()),
        Val::V(mut v) => {
            v.iter_mut().for_each(|x| *x = f(*x));
            Val::V(v)
        }
    }
}

fn values<'a>(e: &Expr, c: &'a dyn Columns) -> Result<Val<'a>, MonitorError> {
    let out = match e {
        Expr::Const(v) => return Ok(Val::C(*v)),
        Expr::Column(name) => return Ok(Val::S(column(c, name)?)),
        Expr::EnumIs {
            column: name, index, ..
        } => {
            let i = *index as f64;
            return Ok(Val::V(
                column(c, name)?
                    .iter()
                    .map(|v| if *v == i { 1.0 } else { 0.0 })
                    .collect(),
            ));
        }
        Expr::Neg(a) => map(values(a, c)?, |v| -v),
        Expr::Add(a, b) => combine(values(a, c)?, values(b, c)?, |p, q| p + q),
        Expr::Sub(a, b) => combine(values(a, c)?, values(b, c)?, |p, q| p - q),
        Expr::Mul(a, b) => combine(values(a, c)?, values(b, c)?, |p, q| p * q),
        Expr::Div(a, b) => combine(values(a, c)?, values(b, c)?, |p, q| p / q),
        Expr::Abs(a) => map(values(a, c)?, f64::abs),
        Expr::Norm(v) => {
            let (x, y, z) = (
                column(c, &format!("{v}.x"))?,
                column(c, &format!("{v}.y"))?,
                column(c, &format!("{v}.z"))?,
            );
            Val::V(
                x.iter()
                    .zip(y)
                    .zip(z)
                    .map(|((a, b), c)| (a * a + b * b + c * c).sqrt())
                    .collect(),
            )
        }
        Expr::Min(v) | Expr::Max(v) => {
            let is_min = matches!(e, Expr::Min(_));
            let mut acc = Val::C(if is_min { f64::INFINITY } else { f64::NEG_INFINITY });
            for x in v {
                acc = combine(acc, values(x, c)?, if is_min { f64::min } else { f64::max });
            }
            acc
        }
    };
    let nan = match &out {
        Val::C(v) => v.is_nan().then_some(0),
        Val::S(s) => s.iter().position(|v| v.is_nan()),
        Val::V(s) => s.iter().position(|v| v.is_nan()),
    };
    if let Some(k) = nan {
        return Err(MonitorError::NotANumber {
            what: e.to_string(),
            t: k as f64 * c.period(),
        });
    }
    Ok(out)
}

/// Values of an expression at every sample.
pub fn eval_expr(e: &Expr, c: &dyn Columns) -> Result<Vec<f64>, MonitorError> {
    Ok(values(e, c)?.into_vec(c.samples()))
}

/// ρ(φ, k) for every sample k.
pub fn robustness(f: &Formula, c: &dyn Columns) -> Result<Vec<f64>, MonitorError> {
    let n = c.samples();
    if n == 0 {
        return Err(MonitorError::Empty);
    }
    let p = c.period();
    let zip = |a: &Formula, b: &Formula, g: fn(f64, f64) -> f64| -> Result<Vec<f64>, MonitorError> {
        let (x, y) = (robustness(a, c)?, robustness(b, c)?);
        Ok(x.iter().zip(&y).map(|(p, q)| g(*p, *q)).collect())
    };
    Ok(match f {
        Formula::Bool(b) => vec![if *b { f64::INFINITY } else { f64::NEG_INFINITY }; n],
        Formula::Cmp { lhs, op, rhs } => {
            let (l, r) = (values(lhs, c)?, values(rhs, c)?);
            // One loop per operator, so the comparison is not re-decided per sample.
            match op {
                CmpOp::Lt | CmpOp::Le => combine(l, r, |x, y| y - x),
                CmpOp::Gt | CmpOp::Ge => combine(l, r, |x, y| x - y),
                CmpOp::Eq => combine(l, r, |x, y| cmp_robustness(x, CmpOp::Eq, y)),
                CmpOp::Ne => combine(l, r, |x, y| cmp_robustness(x, CmpOp::Ne, y)),
            }
            .into_vec(n)
        }
        Formula::Indicator(e) => map(values(e, c)?, |v| v - 0.5).into_vec(n),
        Formula::Not(a) => {
            let mut v = robustness(a, c)?;
            v.iter_mut().for_each(|x| *x = -*x);
            v
        }
        Formula::And(a, b) => zip(a, b, f64::min)?,
        Formula::Or(a, b) => zip(a, b, f64::max)?,
        Formula::Implies(a, b) => zip(a, b, |x, y| (-x).max(y))?,
        Formula::Iff(a, b) => zip(a, b, iff)?,
        Formula::Always(iv, a) => {
            let (lo, hi) = bounds(iv, p)?;
            sliding(&robustness(a, c)?, lo, hi, Extreme::Min)
        }
        Formula::Eventually(iv, a) => {
            let (lo, hi) = bounds(iv, p)?;
            sliding(&robustness(a, c)?, lo, hi, Extreme::Max)
        }
        Formula::Historically(iv, a) => {
            let (lo, hi) = bounds(iv, p)?;
            sliding(
                &robustness(a, c)?,
                hi.map_or(-(n as i64), |h| -h),
                Some(-lo),
                Extreme::Min,
            )
        }
        Formula::Once(iv, a) => {
            let (lo, hi) = bounds(iv, p)?;
            sliding(
                &robustness(a, c)?,
                hi.map_or(-(n as i64), |h| -h),
                Some(-lo),
                Extreme::Max,
            )
        }
        Formula::Until(iv, a, b) => {
            let (lo, hi) = bounds(iv, p)?;
            until(&robustness(a, c)?, &robustness(b, c)?, lo, hi)
        }
        Formula::Since(iv, a, b) => {
            let (lo, hi) = bounds(iv, p)?;
            // since is until on the reversed trace: reversing maps the witness window
            // [k−b, k−a] to [k'+a, k'+b] and φ's range (j, k] to [k', j').
            let mut phi = robustness(a, c)?;
            let mut psi = robustness(b, c)?;
            phi.reverse();
            psi.reverse();
            let mut out = until(&phi, &psi, lo, hi);
            out.reverse();
            out
        }
        Formula::Rise(a) => {
            let x = robustness(a, c)?;
            (0..n)
                .map(|k| if k == 0 { x[0] } else { (-x[k - 1]).min(x[k]) })
                .collect()
        }
        Formula::Fall(a) => {
            let x = robustness(a, c)?;
            (0..n)
                .map(|k| if k == 0 { -x[0] } else { x[k - 1].min(-x[k]) })
                .collect()
        }
        Formula::Prev(a) => {
            let x = robustness(a, c)?;
            (0..n).map(|k| if k == 0 { f64::INFINITY } else { x[k - 1] }).collect()
        }
        Formula::Next(a) => {
            let x = robustness(a, c)?;
            (0..n)
                .map(|k| if k + 1 == n { f64::INFINITY } else { x[k + 1] })
                .collect()
        }
    })
}

/// φ U[lo,hi] ψ with φ needed on [k, j).
fn until(phi: &[f64], psi: &[f64], lo: i64, hi: Option<i64>) -> Vec<f64> {
    let n = phi.len();
    // U∞(m) = max(ψ_m, min(φ_m, U∞(m+1))), computed in place.
    let mut unb = vec![f64::NEG_INFINITY; n];
    let mut next = f64::NEG_INFINITY;
    for m in (0..n).rev() {
        next = pick::<false>(psi[m], pick::<true>(phi[m], next));
        unb[m] = next;
    }
    let lead = (lo > 0).then(|| sliding(phi, 0, Some(lo - 1), Extreme::Min));
    let reach = hi.map(|h| sliding(psi, 0, Some(h - lo), Extreme::Max));
    let lo = lo as usize;
    let mut out = unb;
    // out[k] = min(lead[k], U∞(k+lo), reach(k+lo)); reading ahead of k keeps it in place.
    for k in 0..n {
        let m = k + lo;
        out[k] = if m >= n {
            f64::NEG_INFINITY
        } else {
            let mut v = out[m];
            if let Some(r) = &reach {
                v = pick::<true>(v, r[m]);
            }
            if let Some(l) = &lead {
                v = pick::<true>(v, l[k]);
            }
            v
        };
    }
    out
}
