//! From the raw file to a typed [`Scenario`]: the validation pass.
//!
//! Rules (each failure is a diagnostic naming the file, line and column; every rule is checked
//! and every problem reported, not just the first):
//!
//! 1. The id is 1–64 characters of `a-z 0-9 - _`, starting with a letter or digit.
//! 2. Every scalar parses as a quantity or distribution, is finite, and has the field's
//!    dimension (bare numbers are SI in the field's unit).
//! 3. Every value lies in its field's range, written as containment so NaN fails; for a
//!    distribution the whole support must lie in the range (a normal is truncated at ±3σ).
//! 4. Distributions are well formed: `uniform(lo, hi)` with lo ≤ hi, `normal(mu, sigma)` with
//!    σ > 0, `choice(…)` with 1–1000 values, `grid(lo, hi, n)` with lo ≤ hi and 2 ≤ n ≤ 10000;
//!    integer fields take only `choice` or `grid` with integer points.
//! 5. Resource limits: duration ≤ 3600 s, 1 Hz ≤ rate ≤ 10 kHz, duration × rate ≤ 4·10⁶
//!    ticks (for a family: at the largest values), ≤ 1000 obstacles, targets, intent entries,
//!    roles and properties.
//! 6. Names (obstacles, targets, grasps, properties) are identifiers and unique; every
//!    reference (goals, grasps, APF targets) names something defined.
//! 7. A shape has exactly one of `box`, `sphere`, `cylinder`, `capsule`, with positive sizes;
//!    masses are positive.
//! 8. The human's intent timeline is not empty; each entry has exactly one trigger (`at`,
//!    `when`, `after`) and exactly one action (`goal`, `park`, `release`, `hold`); `when`
//!    conditions are state formulas (no temporal operators).
//! 9. Formulas parse, every signal exists for this robot and controller, units agree.
//! 10. Models, plant modes, controller kinds and roles are known words.

use crate::controllers::{ApfParams, Controller, FusionParams, ResolverParams, SngParams, SngSpace, ThmmParams};
use crate::diag::{Diagnostic, ErrorKind};
use crate::formula::{Formula, ScenarioVocabulary, parse_formula};
use crate::model::*;
use crate::parse::{NameSyntax, ScalarSyntax, TextError, parse_name, parse_scalar};
use crate::raw::{self, RawScenario, Scalar};
use crate::source::Span;
use crate::spans::SpanIndex;
use crate::units::Dim;
use std::collections::BTreeSet;

/// A field's dimension, default, range and integrality.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    /// Dimension.
    pub dim: Dim,
    /// Default value (SI) when the key is absent.
    pub default: Option<f64>,
    /// Smallest allowed value.
    pub lo: f64,
    /// Whether `lo` itself is excluded.
    pub lo_open: bool,
    /// Largest allowed value (inclusive).
    pub hi: f64,
    /// Whether only integers are allowed.
    pub integer: bool,
}

const fn f(dim: Dim, default: Option<f64>, lo: f64, lo_open: bool, hi: f64) -> Field {
    Field {
        dim,
        default,
        lo,
        lo_open,
        hi,
        integer: false,
    }
}
const fn int(default: f64, lo: f64, hi: f64) -> Field {
    Field {
        dim: Dim::NONE,
        default: Some(default),
        lo,
        lo_open: false,
        hi,
        integer: true,
    }
}

/// Largest simulated duration.
pub const MAX_DURATION_S: f64 = 3600.0;
/// Largest number of ticks in one run (duration × rate).
pub const MAX_TICKS: f64 = 4.0e6;
/// Most trials (training included) one scenario may repeat.
pub const MAX_TRIALS: u32 = 50;
/// Largest length of any list in a scenario.
pub const MAX_LIST: usize = 1000;

use std::f64::consts::PI;

