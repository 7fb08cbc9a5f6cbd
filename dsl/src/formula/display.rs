//! How formulas print: the canonical text a template expands to and a trace's verdicts quote.

use super::ast::{CmpOp, Expr, Formula, Interval};
use std::fmt;

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Const(c) => write!(f, "{c}"),
            Expr::Column(c) => f.write_str(c),
            Expr::Derived(d) => write!(f, "{d}"),
            Expr::EnumIs { column, label, .. } => write!(f, "{column} == {label}"),
            Expr::Neg(a) => write!(f, "-({a})"),
            Expr::Add(a, b) => write!(f, "({a} + {b})"),
            Expr::Sub(a, b) => write!(f, "({a} - {b})"),
            Expr::Mul(a, b) => write!(f, "({a} * {b})"),
            Expr::Div(a, b) => write!(f, "({a} / {b})"),
            Expr::Abs(a) => write!(f, "abs({a})"),
            Expr::Norm(v) => write!(f, "norm({v})"),
            Expr::Min(v) | Expr::Max(v) => {
                let name = if matches!(self, Expr::Min(_)) { "min" } else { "max" };
                let parts: Vec<String> = v.iter().map(|e| e.to_string()).collect();
                write!(f, "{name}({})", parts.join(", "))
            }
        }
    }
}

fn iv(i: &Option<Interval>) -> String {
    match i {
        Some(i) => format!("[{} s, {} s]", i.lo, i.hi),
        None => String::new(),
    }
}

impl fmt::Display for Formula {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Formula::*;
        match self {
            Bool(b) => write!(f, "{b}"),
            Cmp { lhs, op, rhs } => {
                let o = match op {
                    CmpOp::Lt => "<",
                    CmpOp::Le => "<=",
                    CmpOp::Gt => ">",
                    CmpOp::Ge => ">=",
                    CmpOp::Eq => "==",
                    CmpOp::Ne => "!=",
                };
                write!(f, "{lhs} {o} {rhs}")
            }
            Indicator(e) => write!(f, "{e}"),
            Not(a) => write!(f, "not ({a})"),
            And(a, b) => write!(f, "({a}) and ({b})"),
            Or(a, b) => write!(f, "({a}) or ({b})"),
            Implies(a, b) => write!(f, "({a}) -> ({b})"),
            Iff(a, b) => write!(f, "({a}) iff ({b})"),
            Always(i, a) => write!(f, "always{} ({a})", iv(i)),
            Eventually(i, a) => write!(f, "eventually{} ({a})", iv(i)),
            Once(i, a) => write!(f, "once{} ({a})", iv(i)),
            Historically(i, a) => write!(f, "historically{} ({a})", iv(i)),
            Until(i, a, b) => write!(f, "({a}) until{} ({b})", iv(i)),
            Since(i, a, b) => write!(f, "({a}) since{} ({b})", iv(i)),
            Rise(a) => write!(f, "rise ({a})"),
            Fall(a) => write!(f, "fall ({a})"),
            Prev(a) => write!(f, "prev ({a})"),
            Next(a) => write!(f, "next ({a})"),
        }
    }
}
