//! The human's intent timeline: what fires each entry (a time, a condition, a delay) and what
//! it does (a new goal, parking, letting go, holding) — the types, as the file writes them,
//! their validation (rule 8 of `crate::validate`) and their write-back.

use crate::diag::{Diagnostic, ErrorKind};
use crate::formula::{Formula, ScenarioVocabulary};
use crate::params::cx::MAX_LIST;
use crate::params::{Cx, Env, Field, Param, Slot, missing};
use crate::source::Span;
use crate::values::{Name, Num};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// When an intent entry fires.
#[derive(Clone, Debug, PartialEq)]
pub enum Trigger {
    /// At this simulation time.
    At(Num),
    /// On the first tick the condition holds (robustness > 0).
    When {
        /// The condition.
        formula: Formula,
        /// As written.
        source: String,
    },
    /// This long after the previous entry fired.
    After(Num),
}

/// What an intent entry does.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Head for a target.
    Goal(Name),
    /// Stop the object at a target.
    Park(Name),
    /// Let go.
    Release,
    /// Hold where it is.
    Hold,
    /// Press the object toward its reference point with this force from now on (S2: the
    /// partners squeeze the load's sides to carry it).
    Squeeze(Num),
}

/// A squeeze force: what a hand can press with.
pub const SQUEEZE: Field = Field::num("a squeeze force", crate::units::Dim::FORCE)
    .at_least(0.0)
    .at_most(1000.0);

/// One intent entry.
#[derive(Clone, Debug, PartialEq)]
pub struct IntentEntry {
    /// When.
    pub trigger: Trigger,
    /// What.
    pub action: Action,
    /// Where it was written.
    pub span: Span,
}

/// One entry of the intent timeline: one trigger, one action.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawIntent {
    /// Fire at this simulation time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<crate::params::kinds::Scalar>,
    /// Fire on the first tick this condition holds (a formula without temporal operators).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub when: Option<String>,
    /// Fire this long after the previous entry fired.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after: Option<crate::params::kinds::Scalar>,
    /// Head for this target (a new intention).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<String>,
    /// Stop the object at this target (parking short of or past the robot's target).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub park: Option<String>,
    /// Let go of the object.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<bool>,
    /// Hold the object where it is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold: Option<bool>,
    /// Press the object toward its reference point with this force from now on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub squeeze: Option<crate::params::kinds::Scalar>,
}

/// The intent timeline as a block's field: required and not empty (rule 8 of `crate::validate`).
impl Param for Vec<IntentEntry> {
    type Raw = Vec<RawIntent>;

    fn read(cx: &mut Cx, path: &str, raw: Option<&Vec<RawIntent>>, spec: &Field, env: &Env) -> Vec<IntentEntry> {
        let Some(list) = raw else {
            missing(cx, path, spec, "a list of entries such as `- { at: 0 s, goal: B }`");
            return Vec::new();
        };
        read_timeline(cx, path, list, env)
    }

    fn write(&self, _spec: &Field) -> Option<Vec<RawIntent>> {
        Some(self.iter().map(raw_intent).collect())
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        for (i, e) in self.iter_mut().enumerate() {
            let p = format!("{path}[{i}]");
            match &mut e.trigger {
                Trigger::At(x) => f(&format!("{p}.at"), Slot::Num(x)),
                Trigger::After(x) => f(&format!("{p}.after"), Slot::Num(x)),
                Trigger::When { .. } => {}
            }
            match &mut e.action {
                Action::Goal(x) => f(&format!("{p}.goal"), Slot::Name(x)),
                Action::Park(x) => f(&format!("{p}.park"), Slot::Name(x)),
                Action::Squeeze(x) => f(&format!("{p}.squeeze"), Slot::Num(x)),
                _ => {}
            }
        }
    }

    fn kind(_spec: &Field) -> String {
        "list of intent entries".into()
    }
}

/// The human's intent timeline at `path` (rule 8): not empty, within the list limit, each
/// entry with one trigger and one action.
fn read_timeline(cx: &mut Cx, path: &str, list: &[RawIntent], env: &Env) -> Vec<IntentEntry> {
    if list.is_empty() {
        cx.push(
            Diagnostic::new(
                ErrorKind::EmptyTimeline,
                cx.span(path),
                "the human's intent timeline is empty",
            )
            .help("add an entry such as `- { at: 0 s, goal: B }`"),
        );
    }
    cx.list_limit(path, list.len(), "intent entries");
    let fallback = ScenarioVocabulary::for_controller("passive", &[], &[]);
    let vocab = env.vocab.unwrap_or(&fallback);
    let mut out = Vec::new();
    for (i, e) in list.iter().enumerate().take(MAX_LIST) {
        if let Some(entry) = intent_entry(cx, &format!("{path}[{i}]"), e, env.targets, vocab) {
            out.push(entry);
        }
    }
    out
}