/// Simulated duration.
pub const DURATION: Field = f(Dim::TIME, None, 0.0, true, MAX_DURATION_S);
/// Control rate; default 1 kHz (S0, S3).
pub const RATE: Field = f(Dim::FREQUENCY, Some(1000.0), 1.0, false, 10_000.0);
/// A gravity component.
pub const GRAVITY: Field = f(Dim::ACCELERATION, None, -100.0, false, 100.0);
/// A position coordinate.
pub const POSITION: Field = f(Dim::LENGTH, None, -1000.0, false, 1000.0);
/// A size.
pub const SIZE: Field = f(Dim::LENGTH, None, 0.0, true, 100.0);
/// An orientation angle.
pub const ANGLE: Field = f(Dim::ANGLE, Some(0.0), -2.0 * PI, false, 2.0 * PI);
/// A mass.
pub const MASS: Field = f(Dim::MASS, None, 0.0, true, 1000.0);
/// A time on the timeline.
pub const TIME_POINT: Field = f(Dim::TIME, None, 0.0, false, MAX_DURATION_S);
/// Human grip stiffness; default 200 N/m [DECISION: a firm grip, ~6 N per 3 cm lag].
pub const HUMAN_STIFFNESS: Field = f(Dim::STIFFNESS, Some(200.0), 0.0, false, 1e5);
/// Human grip damping; default 20 N·s/m [DECISION].
pub const HUMAN_DAMPING: Field = f(Dim::DAMPING, Some(20.0), 0.0, false, 1e4);
/// Human reaction dead time; default 150 ms (simple visual reaction time).
pub const REACTION_DELAY: Field = f(Dim::TIME, Some(0.15), 0.0, false, 2.0);
/// Human force saturation; default 50 N [DECISION].
pub const HUMAN_MAX_FORCE: Field = f(Dim::FORCE, Some(50.0), 0.0, true, 1000.0);
/// Mean speed of the human's reference; default 0.1 m/s [DECISION: S3's tasks take seconds].
pub const HUMAN_SPEED: Field = f(Dim::VELOCITY, Some(0.1), 0.0, true, 5.0);
/// Noise standard deviation; default 0.3 N [DECISION].
pub const NOISE_FORCE: Field = f(Dim::FORCE, Some(0.3), 0.0, false, 100.0);
/// Noise correlation time; default 200 ms [DECISION].
pub const NOISE_TIME: Field = f(Dim::TIME, Some(0.2), 0.0, true, 10.0);
/// F/T sensor rate; default 125 Hz (S3).
pub const SENSOR_RATE: Field = f(Dim::FREQUENCY, Some(125.0), 1.0, false, 10_000.0);
/// End-effector speed limit; default 1 m/s (UR5 TCP, conservative).
pub const EE_VELOCITY: Field = f(Dim::VELOCITY, Some(1.0), 0.0, true, 10.0);
/// End-effector acceleration limit; default 5 m/s² [DECISION].
pub const EE_ACCELERATION: Field = f(Dim::ACCELERATION, Some(5.0), 0.0, true, 100.0);
/// Force limit at the gripper; default 150 N (ISO/TS 15066's default transient limit for
/// collaborative operation, and within a UR5's capacity).
pub const EE_FORCE: Field = f(Dim::FORCE, Some(150.0), 0.0, true, 10_000.0);
/// Workspace radius; default 0.85 m (UR5 reach).
pub const WORKSPACE: Field = f(Dim::LENGTH, Some(0.85), 0.0, true, 10.0);
/// K_A; default 0.0167 (m/s)/N (S3).
pub const ADMITTANCE_GAIN: Field = f(Dim::ADMITTANCE, Some(0.0167), 0.0, true, 10.0);
/// τ_A; default 0.054 s (S3).
pub const ADMITTANCE_TAU: Field = f(Dim::TIME, Some(0.054), 0.0, true, 10.0);
/// Virtual mass M; default 100 kg (S0 Table I).
pub const VIRTUAL_MASS: Field = f(Dim::MASS, Some(100.0), 0.0, true, 1e4);
/// Virtual damping D; default 400 N·s/m (S0 Table I).
pub const VIRTUAL_DAMPING: Field = f(Dim::DAMPING, Some(400.0), 0.0, false, 1e5);
/// ξ; default 125 N/m (S3).
pub const APF_GAIN: Field = f(Dim::STIFFNESS, Some(125.0), 0.0, true, 1e5);
/// d_t; default 8 cm (S3).
pub const APF_CATCHMENT: Field = f(Dim::LENGTH, Some(0.08), 0.0, true, 10.0);
/// d_s; default 4 cm (S3).
pub const APF_START_RAMP: Field = f(Dim::LENGTH, Some(0.04), 0.0, true, 10.0);
/// n; default 30 (S3).
pub const SETTLE_WINDOW: Field = int(30.0, 2.0, 10_000.0);
/// θ_THR; default 0.08 rad (S3).
pub const SETTLE_THRESHOLD: Field = f(Dim::ANGLE, Some(0.08), 0.0, true, PI);
/// F_min; default 1 N ([DECISION] §8.2).
pub const FORCE_GATE: Field = f(Dim::FORCE, Some(1.0), 0.0, false, 1000.0);
/// R_ws; default 0.5 m ([DECISION] §8.2).
pub const WORKSPACE_RADIUS: Field = f(Dim::LENGTH, Some(0.5), 0.0, true, 10.0);
/// T_fade; default 0.5 s ([DECISION] §8.1).
pub const FADE: Field = f(Dim::TIME, Some(0.5), 0.0, false, 10.0);
/// Voting window; default 20 (S3).
pub const VOTE_WINDOW: Field = int(20.0, 1.0, 1000.0);
/// Voting hop; default 10 (S3).
pub const VOTE_HOP: Field = int(10.0, 1.0, 1000.0);
/// α; default 0.99 (S0).
pub const SNG_ALPHA: Field = f(Dim::NONE, Some(0.99), 0.0, true, 0.999_999);
/// Pc; default 0.99 (S0).
pub const SNG_CONFIDENCE: Field = f(Dim::NONE, Some(0.99), 0.0, true, 0.999_999);
/// ẋ_d; default 0.025 m/s (S0 Table I).
pub const SNG_SPEED: Field = f(Dim::VELOCITY, Some(0.025), 0.0, true, 10.0);
/// K_v; default 400 N·s/m ([DECISION] §1.4).
pub const SNG_GAIN: Field = f(Dim::DAMPING, Some(400.0), 0.0, true, 1e5);
/// u_max; default 20 N ([DECISION] §1.4).
pub const SNG_MAX_FORCE: Field = f(Dim::FORCE, Some(20.0), 0.0, true, 1e4);
/// r_min; default 0 m (ALGORITHMS.md §1.1 [DECISION]).
pub const SNG_MIN_RADIUS: Field = f(Dim::LENGTH, Some(0.0), 0.0, false, 1e3);
/// N states; default 10 ([DECISION] §2).
pub const THMM_STATES: Field = int(10.0, 2.0, 100.0);
/// Δ; default 0.1 s ([DECISION] §2).
pub const THMM_LOOKAHEAD: Field = f(Dim::TIME, Some(0.1), 0.0, false, 10.0);
/// K_p; default 300 N/m (S0 Table I).
pub const THMM_STIFFNESS: Field = f(Dim::STIFFNESS, Some(300.0), 0.0, false, 1e5);
/// K_d; default 60 N·s/m (S0 Table I).
pub const THMM_DAMPING: Field = f(Dim::DAMPING, Some(60.0), 0.0, false, 1e5);

