//! The pest parser for text inside YAML scalars: quantities, distributions, names.
//!
//! The grammar lives beside this module in `grammar.pest`. Formulas are lowered in
//! [`crate::formula`]; this module turns quantity and distribution text into plain values and
//! wraps pest's errors so users read "expected a unit such as N or m/s" instead of rule names.

use crate::diag::ErrorKind;
use crate::units::{self, Dim, UnitValue};
use pest::Parser;
use pest::iterators::Pair;
use std::ops::Range;

mod grammar {
    // The derive generates the `Rule` enum, one undocumented variant per grammar rule.
    #![allow(missing_docs)]
    #[derive(pest_derive::Parser)]
    #[grammar = "grammar.pest"]
    pub struct Grammar;
}
pub(crate) use grammar::{Grammar, Rule};

/// Deepest nesting of parentheses and operators a formula may have (pest's call limit guards
/// the parser itself; this bounds what we build from it).
pub const MAX_NESTING: usize = 64;

/// A problem in a piece of text, relative to the text's start.
#[derive(Clone, Debug, PartialEq)]
pub struct TextError {
    /// Byte range inside the text.
    pub range: Range<usize>,
    /// Kind.
    pub kind: ErrorKind,
    /// What was found.
    pub message: String,
    /// What was expected.
    pub expected: Option<String>,
    /// A fix.
    pub help: Option<String>,
}

impl TextError {
    pub(crate) fn new(range: Range<usize>, kind: ErrorKind, message: impl Into<String>) -> TextError {
        TextError {
            range,
            kind,
            message: message.into(),
            expected: None,
            help: None,
        }
    }
    pub(crate) fn expected(mut self, e: impl Into<String>) -> Self {
        self.expected = Some(e.into());
        self
    }
    pub(crate) fn help(mut self, h: impl Into<String>) -> Self {
        self.help = Some(h.into());
        self
    }
}

/// A number with its unit folded to SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantity {
    /// The value in SI.
    pub si: f64,
    /// The dimension of the written unit (`None` for a bare number).
    pub dim: Option<Dim>,
    /// Where it was written (in the text).
    pub start: usize,
    /// End of the text.
    pub end: usize,
}

/// A scalar as written: a quantity or a distribution of quantities.
#[derive(Clone, Debug, PartialEq)]
pub enum ScalarSyntax {
    /// `40 N`.
    Quantity(Quantity),
    /// `uniform(a, b)`, `normal(mu, sigma)`, `choice(…)`, `grid(a, b, n)`.
    Distribution {
        /// Which.
        name: String,
        /// The arguments.
        args: Vec<Quantity>,
    },
}

/// A name as written: `B` or `choice(B, E)`.
#[derive(Clone, Debug, PartialEq)]
pub enum NameSyntax {
    /// One name.
    Name(String, Range<usize>),
    /// `choice(…)` of names.
    Choice(Vec<(String, Range<usize>)>),
}

pub(crate) fn pest_error(e: pest::error::Error<Rule>, what: &str) -> TextError {
    use pest::error::{ErrorVariant, InputLocation};
    let range = match e.location {
        InputLocation::Pos(p) => p..p + 1,
        InputLocation::Span((a, b)) => a..b.max(a + 1),
    };
    let expected = match &e.variant {
        ErrorVariant::ParsingError { positives, .. } => {
            let mut words: Vec<&str> = positives.iter().filter_map(|r| rule_word(*r)).collect();
            words.sort();
            words.dedup();
            if words.is_empty() {
                None
            } else {
                Some(words.join(", or "))
            }
        }
        ErrorVariant::CustomError { message } => Some(message.clone()),
    };
    let mut err = TextError::new(range, ErrorKind::Syntax, format!("this is not a valid {what}"));
    if let Some(x) = expected {
        err = err.expected(x);
    }
    err
}

/// Words for rules in error messages (pest's `renamed_rules`).
fn rule_word(r: Rule) -> Option<&'static str> {
    Some(match r {
        Rule::number | Rule::quantity => "a number such as 40 or 0.5",
        Rule::unit | Rule::unit_word | Rule::unit_group | Rule::unit_pow => "a unit such as N or m/s",
        Rule::unit_int => "an integer exponent",
        Rule::dist_name | Rule::distribution => "a distribution such as uniform(a, b)",
        Rule::ident | Rule::signal => "a name such as object.pose",
        Rule::name_choice => "choice(A, B)",
        Rule::cmp_op => "a comparison (<=, <, >=, >, ==, !=)",
        Rule::add_op | Rule::mul_op => "an operator (+ - * /)",
        Rule::kw_and | Rule::kw_or | Rule::kw_iff | Rule::implies_op => "a connective (and, or, ->, iff)",
        Rule::kw_until | Rule::kw_since => "until or since",
        Rule::temporal_op | Rule::step_op | Rule::kw_not => "a formula",
        Rule::interval => "an interval [a, b]",
        Rule::call | Rule::func_name => "a function such as norm(…)",
        Rule::atom | Rule::factor | Rule::term | Rule::arith | Rule::comparison => "an expression",
        Rule::formula | Rule::iff_f | Rule::implies_f | Rule::or_f | Rule::and_f | Rule::binary_f | Rule::unary_f => {
            "a formula"
        }
        Rule::EOI => "the end of the text",
        _ => return None,
    })
}

