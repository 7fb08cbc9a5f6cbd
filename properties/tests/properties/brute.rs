//! A brute-force evaluator written straight from the definitions of docs/monitor.md §2, with
//! no sliding windows and no decompositions: the oracle for the fast monitor.

use dyad_dsl::formula::{Formula, cmp_robustness};
use dyad_properties::stl::Columns;
use dyad_properties::stl::robustness::eval_expr;

fn s(t: f64, dt: f64) -> i64 {
    (t / dt).round() as i64
}

/// ρ(f, k) by the book.
pub fn rho(f: &Formula, c: &dyn Columns, k: i64) -> f64 {
    let n = c.samples() as i64;
    let dt = c.period();
    let win = |iv: &Option<dyad_dsl::formula::Interval>| iv.map_or((0, i64::MAX / 4), |i| (s(i.lo, dt), s(i.hi, dt)));
    use Formula::*;
    match f {
        Bool(b) => {
            if *b {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            }
        }
        Cmp { lhs, op, rhs } => cmp_robustness(
            eval_expr(lhs, c).unwrap()[k as usize],
            *op,
            eval_expr(rhs, c).unwrap()[k as usize],
        ),
        Indicator(e) => eval_expr(e, c).unwrap()[k as usize] - 0.5,
        Not(a) => -rho(a, c, k),
        And(a, b) => rho(a, c, k).min(rho(b, c, k)),
        Or(a, b) => rho(a, c, k).max(rho(b, c, k)),
        Implies(a, b) => (-rho(a, c, k)).max(rho(b, c, k)),
        Iff(a, b) => {
            let (x, y) = (rho(a, c, k), rho(b, c, k));
            if x == y { -0.0 } else { -(x - y).abs() }
        }
        Always(iv, a) => {
            let (lo, hi) = win(iv);
            (k + lo..=(k.saturating_add(hi)).min(n - 1))
                .map(|j| rho(a, c, j))
                .fold(f64::INFINITY, f64::min)
        }
        Eventually(iv, a) => {
            let (lo, hi) = win(iv);
            (k + lo..=(k.saturating_add(hi)).min(n - 1))
                .map(|j| rho(a, c, j))
                .fold(f64::NEG_INFINITY, f64::max)
        }
        Historically(iv, a) => {
            let (lo, hi) = win(iv);
            ((k - hi).max(0)..=k - lo)
                .map(|j| rho(a, c, j))
                .fold(f64::INFINITY, f64::min)
        }
        Once(iv, a) => {
            let (lo, hi) = win(iv);
            ((k - hi).max(0)..=k - lo)
                .map(|j| rho(a, c, j))
                .fold(f64::NEG_INFINITY, f64::max)
        }
        Until(iv, a, b) => {
            let (lo, hi) = win(iv);
            (k + lo..=(k.saturating_add(hi)).min(n - 1))
                .map(|j| rho(b, c, j).min((k..j).map(|i| rho(a, c, i)).fold(f64::INFINITY, f64::min)))
                .fold(f64::NEG_INFINITY, f64::max)
        }
        Since(iv, a, b) => {
            let (lo, hi) = win(iv);
            ((k - hi).max(0)..=k - lo)
                .map(|j| rho(b, c, j).min((j + 1..=k).map(|i| rho(a, c, i)).fold(f64::INFINITY, f64::min)))
                .fold(f64::NEG_INFINITY, f64::max)
        }
        Rise(a) => {
            if k == 0 {
                rho(a, c, 0)
            } else {
                (-rho(a, c, k - 1)).min(rho(a, c, k))
            }
        }
        Fall(a) => {
            if k == 0 {
                -rho(a, c, 0)
            } else {
                rho(a, c, k - 1).min(-rho(a, c, k))
            }
        }
        Prev(a) => {
            if k == 0 {
                f64::INFINITY
            } else {
                rho(a, c, k - 1)
            }
        }
        Next(a) => {
            if k + 1 >= n {
                f64::INFINITY
            } else {
                rho(a, c, k + 1)
            }
        }
    }
}
