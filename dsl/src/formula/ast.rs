//! The formula AST: expressions over columns, and the temporal formulas built on them.

use crate::signals::{COMPONENTS, Derived};
use std::collections::BTreeSet;

/// A time window `[lo, hi]` in seconds, relative to the evaluation instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Lower bound (s), ≥ 0.
    pub lo: f64,
    /// Upper bound (s), ≥ lo.
    pub hi: f64,
}

/// Comparison operators. Strict and non-strict comparisons have the same robustness.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`: robustness −|a − b|, never positive.
    Eq,
    /// `!=`: robustness |a − b|.
    Ne,
}

/// A numeric expression over trace columns.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A constant in SI.
    Const(f64),
    /// A scalar column (`t`, `object.pose.x`, `robot.role`).
    Column(String),
    /// A quantity computed from the geometry (`dist(object, B)`, `clearance(object)`), read
    /// from its derived column ([`Derived::column`]).
    Derived(Derived),
    /// 1 where the enum column equals the label with this index, else 0.
    EnumIs {
        /// The enum column.
        column: String,
        /// Label index.
        index: u32,
        /// The label.
        label: String,
    },
    /// −e.
    Neg(Box<Expr>),
    /// a + b.
    Add(Box<Expr>, Box<Expr>),
    /// a − b.
    Sub(Box<Expr>, Box<Expr>),
    /// a · b.
    Mul(Box<Expr>, Box<Expr>),
    /// a / b.
    Div(Box<Expr>, Box<Expr>),
    /// |e|.
    Abs(Box<Expr>),
    /// Euclidean norm of a vector signal (columns `v.x`, `v.y`, `v.z`).
    Norm(String),
    /// Smallest argument.
    Min(Vec<Expr>),
    /// Largest argument.
    Max(Vec<Expr>),
}

/// A signal temporal logic formula.
#[derive(Clone, Debug, PartialEq)]
pub enum Formula {
    /// `true` (+∞) or `false` (−∞).
    Bool(bool),
    /// `lhs op rhs`.
    Cmp {
        /// Left side.
        lhs: Expr,
        /// Operator.
        op: CmpOp,
        /// Right side.
        rhs: Expr,
    },
    /// A 0/1 signal thresholded at 0.5 (robustness value − 0.5).
    Indicator(Expr),
    /// `not f`.
    Not(Box<Formula>),
    /// `a and b`.
    And(Box<Formula>, Box<Formula>),
    /// `a or b`.
    Or(Box<Formula>, Box<Formula>),
    /// `a -> b`.
    Implies(Box<Formula>, Box<Formula>),
    /// `a iff b`.
    Iff(Box<Formula>, Box<Formula>),
    /// `always[a, b] f` (unbounded when `None`).
    Always(Option<Interval>, Box<Formula>),
    /// `eventually[a, b] f`.
    Eventually(Option<Interval>, Box<Formula>),
    /// `once[a, b] f` (past).
    Once(Option<Interval>, Box<Formula>),
    /// `historically[a, b] f` (past).
    Historically(Option<Interval>, Box<Formula>),
    /// `a until[a, b] b`.
    Until(Option<Interval>, Box<Formula>, Box<Formula>),
    /// `a since[a, b] b` (past).
    Since(Option<Interval>, Box<Formula>, Box<Formula>),
    /// `rise f`: f became true on this tick.
    Rise(Box<Formula>),
    /// `fall f`: f became false on this tick.
    Fall(Box<Formula>),
    /// `prev f` (weak at the first tick).
    Prev(Box<Formula>),
    /// `next f` (weak at the last tick).
    Next(Box<Formula>),
}

impl Formula {
    /// Whether the formula uses a temporal or step operator (a `when:` condition must not).
    pub fn is_temporal(&self) -> bool {
        use Formula::*;
        match self {
            Bool(_) | Cmp { .. } | Indicator(_) => false,
            Not(a) => a.is_temporal(),
            And(a, b) | Or(a, b) | Implies(a, b) | Iff(a, b) => a.is_temporal() || b.is_temporal(),
            _ => true,
        }
    }

