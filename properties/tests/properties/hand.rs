//! Hand-worked traces: the start- and end-of-trace cases of docs/monitor.md §2–3.

use super::util::{formula, rho, trace};
use dyad_properties::stl::{MonitorError, robustness};

const INF: f64 = f64::INFINITY;

#[test]
fn truncation_at_the_end_follows_option_a() {
    // docs/monitor.md §3: eventually(always[0,1](x > 0)) on x = [-1, 2, -3, 4, 5] is 5 under
    // truncation (the last window holds one sample).
    let t = trace(1.0, &[("x", &[-1.0, 2.0, -3.0, 4.0, 5.0])]);
    assert_eq!(rho("eventually (always[0 s, 1 s] (x > 0))", &t)[0], 5.0);
    assert_eq!(rho("always[0 s, 1 s] (x > 0)", &t), vec![-1.0, -3.0, -3.0, 4.0, 5.0]);
    // Windows entirely past the end are empty: +inf for always, -inf for eventually.
    assert_eq!(rho("always[5 s, 6 s] (x > 0)", &t), vec![INF; 5]);
    assert_eq!(rho("eventually[5 s, 6 s] (x > 0)", &t), vec![-INF; 5]);
    assert_eq!(
        rho("eventually[3 s, 9 s] (x > 0)", &t),
        vec![5.0, 5.0, -INF, -INF, -INF]
    );
}

#[test]
fn until_needs_phi_before_the_witness_only() {
    // phi fails exactly where psi holds: RTAMT's `until_phi_not_needed_at_psi_instant`.
    let t = trace(1.0, &[("p", &[1.0, 1.0, -1.0]), ("q", &[-1.0, -1.0, 1.0])]);
    assert_eq!(rho("(p > 0) until (q > 0)", &t), vec![1.0, 1.0, 1.0]);
    assert_eq!(rho("(p > 0) until[1 s, 2 s] (q > 0)", &t), vec![1.0, 1.0, -INF]);
    assert_eq!(rho("(p > 0) until[0 s, 1 s] (q > 0)", &t), vec![-1.0, 1.0, 1.0]);
}

#[test]
fn past_operators_at_the_start_of_the_trace() {
    let t = trace(1.0, &[("x", &[3.0, -1.0, 2.0])]);
    assert_eq!(rho("once[1 s, 1 s] (x > 0)", &t), vec![-INF, 3.0, -1.0]);
    assert_eq!(rho("historically[1 s, 5 s] (x > 0)", &t), vec![INF, 3.0, -1.0]);
    assert_eq!(rho("(x > 0) since[1 s, 2 s] (x > 0)", &t), vec![-INF, -1.0, -1.0]);
    assert_eq!(rho("prev (x > 0)", &t), vec![INF, 3.0, -1.0]);
}

#[test]
fn bounds_in_seconds_become_samples() {
    let t = trace(0.01, &[("x", &[1.0, 2.0, 3.0, 4.0])]);
    assert_eq!(rho("eventually[0 s, 20 ms] (x > 0)", &t), vec![3.0, 4.0, 4.0, 4.0]);
    let f = formula("eventually[0 s, 15 ms] (x > 0)", &["x"]);
    assert_eq!(
        robustness(&f, &t),
        Err(MonitorError::Bound {
            bound: 0.015,
            period: 0.01
        })
    );
}

#[test]
fn nan_in_a_signal_is_an_error_naming_it_and_the_time() {
    let t = trace(0.5, &[("x", &[1.0, f64::NAN, 3.0])]);
    let f = formula("always (x > 0)", &["x"]);
    assert_eq!(
        robustness(&f, &t),
        Err(MonitorError::NotANumber {
            what: "x".into(),
            t: 0.5
        })
    );
    let t = trace(0.5, &[("x", &[0.0, 1.0])]);
    let f = formula("x / x > 0", &["x"]);
    assert!(matches!(robustness(&f, &t), Err(MonitorError::NotANumber { t, .. }) if t == 0.0));
}

#[test]
fn enum_indicators_are_plus_or_minus_one_half() {
    let t = trace(1.0, &[("role", &[0.0, 1.0, 0.0])]);
    assert_eq!(rho("role >= 0.5", &t), vec![-0.5, 0.5, -0.5]);
}
