//! The parameter reference (`docs/scenario-reference.md`, `dyad schema --reference`),
//! generated from the blocks' declarations (`crate::params`): every key of every block with
//! its kind, unit, default and the default's source, range, and meaning; then the signal
//! vocabulary (`crate::signals`) and the unit symbols (`crate::units`).

use crate::controllers::Controller;
use crate::model::{Human, Limits, Plant};
use crate::params::{Block, FieldDoc};

/// Where each block lives in a scenario file.
fn blocks() -> Vec<(String, String, Vec<FieldDoc>)> {
    let mut out = vec![
        (
            "partners.human".to_string(),
            "The human partner (`model: intent-driven`).".to_string(),
            Human::fields(),
        ),
        (
            "partners.robot.limits".to_string(),
            "Limits of the robot's end effector.".to_string(),
            Limits::fields(),
        ),
    ];
    for (word, doc, fields) in Plant::layouts() {
        out.push((format!("partners.robot.plant (mode: {word})"), doc, fields));
    }
    for (word, doc, fields) in Controller::layouts() {
        out.push((format!("partners.robot.controller (kind: {word})"), doc, fields));
    }
    for (path, doc, fields) in crate::teleop::reference_blocks() {
        out.push((path.to_string(), doc.to_string(), fields));
    }
    out
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn table(out: &mut String, prefix: &str, fields: &[FieldDoc], nested: &mut Vec<(String, Vec<FieldDoc>)>) {
    out.push_str("| key | value | default | range | meaning |\n|---|---|---|---|---|\n");
    for f in fields {
        let spec = &f.spec;
        let default = match spec.default {
            Some(d) => {
                let mut s = crate::units::fmt_quantity(d, spec.dim);
                if !spec.source.is_empty() {
                    s.push_str(&format!(" ({})", spec.source));
                }
                s
            }
            None if spec.required => "required".into(),
            None if !spec.source.is_empty() => spec.source.to_string(),
            None => "—".into(),
        };
        let range = if spec.lo.is_finite() || spec.hi.is_finite() {
            format!(
                "{}{}, {}]",
                if spec.lo_open { "(" } else { "[" },
                if spec.lo.is_finite() {
                    crate::units::fmt_num(spec.lo)
                } else {
                    "−∞".into()
                },
                if spec.hi.is_finite() {
                    crate::units::fmt_num(spec.hi)
                } else {
                    "∞".into()
                }
            )
        } else {
            "—".into()
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            f.key,
            cell(&f.kind),
            cell(&default),
            range,
            cell(&f.doc)
        ));
        if let Some((_, inner)) = &f.nested {
            nested.push((format!("{prefix}.{}", f.key), inner.clone()));
        }
    }
    out.push('\n');
}

/// The reference as Markdown.
pub fn markdown() -> String {
    let mut out = String::from(
        "# Scenario parameter reference\n\n\
         Generated from the parameters' declarations (`dsl/src/controllers.rs`, `dsl/src/model.rs`) by\n\
         `dyad schema --reference`; a test keeps this file current. Values are in SI units unless a\n\
         unit is written (`docs/scenario-format.md`); a default's source is in brackets: a seed paper\n\
         (`docs/algorithms.md` names them), or `[DECISION]` where the papers give no value. Any number\n\
         may be a distribution (`uniform(a, b)`, `normal(mu, sigma)`, `choice(…)`, `grid(a, b, n)`),\n\
         whose whole support must lie in the range.\n\n",
    );
    for (path, doc, fields) in blocks() {
        out.push_str(&format!("## `{path}`\n\n{doc}\n\n"));
        let prefix = path.split(' ').next().unwrap_or("").to_string();
        section(&mut out, &prefix, &fields, false);
    }
    signals(&mut out);
    units(&mut out);
    out
}

