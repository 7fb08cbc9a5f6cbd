//! The validation context: where every value was written, the problems found so far, and
//! the readers of scalars (rules 2–4), names, formulas and identifiers that report them.

use super::kinds::{RawVec3, Scalar};
use crate::diag::{Diagnostic, ErrorKind};
use crate::formula::{Formula, ScenarioVocabulary, parse_formula};
use crate::params::Field;
use crate::parse::{NameSyntax, ScalarSyntax, TextError, parse_name, parse_scalar};
use crate::source::Span;
use crate::spans::SpanIndex;
use crate::units::Dim;
use crate::values::*;

/// Largest length of any list in a scenario.
pub const MAX_LIST: usize = 1000;

/// Validation state: the span index and the problems found so far.
pub struct Cx<'a> {
    pub(crate) spans: &'a SpanIndex,
    pub(crate) sources: &'a crate::source::SourceMap,
    pub(crate) diags: Vec<Diagnostic>,
}

impl Cx<'_> {
    pub(crate) fn span(&self, path: &str) -> Span {
        self.spans.get(path)
    }

    pub(crate) fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    fn text_error(&mut self, path: &str, quoted_offset: usize, e: TextError) {
        let base = self.span(path);
        let span = base.sub(e.range.start + quoted_offset, e.range.len());
        let mut d = Diagnostic::new(e.kind, span, e.message);
        d.expected = e.expected;
        d.help = e.help;
        self.push(d);
    }

    /// Reads a scalar field (rules 2–4). Returns a usable placeholder after an error so that
    /// validation goes on and reports every problem.
    pub fn num(&mut self, path: &str, raw: Option<&Scalar>, field: &Field, what: &str) -> Num {
        let span = self.span(path);
        let Some(raw) = raw else {
            return match field.default {
                Some(d) => Num::fixed(d, field.dim, span),
                None => {
                    self.push(
                        Diagnostic::new(ErrorKind::MissingKey, span, format!("{what} is missing"))
                            .expected(field.dim.describe()),
                    );
                    Num::fixed(field.lo.max(1.0).min(field.hi), field.dim, span)
                }
            };
        };
        let placeholder = Num::fixed(
            field.default.unwrap_or(field.hi.min(1.0).max(field.lo)),
            field.dim,
            span,
        );
        let (text, offset) = match raw {
            Scalar::Number(v) => {
                if !v.is_finite() {
                    self.push(
                        Diagnostic::new(
                            ErrorKind::NotFinite,
                            span,
                            format!("{what} is {v}, not a finite number"),
                        )
                        .help("every value must be finite"),
                    );
                    return placeholder;
                }
                let n = Num::fixed(*v, field.dim, span);
                return if self.check_range(&n, field, what, span) {
                    n
                } else {
                    placeholder
                };
            }
            Scalar::Text(t) => (t.as_str(), quote_offset(self, path)),
        };
        let syn = match parse_scalar(text) {
            Ok(s) => s,
            Err(e) => {
                self.text_error(path, offset, e);
                return placeholder;
            }
        };
        let num = match syn {
            ScalarSyntax::Quantity(q) => {
                if !self.check_dim(q.dim, field, what, span.sub(offset + q.start, q.end - q.start)) {
                    return placeholder;
                }
                Num::fixed(q.si, field.dim, span)
            }
            ScalarSyntax::Distribution { name, args } => {
                for q in &args {
                    if !self.check_dim(q.dim, field, what, span.sub(offset + q.start, q.end - q.start)) {
                        return placeholder;
                    }
                }
                match self.distribution(&name, &args, field, what, span) {
                    Some(d) => Num {
                        param: Param::Dist(d),
                        dim: field.dim,
                        span,
                    },
                    None => return placeholder,
                }
            }
        };
        if self.check_range(&num, field, what, span) {
            num
        } else {
            placeholder
        }
    }

    fn check_dim(&mut self, found: Option<Dim>, field: &Field, what: &str, span: Span) -> bool {
        match found {
            Some(d) if d != field.dim => {
                self.push(
                    Diagnostic::new(
                        ErrorKind::WrongDimension,
                        span,
                        format!("{what} must be {}, found {}", field.dim.describe(), d.describe()),
                    )
                    .expected(format!("a value in {}", display_unit(field.dim)))
                    .help(format!("write the value in {}", display_unit(field.dim))),
                );
                false
            }
            _ => true,
        }
    }

    fn distribution(
        &mut self,
        name: &str,
        args: &[crate::parse::Quantity],
        field: &Field,
        what: &str,
        span: Span,
    ) -> Option<Dist> {
        let bad = |cx: &mut Self, msg: String, help: &str| {
            cx.push(Diagnostic::new(ErrorKind::BadDistribution, span, msg).help(help.to_string()));
            None
        };
        let v: Vec<f64> = args.iter().map(|q| q.si).collect();
        let q = |x: f64| fmt_quantity(x, field.dim);
        let d = match (name, v.len()) {
            ("uniform", 2) => {
                if v[0] > v[1] {
                    return bad(
                        self,
                        format!("uniform({}, {}) has low > high", q(v[0]), q(v[1])),
                        "write the smaller bound first",
                    );
                }
                Dist::Uniform { lo: v[0], hi: v[1] }
            }
            ("normal", 2) => {
                if v[1] <= 0.0 {
                    return bad(
                        self,
                        format!("normal({}, {}) needs sigma > 0", q(v[0]), q(v[1])),
                        "give a positive standard deviation",
                    );
                }
                Dist::Normal { mu: v[0], sigma: v[1] }
            }
            ("choice", n) if (1..=MAX_LIST).contains(&n) => Dist::Choice(v.clone()),
            ("choice", _) => {
                return bad(
                    self,
                    "choice(…) needs between 1 and 1000 values".into(),
                    "list the values",
                );
            }
            ("grid", 3) => {
                let n = v[2];
                if args[2].dim.is_some() || !(2.0..=10_000.0).contains(&n) || n.fract() != 0.0 {
                    return bad(
                        self,
                        format!("grid(lo, hi, n) needs a plain integer 2 ≤ n ≤ 10000, found {n}"),
                        "e.g. grid(10 N, 40 N, 4)",
                    );
                }
                if v[0] > v[1] {
                    return bad(
                        self,
                        format!("grid({}, {}, n) has low > high", q(v[0]), q(v[1])),
                        "write the smaller bound first",
                    );
                }
                Dist::Grid {
                    lo: v[0],
                    hi: v[1],
                    n: n as u32,
                }
            }
            ("uniform" | "normal", _) => {
                return bad(
                    self,
                    format!("{name} takes two arguments"),
                    "e.g. uniform(100 ms, 300 ms)",
                );
            }
            ("grid", _) => {
                return bad(
                    self,
                    "grid takes three arguments (lo, hi, n)".into(),
                    "e.g. grid(10 N, 40 N, 4)",
                );
            }
            _ => {
                return bad(
                    self,
                    format!("unknown distribution `{name}`"),
                    "use uniform, normal, choice or grid",
                );
            }
        };
        if field.integer {
            let ok = match &d {
                Dist::Choice(v) => v.iter().all(|x| x.fract() == 0.0),
                Dist::Grid { .. } => (0..d.discrete_len()).all(|i| d.discrete_value(i).fract() == 0.0),
                _ => false,
            };
            if !ok {
                self.push(
                    Diagnostic::new(ErrorKind::BadDistribution, span, format!("{what} is a whole number"))
                        .help("use choice(…) or grid(…) with integer points"),
                );
                return None;
            }
        }
        Some(d)
    }

    fn check_range(&mut self, n: &Num, field: &Field, what: &str, span: Span) -> bool {
        let (lo, hi) = match &n.param {
            Param::Fixed(v) => (*v, *v),
            Param::Dist(d) => d.support(),
        };
        let lo_ok = if field.lo_open { lo > field.lo } else { lo >= field.lo };
        let ok = lo_ok && hi <= field.hi;
        if !ok {
            let unit = display_unit(field.dim);
            let open = if field.lo_open { "(" } else { "[" };
            let range = format!("{open}{}, {}] {unit}", fmt_num(field.lo), fmt_num(field.hi));
            let found = if lo == hi {
                fmt_quantity(lo, field.dim)
            } else {
                format!("values from {} to {}", fmt_num(lo), fmt_quantity(hi, field.dim))
            };
            let limit_kind = if field.lo <= 0.0 && field.lo_open && lo <= 0.0 {
                "must be positive"
            } else {
                "is out of range"
            };
            self.push(
                Diagnostic::new(ErrorKind::OutOfRange, span, format!("{what} {limit_kind}: {found}"))
                    .expected(format!("a value in {range}")),
            );
            return false;
        }
        if field.integer
            && let Param::Fixed(v) = n.param
            && v.fract() != 0.0
        {
            self.push(Diagnostic::new(
                ErrorKind::OutOfRange,
                span,
                format!("{what} must be a whole number, found {}", fmt_num(v)),
            ));
            return false;
        }
        true
    }

    pub(crate) fn vec3(
        &mut self,
        path: &str,
        raw: Option<&RawVec3>,
        field: &Field,
        what: &str,
        default: [f64; 3],
    ) -> Vec3 {
        let span = self.span(path);
        match raw {
            Some(v) => [0, 1, 2].map(|i| self.num(&format!("{path}[{i}]"), Some(&v[i]), field, what)),
            None => default.map(|d| Num::fixed(d, field.dim, span)),
        }
    }

    pub(crate) fn name(&mut self, path: &str, text: &str, defined: &[String], what: &str) -> Name {
        let span = self.span(path);
        let offset = quote_offset(self, path);
        let syn = match parse_name(text) {
            Ok(s) => s,
            Err(e) => {
                self.text_error(path, offset, e);
                return Name {
                    param: NameParam::Fixed(text.to_string()),
                    span,
                };
            }
        };
        let check = |cx: &mut Self, n: &str, r: &std::ops::Range<usize>| {
            if !defined.iter().any(|d| d == n) {
                let d = Diagnostic::new(
                    ErrorKind::UndefinedName,
                    span.sub(offset + r.start, r.len()),
                    format!("{what} `{n}` is not defined"),
                )
                .expected(if defined.is_empty() {
                    "a name defined under environment.targets (there are none)".to_string()
                } else {
                    format!("one of {}", defined.join(", "))
                });
                let d = d.suggest(n, defined.iter().map(String::as_str));
                cx.push(if d.help.is_none() {
                    d.help("define it under environment.targets")
                } else {
                    d
                });
            }
        };
        match syn {
            NameSyntax::Name(n, r) => {
                check(self, &n, &r);
                Name {
                    param: NameParam::Fixed(n),
                    span,
                }
            }
            NameSyntax::Choice(v) => {
                for (n, r) in &v {
                    check(self, n, r);
                }
                Name {
                    param: NameParam::Choice(v.into_iter().map(|(n, _)| n).collect()),
                    span,
                }
            }
        }
    }

    pub(crate) fn formula(&mut self, path: &str, text: &str, vocab: &ScenarioVocabulary) -> Option<Formula> {
        let offset = quote_offset(self, path);
        match parse_formula(text, vocab) {
            Ok(f) => Some(f),
            Err(e) => {
                self.text_error(path, offset, e);
                None
            }
        }
    }

    pub(crate) fn ident(&mut self, path: &str, name: &str, what: &str) {
        let ok = !name.is_empty()
            && name.len() <= 64
            && name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !ok {
            self.push(
                Diagnostic::new(
                    ErrorKind::Syntax,
                    self.span(path),
                    format!("{what} `{name}` is not a valid name"),
                )
                .expected("1–64 letters, digits, `_` or `-`, starting with a letter"),
            );
        }
    }

    pub(crate) fn list_limit(&mut self, path: &str, len: usize, what: &str) {
        if len > MAX_LIST {
            self.push(
                Diagnostic::new(
                    ErrorKind::Limit,
                    self.span(path),
                    format!("{len} {what} is more than the limit of {MAX_LIST}"),
                )
                .help("split the scenario"),
            );
        }
    }
}

use crate::units::{fmt_num, fmt_quantity};

/// The SI unit written for a dimension, or "a plain number".
fn display_unit(d: Dim) -> String {
    if d == Dim::NONE {
        "plain numbers".into()
    } else {
        d.si_unit()
    }
}

/// 1 when the scalar at `path` is written quoted (its text starts one byte into the span).
fn quote_offset(cx: &Cx, path: &str) -> usize {
    if !cx.spans.contains(path) {
        return 0;
    }
    let s = cx.spans.get(path);
    match cx
        .sources
        .get(s.file)
        .and_then(|f| f.text.as_bytes().get(s.start as usize))
    {
        Some(b'"') | Some(b'\'') => 1,
        _ => 0,
    }
}
