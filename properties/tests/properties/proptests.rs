//! The fast monitor equals the brute-force evaluator on random traces and random formulas
//! up to depth 4.

use super::brute;
use super::util::trace;
use dyad_dsl::formula::{CmpOp, Expr, Formula, Interval};
use proptest::prelude::*;

const DT: f64 = 0.5;

fn atom() -> impl Strategy<Value = Formula> {
    (prop_oneof![Just("a"), Just("b")], -3i32..3, any::<bool>()).prop_map(|(s, c, le)| Formula::Cmp {
        lhs: Expr::Column(s.into()),
        op: if le { CmpOp::Le } else { CmpOp::Ge },
        rhs: Expr::Const(c as f64),
    })
}

fn interval() -> impl Strategy<Value = Option<Interval>> {
    prop_oneof![
        Just(None),
        (0u32..6, 0u32..8).prop_map(|(lo, w)| Some(Interval {
            lo: lo as f64 * DT,
            hi: (lo + w) as f64 * DT
        })),
    ]
}

fn formula() -> impl Strategy<Value = Formula> {
    atom().prop_recursive(4, 32, 2, |inner| {
        let b = |f: Formula| Box::new(f);
        prop_oneof![
            inner.clone().prop_map(move |a| Formula::Not(b(a))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| Formula::And(b(x), b(y))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| Formula::Or(b(x), b(y))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| Formula::Implies(b(x), b(y))),
            (inner.clone(), inner.clone()).prop_map(move |(x, y)| Formula::Iff(b(x), b(y))),
            (interval(), inner.clone()).prop_map(move |(i, a)| Formula::Always(i, b(a))),
            (interval(), inner.clone()).prop_map(move |(i, a)| Formula::Eventually(i, b(a))),
            (interval(), inner.clone()).prop_map(move |(i, a)| Formula::Once(i, b(a))),
            (interval(), inner.clone()).prop_map(move |(i, a)| Formula::Historically(i, b(a))),
            (interval(), inner.clone(), inner.clone()).prop_map(move |(i, x, y)| Formula::Until(i, b(x), b(y))),
            (interval(), inner.clone(), inner.clone()).prop_map(move |(i, x, y)| Formula::Since(i, b(x), b(y))),
            inner.clone().prop_map(move |a| Formula::Rise(b(a))),
            inner.clone().prop_map(move |a| Formula::Fall(b(a))),
            inner.clone().prop_map(move |a| Formula::Prev(b(a))),
            inner.prop_map(move |a| Formula::Next(b(a))),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]
    #[test]
    fn fast_monitor_equals_brute_force(
        f in formula(),
        a in proptest::collection::vec(-4i32..4, 1..24),
        seed in any::<u64>(),
    ) {
        let n = a.len();
        let b: Vec<f64> = (0..n).map(|k| (((seed >> (k % 60)) & 7) as f64) - 3.5).collect();
        let a: Vec<f64> = a.into_iter().map(f64::from).collect();
        let t = trace(DT, &[("a", &a), ("b", &b)]);
        let fast = dyad_properties::stl::robustness(&f, &t).unwrap();
        for k in 0..n {
            let slow = brute::rho(&f, &t, k as i64);
            prop_assert_eq!(fast[k], slow, "k = {} in {}", k, f);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]
    #[test]
    fn csv_text_is_read_or_refused(text in "[a-z0-9.,;\"\\n\\r eE+-]{0,400}", wide in 0usize..3000) {
        // Random CSV-ish text alone, and after a valid file of `t` and `wide` columns over
        // two rows: columns of equal length with a name each, or an error naming a line —
        // never a panic.
        let _ = dyad_properties::csv::CsvColumns::parse(&text);
        let header: Vec<String> = std::iter::once("t".to_string()).chain((0..wide).map(|i| format!("c{i}"))).collect();
        let row = |t: &str| std::iter::once(t.to_string()).chain((0..wide).map(|_| "1".to_string())).collect::<Vec<_>>().join(",");
        let valid = format!("{}\n{}\n{}\n", header.join(","), row("0"), row("0.001"));
        let c = dyad_properties::csv::CsvColumns::parse(&valid).unwrap();
        prop_assert_eq!(c.names().len(), wide + 1);
        match dyad_properties::csv::CsvColumns::parse(&format!("{valid}{text}")) {
            Ok(c) => prop_assert_eq!(c.names().len(), wide + 1),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