/// The signal vocabulary (`crate::signals`): what formulas may name.
fn signals(out: &mut String) {
    use crate::signals::{Availability, BASE_SIGNALS, BODIES, BODY_SIGNALS, JOINT_SIGNALS, SIGNALS, SignalKind};
    out.push_str(
        "## Signals\n\n\
         What a formula may name (`crate::signals`, the one list the engine, the monitor and the\n\
         traces share). World frame, z up, SI units; a vector `v` is the columns `v.x`, `v.y`,\n\
         `v.z` and, in a formula, `norm(v)` or `v.x`. Enum and event comparisons\n\
         (`robot.role == follower`) have robustness ±0.5.\n\n\
         | signal | kind | unit | published | meaning |\n|---|---|---|---|---|\n",
    );
    for sig in SIGNALS {
        let kind = match sig.kind {
            SignalKind::Scalar => "scalar".to_string(),
            SignalKind::Vector => "vector".to_string(),
            SignalKind::Enum(labels) => format!("enum: {}", labels.join(", ")),
            SignalKind::TargetEnum => "enum: the target names, none".to_string(),
            SignalKind::Event => "event (1 on the tick)".to_string(),
            SignalKind::Flag => "flag (1 while true)".to_string(),
        };
        let published = match sig.availability {
            Availability::Everywhere => "always".to_string(),
            Availability::Always => "carrying tasks".to_string(),
            Availability::Controller([crate::signals::TELEOP]) => "teleoperation tasks".to_string(),
            Availability::Controller(kinds) => format!("controllers {}", kinds.join(", ")),
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            sig.name,
            kind,
            unit(sig.dim),
            published,
            cell(sig.doc)
        ));
    }
    for (base, revolute, prismatic, doc) in JOINT_SIGNALS {
        out.push_str(&format!(
            "| `{base}.j1` … `{base}.jN` | scalar per joint, root first | {} (revolute), {} (prismatic) | articulated robots | {} |\n",
            revolute.si_unit(),
            prismatic.si_unit(),
            cell(doc)
        ));
    }
    for (name, dim, doc) in BODY_SIGNALS {
        out.push_str(&format!(
            "| `{name}` | scalar | {} | robots with a body (arms, bases) | {} |\n",
            dim.si_unit(),
            cell(doc)
        ));
    }
    for (name, dim, doc) in BASE_SIGNALS {
        out.push_str(&format!(
            "| `{name}` | scalar | {} | robots that drive on the floor (`telepresence`) | {} |\n",
            dim.si_unit(),
            cell(doc)
        ));
    }
    let bodies: Vec<String> = BODIES.iter().map(|(b, _)| format!("`{b}`")).collect();
    out.push_str(&format!(
        "\nDerived signals: `dist(A, B)` (m), the distance between two points, each a body ({}) or a\n\
         target name; `clearance(object)` (m), the object's signed distance from its shape to the\n\
         nearest obstacle (negative when penetrating).\n\n",
        bodies.join(", ")
    ));
}

/// A dimension's SI unit, or a dash for a pure number.
fn unit(d: crate::units::Dim) -> String {
    if d == crate::units::Dim::NONE {
        "—".into()
    } else {
        d.si_unit()
    }
}

/// The unit symbols the grammar accepts.
fn units(out: &mut String) {
    out.push_str(
        "## Units\n\n\
         Symbols, case-sensitive, combined with `*`, `/`, `^` and parentheses without spaces\n\
         (`N*s/m`, `(m/s)/N`, `m/s^2`); a bare number is SI in the field's unit.\n\n\
         | symbol | quantity | in SI |\n|---|---|---|\n",
    );
    for u in crate::units::UNITS {
        out.push_str(&format!(
            "| `{}` | {} | {} {} |\n",
            u.symbol,
            u.dim.quantity(),
            crate::units::fmt_num(u.scale),
            u.dim.si_unit()
        ));
    }
}

/// A block's table, then each nested block's, in file order.
fn section(out: &mut String, prefix: &str, fields: &[FieldDoc], heading: bool) {
    if heading {
        out.push_str(&format!("### `{prefix}`\n\n"));
    }
    let mut nested = Vec::new();
    table(out, prefix, fields, &mut nested);
    for (p, inner) in nested {
        section(out, &p, &inner, true);
    }
}