fn intent_entry(
    cx: &mut Cx,
    p: &str,
    e: &RawIntent,
    targets: &[String],
    vocab: &ScenarioVocabulary,
) -> Option<IntentEntry> {
    let span = cx.span(p);
    let triggers = e.at.is_some() as usize + e.when.is_some() as usize + e.after.is_some() as usize;
    let actions = e.goal.is_some() as usize
        + e.park.is_some() as usize
        + e.release.is_some() as usize
        + e.hold.is_some() as usize
        + e.squeeze.is_some() as usize;
    if triggers != 1 {
        cx.push(
            Diagnostic::new(
                ErrorKind::WrongType,
                span,
                format!("an intent entry needs exactly one trigger, found {triggers}"),
            )
            .expected("one of at: TIME, when: \"CONDITION\", after: DELAY"),
        );
    }
    if actions != 1 {
        cx.push(
            Diagnostic::new(
                ErrorKind::WrongType,
                span,
                format!("an intent entry needs exactly one action, found {actions}"),
            )
            .expected("one of goal: TARGET, park: TARGET, release: true, hold: true, squeeze: FORCE"),
        );
    }
    if triggers != 1 || actions != 1 {
        return None;
    }
    let trigger = if let Some(at) = &e.at {
        Trigger::At(cx.num(
            &format!("{p}.at"),
            Some(at),
            &crate::params::TIME_POINT,
            "the intent time",
        ))
    } else if let Some(after) = &e.after {
        Trigger::After(cx.num(
            &format!("{p}.after"),
            Some(after),
            &crate::params::TIME_POINT,
            "the intent delay",
        ))
    } else {
        let text = e.when.clone().unwrap_or_default();
        let f = cx.formula(&format!("{p}.when"), &text, vocab)?;
        if f.is_temporal() {
            cx.push(
                Diagnostic::new(
                    ErrorKind::WrongType,
                    cx.span(&format!("{p}.when")),
                    "a `when` condition is checked tick by tick and cannot use temporal operators",
                )
                .help("write a state condition such as `dist(object, B) < 15 cm`"),
            );
            return None;
        }
        Trigger::When {
            formula: f,
            source: text,
        }
    };
    let flag = |cx: &mut Cx, key: &str, v: bool| {
        if !v {
            cx.push(
                Diagnostic::new(
                    ErrorKind::WrongType,
                    cx.span(&format!("{p}.{key}")),
                    format!("`{key}: false` does nothing"),
                )
                .help(format!("write `{key}: true` or remove the entry")),
            );
        }
    };
    let action = if let Some(g) = &e.goal {
        Action::Goal(cx.name(&format!("{p}.goal"), g, targets, "goal"))
    } else if let Some(g) = &e.park {
        Action::Park(cx.name(&format!("{p}.park"), g, targets, "parking place"))
    } else if let Some(f) = &e.squeeze {
        Action::Squeeze(cx.num(&format!("{p}.squeeze"), Some(f), &SQUEEZE, "the squeeze force"))
    } else if let Some(v) = e.release {
        flag(cx, "release", v);
        Action::Release
    } else {
        flag(cx, "hold", e.hold.unwrap_or(true));
        Action::Hold
    };
    Some(IntentEntry { trigger, action, span })
}

/// An intent entry as the file writes it.
fn raw_intent(e: &IntentEntry) -> RawIntent {
    let mut r = RawIntent {
        at: None,
        when: None,
        after: None,
        goal: None,
        park: None,
        release: None,
        hold: None,
        squeeze: None,
    };
    match &e.trigger {
        Trigger::At(x) => r.at = Some(crate::params::kinds::scalar(x)),
        Trigger::After(x) => r.after = Some(crate::params::kinds::scalar(x)),
        Trigger::When { source, .. } => r.when = Some(source.clone()),
    }
    match &e.action {
        Action::Goal(n) => r.goal = Some(n.value().to_string()),
        Action::Park(n) => r.park = Some(n.value().to_string()),
        Action::Release => r.release = Some(true),
        Action::Hold => r.hold = Some(true),
        Action::Squeeze(x) => r.squeeze = Some(crate::params::kinds::scalar(x)),
    }
    r
}

crate::block! {
    /// `person` only: another way through the task, which a trial takes with probability `p`
    /// (docs/human-models.md §1); the main `intent` takes what the routes leave.
    pub struct Route / RawRoute {
        /// The probability that a trial takes this route.
        p: Num = Field::num("the route's probability", crate::units::Dim::NONE).required().at_least(0.0).at_most(1.0),
        /// The route's intent timeline (the same rules as `intent`).
        intent: Vec<IntentEntry> = Field::name("the route's intent timeline").required(),
    }
}

/// Alternative routes: optional (absent = none), within the list limit, their probabilities
/// summing to at most 1.
impl Param for Vec<Route> {
    type Raw = Vec<RawRoute>;

    fn read(cx: &mut Cx, path: &str, raw: Option<&Vec<RawRoute>>, _spec: &Field, env: &Env) -> Vec<Route> {
        let Some(list) = raw else {
            return Vec::new();
        };
        cx.list_limit(path, list.len(), "routes");
        let routes: Vec<Route> = list
            .iter()
            .enumerate()
            .take(MAX_LIST)
            .map(|(i, r)| <Route as crate::params::Block>::read_block(cx, &format!("{path}[{i}]"), r, env))
            .collect();
        let total: f64 = routes.iter().map(|r| r.p.value()).sum();
        if total > 1.0 + 1e-12 {
            cx.push(
                Diagnostic::new(
                    ErrorKind::OutOfRange,
                    cx.span(path),
                    format!("the routes' probabilities add up to {total:.3}, more than 1"),
                )
                .help("the main `intent` takes 1 minus their sum: make them add up to at most 1"),
            );
        }
        routes
    }

    fn write(&self, _spec: &Field) -> Option<Vec<RawRoute>> {
        if self.is_empty() {
            return None;
        }
        Some(self.iter().map(<Route as crate::params::Block>::write_block).collect())
    }

    fn visit(&mut self, path: &str, f: &mut dyn FnMut(&str, Slot<'_>)) {
        for (i, r) in self.iter_mut().enumerate() {
            <Route as crate::params::Block>::visit_block(r, &format!("{path}[{i}]"), f);
        }
    }

    fn kind(_spec: &Field) -> String {
        "list of routes".into()
    }

    fn nested() -> Option<(&'static str, Vec<crate::params::FieldDoc>)> {
        Some(("RawRoute", <Route as crate::params::Block>::fields()))
    }
}