/// Validation state: the span index and the problems found so far.
pub(crate) struct Cx<'a> {
    pub spans: &'a SpanIndex,
    pub sources: &'a crate::source::SourceMap,
    pub diags: Vec<Diagnostic>,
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

    fn vec3(&mut self, path: &str, raw: Option<&raw::Vec3>, field: &Field, what: &str, default: [f64; 3]) -> Vec3 {
        let span = self.span(path);
        match raw {
            Some(v) => [0, 1, 2].map(|i| self.num(&format!("{path}[{i}]"), Some(&v[i]), field, what)),
            None => default.map(|d| Num::fixed(d, field.dim, span)),
        }
    }

    fn name(&mut self, path: &str, text: &str, defined: &[String], what: &str) -> Name {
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

    fn ident(&mut self, path: &str, name: &str, what: &str) {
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

    fn list_limit(&mut self, path: &str, len: usize, what: &str) {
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

/// A number for a message: plain for ordinary magnitudes, scientific for huge or tiny ones.
pub fn fmt_num(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e6 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A quantity for a message, in the SI unit of its dimension.
pub fn fmt_quantity(v: f64, d: Dim) -> String {
    if d == Dim::NONE {
        fmt_num(v)
    } else {
        format!("{} {}", fmt_num(v), d.si_unit())
    }
}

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

fn shape(
    cx: &mut Cx,
    path: &str,
    box_: &Option<raw::Vec3>,
    sphere: &Option<Scalar>,
    cyl: &Option<raw::RawRound>,
    cap: &Option<raw::RawRound>,
    what: &str,
) -> Shape {
    let count = box_.is_some() as usize + sphere.is_some() as usize + cyl.is_some() as usize + cap.is_some() as usize;
    if count != 1 {
        cx.push(
            Diagnostic::new(
                ErrorKind::WrongType,
                cx.span(path),
                if count == 0 {
                    format!("{what} has no shape")
                } else {
                    format!("{what} has {count} shapes")
                },
            )
            .expected(
                "exactly one of box: [x, y, z], sphere: r, cylinder: {radius, height}, capsule: {radius, height}",
            ),
        );
    }
    if let Some(b) = box_ {
        return Shape::Box(cx.vec3(
            &format!("{path}.box"),
            Some(b),
            &SIZE,
            &format!("{what}'s box size"),
            [0.0; 3],
        ));
    }
    if let Some(r) = sphere {
        return Shape::Sphere(cx.num(
            &format!("{path}.sphere"),
            Some(r),
            &SIZE,
            &format!("{what}'s sphere radius"),
        ));
    }
    let round = |cx: &mut Cx, key: &str, r: &raw::RawRound| {
        (
            cx.num(
                &format!("{path}.{key}.radius"),
                Some(&r.radius),
                &SIZE,
                &format!("{what}'s {key} radius"),
            ),
            cx.num(
                &format!("{path}.{key}.height"),
                Some(&r.height),
                &SIZE,
                &format!("{what}'s {key} height"),
            ),
        )
    };
    if let Some(c) = cyl {
        let (radius, height) = round(cx, "cylinder", c);
        return Shape::Cylinder { radius, height };
    }
    if let Some(c) = cap {
        let (radius, height) = round(cx, "capsule", c);
        return Shape::Capsule { radius, height };
    }
    Shape::Sphere(Num::fixed(0.1, Dim::LENGTH, cx.span(path)))
}

fn grasp(cx: &mut Cx, path: &str, g: &raw::RawGrasp, object: &Object, what: &str) -> Grasp {
    match g {
        raw::RawGrasp::Point(p) => Grasp {
            name: None,
            point: cx.vec3(path, Some(p), &POSITION, what, [0.0; 3]),
        },
        raw::RawGrasp::Named(n) => match object.grasps.iter().find(|(k, _)| k == n) {
            Some((_, p)) => Grasp {
                name: Some(n.clone()),
                point: p.clone(),
            },
            None => {
                let names: Vec<&str> = object.grasps.iter().map(|(k, _)| k.as_str()).collect();
                let d = Diagnostic::new(
                    ErrorKind::UndefinedName,
                    cx.span(path),
                    format!("grasp `{n}` is not defined"),
                )
                .expected("a point [x, y, z] in the object frame or a name from object.grasps")
                .suggest(n, names);
                cx.push(d);
                Grasp {
                    name: Some(n.clone()),
                    point: [0.0; 3].map(|v| Num::fixed(v, Dim::LENGTH, cx.span(path))),
                }
            }
        },
    }
}

/// Validates a raw scenario (rules 1–10 of this module).
pub(crate) fn validate(
    raw: &RawScenario,
    spans: &SpanIndex,
    sources: &crate::source::SourceMap,
    files: &crate::urdf::Files,
) -> Result<Scenario, Vec<Diagnostic>> {
    let mut cx = Cx {
        spans,
        sources,
        diags: Vec::new(),
    };

    // 1. id
    let id = raw.scenario.clone();
    let id_ok = !id.is_empty()
        && id.len() <= 64
        && id
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_lowercase() || c.is_ascii_digit())
        && id
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-' || c == '_');
    if !id_ok {
        cx.push(
            Diagnostic::new(
                ErrorKind::Syntax,
                cx.span("scenario"),
                format!("scenario id `{id}` is not valid"),
            )
            .expected("1–64 characters of a-z, 0-9, `-` or `_`"),
        );
    }

    let duration = cx.num("duration", Some(&raw.duration), &DURATION, "duration");
    let rate = cx.num("rate", raw.rate.as_ref(), &RATE, "rate");
    let max = |n: &Num| match &n.param {
        Param::Fixed(v) => *v,
        Param::Dist(d) => d.support().1,
    };
    let ticks = max(&duration) * max(&rate);
    if ticks.is_nan() || ticks > MAX_TICKS {
        cx.push(
            Diagnostic::new(
                ErrorKind::Limit,
                cx.span("duration"),
                format!("duration × rate is {ticks:.3e} ticks, above the limit of {MAX_TICKS:.0e}"),
            )
            .help("shorten the duration or lower the rate"),
        );
    }

    let trials = Trials {
        count: raw.trials.unwrap_or(1),
        training: raw.training_trials.unwrap_or(0),
    };
    if trials.count == 0 {
        cx.push(
            Diagnostic::new(ErrorKind::OutOfRange, cx.span("trials"), "`trials: 0` runs nothing")
                .expected("at least 1 trial")
                .help("write `trials: 1` or remove the key"),
        );
    } else if trials.total() > MAX_TRIALS {
        cx.push(
            Diagnostic::new(
                ErrorKind::Limit,
                cx.span("trials"),
                format!(
                    "{} trials ({} training) are more than the limit of {MAX_TRIALS}",
                    trials.total(),
                    trials.training
                ),
            )
            .help("repeat fewer trials"),
        );
    }

    // Environment.
    let env = &raw.environment;
    let gravity = cx.vec3(
        "environment.gravity",
        env.gravity.as_ref(),
        &GRAVITY,
        "gravity",
        [0.0, 0.0, -9.81],
    );
    cx.list_limit("environment.obstacles", env.obstacles.len(), "obstacles");
    cx.list_limit("environment.targets", env.targets.len(), "targets");
    let mut obstacles = Vec::new();
    let mut names = BTreeSet::new();
    for (i, o) in env.obstacles.iter().enumerate().take(MAX_LIST) {
        let p = format!("environment.obstacles[{i}]");
        cx.ident(&format!("{p}.name"), &o.name, "obstacle name");
        if !names.insert(o.name.clone()) {
            cx.push(Diagnostic::new(
                ErrorKind::Duplicate,
                cx.span(&format!("{p}.name")),
                format!("obstacle `{}` is defined twice", o.name),
            ));
        }
        let shape = shape(
            &mut cx,
            &p,
            &o.box_,
            &o.sphere,
            &o.cylinder,
            &o.capsule,
            &format!("obstacle `{}`", o.name),
        );
        let at = cx.vec3(
            &format!("{p}.at"),
            Some(&o.at),
            &POSITION,
            "obstacle position",
            [0.0; 3],
        );
        let rotation = cx.vec3(
            &format!("{p}.rotation"),
            o.rotation.as_ref(),
            &ANGLE,
            "obstacle rotation",
            [0.0; 3],
        );
        obstacles.push(Obstacle {
            name: o.name.clone(),
            shape,
            at,
            rotation,
            span: cx.span(&p),
        });
    }
    let mut targets = Vec::new();
    for (name, at) in env.targets.iter().take(MAX_LIST) {
        let p = format!("environment.targets.{name}");
        if !(name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && name.len() <= 64)
            || crate::signals::BODIES.iter().any(|(b, _)| b == name)
        {
            cx.push(
                Diagnostic::new(
                    ErrorKind::Syntax,
                    cx.spans.key(&p),
                    format!("target name `{name}` is not valid"),
                )
                .expected("letters, digits and `_`, starting with a letter, and not a body name (object)"),
            );
        }
        if names.contains(name) {
            cx.push(Diagnostic::new(
                ErrorKind::Duplicate,
                cx.spans.key(&p),
                format!("`{name}` names both an obstacle and a target"),
            ));
        }
        targets.push(Target {
            name: name.clone(),
            at: cx.vec3(&p, Some(at), &POSITION, "target position", [0.0; 3]),
        });
    }
    let target_names: Vec<String> = targets.iter().map(|t| t.name.clone()).collect();

    // Object.
    let o = &raw.object;
    let oshape = shape(
        &mut cx,
        "object",
        &o.box_,
        &o.sphere,
        &o.cylinder,
        &o.capsule,
        "the object",
    );
    let mass = cx.num("object.mass", Some(&o.mass), &MASS, "the object's mass");
    let oat = cx.vec3("object.at", Some(&o.at), &POSITION, "object position", [0.0; 3]);
    let orot = cx.vec3(
        "object.rotation",
        o.rotation.as_ref(),
        &ANGLE,
        "object rotation",
        [0.0; 3],
    );
    cx.list_limit("object.grasps", o.grasps.len(), "grasps");
    let mut grasps = Vec::new();
    for (name, p) in o.grasps.iter().take(MAX_LIST) {
        let path = format!("object.grasps.{name}");
        cx.ident(&path, name, "grasp name");
        grasps.push((
            name.clone(),
            cx.vec3(&path, Some(p), &POSITION, "grasp point", [0.0; 3]),
        ));
    }
    let object = Object {
        shape: oshape,
        mass,
        at: oat,
        rotation: orot,
        grasps,
    };

    // The controller first: it decides which signals formulas may use.
    let r = &raw.partners.robot;
    let controller = controller(&mut cx, &r.controller, &target_names, files);
    let kind = controller.kind();
    let tn: Vec<&str> = target_names.iter().map(String::as_str).collect();
    let on: Vec<&str> = obstacles.iter().map(|o| o.name.as_str()).collect();
    let user_urdf = match &r.model {
        raw::RawRobotModel::Urdf(u) => crate::urdf::load(&mut cx, "partners.robot.model", u, files),
        raw::RawRobotModel::Named(_) => None,
    };
    let joints = match (&r.model, &user_urdf) {
        (raw::RawRobotModel::Named(n), _) => crate::model::arm_joints(n),
        (raw::RawRobotModel::Urdf(_), Some(u)) => &u.motions[..],
        (raw::RawRobotModel::Urdf(_), None) => &[],
    };
    let base = matches!(&r.model, raw::RawRobotModel::Named(n) if n == "telepresence");
    let vocab = ScenarioVocabulary::for_controller(kind, &tn, &on)
        .with_joints(joints)
        .with_body(base);

    // Human.
    let h = &raw.partners.human;
    if h.model != "intent-driven" {
        let d = Diagnostic::new(
            ErrorKind::UnknownVariant,
            cx.span("partners.human.model"),
            format!("unknown human model `{}`", h.model),
        )
        .expected("intent-driven")
        .suggest(&h.model, ["intent-driven"]);
        cx.push(if d.help.is_none() {
            d.help("this build has one human model: intent-driven")
        } else {
            d
        });
    }
    let hgrasp = grasp(&mut cx, "partners.human.grasp", &h.grasp, &object, "human grasp");
    let hp = "partners.human";
    let noise = h.noise.as_ref();
    let human_fields = (
        cx.num(
            &format!("{hp}.stiffness"),
            h.stiffness.as_ref(),
            &HUMAN_STIFFNESS,
            "the human's grip stiffness",
        ),
        cx.num(
            &format!("{hp}.damping"),
            h.damping.as_ref(),
            &HUMAN_DAMPING,
            "the human's grip damping",
        ),
        cx.num(
            &format!("{hp}.reaction_delay"),
            h.reaction_delay.as_ref(),
            &REACTION_DELAY,
            "the reaction delay",
        ),
        cx.num(
            &format!("{hp}.max_force"),
            h.max_force.as_ref(),
            &HUMAN_MAX_FORCE,
            "the human's force limit",
        ),
        cx.num(
            &format!("{hp}.speed"),
            h.speed.as_ref(),
            &HUMAN_SPEED,
            "the human's speed",
        ),
        cx.num(
            &format!("{hp}.noise.force"),
            noise.and_then(|n| n.force.as_ref()),
            &NOISE_FORCE,
            "the noise level",
        ),
        cx.num(
            &format!("{hp}.noise.time_constant"),
            noise.and_then(|n| n.time_constant.as_ref()),
            &NOISE_TIME,
            "the noise time constant",
        ),
    );
    if h.intent.is_empty() {
        cx.push(
            Diagnostic::new(
                ErrorKind::EmptyTimeline,
                cx.span("partners.human.intent"),
                "the human's intent timeline is empty",
            )
            .help("add an entry such as `- { at: 0 s, goal: B }`"),
        );
    }
    cx.list_limit("partners.human.intent", h.intent.len(), "intent entries");
    let mut intent = Vec::new();
    for (i, e) in h.intent.iter().enumerate().take(MAX_LIST) {
        let p = format!("{hp}.intent[{i}]");
        if let Some(entry) = intent_entry(&mut cx, &p, e, &target_names, &vocab) {
            intent.push(entry);
        }
    }
    let (stiffness, damping, reaction_delay, max_force, speed, noise_force, noise_time) = human_fields;
    let human = Human {
        model: HumanModel::IntentDriven,
        grasp: hgrasp,
        stiffness,
        damping,
        reaction_delay,
        max_force,
        speed,
        noise_force,
        noise_time,
        intent,
    };

    // Robot.
    let rp = "partners.robot";
    let model = match &r.model {
        raw::RawRobotModel::Named(n) if n == "cartesian" => RobotModel::Cartesian,
        raw::RawRobotModel::Named(n) if n == "telepresence" => RobotModel::Telepresence,
        raw::RawRobotModel::Named(n) if let Some((m, _)) = crate::model::ARM_JOINTS.iter().find(|(m, _)| m == n) => {
            RobotModel::Arm(m)
        }
        raw::RawRobotModel::Named(n) => {
            let d = Diagnostic::new(
                ErrorKind::UnknownVariant,
                cx.span(&format!("{rp}.model")),
                format!("unknown robot model `{n}`"),
            )
            .expected(format!("one of {}", ROBOT_MODELS.join(", ")))
            .suggest(n, ROBOT_MODELS.iter().copied());
            cx.push(d);
            RobotModel::Cartesian
        }
        // Its problems were reported where it was read (above).
        raw::RawRobotModel::Urdf(_) => user_urdf.map_or(RobotModel::Cartesian, RobotModel::Urdf),
    };
    let rgrasp = grasp(&mut cx, &format!("{rp}.grasp"), &r.grasp, &object, "robot grasp");
    let base = cx.vec3(
        &format!("{rp}.base"),
        r.base.as_ref(),
        &POSITION,
        "robot base",
        [0.0; 3],
    );
    let plant = plant(&mut cx, r.plant.as_ref(), controller.is_s0());
    let lim = r.limits.clone().unwrap_or_default();
    let limits = Limits {
        velocity: cx.num(
            &format!("{rp}.limits.velocity"),
            lim.velocity.as_ref(),
            &EE_VELOCITY,
            "the velocity limit",
        ),
        acceleration: cx.num(
            &format!("{rp}.limits.acceleration"),
            lim.acceleration.as_ref(),
            &EE_ACCELERATION,
            "the acceleration limit",
        ),
        workspace: cx.num(
            &format!("{rp}.limits.workspace"),
            lim.workspace.as_ref(),
            &WORKSPACE,
            "the workspace radius",
        ),
        force: cx.num(
            &format!("{rp}.limits.force"),
            lim.force.as_ref(),
            &EE_FORCE,
            "the force limit",
        ),
    };
    let sensor_rate = cx.num(
        &format!("{rp}.sensor_rate"),
        r.sensor_rate.as_ref(),
        &SENSOR_RATE,
        "the sensor rate",
    );
    cx.list_limit(&format!("{rp}.roles"), r.roles.len(), "roles");
    let mut roles = Vec::new();
    for (i, e) in r.roles.iter().enumerate().take(MAX_LIST) {
        let p = format!("{rp}.roles[{i}]");
        let at = cx.num(&format!("{p}.at"), Some(&e.at), &TIME_POINT, "the role switch time");
        let role = match e.role.as_str() {
            "follower" => Role::Follower,
            "proactive" => Role::Proactive,
            other => {
                let d = Diagnostic::new(
                    ErrorKind::UnknownVariant,
                    cx.span(&format!("{p}.role")),
                    format!("unknown role `{other}`"),
                )
                .expected("follower or proactive")
                .suggest(other, crate::signals::ROLES.iter().copied());
                cx.push(d);
                Role::Follower
            }
        };
        roles.push(RoleEntry { at, role });
    }
    let robot = Robot {
        model,
        grasp: rgrasp,
        base,
        plant,
        limits,
        sensor_rate,
        controller,
        controller_span: cx.span(&format!("{rp}.controller")),
        roles,
    };

    // Properties and assumptions.
    let props = |cx: &mut Cx, key: &str, list: &[raw::RawProperty], seen: &mut BTreeSet<String>| {
        cx.list_limit(key, list.len(), key);
        let mut out = Vec::new();
        for (i, p) in list.iter().enumerate().take(MAX_LIST) {
            let path = format!("{key}[{i}]");
            cx.ident(&format!("{path}.name"), &p.name, "property name");
            if !seen.insert(p.name.clone()) {
                cx.push(Diagnostic::new(
                    ErrorKind::Duplicate,
                    cx.span(&format!("{path}.name")),
                    format!("`{}` is defined twice", p.name),
                ));
            }
            if let Some((source, formula, latency)) = crate::templates::expand(cx, &path, p, &vocab) {
                out.push(Property {
                    name: p.name.clone(),
                    formula,
                    source,
                    latency,
                    raw: p.clone(),
                    span: cx.span(&path),
                });
            }
        }
        out
    };
    let mut seen = BTreeSet::new();
    let assume = props(&mut cx, "assume", &raw.assume, &mut seen);
    let properties = props(&mut cx, "properties", &raw.properties, &mut seen);

    if !cx.diags.is_empty() {
        let mut d = cx.diags;
        d.sort_by_key(|d| d.span.map(|s| (s.file.0, s.start)).unwrap_or((0, 0)));
        return Err(d);
    }
    Ok(Scenario {
        id,
        description: raw.description.clone(),
        duration,
        rate,
        seed: raw.seed.unwrap_or(0),
        trials,
        environment: Environment {
            gravity,
            obstacles,
            targets,
        },
        object,
        human,
        robot,
        assume,
        properties,
    })
}

fn intent_entry(
    cx: &mut Cx,
    p: &str,
    e: &raw::RawIntent,
    targets: &[String],
    vocab: &ScenarioVocabulary,
) -> Option<IntentEntry> {
    let span = cx.span(p);
    let triggers = e.at.is_some() as usize + e.when.is_some() as usize + e.after.is_some() as usize;
    let actions = e.goal.is_some() as usize
        + e.park.is_some() as usize
        + e.release.is_some() as usize
        + e.hold.is_some() as usize;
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
            .expected("one of goal: TARGET, park: TARGET, release: true, hold: true"),
        );
    }
    if triggers != 1 || actions != 1 {
        return None;
    }
    let trigger = if let Some(at) = &e.at {
        Trigger::At(cx.num(&format!("{p}.at"), Some(at), &TIME_POINT, "the intent time"))
    } else if let Some(after) = &e.after {
        Trigger::After(cx.num(&format!("{p}.after"), Some(after), &TIME_POINT, "the intent delay"))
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
    } else if let Some(v) = e.release {
        flag(cx, "release", v);
        Action::Release
    } else {
        flag(cx, "hold", e.hold.unwrap_or(true));
        Action::Hold
    };
    Some(IntentEntry { trigger, action, span })
}

fn plant(cx: &mut Cx, raw: Option<&raw::RawPlant>, s0: bool) -> Plant {
    let p = "partners.robot.plant";
    let mode = raw
        .map(|r| r.mode.as_str())
        .unwrap_or(if s0 { "virtual" } else { "admittance" });
    let get = |f: fn(&raw::RawPlant) -> &Option<Scalar>| raw.and_then(|r| f(r).as_ref());
    let unused = |cx: &mut Cx, key: &str, present: bool, mode: &str| {
        if present {
            cx.push(
                Diagnostic::new(
                    ErrorKind::UnknownKey,
                    cx.spans.key(&format!("{p}.{key}")),
                    format!("`{key}` has no meaning for the {mode} plant"),
                )
                .help("remove it or change `mode`"),
            );
        }
    };
    match mode {
        "admittance" => {
            unused(cx, "mass", get(|r| &r.mass).is_some(), mode);
            unused(cx, "damping", get(|r| &r.damping).is_some(), mode);
            Plant::Admittance {
                gain: cx.num(
                    &format!("{p}.gain"),
                    get(|r| &r.gain),
                    &ADMITTANCE_GAIN,
                    "the admittance gain K_A",
                ),
                time_constant: cx.num(
                    &format!("{p}.time_constant"),
                    get(|r| &r.time_constant),
                    &ADMITTANCE_TAU,
                    "the admittance time constant τ_A",
                ),
            }
        }
        "virtual" => {
            unused(cx, "gain", get(|r| &r.gain).is_some(), mode);
            unused(cx, "time_constant", get(|r| &r.time_constant).is_some(), mode);
            Plant::Virtual {
                mass: cx.num(
                    &format!("{p}.mass"),
                    get(|r| &r.mass),
                    &VIRTUAL_MASS,
                    "the virtual mass M",
                ),
                damping: cx.num(
                    &format!("{p}.damping"),
                    get(|r| &r.damping),
                    &VIRTUAL_DAMPING,
                    "the virtual damping D",
                ),
            }
        }
        other => {
            let d = Diagnostic::new(
                ErrorKind::UnknownVariant,
                cx.span(&format!("{p}.mode")),
                format!("unknown plant mode `{other}`"),
            )
            .expected("admittance or virtual")
            .suggest(other, ["admittance", "virtual"]);
            cx.push(d);
            Plant::Admittance {
                gain: Num::fixed(0.0167, Dim::ADMITTANCE, cx.span(p)),
                time_constant: Num::fixed(0.054, Dim::TIME, cx.span(p)),
            }
        }
    }
}

fn apf(
    cx: &mut Cx,
    p: &str,
    gain: &Option<Scalar>,
    catchment: &Option<Scalar>,
    start_ramp: &Option<Scalar>,
) -> ApfParams {
    ApfParams {
        target: None,
        gain: cx.num(&format!("{p}.gain"), gain.as_ref(), &APF_GAIN, "the APF gain ξ"),
        catchment: cx.num(
            &format!("{p}.catchment"),
            catchment.as_ref(),
            &APF_CATCHMENT,
            "the catchment radius d_t",
        ),
        start_ramp: cx.num(
            &format!("{p}.start_ramp"),
            start_ramp.as_ref(),
            &APF_START_RAMP,
            "the start ramp radius d_s",
        ),
    }
}

fn sng(cx: &mut Cx, p: &str, s: &raw::RawSng, targets: &[String]) -> SngParams {
    let space = match s.space.as_deref() {
        None | Some("plane") => SngSpace::Plane,
        Some("pose") => SngSpace::Pose,
        Some(other) => {
            let d = Diagnostic::new(
                ErrorKind::UnknownVariant,
                cx.span(&format!("{p}.space")),
                format!("unknown SNG space `{other}`"),
            )
            .expected("plane (the object's point in the horizontal plane) or pose (its full 6-D pose)")
            .suggest(other, ["plane", "pose"]);
            cx.push(d);
            SngSpace::Plane
        }
    };
    SngParams {
        goal: cx.name(&format!("{p}.goal"), &s.goal, targets, "goal"),
        space,
        alpha: cx.num(&format!("{p}.alpha"), s.alpha.as_ref(), &SNG_ALPHA, "the coverage α"),
        confidence: cx.num(
            &format!("{p}.confidence"),
            s.confidence.as_ref(),
            &SNG_CONFIDENCE,
            "the confidence Pc",
        ),
        speed: cx.num(&format!("{p}.speed"), s.speed.as_ref(), &SNG_SPEED, "the desired speed"),
        gain: cx.num(&format!("{p}.gain"), s.gain.as_ref(), &SNG_GAIN, "the gain K_v"),
        max_force: cx.num(
            &format!("{p}.max_force"),
            s.max_force.as_ref(),
            &SNG_MAX_FORCE,
            "the force limit u_max",
        ),
        min_radius: cx.num(
            &format!("{p}.min_radius"),
            s.min_radius.as_ref(),
            &SNG_MIN_RADIUS,
            "the smallest ball r_min",
        ),
    }
}

fn thmm(cx: &mut Cx, p: &str, t: Option<&raw::RawThmm>) -> ThmmParams {
    let d = raw::RawThmm::default();
    let t = t.unwrap_or(&d);
    ThmmParams {
        states: cx.num(
            &format!("{p}.states"),
            t.states.as_ref(),
            &THMM_STATES,
            "the number of states",
        ),
        lookahead: cx.num(
            &format!("{p}.lookahead"),
            t.lookahead.as_ref(),
            &THMM_LOOKAHEAD,
            "the look-ahead Δ",
        ),
        stiffness: cx.num(
            &format!("{p}.stiffness"),
            t.stiffness.as_ref(),
            &THMM_STIFFNESS,
            "the stiffness K_p",
        ),
        damping: cx.num(
            &format!("{p}.damping"),
            t.damping.as_ref(),
            &THMM_DAMPING,
            "the damping K_d",
        ),
    }
}

fn controller(cx: &mut Cx, raw: &raw::RawController, targets: &[String], files: &crate::urdf::Files) -> Controller {
    let p = "partners.robot.controller";
    match raw {
        raw::RawController::Passive(_) => Controller::Passive,
        raw::RawController::Apf(a) => {
            let mut params = apf(cx, p, &a.gain, &a.catchment, &a.start_ramp);
            params.target = Some(cx.name(&format!("{p}.target"), &a.target, targets, "APF target"));
            Controller::Apf(params)
        }
        raw::RawController::ConflictResolver(r) => Controller::ConflictResolver(ResolverParams {
            apf: apf(cx, p, &r.gain, &r.catchment, &r.start_ramp),
            window: cx.num(
                &format!("{p}.window"),
                r.window.as_ref(),
                &SETTLE_WINDOW,
                "the settling window n",
            ),
            settle_threshold: cx.num(
                &format!("{p}.settle_threshold"),
                r.settle_threshold.as_ref(),
                &SETTLE_THRESHOLD,
                "the settling threshold θ_THR",
            ),
            force_gate: cx.num(
                &format!("{p}.force_gate"),
                r.force_gate.as_ref(),
                &FORCE_GATE,
                "the force gate",
            ),
            workspace_radius: cx.num(
                &format!("{p}.workspace_radius"),
                r.workspace_radius.as_ref(),
                &WORKSPACE_RADIUS,
                "the workspace radius R_ws",
            ),
            workspace_centre: r.workspace_centre.as_ref().map(|c| {
                cx.vec3(
                    &format!("{p}.workspace_centre"),
                    Some(c),
                    &POSITION,
                    "the workspace circle's centre",
                    [0.0; 3],
                )
            }),
            fade: cx.num(&format!("{p}.fade"), r.fade.as_ref(), &FADE, "the fade time"),
            vote_window: cx.num(
                &format!("{p}.vote_window"),
                r.vote_window.as_ref(),
                &VOTE_WINDOW,
                "the voting window",
            ),
            vote_hop: cx.num(
                &format!("{p}.vote_hop"),
                r.vote_hop.as_ref(),
                &VOTE_HOP,
                "the voting hop",
            ),
            model: r
                .model
                .as_ref()
                .and_then(|m| crate::urdf::classifier(cx, p, m, r.model_sha256.as_deref(), files)),
        }),
        raw::RawController::Sng(s) => Controller::Sng(sng(cx, p, s, targets)),
        raw::RawController::Thmm(t) => Controller::Thmm(thmm(cx, p, Some(t))),
        raw::RawController::PlanInit(f) | raw::RawController::Homotopy(f) | raw::RawController::Mcdm(f) => {
            let params = FusionParams {
                sng: sng(cx, &format!("{p}.sng"), &f.sng, targets),
                thmm: thmm(cx, &format!("{p}.thmm"), f.thmm.as_ref()),
            };
            if params.sng.space == SngSpace::Pose {
                cx.push(
                    Diagnostic::new(
                        ErrorKind::UnknownVariant,
                        cx.span(&format!("{p}.sng.space")),
                        "the tHMM learner and its fusions learn planar paths; a 6-D pose plan runs only as `kind: sng`",
                    )
                    .help("use `kind: sng` for `space: pose`, or remove `space` to plan in the plane"),
                );
            }
            match raw {
                raw::RawController::PlanInit(_) => Controller::PlanInit(params),
                raw::RawController::Homotopy(_) => Controller::Homotopy(params),
                _ => Controller::Mcdm(params),
            }
        }
    }
}
