//! Temporal formulas: the typed AST, its lowering from the grammar, and its unit checks.
//!
//! Properties, assumptions and `when:` conditions are Signal Temporal Logic formulas over the
//! signals of [`crate::signals`]. Lowering resolves every name against a [`Vocabulary`]
//! (signals, targets, bodies), checks dimensions (a force is never compared with a length;
//! bare numbers take the unit of the other side) and turns enum comparisons such as
//! `robot.role == follower` into 0/1 indicators thresholded at 0.5 (DESIGN.md "Properties").
//!
//! Quantities that need geometry (`dist(object, B)`, `clearance(object)`) become *derived
//! columns* named by their canonical text; the engine publishes them because it knows the
//! instance's geometry. The monitor only ever reads columns.
//!
//! ```
//! use dyad_dsl::formula::{parse_formula, Formula, ScenarioVocabulary};
//! let vocab = ScenarioVocabulary::for_controller("passive", &["B"], &[]);
//! let f = parse_formula("always norm(robot.wrench.force) <= 40 N", &vocab).unwrap();
//! assert!(matches!(f, Formula::Always(None, _)));
//! assert_eq!(f.to_string(), "always (norm(robot.wrench.force) <= 40)");
//! ```

use crate::diag::{ErrorKind, did_you_mean};
use crate::parse::{Grammar, MAX_NESTING, Rule, TextError, pest_error, quantity};
use crate::signals::{self, BODIES, COMPONENTS, SignalKind};
use crate::units::Dim;
use pest::Parser;
use pest::iterators::Pair;
use std::collections::BTreeSet;
use std::fmt;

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
    /// A scalar column (`t`, `object.pose.x`, `clearance(object)`, `robot.role`).
    Column(String),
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

/// What a signal name means to the formula checker.
#[derive(Clone, Debug, PartialEq)]
pub enum NameInfo {
    /// A scalar column with its dimension (`None`: unknown, e.g. a CSV column).
    Scalar(Option<Dim>),
    /// A 3-vector signal.
    Vector(Dim),
    /// An enum signal with its labels.
    Enum(Vec<String>),
    /// A 0/1 signal (event or flag).
    Indicator,
}

/// The names a formula may use.
pub trait Vocabulary {
    /// What `name` is, if it is a signal.
    fn signal(&self, name: &str) -> Option<NameInfo>;
    /// Every signal name (for "did you mean").
    fn signal_names(&self) -> Vec<String>;
    /// Whether `name` is a point that `dist`/`clearance` accept (body or target).
    fn is_point(&self, name: &str) -> bool;
    /// Whether `name` is a body `clearance` accepts.
    fn is_body(&self, name: &str) -> bool;
    /// Every point name.
    fn point_names(&self) -> Vec<String>;
}

/// The vocabulary of a scenario: the signal list filtered by controller, plus its targets.
#[derive(Clone, Debug)]
pub struct ScenarioVocabulary {
    controller: String,
    targets: Vec<String>,
    obstacles: Vec<String>,
    joints: Vec<crate::model::JointMotion>,
    /// Whether the robot has a body (`BODY_SIGNALS`).
    body: bool,
}

impl ScenarioVocabulary {
    /// Vocabulary for a scenario whose robot runs `controller`, with these targets and
    /// obstacles.
    pub fn for_controller(controller: &str, targets: &[&str], obstacles: &[&str]) -> ScenarioVocabulary {
        ScenarioVocabulary {
            controller: controller.to_string(),
            targets: targets.iter().map(|s| s.to_string()).collect(),
            obstacles: obstacles.iter().map(|s| s.to_string()).collect(),
            joints: Vec::new(),
            body: false,
        }
    }

    /// The same vocabulary for a robot whose movable joints move as `joints` says (its
    /// per-joint signals `robot.joints.q.j1` …, in rad or m).
    pub fn with_joints(mut self, joints: &[crate::model::JointMotion]) -> ScenarioVocabulary {
        self.joints = joints.to_vec();
        self.body |= !joints.is_empty();
        self
    }

    /// The vocabulary of a robot that has a body even without joints (a mobile base).
    pub fn with_body(mut self, body: bool) -> ScenarioVocabulary {
        self.body |= body;
        self
    }
}