/// Parses the text of a scalar field.
pub fn parse_scalar(text: &str) -> Result<ScalarSyntax, TextError> {
    let mut pairs = Grammar::parse(Rule::scalar_text, text).map_err(|e| pest_error(e, "quantity or distribution"))?;
    let top = pairs.next().and_then(|p| p.into_inner().next());
    let Some(p) = top else {
        return Err(TextError::new(0..text.len().max(1), ErrorKind::Syntax, "empty value"));
    };
    match p.as_rule() {
        Rule::quantity => Ok(ScalarSyntax::Quantity(quantity(p)?)),
        Rule::non_finite => Err(TextError::new(
            p.as_span().start()..p.as_span().end(),
            ErrorKind::NotFinite,
            format!("`{}` is not a finite number", p.as_str()),
        )
        .help("every value must be finite; remove the NaN or infinity")),
        Rule::distribution => {
            let mut inner = p.into_inner();
            let name = inner.next().map(|n| n.as_str().to_string()).unwrap_or_default();
            let args = inner.map(quantity).collect::<Result<Vec<_>, _>>()?;
            Ok(ScalarSyntax::Distribution { name, args })
        }
        _ => Err(TextError::new(
            0..text.len(),
            ErrorKind::Internal,
            "unexpected parse tree",
        )),
    }
}

/// Parses the text of a name field (`B` or `choice(B, E)`).
pub fn parse_name(text: &str) -> Result<NameSyntax, TextError> {
    let mut pairs = Grammar::parse(Rule::name_text, text).map_err(|e| pest_error(e, "name"))?;
    let Some(p) = pairs.next().and_then(|p| p.into_inner().next()) else {
        return Err(TextError::new(0..text.len().max(1), ErrorKind::Syntax, "empty name"));
    };
    let r = |p: &Pair<Rule>| p.as_span().start()..p.as_span().end();
    match p.as_rule() {
        Rule::ident => Ok(NameSyntax::Name(p.as_str().to_string(), r(&p))),
        Rule::name_choice => Ok(NameSyntax::Choice(
            p.into_inner().map(|i| (i.as_str().to_string(), r(&i))).collect(),
        )),
        _ => Err(TextError::new(
            0..text.len(),
            ErrorKind::Internal,
            "unexpected parse tree",
        )),
    }
}

/// Lowers a `quantity` pair.
pub(crate) fn quantity(p: Pair<Rule>) -> Result<Quantity, TextError> {
    let span = p.as_span();
    let mut inner = p.into_inner();
    let num = inner
        .next()
        .ok_or_else(|| TextError::new(span.start()..span.end(), ErrorKind::Internal, "no number"))?;
    let value: f64 = num.as_str().parse().map_err(|_| {
        TextError::new(
            span.start()..span.end(),
            ErrorKind::Syntax,
            format!("`{}` is not a number", num.as_str()),
        )
    })?;
    if !value.is_finite() {
        return Err(TextError::new(
            span.start()..span.end(),
            ErrorKind::NotFinite,
            format!("`{}` overflows to infinity", num.as_str()),
        )
        .help("write a finite number"));
    }
    let (scale, dim) = match inner.next() {
        Some(u) => {
            let uv = unit_value(u)?;
            (uv.scale, Some(uv.dim))
        }
        None => (1.0, None),
    };
    let si = value * scale;
    if !si.is_finite() {
        return Err(TextError::new(
            span.start()..span.end(),
            ErrorKind::NotFinite,
            "the value overflows in SI units",
        ));
    }
    Ok(Quantity {
        si,
        dim,
        start: span.start(),
        end: span.end(),
    })
}

fn unit_value(p: Pair<Rule>) -> Result<UnitValue, TextError> {
    match p.as_rule() {
        Rule::unit => {
            let mut acc = UnitValue::ONE;
            let mut op = "*";
            for part in p.into_inner() {
                match part.as_rule() {
                    Rule::unit_op => op = if part.as_str() == "/" { "/" } else { "*" },
                    _ => {
                        let v = unit_value(part)?;
                        acc = if op == "/" {
                            UnitValue {
                                scale: acc.scale / v.scale,
                                dim: acc.dim.per(v.dim),
                            }
                        } else {
                            UnitValue {
                                scale: acc.scale * v.scale,
                                dim: acc.dim.times(v.dim),
                            }
                        };
                    }
                }
            }
            Ok(acc)
        }
        Rule::unit_group => match p.into_inner().next() {
            Some(inner) => unit_value(inner),
            None => Ok(UnitValue::ONE),
        },
        Rule::unit_pow => {
            let span = p.as_span();
            let mut inner = p.into_inner();
            let word = inner.next().map(|w| w.as_str()).unwrap_or("");
            let Some(def) = units::unit(word) else {
                let err = TextError::new(
                    span.start()..span.start() + word.len(),
                    ErrorKind::UnknownUnit,
                    format!("unknown unit `{word}`"),
                )
                .expected("a unit such as N, m, cm, s, ms, Hz, kHz, rad, deg, kg");
                return Err(match crate::diag::did_you_mean(word, units::unit_symbols()) {
                    Some(s) => err.help(format!("did you mean `{s}`?")),
                    None => err,
                });
            };
            let pow: i8 = match inner.next() {
                Some(e) => e.as_str().parse().ok().filter(|p: &i8| p.abs() <= 4).ok_or_else(|| {
                    TextError::new(
                        span.start()..span.end(),
                        ErrorKind::Syntax,
                        "unit exponents must lie in -4..=4",
                    )
                })?,
                None => 1,
            };
            Ok(UnitValue {
                scale: def.scale.powi(pow as i32),
                dim: def.dim.powi(pow),
            })
        }
        _ => Ok(UnitValue::ONE),
    }
}
