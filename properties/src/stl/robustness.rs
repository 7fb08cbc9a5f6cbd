//! The offline robustness monitor: ρ(φ, k) for every sample k, in O(n) per operator.
//!
//! Discrete-time semantics exactly as RTAMT's offline evaluator (docs/monitor.md §2–3): bounds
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
use dyad_dsl::formula::compiled::{Arith, Binary, Logic, Step, Temporal};
use dyad_dsl::formula::{CmpOp, Compiled, Expr, Formula, Interval, Node, cmp_robustness, iff};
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
    fn nan_at(&self) -> Option<usize> {
        match self {
            Val::C(v) => v.is_nan().then_some(0),
            Val::S(s) => s.iter().position(|v| v.is_nan()),
            Val::V(s) => s.iter().position(|v| v.is_nan()),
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

/// A formula compiled against some columns (`dyad_dsl::formula::Compiled`), with the
/// expression each node computes and the names of the columns it reads, in the order it
/// first reads them.
struct Program<'f> {
    compiled: Compiled,
    sources: Vec<Option<&'f Expr>>,
    names: Vec<String>,
}

/// Compiles `f` (or the expression `e`), numbering the columns it reads as it meets them.
fn program<'f>(f: Option<&'f Formula>, e: Option<&'f Expr>) -> Result<Program<'f>, MonitorError> {
    let names = std::cell::RefCell::new(Vec::<String>::new());
    let index = |name: &str| {
        let mut v = names.borrow_mut();
        Some(v.iter().position(|n| n == name).unwrap_or_else(|| {
            v.push(name.to_string());
            v.len() - 1
        }))
    };
    let (compiled, sources) = match (f, e) {
        (Some(f), _) => Compiled::with_sources(f, &index),
        (None, Some(e)) => Compiled::expression(e, &index),
        (None, None) => return Err(MonitorError::Empty),
    }
    .map_err(MonitorError::MissingSignal)?;
    Ok(Program {
        compiled,
        sources,
        names: names.into_inner(),
    })
}

/// Evaluates a program over `n` samples: one pass over its nodes in post-order, each
/// node's values taken from its operands' (which are then dropped, unless `keep` asks for
/// them). Returns the root's values, and those of node `keep`.
///
/// Errors come in the order a reader of the formula meets them: a bound that is not a
/// whole number of samples first (checked before anything is evaluated), then a missing or
/// NaN column where the evaluation first reads it, or an expression that is NaN where it is
/// computed.
fn evaluate<'c>(
    p: &Program<'_>,
    c: &'c dyn Columns,
    keep: Option<usize>,
) -> Result<(Vec<f64>, Option<Vec<f64>>), MonitorError> {
    let (n, period) = (c.samples(), c.period());
    if n == 0 {
        return Err(MonitorError::Empty);
    }
    let nodes = p.compiled.nodes();
    for node in nodes {
        if let Node::Temporal(_, iv, _) | Node::Binary(_, iv, _, _) = node {
            bounds(iv, period)?;
        }
    }
    // Columns are fetched (and checked for NaN) once, where they are first read.
    let mut fetched: Vec<Option<&'c [f64]>> = vec![None; p.names.len()];
    let mut col = |k: usize| -> Result<&'c [f64], MonitorError> {
        if let Some(s) = fetched[k] {
            return Ok(s);
        }
        let s = column(c, &p.names[k])?;
        fetched[k] = Some(s);
        Ok(s)
    };
    let mut vals: Vec<Option<Val<'_>>> = Vec::with_capacity(nodes.len());
    let mut kept = None;
    // The values of operand `i`: moved out (a tree uses each once), or copied for `keep`.
    fn take<'a>(
        vals: &mut [Option<Val<'a>>],
        i: usize,
        keep: Option<usize>,
        kept: &mut Option<Vec<f64>>,
        n: usize,
    ) -> Val<'a> {
        let v = vals[i].take().unwrap_or(Val::C(f64::NAN));
        if keep == Some(i) {
            let copy = match &v {
                Val::C(c) => vec![*c; n],
                Val::S(s) => s.to_vec(),
                Val::V(x) => x.clone(),
            };
            *kept = Some(copy);
        }
        v
    }
    let rob = |v: Val<'_>| v.into_vec(n);
    for (i, node) in nodes.iter().enumerate() {
        let mut t = |k: usize| take(&mut vals, k, keep, &mut kept, n);
        let out: Val<'_> = match *node {
            Node::Const(c) => Val::C(c),
            Node::Column(k) => Val::S(col(k)?),
            Node::EnumIs { column: k, index } => {
                Val::V(col(k)?.iter().map(|v| if *v == index { 1.0 } else { 0.0 }).collect())
            }
            Node::Norm([x, y, z]) => {
                let (x, y, z) = (col(x)?, col(y)?, col(z)?);
                Val::V(
                    x.iter()
                        .zip(y)
                        .zip(z)
                        .map(|((a, b), c)| (a * a + b * b + c * c).sqrt())
                        .collect(),
                )
            }
            Node::Neg(a) => map(t(a), |v| -v),
            Node::Abs(a) => map(t(a), f64::abs),
            Node::Arith(op, a, b) => {
                let (x, y) = (t(a), t(b));
                match op {
                    // min/max as the monitor always took them (f64::min/max).
                    Arith::Min => combine(x, y, f64::min),
                    Arith::Max => combine(x, y, f64::max),
                    op => combine(x, y, |p, q| op.apply(p, q)),
                }
            }
            Node::Bool(b) => Val::V(vec![if b { f64::INFINITY } else { f64::NEG_INFINITY }; n]),
            Node::Cmp(op, a, b) => {
                let (l, r) = (t(a), t(b));
                // One loop per operator, so the comparison is not re-decided per sample.
                Val::V(
                    match op {
                        CmpOp::Lt | CmpOp::Le => combine(l, r, |x, y| y - x),
                        CmpOp::Gt | CmpOp::Ge => combine(l, r, |x, y| x - y),
                        CmpOp::Eq => combine(l, r, |x, y| cmp_robustness(x, CmpOp::Eq, y)),
                        CmpOp::Ne => combine(l, r, |x, y| cmp_robustness(x, CmpOp::Ne, y)),
                    }
                    .into_vec(n),
                )
            }
            Node::Indicator(a) => Val::V(map(t(a), |v| v - 0.5).into_vec(n)),
            Node::Not(a) => {
                let mut v = rob(t(a));
                v.iter_mut().for_each(|x| *x = -*x);
                Val::V(v)
            }
            Node::Logic(op, a, b) => {
                let (x, y) = (rob(t(a)), rob(t(b)));
                let g: fn(f64, f64) -> f64 = match op {
                    Logic::And => f64::min,
                    Logic::Or => f64::max,
                    Logic::Implies => |x, y| (-x).max(y),
                    Logic::Iff => iff,
                };
                Val::V(x.iter().zip(&y).map(|(p, q)| g(*p, *q)).collect())
            }
            Node::Temporal(op, iv, a) => {
                let (lo, hi) = bounds(&iv, period)?;
                let x = rob(t(a));
                Val::V(match op {
                    Temporal::Always => sliding(&x, lo, hi, Extreme::Min),
                    Temporal::Eventually => sliding(&x, lo, hi, Extreme::Max),
                    Temporal::Historically => sliding(&x, hi.map_or(-(n as i64), |h| -h), Some(-lo), Extreme::Min),
                    Temporal::Once => sliding(&x, hi.map_or(-(n as i64), |h| -h), Some(-lo), Extreme::Max),
                })
            }
            Node::Binary(op, iv, a, b) => {
                let (lo, hi) = bounds(&iv, period)?;
                let (mut phi, mut psi) = (rob(t(a)), rob(t(b)));
                Val::V(match op {
                    Binary::Until => until(&phi, &psi, lo, hi),
                    Binary::Since => {
                        // since is until on the reversed trace: reversing maps the witness
                        // window [k−b, k−a] to [k'+a, k'+b] and φ's range (j, k] to [k', j').
                        phi.reverse();
                        psi.reverse();
                        let mut out = until(&phi, &psi, lo, hi);
                        out.reverse();
                        out
                    }
                })
            }
            Node::Step(op, a) => {
                let x = rob(t(a));
                Val::V(match op {
                    Step::Rise => (0..n)
                        .map(|k| if k == 0 { x[0] } else { (-x[k - 1]).min(x[k]) })
                        .collect(),
                    Step::Fall => (0..n)
                        .map(|k| if k == 0 { -x[0] } else { x[k - 1].min(-x[k]) })
                        .collect(),
                    Step::Prev => (0..n).map(|k| if k == 0 { f64::INFINITY } else { x[k - 1] }).collect(),
                    Step::Next => (0..n)
                        .map(|k| if k + 1 == n { f64::INFINITY } else { x[k + 1] })
                        .collect(),
                })
            }
        };
        // An expression that is NaN somewhere is an error naming it (a column's own NaN was
        // found when it was fetched).
        if let Some(e) = p.sources[i]
            && !matches!(node, Node::Column(_))
            && let Some(k) = out.nan_at()
        {
            return Err(MonitorError::NotANumber {
                what: e.to_string(),
                t: k as f64 * period,
            });
        }
        vals.push(Some(out));
    }
    if keep == Some(nodes.len() - 1) {
        let root = vals.pop().flatten().map_or_else(Vec::new, |v| v.into_vec(n));
        return Ok((root.clone(), Some(root)));
    }
    let root = vals.pop().flatten().map_or_else(Vec::new, |v| v.into_vec(n));
    Ok((root, kept))
}

/// Values of an expression at every sample.
pub fn eval_expr(e: &Expr, c: &dyn Columns) -> Result<Vec<f64>, MonitorError> {
    Ok(evaluate(&program(None, Some(e))?, c, None)?.0)
}

/// ρ(φ, k) for every sample k.
pub fn robustness(f: &Formula, c: &dyn Columns) -> Result<Vec<f64>, MonitorError> {
    Ok(evaluate(&program(Some(f), None)?, c, None)?.0)
}

/// ρ(φ, k) for every sample k, and ρ of its top operator's (first) operand — the body of a
/// top-level `always` or `eventually` — from one evaluation.
pub fn robustness_and_body(f: &Formula, c: &dyn Columns) -> Result<(Vec<f64>, Vec<f64>), MonitorError> {
    let p = program(Some(f), None)?;
    let body = match p.compiled.nodes().last() {
        Some(Node::Temporal(_, _, a)) | Some(Node::Step(_, a)) | Some(Node::Not(a)) => Some(*a),
        _ => None,
    };
    let (root, kept) = evaluate(&p, c, body)?;
    let body = kept.unwrap_or_else(|| root.clone());
    Ok((root, body))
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