impl Vocabulary for ScenarioVocabulary {
    fn signal(&self, name: &str) -> Option<NameInfo> {
        if let Some(d) = signals::joint_signal(name, &self.joints) {
            return Some(NameInfo::Scalar(Some(d)));
        }
        if let Some((_, d, _)) = signals::BODY_SIGNALS.iter().find(|(n, _, _)| *n == name)
            && self.body
        {
            return Some(NameInfo::Scalar(Some(*d)));
        }
        let spec = signals::signal(name).filter(|s| s.available_for(&self.controller))?;
        Some(match spec.kind {
            SignalKind::Scalar => NameInfo::Scalar(Some(spec.dim)),
            SignalKind::Vector => NameInfo::Vector(spec.dim),
            SignalKind::Enum(labels) => NameInfo::Enum(labels.iter().map(|s| s.to_string()).collect()),
            SignalKind::TargetEnum => NameInfo::Enum(target_labels(&self.targets)),
            SignalKind::Event | SignalKind::Flag => NameInfo::Indicator,
        })
    }
    fn signal_names(&self) -> Vec<String> {
        signals::SIGNALS
            .iter()
            .filter(|s| s.available_for(&self.controller))
            .map(|s| s.name.to_string())
            .chain(
                signals::JOINT_SIGNALS
                    .iter()
                    .flat_map(|(b, _, _, _)| (1..=self.joints.len()).map(move |i| signals::joint_column(b, i))),
            )
            .chain(
                signals::BODY_SIGNALS
                    .iter()
                    .filter(|_| self.body)
                    .map(|(n, _, _)| n.to_string()),
            )
            .collect()
    }
    fn is_point(&self, name: &str) -> bool {
        BODIES.iter().any(|(b, _)| *b == name) || self.targets.iter().any(|t| t == name)
    }
    fn is_body(&self, name: &str) -> bool {
        name == "object"
    }
    fn point_names(&self) -> Vec<String> {
        let mut v: Vec<String> = BODIES.iter().map(|(b, _)| b.to_string()).collect();
        v.extend(self.targets.iter().cloned());
        v.extend(self.obstacles.iter().cloned());
        v
    }
}

/// Labels of `human.goal`: `none`, then the targets in name order.
pub fn target_labels(targets: &[String]) -> Vec<String> {
    let mut v = vec!["none".to_string()];
    v.extend(targets.iter().cloned());
    v
}

/// Parses and checks a formula.
pub fn parse_formula(text: &str, vocab: &dyn Vocabulary) -> Result<Formula, TextError> {
    let mut pairs = Grammar::parse(Rule::formula_text, text).map_err(|e| pest_error(e, "formula"))?;
    let top = pairs.next().and_then(|p| p.into_inner().next());
    let Some(f) = top else {
        return Err(TextError::new(0..text.len().max(1), ErrorKind::Syntax, "empty formula")
            .expected("a formula such as `always norm(robot.wrench.force) <= 40 N`"));
    };
    let mut cx = Lower { vocab, depth: 0 };
    let lowered = cx.lower(f)?;
    cx.to_formula(lowered, 0..text.len())
}

#[derive(Clone, Debug)]
enum Kind {
    Number,
    Vector(String),
    EnumSig(String, Vec<String>),
    Indicator,
    Point(String),
    Label(String),
}

#[derive(Clone, Debug)]
struct Typed {
    expr: Expr,
    dim: DimInfo,
    kind: Kind,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum DimInfo {
    Known(Dim),
    Bare,
    Unknown,
}

enum Lowered {
    Expr(Typed),
    Formula(Formula),
}

struct Lower<'a> {
    vocab: &'a dyn Vocabulary,
    depth: usize,
}

fn range(p: &Pair<Rule>) -> std::ops::Range<usize> {
    p.as_span().start()..p.as_span().end()
}

fn dim_text(d: DimInfo) -> String {
    match d {
        DimInfo::Known(d) => d.describe(),
        _ => "a plain number".into(),
    }
}