    /// How deeply the formula nests: 1 for an atom, one more per operator above it.
    pub fn depth(&self) -> usize {
        use Formula::*;
        match self {
            Bool(_) => 1,
            Cmp { lhs, rhs, .. } => 1 + lhs.depth().max(rhs.depth()),
            Indicator(e) => 1 + e.depth(),
            Not(a)
            | Always(_, a)
            | Eventually(_, a)
            | Once(_, a)
            | Historically(_, a)
            | Rise(a)
            | Fall(a)
            | Prev(a)
            | Next(a) => 1 + a.depth(),
            And(a, b) | Or(a, b) | Implies(a, b) | Iff(a, b) | Until(_, a, b) | Since(_, a, b) => {
                1 + a.depth().max(b.depth())
            }
        }
    }

    /// Every column the formula reads (vectors as their three components).
    pub fn columns(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        self.visit_exprs(&mut |e| e.columns_into(&mut out));
        out
    }

    /// Every derived quantity the formula reads (what the engine must compute for it).
    pub fn derived(&self) -> BTreeSet<Derived> {
        let mut out = BTreeSet::new();
        self.visit_exprs(&mut |e| e.derived_into(&mut out));
        out
    }

    /// Calls `f` on every expression at the leaves.
    pub fn visit_exprs(&self, f: &mut dyn FnMut(&Expr)) {
        use Formula::*;
        match self {
            Bool(_) => {}
            Cmp { lhs, rhs, .. } => {
                f(lhs);
                f(rhs)
            }
            Indicator(e) => f(e),
            Not(a)
            | Always(_, a)
            | Eventually(_, a)
            | Once(_, a)
            | Historically(_, a)
            | Rise(a)
            | Fall(a)
            | Prev(a)
            | Next(a) => a.visit_exprs(f),
            And(a, b) | Or(a, b) | Implies(a, b) | Iff(a, b) | Until(_, a, b) | Since(_, a, b) => {
                a.visit_exprs(f);
                b.visit_exprs(f)
            }
        }
    }
}

/// Robustness of `a iff b`: −|a − b| (RTAMT), and −0 when both are the same infinity
/// (where the difference would be NaN).
pub fn iff(a: f64, b: f64) -> f64 {
    if a == b { -0.0 } else { -(a - b).abs() }
}

/// Robustness of `a op b` (docs/monitor.md §2).
pub fn cmp_robustness(a: f64, op: CmpOp, b: f64) -> f64 {
    match op {
        CmpOp::Lt | CmpOp::Le => b - a,
        CmpOp::Gt | CmpOp::Ge => a - b,
        CmpOp::Eq => -(a - b).abs(),
        CmpOp::Ne => (a - b).abs(),
    }
}

impl Expr {
    /// How deeply the expression nests.
    pub fn depth(&self) -> usize {
        match self {
            Expr::Const(_) | Expr::Column(_) | Expr::Derived(_) | Expr::EnumIs { .. } | Expr::Norm(_) => 1,
            Expr::Neg(a) | Expr::Abs(a) => 1 + a.depth(),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => 1 + a.depth().max(b.depth()),
            Expr::Min(v) | Expr::Max(v) => 1 + v.iter().map(Expr::depth).max().unwrap_or(0),
        }
    }

    fn derived_into(&self, out: &mut BTreeSet<Derived>) {
        match self {
            Expr::Derived(d) => {
                out.insert(d.clone());
            }
            Expr::Const(_) | Expr::Column(_) | Expr::EnumIs { .. } | Expr::Norm(_) => {}
            Expr::Neg(a) | Expr::Abs(a) => a.derived_into(out),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.derived_into(out);
                b.derived_into(out)
            }
            Expr::Min(v) | Expr::Max(v) => v.iter().for_each(|e| e.derived_into(out)),
        }
    }

    fn columns_into(&self, out: &mut BTreeSet<String>) {
        match self {
            Expr::Const(_) => {}
            Expr::Column(c) | Expr::EnumIs { column: c, .. } => {
                out.insert(c.clone());
            }
            Expr::Derived(d) => {
                out.insert(d.column());
            }
            Expr::Norm(v) => {
                for c in COMPONENTS {
                    out.insert(format!("{v}.{c}"));
                }
            }
            Expr::Neg(a) | Expr::Abs(a) => a.columns_into(out),
            Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
                a.columns_into(out);
                b.columns_into(out)
            }
            Expr::Min(v) | Expr::Max(v) => v.iter().for_each(|e| e.columns_into(out)),
        }
    }
}
