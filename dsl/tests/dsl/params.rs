//! One declaration per parameter: every number declared in a block (`block!`) is validated,
//! becomes a family parameter when it is a distribution, is written back by an instance, and
//! is described by the JSON Schema — all from its declaration, for every controller kind,
//! plant mode, the human and the limits.

use super::util::base;
use dyad_dsl::controllers::Controller;
use dyad_dsl::model::{Human, Limits, Plant};
use dyad_dsl::params::{Block, FieldDoc};
use dyad_dsl::units::Dim;
use dyad_dsl::{ErrorKind, Site, load_str};

/// The scenario text with `key: value` inside a block.
type Writer = Box<dyn Fn(&str, &str) -> String>;

/// Where a block's keys are written, the text that puts it there, and its fields.
struct Case {
    path: String,
    fields: Vec<FieldDoc>,
    write: Writer,
}

fn controller_block(kind: &str) -> String {
    match kind {
        "apf" => "kind: apf, target: B".into(),
        "sng" => "kind: sng, goal: B".into(),
        "plan-init" | "homotopy" | "mcdm" => format!("kind: {kind}, sng: {{ goal: B }}"),
        "tp-gmm-attractor" => format!(
            "kind: tp-gmm-attractor, model: {}/../scenarios/transport/s2.tpgmm, target: B",
            env!("CARGO_MANIFEST_DIR")
        ),
        "demonstrator" => "kind: demonstrator, target: B".into(),
        k => format!("kind: {k}"),
    }
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (kind, _, fields) in Controller::layouts() {
        let k = kind.to_string();
        out.push(Case {
            path: "partners.robot.controller".into(),
            fields,
            write: Box::new(move |key, value| {
                base().replace(
                    "controller: { kind: passive }",
                    &format!("controller: {{ {}, {key}: \"{value}\" }}", controller_block(&k)),
                )
            }),
        });
    }
    for (mode, _, fields) in Plant::layouts() {
        let m = mode.to_string();
        out.push(Case {
            path: "partners.robot.plant".into(),
            fields,
            write: Box::new(move |key, value| {
                base().replace(
                    "    controller: { kind: passive }",
                    &format!("    controller: {{ kind: passive }}\n    plant: {{ mode: {m}, {key}: \"{value}\" }}"),
                )
            }),
        });
    }
    out.push(Case {
        path: "partners.robot.limits".into(),
        fields: Limits::fields(),
        write: Box::new(|key, value| {
            base().replace(
                "    controller: { kind: passive }",
                &format!("    controller: {{ kind: passive }}\n    limits: {{ {key}: \"{value}\" }}"),
            )
        }),
    });
    out.push(Case {
        path: "partners.human".into(),
        fields: Human::fields(),
        write: Box::new(|key, value| base().replace("    intent:", &format!("    {key}: \"{value}\"\n    intent:"))),
    });
    out
}

/// A value of `f` written with its unit.
fn quantity(v: f64, dim: Dim) -> String {
    if dim == Dim::NONE {
        format!("{v}")
    } else {
        format!("{v} {}", dim.si_unit())
    }
}

#[test]
fn every_declared_number_is_validated_varied_written_back_and_described() {
    let schema = dyad_dsl::schema::json_schema_text();
    let mut checked = 0;
    for case in cases() {
        for f in case
            .fields
            .iter()
            .filter(|f| f.kind.contains('(') || f.kind == "whole number" || f.kind == "number")
        {
            let spec = &f.spec;
            let Some(default) = spec.default else { continue };
            let path = format!("{}.{}", case.path, f.key);
            // Above its range: refused at that key.
            let over = (case.write)(f.key, &quantity(spec.hi * 2.0 + 1.0, spec.dim));
            let e = load_str("x.yaml", &over)
                .err()
                .unwrap_or_else(|| panic!("{path}: accepted above its range"));
            assert!(
                e.diagnostics.iter().any(|d| d.kind == ErrorKind::OutOfRange),
                "{path}: {}",
                e.render(false)
            );
            // A distribution inside its range: a family parameter at that path.
            // From the default up, halfway to the range's end (or to twice the default).
            let (lo, hi) = if spec.integer {
                (default, default + 1.0)
            } else {
                (
                    default,
                    default + (spec.hi.min(default.abs() * 2.0 + 1.0) - default) * 0.5,
                )
            };
            let value = if spec.integer {
                format!("choice({}, {})", quantity(lo, spec.dim), quantity(hi, spec.dim))
            } else {
                format!("uniform({}, {})", quantity(lo, spec.dim), quantity(hi, spec.dim))
            };
            let family = (case.write)(f.key, &value);
            let s = load_str("x.yaml", &family)
                .unwrap_or_else(|e| panic!("{path} = {value}: {}", e.render(false)))
                .scenario;
            assert!(
                s.sites()
                    .iter()
                    .any(|site| matches!(site, Site::Num { path: p, .. } if *p == path)),
                "{path} is not a family parameter: {:?}",
                s.sites()
            );
            // The instance writes it back, and the written file loads to the same instance.
            let inst = s.nominal();
            let again = load_str("i.yaml", &inst.to_yaml()).unwrap().scenario.nominal();
            assert_eq!(again, inst, "{path}");
            assert!(
                inst.to_yaml().contains(&format!("{}:", f.key)),
                "{path} not written back"
            );
            // The schema describes it with its unit and default.
            assert!(
                schema.contains(&f.description().replace('"', "\\\"")),
                "{path}: {}",
                f.description()
            );
            checked += 1;
        }
    }
    // 36 today: every number of the four controller blocks that have them, both plant modes,
    // the limits and the human (fusions nest the sng and thmm blocks checked on their own).
    assert!(checked >= 36, "{checked} parameters checked");
}