impl Lower<'_> {
    fn lower(&mut self, p: Pair<Rule>) -> Result<Lowered, TextError> {
        self.depth += 1;
        if self.depth > MAX_NESTING * 16 {
            return Err(
                TextError::new(range(&p), ErrorKind::Limit, "the formula is nested too deeply").help(format!(
                    "split it; at most {MAX_NESTING} levels of parentheses are allowed"
                )),
            );
        }
        let r = self.lower_inner(p);
        self.depth -= 1;
        r
    }

    fn lower_inner(&mut self, p: Pair<Rule>) -> Result<Lowered, TextError> {
        let rg = range(&p);
        match p.as_rule() {
            Rule::formula | Rule::atom => {
                let inner = p.into_inner().next().ok_or_else(|| internal(&rg))?;
                self.lower(inner)
            }
            Rule::iff_f | Rule::or_f | Rule::and_f => {
                let mut it = p.into_inner();
                let first = it.next().ok_or_else(|| internal(&rg))?;
                let first_rg = range(&first);
                let mut acc = self.lower(first)?;
                while let Some(op) = it.next() {
                    let rhs_p = it.next().ok_or_else(|| internal(&rg))?;
                    let rhs_rg = range(&rhs_p);
                    let rhs = self.lower(rhs_p)?;
                    let a = Box::new(self.to_formula(acc, first_rg.clone())?);
                    let b = Box::new(self.to_formula(rhs, rhs_rg)?);
                    acc = Lowered::Formula(match op.as_rule() {
                        Rule::kw_iff => Formula::Iff(a, b),
                        Rule::kw_or => Formula::Or(a, b),
                        _ => Formula::And(a, b),
                    });
                }
                Ok(acc)
            }
            Rule::implies_f => {
                let mut it = p.into_inner();
                let a_p = it.next().ok_or_else(|| internal(&rg))?;
                let a_rg = range(&a_p);
                let a = self.lower(a_p)?;
                match (it.next(), it.next()) {
                    (Some(_), Some(b_p)) => {
                        let b_rg = range(&b_p);
                        let b = self.lower(b_p)?;
                        Ok(Lowered::Formula(Formula::Implies(
                            Box::new(self.to_formula(a, a_rg)?),
                            Box::new(self.to_formula(b, b_rg)?),
                        )))
                    }
                    _ => Ok(a),
                }
            }
            Rule::binary_f => {
                let mut it = p.into_inner();
                let a_p = it.next().ok_or_else(|| internal(&rg))?;
                let a_rg = range(&a_p);
                let a = self.lower(a_p)?;
                let Some(op) = it.next() else { return Ok(a) };
                let mut next = it.next().ok_or_else(|| internal(&rg))?;
                let mut iv = None;
                if next.as_rule() == Rule::interval {
                    iv = Some(self.interval(next)?);
                    next = it.next().ok_or_else(|| internal(&rg))?;
                }
                let b_rg = range(&next);
                let b = self.lower(next)?;
                let a = Box::new(self.to_formula(a, a_rg)?);
                let b = Box::new(self.to_formula(b, b_rg)?);
                Ok(Lowered::Formula(if op.as_rule() == Rule::kw_until {
                    Formula::Until(iv, a, b)
                } else {
                    Formula::Since(iv, a, b)
                }))
            }
            Rule::unary_f => {
                let mut it = p.into_inner();
                let first = it.next().ok_or_else(|| internal(&rg))?;
                match first.as_rule() {
                    Rule::comparison => self.lower(first),
                    Rule::kw_not => {
                        let x = it.next().ok_or_else(|| internal(&rg))?;
                        let xr = range(&x);
                        let f = self.lower(x)?;
                        Ok(Lowered::Formula(Formula::Not(Box::new(self.to_formula(f, xr)?))))
                    }
                    Rule::temporal_op => {
                        let word = first.as_str().to_string();
                        let mut next = it.next().ok_or_else(|| internal(&rg))?;
                        let mut iv = None;
                        if next.as_rule() == Rule::interval {
                            iv = Some(self.interval(next)?);
                            next = it.next().ok_or_else(|| internal(&rg))?;
                        }
                        let xr = range(&next);
                        let f = self.lower(next)?;
                        let f = Box::new(self.to_formula(f, xr)?);
                        Ok(Lowered::Formula(match word.as_str() {
                            "always" => Formula::Always(iv, f),
                            "eventually" => Formula::Eventually(iv, f),
                            "once" => Formula::Once(iv, f),
                            _ => Formula::Historically(iv, f),
                        }))
                    }
                    Rule::step_op => {
                        let word = first.as_str().to_string();
                        let x = it.next().ok_or_else(|| internal(&rg))?;
                        let xr = range(&x);
                        let f = self.lower(x)?;
                        let f = Box::new(self.to_formula(f, xr)?);
                        Ok(Lowered::Formula(match word.as_str() {
                            "rise" => Formula::Rise(f),
                            "fall" => Formula::Fall(f),
                            "prev" => Formula::Prev(f),
                            _ => Formula::Next(f),
                        }))
                    }
                    _ => Err(internal(&rg)),
                }
            }
            Rule::comparison => {
                let mut it = p.into_inner();
                let a_p = it.next().ok_or_else(|| internal(&rg))?;
                let a_rg = range(&a_p);
                let a = self.lower(a_p)?;
                let Some(op) = it.next() else { return Ok(a) };
                let b_p = it.next().ok_or_else(|| internal(&rg))?;
                let b_rg = range(&b_p);
                let b = self.lower(b_p)?;
                let a = self.to_expr(a, a_rg.clone())?;
                let b = self.to_expr(b, b_rg.clone())?;
                self.compare(a, op.as_str(), b, a_rg, b_rg, rg).map(Lowered::Formula)
            }
            Rule::arith | Rule::term => {
                let mut it = p.into_inner();
                let first = it.next().ok_or_else(|| internal(&rg))?;
                let first_rg = range(&first);
                let mut acc = self.lower(first)?;
                let mut acc_rg = first_rg;
                while let Some(op) = it.next() {
                    let rhs_p = it.next().ok_or_else(|| internal(&rg))?;
                    let rhs_rg = range(&rhs_p);
                    let rhs = self.lower(rhs_p)?;
                    let a = self.number(self.to_expr(acc, acc_rg.clone())?, &acc_rg)?;
                    let b = self.number(self.to_expr(rhs, rhs_rg.clone())?, &rhs_rg)?;
                    let whole = acc_rg.start..rhs_rg.end;
                    let t = match op.as_str() {
                        "+" | "-" => {
                            let dim = self.same_dim(a.dim, b.dim, &whole, "add")?;
                            let e = if op.as_str() == "+" {
                                Expr::Add(Box::new(a.expr), Box::new(b.expr))
                            } else {
                                Expr::Sub(Box::new(a.expr), Box::new(b.expr))
                            };
                            Typed {
                                expr: e,
                                dim,
                                kind: Kind::Number,
                            }
                        }
                        "*" => Typed {
                            dim: mul_dim(a.dim, b.dim, false),
                            expr: Expr::Mul(Box::new(a.expr), Box::new(b.expr)),
                            kind: Kind::Number,
                        },
                        _ => Typed {
                            dim: mul_dim(a.dim, b.dim, true),
                            expr: Expr::Div(Box::new(a.expr), Box::new(b.expr)),
                            kind: Kind::Number,
                        },
                    };
                    acc = Lowered::Expr(t);
                    acc_rg = whole;
                }
                Ok(acc)
            }
            Rule::factor => {
                let mut it = p.into_inner();
                let first = it.next().ok_or_else(|| internal(&rg))?;
                if first.as_rule() == Rule::neg {
                    let x = it.next().ok_or_else(|| internal(&rg))?;
                    let xr = range(&x);
                    let l = self.lower(x)?;
                    let t = self.number(self.to_expr(l, xr.clone())?, &xr)?;
                    Ok(Lowered::Expr(Typed {
                        expr: Expr::Neg(Box::new(t.expr)),
                        dim: t.dim,
                        kind: Kind::Number,
                    }))
                } else {
                    self.lower(first)
                }
            }
            Rule::quantity => {
                let q = quantity(p)?;
                Ok(Lowered::Expr(Typed {
                    expr: Expr::Const(q.si),
                    dim: q.dim.map(DimInfo::Known).unwrap_or(DimInfo::Bare),
                    kind: Kind::Number,
                }))
            }
            Rule::kw_true => Ok(Lowered::Formula(Formula::Bool(true))),
            Rule::kw_false => Ok(Lowered::Formula(Formula::Bool(false))),
            Rule::signal => self.signal(p.as_str(), rg),
            Rule::call => self.call(p),
            _ => Err(internal(&rg)),
        }
    }

    fn signal(&mut self, name: &str, rg: std::ops::Range<usize>) -> Result<Lowered, TextError> {
        let typed = |expr, dim, kind| Ok(Lowered::Expr(Typed { expr, dim, kind }));
        if let Some(info) = self.vocab.signal(name) {
            return match info {
                NameInfo::Scalar(d) => typed(
                    Expr::Column(name.into()),
                    d.map(DimInfo::Known).unwrap_or(DimInfo::Unknown),
                    Kind::Number,
                ),
                NameInfo::Vector(d) => typed(Expr::Norm(name.into()), DimInfo::Known(d), Kind::Vector(name.into())),
                NameInfo::Enum(labels) => typed(
                    Expr::Column(name.into()),
                    DimInfo::Known(Dim::NONE),
                    Kind::EnumSig(name.into(), labels),
                ),
                NameInfo::Indicator => typed(Expr::Column(name.into()), DimInfo::Known(Dim::NONE), Kind::Indicator),
            };
        }
        if let Some((base, comp)) = name.rsplit_once('.')
            && COMPONENTS.contains(&comp)
            && let Some(NameInfo::Vector(d)) = self.vocab.signal(base)
        {
            return typed(Expr::Column(name.into()), DimInfo::Known(d), Kind::Number);
        }
        if self.vocab.is_point(name) {
            return typed(Expr::Const(0.0), DimInfo::Known(Dim::LENGTH), Kind::Point(name.into()));
        }
        // Possibly an enum label; resolved by the comparison, or reported there.
        if !name.contains('.') {
            return typed(Expr::Const(0.0), DimInfo::Bare, Kind::Label(name.into()));
        }
        Err(self.unknown_signal(name, rg))
    }

    fn unknown_signal(&self, name: &str, rg: std::ops::Range<usize>) -> TextError {
        let names = self.vocab.signal_names();
        let err = TextError::new(rg, ErrorKind::UnknownSignal, format!("unknown signal `{name}`"))
            .expected("a signal such as object.pose, human.force, robot.wrench.force, robot.role");
        let mut all: Vec<String> = names.clone();
        for n in &names {
            if let Some(NameInfo::Vector(_)) = self.vocab.signal(n) {
                for c in COMPONENTS {
                    all.push(format!("{n}.{c}"));
                }
            }
        }
        match did_you_mean(name, all.iter().map(String::as_str)) {
            Some(s) => err.help(format!("did you mean `{s}`?")),
            None => err.help("`dyad explain FILE` lists the signals this scenario publishes"),
        }
    }

    fn call(&mut self, p: Pair<Rule>) -> Result<Lowered, TextError> {
        let rg = range(&p);
        let mut it = p.into_inner();
        let name = it.next().ok_or_else(|| internal(&rg))?.as_str().to_string();
        let mut args = Vec::new();
        for a in it {
            let ar = range(&a);
            let l = self.lower(a)?;
            args.push((self.to_expr(l, ar.clone())?, ar));
        }
        let arity = |n: usize| -> Result<(), TextError> {
            if args.len() == n {
                Ok(())
            } else {
                Err(TextError::new(
                    rg.clone(),
                    ErrorKind::Syntax,
                    format!(
                        "`{name}` takes {n} argument{}, found {}",
                        if n == 1 { "" } else { "s" },
                        args.len()
                    ),
                ))
            }
        };
        let out = |expr, dim| {
            Ok(Lowered::Expr(Typed {
                expr,
                dim,
                kind: Kind::Number,
            }))
        };
        match name.as_str() {
            "abs" => {
                arity(1)?;
                let (a, ar) = args.remove(0);
                let a = self.number(a, &ar)?;
                out(Expr::Abs(Box::new(a.expr)), a.dim)
            }
            "norm" => {
                arity(1)?;
                let (a, ar) = args.remove(0);
                match a.kind {
                    Kind::Vector(v) => out(Expr::Norm(v), a.dim),
                    Kind::Number => out(Expr::Abs(Box::new(a.expr)), a.dim),
                    _ => Err(TextError::new(ar, ErrorKind::WrongType, "`norm` takes a vector signal")
                        .expected("a vector signal such as human.force")),
                }
            }
            "min" | "max" => {
                if args.len() < 2 {
                    return Err(TextError::new(
                        rg.clone(),
                        ErrorKind::Syntax,
                        format!("`{name}` takes two or more arguments"),
                    ));
                }
                let mut dim = DimInfo::Bare;
                let mut es = Vec::new();
                for (a, ar) in args {
                    let a = self.number(a, &ar)?;
                    dim = self.same_dim(dim, a.dim, &rg, "combine")?;
                    es.push(a.expr);
                }
                out(if name == "min" { Expr::Min(es) } else { Expr::Max(es) }, dim)
            }
            "dist" => {
                arity(2)?;
                let mut names = Vec::new();
                for (a, ar) in &args {
                    match &a.kind {
                        Kind::Point(n) => names.push(n.clone()),
                        // A body whose position is itself a signal (human.hand).
                        Kind::Vector(v) if BODIES.iter().any(|(b, _)| b == v) => names.push(v.clone()),
                        _ => {
                            return Err(self.not_point(a, ar.clone()));
                        }
                    }
                }
                out(
                    Expr::Column(format!("dist({},{})", names[0], names[1])),
                    DimInfo::Known(Dim::LENGTH),
                )
            }
            "clearance" => {
                arity(1)?;
                let (a, ar) = &args[0];
                match &a.kind {
                    Kind::Point(n) if self.vocab.is_body(n) => {
                        out(Expr::Column(format!("clearance({n})")), DimInfo::Known(Dim::LENGTH))
                    }
                    _ => Err(
                        TextError::new(ar.clone(), ErrorKind::UndefinedName, "`clearance` takes a body")
                            .expected("`object`"),
                    ),
                }
            }
            _ => Err(internal(&rg)),
        }
    }

    fn not_point(&self, a: &Typed, ar: std::ops::Range<usize>) -> TextError {
        let found = match &a.kind {
            Kind::Label(n) => n.clone(),
            _ => "this".into(),
        };
        let err = TextError::new(
            ar,
            ErrorKind::UndefinedName,
            format!("`{found}` is not a body or target"),
        )
        .expected("object, robot.ee, human.hand or a target of `environment.targets`");
        let names = self.vocab.point_names();
        match did_you_mean(&found, names.iter().map(String::as_str)) {
            Some(s) => err.help(format!("did you mean `{s}`?")),
            None => err.help("define the target under `environment.targets`"),
        }
    }

    fn interval(&mut self, p: Pair<Rule>) -> Result<Interval, TextError> {
        let rg = range(&p);
        let mut it = p.into_inner();
        let (Some(a), Some(b)) = (it.next(), it.next()) else {
            return Err(internal(&rg));
        };
        let a = quantity(a)?;
        let b = quantity(b)?;
        for q in [&a, &b] {
            if let Some(d) = q.dim
                && d != Dim::TIME
            {
                return Err(
                    TextError::new(q.start..q.end, ErrorKind::WrongDimension, "interval bounds are times")
                        .expected("a time such as 1.5 s or 150 ms"),
                );
            }
        }
        if a.si < 0.0 {
            return Err(
                TextError::new(rg, ErrorKind::BadInterval, "interval bounds must not be negative")
                    .help("write [0 s, b] to start now"),
            );
        }
        if a.si > b.si {
            return Err(TextError::new(
                rg,
                ErrorKind::BadInterval,
                format!("interval [{}, {}] has a > b", a.si, b.si),
            )
            .help("write the smaller bound first"));
        }
        Ok(Interval { lo: a.si, hi: b.si })
    }

    fn to_expr(&self, l: Lowered, rg: std::ops::Range<usize>) -> Result<Typed, TextError> {
        match l {
            Lowered::Expr(t) => Ok(t),
            Lowered::Formula(_) => {
                Err(
                    TextError::new(rg, ErrorKind::WrongType, "a formula cannot be used as a number")
                        .help("compare numbers, combine formulas with and/or"),
                )
            }
        }
    }

    fn number(&self, t: Typed, rg: &std::ops::Range<usize>) -> Result<Typed, TextError> {
        match &t.kind {
            Kind::Number => Ok(t),
            Kind::Vector(v) => Err(
                TextError::new(rg.clone(), ErrorKind::WrongType, format!("`{v}` is a vector"))
                    .help(format!("use norm({v}) or a component such as {v}.x")),
            ),
            Kind::EnumSig(n, _) => {
                Err(
                    TextError::new(rg.clone(), ErrorKind::WrongType, format!("`{n}` is not a number"))
                        .help(format!("compare it with a label: `{n} == …`")),
                )
            }
            Kind::Indicator => Ok(t),
            Kind::Point(n) => Err(TextError::new(
                rg.clone(),
                ErrorKind::WrongType,
                format!("`{n}` is a place, not a number"),
            )
            .help(format!("use dist({n}, …)"))),
            Kind::Label(n) => Err(self.unknown_signal(n, rg.clone())),
        }
    }

    fn to_formula(&self, l: Lowered, rg: std::ops::Range<usize>) -> Result<Formula, TextError> {
        match l {
            Lowered::Formula(f) => Ok(f),
            Lowered::Expr(t) => match t.kind {
                Kind::Indicator => Ok(Formula::Indicator(t.expr)),
                Kind::Label(n) => Err(self.unknown_signal(&n, rg)),
                _ => Err(TextError::new(rg, ErrorKind::WrongType, "a number is not a formula")
                    .help("compare it, e.g. `norm(human.force) <= 60 N`")),
            },
        }
    }

    fn same_dim(&self, a: DimInfo, b: DimInfo, rg: &std::ops::Range<usize>, verb: &str) -> Result<DimInfo, TextError> {
        match (a, b) {
            (DimInfo::Known(x), DimInfo::Known(y)) if x != y => Err(TextError::new(
                rg.clone(),
                ErrorKind::WrongDimension,
                format!("cannot {verb} {} and {}", dim_text(a), dim_text(b)),
            )
            .help("both sides must have the same unit")),
            (DimInfo::Known(x), _) | (_, DimInfo::Known(x)) => Ok(DimInfo::Known(x)),
            (DimInfo::Unknown, _) | (_, DimInfo::Unknown) => Ok(DimInfo::Unknown),
            _ => Ok(DimInfo::Bare),
        }
    }

    fn compare(
        &self,
        a: Typed,
        op: &str,
        b: Typed,
        a_rg: std::ops::Range<usize>,
        b_rg: std::ops::Range<usize>,
        rg: std::ops::Range<usize>,
    ) -> Result<Formula, TextError> {
        // Enum comparisons: `robot.role == follower`, either way round.
        let (enum_side, label_side) = match (&a.kind, &b.kind) {
            (Kind::EnumSig(..), _) => (Some((&a, a_rg.clone())), Some((&b, b_rg.clone()))),
            (_, Kind::EnumSig(..)) => (Some((&b, b_rg.clone())), Some((&a, a_rg.clone()))),
            _ => (None, None),
        };
        if let (Some((e, _)), Some((l, l_rg))) = (enum_side, label_side) {
            let Kind::EnumSig(column, labels) = &e.kind else {
                return Err(internal(&rg));
            };
            if op != "==" && op != "!=" {
                return Err(TextError::new(
                    rg,
                    ErrorKind::WrongType,
                    format!("`{column}` can only be compared with == or !="),
                )
                .help(format!("labels: {}", labels.join(", "))));
            }
            let label = match &l.kind {
                Kind::Label(n) | Kind::Point(n) => n.clone(),
                _ => {
                    return Err(
                        TextError::new(l_rg, ErrorKind::WrongType, format!("compare `{column}` with a label"))
                            .expected(labels.join(", ")),
                    );
                }
            };
            let Some(index) = labels.iter().position(|x| *x == label) else {
                let err = TextError::new(
                    l_rg,
                    ErrorKind::UndefinedName,
                    format!("`{label}` is not a label of `{column}`"),
                )
                .expected(labels.join(", "));
                return Err(match did_you_mean(&label, labels.iter().map(String::as_str)) {
                    Some(s) => err.help(format!("did you mean `{s}`?")),
                    None => err,
                });
            };
            let ind = Formula::Indicator(Expr::EnumIs {
                column: column.clone(),
                index: index as u32,
                label,
            });
            return Ok(if op == "==" { ind } else { Formula::Not(Box::new(ind)) });
        }
        let a = self.number(a, &a_rg)?;
        let b = self.number(b, &b_rg)?;
        self.same_dim(a.dim, b.dim, &rg, "compare")?;
        let op = match op {
            "<" => CmpOp::Lt,
            "<=" => CmpOp::Le,
            ">" => CmpOp::Gt,
            ">=" => CmpOp::Ge,
            "==" => CmpOp::Eq,
            _ => CmpOp::Ne,
        };
        Ok(Formula::Cmp {
            lhs: a.expr,
            op,
            rhs: b.expr,
        })
    }
}

