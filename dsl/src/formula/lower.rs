//! From the grammar's parse tree to the typed AST: names resolved against a vocabulary,
//! dimensions checked, enum comparisons turned into indicators, size and depth bounded.

use super::ast::{CmpOp, Expr, Formula, Interval};
use super::vocabulary::{NameInfo, Vocabulary};
use crate::diag::{ErrorKind, did_you_mean};
use crate::parse::{Grammar, MAX_NESTING, Rule, TextError, pest_error, quantity};
use crate::signals::{BODIES, Body, COMPONENTS, Derived, Point};
use crate::units::Dim;
use pest::Parser;
use pest::iterators::Pair;

/// Most nodes a formula may have (operators, operands, constants and signals). Real
/// properties have tens; the bound keeps every walk over a formula short.
pub const MAX_NODES: usize = 2000;
/// Deepest a formula may nest (a flat chain `a and b and …` nests one level per term).
pub const MAX_DEPTH: usize = 200;

/// Parses and checks a formula, within [`MAX_NODES`] and [`MAX_DEPTH`].
pub fn parse_formula(text: &str, vocab: &dyn Vocabulary) -> Result<Formula, TextError> {
    let mut pairs = Grammar::parse(Rule::formula_text, text).map_err(|e| pest_error(e, "formula"))?;
    let top = pairs.next().and_then(|p| p.into_inner().next());
    let Some(f) = top else {
        return Err(TextError::new(0..text.len().max(1), ErrorKind::Syntax, "empty formula")
            .expected("a formula such as `always norm(robot.wrench.force) <= 40 N`"));
    };
    let mut cx = Lower {
        vocab,
        depth: 0,
        nodes: 0,
    };
    let lowered = cx.lower(f)?;
    let formula = cx.to_formula(lowered, 0..text.len())?;
    let depth = formula.depth();
    if depth > MAX_DEPTH {
        return Err(TextError::new(
            0..text.len().max(1),
            ErrorKind::Limit,
            format!("the formula nests {depth} levels deep, more than the limit of {MAX_DEPTH}"),
        )
        .help("split it into several properties"));
    }
    Ok(formula)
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
    /// Parse-tree nodes lowered so far: the AST has no more nodes than this.
    nodes: usize,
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
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(TextError::new(
                range(&p),
                ErrorKind::Limit,
                format!("the formula has more than {MAX_NODES} terms"),
            )
            .help("split it into several properties"));
        }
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
                let mut points = Vec::new();
                for (a, ar) in &args {
                    let name = match &a.kind {
                        Kind::Point(n) => n,
                        // A body whose position is itself a signal (human.hand).
                        Kind::Vector(v) if BODIES.iter().any(|(b, _)| b == v) => v,
                        _ => return Err(self.not_point(a, ar.clone())),
                    };
                    points.push(Body::named(name).map_or_else(|| Point::Target(name.clone()), Point::Body));
                }
                let b = points.pop().ok_or_else(|| internal(&rg))?;
                let a = points.pop().ok_or_else(|| internal(&rg))?;
                out(Expr::Derived(Derived::Dist(a, b)), DimInfo::Known(Dim::LENGTH))
            }
            "clearance" => {
                arity(1)?;
                let (a, ar) = &args[0];
                match &a.kind {
                    Kind::Point(n) if self.vocab.is_body(n) => match Body::named(n) {
                        Some(b) => out(Expr::Derived(Derived::Clearance(b)), DimInfo::Known(Dim::LENGTH)),
                        None => Err(internal(ar)),
                    },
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
