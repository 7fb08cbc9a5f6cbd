//! State formulas compiled against a layout, evaluated on one row without allocating.
//!
//! The human's `when:` conditions are checked every tick. Their formulas (no temporal
//! operators: the validator makes sure) are compiled once into column indices, so the
//! inner loop reads the row directly.

use dyad_dsl::formula::{CmpOp, Expr, Formula, cmp_robustness};
use dyad_trace::Layout;

/// A compiled numeric expression.
#[derive(Clone, Debug)]
pub enum CExpr {
    /// Constant.
    Const(f64),
    /// A column.
    Col(usize),
    /// 1 when the column equals the label index.
    EnumIs(usize, f64),
    /// −e.
    Neg(Box<CExpr>),
    /// a ∘ b for + − × ÷.
    Bin(char, Box<CExpr>, Box<CExpr>),
    /// |e|.
    Abs(Box<CExpr>),
    /// Norm of the three columns starting here.
    Norm(usize),
    /// Minimum.
    Min(Vec<CExpr>),
    /// Maximum.
    Max(Vec<CExpr>),
}

/// A compiled state formula.
#[derive(Clone, Debug)]
pub enum Cond {
    /// Constant truth.
    Bool(bool),
    /// Comparison.
    Cmp(CExpr, CmpOp, CExpr),
    /// 0/1 indicator.
    Ind(CExpr),
    /// not.
    Not(Box<Cond>),
    /// and / or / implies / iff.
    Bin(char, Box<Cond>, Box<Cond>),
}

fn col(layout: &Layout, name: &str) -> Result<usize, String> {
    layout
        .get(name)
        .ok_or_else(|| format!("the run publishes no column `{name}`"))
}

fn expr(e: &Expr, l: &Layout) -> Result<CExpr, String> {
    Ok(match e {
        Expr::Const(c) => CExpr::Const(*c),
        Expr::Column(c) => CExpr::Col(col(l, c)?),
        Expr::EnumIs { column, index, .. } => CExpr::EnumIs(col(l, column)?, *index as f64),
        Expr::Neg(a) => CExpr::Neg(Box::new(expr(a, l)?)),
        Expr::Add(a, b) => CExpr::Bin('+', Box::new(expr(a, l)?), Box::new(expr(b, l)?)),
        Expr::Sub(a, b) => CExpr::Bin('-', Box::new(expr(a, l)?), Box::new(expr(b, l)?)),
        Expr::Mul(a, b) => CExpr::Bin('*', Box::new(expr(a, l)?), Box::new(expr(b, l)?)),
        Expr::Div(a, b) => CExpr::Bin('/', Box::new(expr(a, l)?), Box::new(expr(b, l)?)),
        Expr::Abs(a) => CExpr::Abs(Box::new(expr(a, l)?)),
        Expr::Norm(v) => CExpr::Norm(col(l, &format!("{v}.x"))?),
        Expr::Min(v) => CExpr::Min(v.iter().map(|e| expr(e, l)).collect::<Result<_, _>>()?),
        Expr::Max(v) => CExpr::Max(v.iter().map(|e| expr(e, l)).collect::<Result<_, _>>()?),
    })
}

impl Cond {
    /// Compiles a non-temporal formula.
    pub fn compile(f: &Formula, l: &Layout) -> Result<Cond, String> {
        Ok(match f {
            Formula::Bool(b) => Cond::Bool(*b),
            Formula::Cmp { lhs, op, rhs } => Cond::Cmp(expr(lhs, l)?, *op, expr(rhs, l)?),
            Formula::Indicator(e) => Cond::Ind(expr(e, l)?),
            Formula::Not(a) => Cond::Not(Box::new(Cond::compile(a, l)?)),
            Formula::And(a, b) => Cond::Bin('&', Box::new(Cond::compile(a, l)?), Box::new(Cond::compile(b, l)?)),
            Formula::Or(a, b) => Cond::Bin('|', Box::new(Cond::compile(a, l)?), Box::new(Cond::compile(b, l)?)),
            Formula::Implies(a, b) => Cond::Bin('>', Box::new(Cond::compile(a, l)?), Box::new(Cond::compile(b, l)?)),
            Formula::Iff(a, b) => Cond::Bin('=', Box::new(Cond::compile(a, l)?), Box::new(Cond::compile(b, l)?)),
            _ => return Err("a temporal operator cannot be checked at one instant".into()),
        })
    }

    /// Robustness on one row (same values as `Formula::robustness_now`).
    pub fn robustness(&self, row: &[f64]) -> f64 {
        match self {
            Cond::Bool(true) => f64::INFINITY,
            Cond::Bool(false) => f64::NEG_INFINITY,
            Cond::Cmp(a, op, b) => cmp_robustness(a.eval(row), *op, b.eval(row)),
            Cond::Ind(e) => e.eval(row) - 0.5,
            Cond::Not(a) => -a.robustness(row),
            Cond::Bin(op, a, b) => {
                let (x, y) = (a.robustness(row), b.robustness(row));
                match op {
                    '&' => x.min(y),
                    '|' => x.max(y),
                    '>' => (-x).max(y),
                    _ => dyad_dsl::formula::iff(x, y),
                }
            }
        }
    }
}

impl CExpr {
    fn eval(&self, row: &[f64]) -> f64 {
        match self {
            CExpr::Const(c) => *c,
            CExpr::Col(i) => row[*i],
            CExpr::EnumIs(i, v) => {
                if row[*i] == *v {
                    1.0
                } else {
                    0.0
                }
            }
            CExpr::Neg(a) => -a.eval(row),
            CExpr::Bin(op, a, b) => {
                let (x, y) = (a.eval(row), b.eval(row));
                match op {
                    '+' => x + y,
                    '-' => x - y,
                    '*' => x * y,
                    _ => x / y,
                }
            }
            CExpr::Abs(a) => a.eval(row).abs(),
            CExpr::Norm(i) => (row[*i] * row[*i] + row[i + 1] * row[i + 1] + row[i + 2] * row[i + 2]).sqrt(),
            CExpr::Min(v) => v.iter().map(|e| e.eval(row)).fold(f64::INFINITY, f64::min),
            CExpr::Max(v) => v.iter().map(|e| e.eval(row)).fold(f64::NEG_INFINITY, f64::max),
        }
    }
}