fn mul_dim(a: DimInfo, b: DimInfo, div: bool) -> DimInfo {
    match (a, b) {
        (DimInfo::Unknown, _) | (_, DimInfo::Unknown) => DimInfo::Unknown,
        (DimInfo::Bare, DimInfo::Bare) => DimInfo::Bare,
        (x, y) => {
            let k = |d: DimInfo| match d {
                DimInfo::Known(d) => d,
                _ => Dim::NONE,
            };
            DimInfo::Known(if div { k(x).per(k(y)) } else { k(x).times(k(y)) })
        }
    }
}

fn internal(rg: &std::ops::Range<usize>) -> TextError {
    TextError::new(rg.clone(), ErrorKind::Internal, "unexpected parse tree")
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

    /// Every column the formula reads (vectors as their three components).
    pub fn columns(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        self.visit_exprs(&mut |e| e.columns_into(&mut out));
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

    /// Robustness of a non-temporal formula at one instant, reading columns through `get`.
    /// Temporal operators are not defined at an instant and give NaN (callers check
    /// [`Formula::is_temporal`] first).
    pub fn robustness_now(&self, get: &dyn Fn(&str) -> f64) -> f64 {
        use Formula::*;
        match self {
            Bool(b) => {
                if *b {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                }
            }
            Cmp { lhs, op, rhs } => cmp_robustness(lhs.eval(get), *op, rhs.eval(get)),
            Indicator(e) => e.eval(get) - 0.5,
            Not(a) => -a.robustness_now(get),
            And(a, b) => a.robustness_now(get).min(b.robustness_now(get)),
            Or(a, b) => a.robustness_now(get).max(b.robustness_now(get)),
            Implies(a, b) => (-a.robustness_now(get)).max(b.robustness_now(get)),
            Iff(a, b) => iff(a.robustness_now(get), b.robustness_now(get)),
            _ => f64::NAN,
        }
    }
}

/// Robustness of `a iff b`: −|a − b| (RTAMT), and −0 when both are the same infinity
/// (where the difference would be NaN).
pub fn iff(a: f64, b: f64) -> f64 {
    if a == b { -0.0 } else { -(a - b).abs() }
}

/// Robustness of `a op b` (DESIGN.md / notes/stl.md §2).
pub fn cmp_robustness(a: f64, op: CmpOp, b: f64) -> f64 {
    match op {
        CmpOp::Lt | CmpOp::Le => b - a,
        CmpOp::Gt | CmpOp::Ge => a - b,
        CmpOp::Eq => -(a - b).abs(),
        CmpOp::Ne => (a - b).abs(),
    }
}

impl Expr {
    fn columns_into(&self, out: &mut BTreeSet<String>) {
        match self {
            Expr::Const(_) => {}
            Expr::Column(c) | Expr::EnumIs { column: c, .. } => {
                out.insert(c.clone());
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

    /// Value at one instant, reading columns through `get`.
    pub fn eval(&self, get: &dyn Fn(&str) -> f64) -> f64 {
        match self {
            Expr::Const(c) => *c,
            Expr::Column(c) => get(c),
            Expr::EnumIs { column, index, .. } => {
                if get(column) == *index as f64 {
                    1.0
                } else {
                    0.0
                }
            }
            Expr::Neg(a) => -a.eval(get),
            Expr::Add(a, b) => a.eval(get) + b.eval(get),
            Expr::Sub(a, b) => a.eval(get) - b.eval(get),
            Expr::Mul(a, b) => a.eval(get) * b.eval(get),
            Expr::Div(a, b) => a.eval(get) / b.eval(get),
            Expr::Abs(a) => a.eval(get).abs(),
            Expr::Norm(v) => {
                let x = get(&format!("{v}.x"));
                let y = get(&format!("{v}.y"));
                let z = get(&format!("{v}.z"));
                (x * x + y * y + z * z).sqrt()
            }
            Expr::Min(v) => v.iter().map(|e| e.eval(get)).fold(f64::INFINITY, f64::min),
            Expr::Max(v) => v.iter().map(|e| e.eval(get)).fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Const(c) => write!(f, "{c}"),
            Expr::Column(c) => {
                // Derived columns print as the call they came from.
                if let Some(args) = c.strip_prefix("dist(") {
                    write!(f, "dist({}", args.replace(',', ", "))
                } else {
                    f.write_str(c)
                }
            }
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
