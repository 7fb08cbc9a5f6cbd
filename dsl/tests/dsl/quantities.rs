//! Quantities with units, checked against hand-computed SI values.

use dyad_dsl::parse::{ScalarSyntax, parse_scalar};
use dyad_dsl::units::Dim;

fn q(text: &str) -> (f64, Option<Dim>) {
    match parse_scalar(text).unwrap() {
        ScalarSyntax::Quantity(q) => (q.si, q.dim),
        other => panic!("{text}: {other:?}"),
    }
}

#[test]
fn the_issue_examples_fold_to_si() {
    assert_eq!(q("40 N"), (40.0, Some(Dim::FORCE)));
    assert_eq!(q("8 cm"), (0.08, Some(Dim::LENGTH)));
    assert_eq!(q("150 ms"), (0.15, Some(Dim::TIME)));
    assert_eq!(q("1 kHz"), (1000.0, Some(Dim::FREQUENCY)));
    assert_eq!(q("0.08 rad"), (0.08, Some(Dim::ANGLE)));
    assert_eq!(q("10 deg").0, 10.0 * std::f64::consts::PI / 180.0);
    assert_eq!(q("400 N*s/m"), (400.0, Some(Dim::DAMPING)));
    assert_eq!(q("2.5 kg"), (2.5, Some(Dim::MASS)));
    assert_eq!(q("0.0167 (m/s)/N"), (0.0167, Some(Dim::ADMITTANCE)));
    assert_eq!(q("9.81 m/s^2"), (9.81, Some(Dim::ACCELERATION)));
    assert_eq!(q("-0.15 m"), (-0.15, Some(Dim::LENGTH)));
    assert_eq!(q("1e-3"), (1e-3, None));
    assert_eq!(q("250g").0, 0.25);
    assert_eq!(q("2 N*m"), (2.0, Some(Dim::TORQUE)));
    assert_eq!(q("3 N/m"), (3.0, Some(Dim::STIFFNESS)));
}

#[test]
fn derived_units_agree_with_base_units() {
    // N = kg*m/s^2, so N*s/m = kg/s.
    assert_eq!(q("1 kg/s").1, q("1 N*s/m").1);
    assert_eq!(q("1 kg*m/s^2").1, Some(Dim::FORCE));
    assert_eq!(q("1 (m/s)/N").1, q("1 s/kg").1);
}

#[test]
fn unknown_units_and_non_finite_numbers_are_errors() {
    let e = parse_scalar("3 furlong").unwrap_err();
    assert_eq!(e.kind, dyad_dsl::ErrorKind::UnknownUnit);
    let e = parse_scalar("1 Nm").unwrap_err();
    assert_eq!(e.kind, dyad_dsl::ErrorKind::UnknownUnit);
    assert_eq!(e.help.as_deref(), Some("did you mean `N`?"));
    assert_eq!(parse_scalar("nan").unwrap_err().kind, dyad_dsl::ErrorKind::NotFinite);
    assert_eq!(parse_scalar("-inf N").unwrap_err().kind, dyad_dsl::ErrorKind::NotFinite);
    assert_eq!(
        parse_scalar("1e400 m").unwrap_err().kind,
        dyad_dsl::ErrorKind::NotFinite
    );
    assert_eq!(parse_scalar("").unwrap_err().kind, dyad_dsl::ErrorKind::Syntax);
}

#[test]
fn distributions_parse_with_their_arguments() {
    match parse_scalar("uniform(100 ms, 300 ms)").unwrap() {
        ScalarSyntax::Distribution { name, args } => {
            assert_eq!(name, "uniform");
            assert_eq!(args.iter().map(|a| a.si).collect::<Vec<_>>(), vec![0.1, 0.3]);
        }
        _ => panic!(),
    }
    for t in ["normal(1 N, 0.1 N)", "choice(1, 2, 3)", "grid(10 N, 40 N, 4)"] {
        assert!(
            matches!(parse_scalar(t).unwrap(), ScalarSyntax::Distribution { .. }),
            "{t}"
        );
    }
}
