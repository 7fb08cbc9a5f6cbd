//! Property templates: sugar for the formulas pHRI properties are usually written as.
//!
//! | template | fields | expands to |
//! |---|---|---|
//! | `max_force` | `limit`, `signal` (default `robot.wrench.force`) | `always norm(SIGNAL) <= LIMIT` |
//! | `response_latency` | `trigger`, `response`, `within` | `always ((TRIGGER) -> eventually[0 s, WITHIN] (RESPONSE))` |
//! | `clearance` | `min` (default 0 m) | `always clearance(object) > MIN` |
//! | `reach_within` | `target`, `within`, `tolerance` (default 3 cm) | `eventually[0 s, WITHIN] dist(object, TARGET) < TOLERANCE` |
//! | `min_distance` | `between: [A, B]`, `min` | `always dist(A, B) >= MIN` (e.g. proxemic distance) |
//!
//! The expansion is an ordinary formula (`dyad explain` prints it); `response_latency` also
//! keeps its trigger and response so the checker can report the measured latency in seconds
//! beside the (spatial) robustness. Template values are fixed quantities, not distributions.

use crate::diag::{Diagnostic, ErrorKind};
use crate::formula::{Formula, ScenarioVocabulary};
use crate::params::Cx;
use crate::params::Field;
use crate::units::Dim;
use crate::values::Param;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Template names.
pub const TEMPLATES: &[&str] = &[
    "clearance",
    "max_force",
    "min_distance",
    "reach_within",
    "response_latency",
];

const LIMIT: Field = Field::num("the force bound", Dim::FORCE).above(0.0).at_most(1e6);
const WITHIN: Field = Field::num("the deadline", Dim::TIME).at_least(0.0).at_most(3600.0);
const MIN: Field = Field::num("the smallest distance", Dim::LENGTH)
    .default(0.0, "")
    .at_least(-1000.0)
    .at_most(1000.0);
const TOLERANCE: Field = Field::num("the tolerance", Dim::LENGTH)
    .default(0.03, "3 cm")
    .above(0.0)
    .at_most(1000.0);

/// The expansion of a property entry: formula text, typed formula, latency parts.
pub(crate) type Expanded = (String, Formula, Option<(Formula, Formula)>);

fn fixed(
    cx: &mut Cx,
    path: &str,
    raw: Option<&crate::params::kinds::Scalar>,
    field: &Field,
    what: &str,
) -> Option<f64> {
    let n = cx.num(path, raw, field, what);
    match n.param {
        Param::Fixed(v) => Some(v),
        Param::Dist(_) => {
            cx.push(
                Diagnostic::new(
                    ErrorKind::BadDistribution,
                    n.span,
                    format!("{what} must be a fixed value"),
                )
                .help("a template's values are part of the property, not of the scenario family"),
            );
            None
        }
    }
}

