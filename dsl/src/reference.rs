//! The parameter reference (`docs/scenario-reference.md`, `dyad schema --reference`),
//! generated from the blocks' declarations (`crate::params`): every key of every block with
//! its kind, unit, default and the default's source, range, and meaning.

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
    out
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