/// Expands and checks one property entry at `path`.
pub(crate) fn expand(cx: &mut Cx, path: &str, p: &RawProperty, vocab: &ScenarioVocabulary) -> Option<Expanded> {
    let span = cx.span(path);
    match (&p.formula, &p.template) {
        (Some(text), None) => {
            let f = cx.formula(&format!("{path}.formula"), text, vocab)?;
            Some((text.clone(), f, None))
        }
        (None, Some(t)) => {
            let text = match t.as_str() {
                "max_force" => {
                    let limit = fixed(
                        cx,
                        &format!("{path}.limit"),
                        p.limit.as_ref(),
                        &LIMIT,
                        "the force limit",
                    )?;
                    let signal = p.signal.clone().unwrap_or_else(|| "robot.wrench.force".into());
                    format!("always norm({signal}) <= {limit} N")
                }
                "response_latency" => {
                    let (Some(trig), Some(resp)) = (&p.trigger, &p.response) else {
                        cx.push(
                            Diagnostic::new(
                                ErrorKind::MissingKey,
                                span,
                                "response_latency needs `trigger` and `response`",
                            )
                            .help("e.g. trigger: \"human.intent_changed\", response: \"robot.role == follower\""),
                        );
                        return None;
                    };
                    let within = fixed(
                        cx,
                        &format!("{path}.within"),
                        p.within.as_ref(),
                        &WITHIN,
                        "the deadline",
                    )?;
                    let tf = cx.formula(&format!("{path}.trigger"), trig, vocab)?;
                    let rf = cx.formula(&format!("{path}.response"), resp, vocab)?;
                    let text = format!("always (({trig}) -> eventually[0 s, {within} s] ({resp}))");
                    let f = cx.formula(path, &text, vocab)?;
                    return Some((text, f, Some((tf, rf))));
                }
                "clearance" => {
                    let min = fixed(cx, &format!("{path}.min"), p.min.as_ref(), &MIN, "the clearance")?;
                    format!("always clearance(object) > {min} m")
                }
                "reach_within" => {
                    let Some(target) = &p.target else {
                        cx.push(Diagnostic::new(
                            ErrorKind::MissingKey,
                            span,
                            "reach_within needs `target`",
                        ));
                        return None;
                    };
                    let within = fixed(
                        cx,
                        &format!("{path}.within"),
                        p.within.as_ref(),
                        &WITHIN,
                        "the deadline",
                    )?;
                    let tol = fixed(
                        cx,
                        &format!("{path}.tolerance"),
                        p.tolerance.as_ref(),
                        &TOLERANCE,
                        "the tolerance",
                    )?;
                    format!("eventually[0 s, {within} s] dist(object, {target}) < {tol} m")
                }
                "min_distance" => {
                    let Some([a, b]) = &p.between else {
                        cx.push(Diagnostic::new(
                            ErrorKind::MissingKey,
                            span,
                            "min_distance needs `between: [A, B]`",
                        ));
                        return None;
                    };
                    let min = fixed(cx, &format!("{path}.min"), p.min.as_ref(), &MIN, "the distance")?;
                    format!("always dist({a}, {b}) >= {min} m")
                }
                other => {
                    let d = Diagnostic::new(
                        ErrorKind::UnknownVariant,
                        cx.span(&format!("{path}.template")),
                        format!("unknown template `{other}`"),
                    )
                    .expected(format!("one of {}", TEMPLATES.join(", ")))
                    .suggest(other, TEMPLATES.iter().copied());
                    cx.push(d);
                    return None;
                }
            };
            let f = cx.formula(path, &text, vocab)?;
            Some((text, f, None))
        }
        _ => {
            cx.push(
                Diagnostic::new(
                    ErrorKind::WrongType,
                    span,
                    "a property has either `formula` or `template`, not both or neither",
                )
                .expected("formula: \"…\" or template: NAME with its fields"),
            );
            None
        }
    }
}

/// A property or assumption: a formula, or a template that expands to one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawProperty {
    /// Unique name.
    pub name: String,
    /// The formula (or use `template`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub formula: Option<String>,
    /// `max_force`, `response_latency`, `clearance`, `reach_within` or `min_distance`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub template: Option<String>,
    /// max_force: the force bound.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<crate::params::kinds::Scalar>,
    /// max_force: the vector signal (default `robot.wrench.force`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signal: Option<String>,
    /// response_latency: the formula that triggers a response.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trigger: Option<String>,
    /// response_latency: the formula that answers it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub response: Option<String>,
    /// response_latency, reach_within: the deadline.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub within: Option<crate::params::kinds::Scalar>,
    /// clearance, min_distance: the smallest allowed distance (default 0 m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<crate::params::kinds::Scalar>,
    /// reach_within: the target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// reach_within: how close counts as reached (default 3 cm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<crate::params::kinds::Scalar>,
    /// min_distance: the two bodies or targets.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub between: Option<[String; 2]>,
}
