//! The explorer against synthetic runners whose unsafe regions are known in closed form,
//! so every expected number comes from the region's definition, not from the explorer.

use dyad_dsl::model::Scenario;
use dyad_dsl::{Dist, Instance};
use dyad_explore::report::merge;
use dyad_explore::space::{Coord, Space, continuous};
use dyad_explore::{Config, Evaluation, ExploreError, Margin, Method, Shard, family};
use dyad_properties::Outcome;

/// The default family with its human parameters replaced by `human` (YAML lines).
fn family(human: &str) -> Scenario {
    let text = dyad_dsl::DEFAULT_SCENARIO
        .replace("    stiffness: uniform(150 N/m, 400 N/m)\n", "")
        .replace("    reaction_delay: uniform(100 ms, 300 ms)\n", "")
        .replace("    max_force: uniform(20 N, 60 N)\n", human);
    dyad_dsl::load_str("synthetic.yaml", &text).unwrap().scenario
}

const CONTINUOUS: &str = "    stiffness: uniform(150 N/m, 400 N/m)\n    reaction_delay: uniform(100 ms, 300 ms)\n    max_force: uniform(20 N, 60 N)\n";

/// A checked run whose first property has robustness `rho` (the second always holds).
fn eval(rho: f64) -> Evaluation {
    let m = |r: f64| Margin {
        holds: r > 0.0,
        robustness: r,
        at_s: 1.0,
    };
    Evaluation::checked(
        if rho > 0.0 { Outcome::Holds } else { Outcome::Violated },
        vec![m(rho), m(1.0)],
        0.0,
    )
}

fn stiffness(i: &Instance) -> f64 {
    i.human.stiffness.value()
}

fn cfg(method: Method, budget: usize, seed: u64, jobs: usize) -> Config {
    Config {
        budget,
        method,
        seed,
        shard: Shard::ALL,
        jobs,
        shrink_budget: 64,
        ..Config::default()
    }
}

#[test]
fn coordinates_map_through_the_distributions_quantiles() {
    let u = Dist::Uniform { lo: 100.0, hi: 300.0 };
    assert_eq!(continuous(&u, -1.0), 100.0);
    assert_eq!(continuous(&u, 0.0), 200.0);
    assert_eq!(continuous(&u, 1.0), 300.0);
    assert_eq!(continuous(&u, 0.5), 250.0);
    let n = Dist::Normal { mu: 10.0, sigma: 2.0 };
    assert_eq!(continuous(&n, 0.0), 10.0);
    assert!((continuous(&n, 1.0) - 16.0).abs() < 1e-6, "u = 1 is the +3σ truncation");
    // Φ(1) = 0.841344746, Φ(3) = 0.998650102 (tables): the u that maps to μ + σ.
    let u1 = (0.841_344_746 - 0.5) / (0.998_650_102 - 0.5);
    assert!((continuous(&n, u1) - 12.0).abs() < 1e-6);
    assert!((continuous(&n, -u1) - 8.0).abs() < 1e-6);
}

#[test]
fn discrete_values_are_ordered_nominal_first() {
    let s = family("    reaction_delay: choice(300 ms, 100 ms, 200 ms)\n    max_force: grid(20 N, 60 N, 5)\n");
    let space = Space::of(&s);
    let vals = |d: usize| -> Vec<f64> {
        (0..5)
            .filter_map(|i| match space.value(d, Coord::I(i)) {
                dyad_dsl::Value::Num(x) => Some(x),
                _ => None,
            })
            .collect()
    };
    let (rd, mf) = (
        space
            .dims
            .iter()
            .position(|d| d.path.ends_with("reaction_delay"))
            .unwrap(),
        space.dims.iter().position(|d| d.path.ends_with("max_force")).unwrap(),
    );
    // choice: nominal is the first written (0.3 s), then by distance: 0.2, 0.1.
    assert_eq!(&vals(rd)[..3], &[0.3, 0.2, 0.1]);
    // grid 20..60 in 5: nominal is the middle (40), then 30, 50 (ties keep file order), 20, 60.
    assert_eq!(vals(mf), vec![40.0, 30.0, 50.0, 20.0, 60.0]);
}

#[test]
fn a_sweep_covers_every_combination_exactly_once() {
    let s = family("    reaction_delay: choice(100 ms, 200 ms, 300 ms)\n    max_force: grid(20 N, 60 N, 4)\n");
    let seen = std::sync::Mutex::new(Vec::new());
    let runner = |i: &Instance| {
        seen.lock()
            .unwrap()
            .push((i.human.reaction_delay.value(), i.human.max_force.value()));
        eval(1.0)
    };
    let r = family::check(&s, "s", &runner, &cfg(Method::Auto, 12, 0, 2), &mut |_| {})
        .unwrap()
        .result;
    assert_eq!(r.method, "sweep");
    assert_eq!(r.runs, 12);
    let mut pairs = seen.into_inner().unwrap();
    pairs.remove(0); // the nominal run
    pairs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    pairs.dedup();
    assert_eq!(pairs.len(), 12, "3 × 4 distinct combinations");
    for c in &r.coverage {
        let each = if c.parameter.ends_with("reaction_delay") { 4 } else { 3 };
        assert!(c.values.values().all(|n| *n == each), "{c:?}");
    }
    // Too many combinations for the budget: refused, with the count.
    let too_many = family::check(&s, "s", &runner_holds, &cfg(Method::Sweep, 5, 0, 1), &mut |_| {});
    assert!(matches!(
        too_many,
        Err(ExploreError::SweepTooLarge { points: 12, budget: 5 })
    ));
}

fn runner_holds(_: &Instance) -> Evaluation {
    eval(1.0)
}

/// Unsafe above 350 N/m of grip stiffness (robustness 350 − k).
fn stiff_runner(i: &Instance) -> Evaluation {
    eval(350.0 - stiffness(i))
}

#[test]
fn random_finds_and_shrinks_to_the_boundary_with_the_rest_nominal() {
    let s = family(CONTINUOUS);
    let r = family::check(&s, "s", &stiff_runner, &cfg(Method::Random, 100, 3, 2), &mut |_| {})
        .unwrap()
        .result;
    assert_eq!(r.outcome, Outcome::Violated);
    let c = &r.counterexamples[0];
    assert_eq!(c.property, "bounded-force");
    let k: f64 = c.values["partners.human.stiffness"].parse().unwrap();
    // Region: k > 350 in [150, 400]; proptest then six halvings toward 275 leave it within
    // 125/64 N/m of the boundary.
    assert!(k > 350.0 && k < 350.0 + 125.0 / 64.0 + 1e-9, "k = {k}");
    assert_eq!(c.values["partners.human.reaction_delay"], "0.2");
    assert_eq!(c.values["partners.human.max_force"], "40");
    assert!(c.shrink_runs <= 64);
    // Region volume is 50/250 = 20 %: the violation count over 100 draws is binomial.
    let v = r.properties[0].violations;
    assert!((8..=34).contains(&v), "{v} violations in 100 draws of a 20 % region");
}

#[test]
fn results_do_not_depend_on_jobs_and_shards_merge_to_the_whole() {
    let s = family(CONTINUOUS);
    for method in [Method::Random, Method::Search, Method::Cma] {
        let one = family::check(&s, "s", &stiff_runner, &cfg(method, 48, 7, 1), &mut |_| {})
            .unwrap()
            .result;
        let two = family::check(&s, "s", &stiff_runner, &cfg(method, 48, 7, 2), &mut |_| {})
            .unwrap()
            .result;
        assert_eq!(one.counterexamples, two.counterexamples, "{method:?}");
        assert_eq!(one.properties, two.properties, "{method:?}");
    }
    // Random case i is the same in every shard: three shards merge to the unsharded counts.
    let whole = family::check(&s, "s", &stiff_runner, &cfg(Method::Random, 48, 7, 2), &mut |_| {})
        .unwrap()
        .result;
    let parts: Vec<_> = (1..=3)
        .map(|k| {
            let mut c = cfg(Method::Random, 48, 7, 2);
            c.shard = Shard { index: k, count: 3 };
            dyad_explore::report::CheckResult {
                dyad_version: "t".into(),
                outcome: Outcome::Holds,
                scenarios: vec![family::check(&s, "s", &stiff_runner, &c, &mut |_| {}).unwrap().result],
            }
        })
        .collect();
    let merged = merge(&parts).unwrap();
    let m = &merged.scenarios[0];
    assert_eq!(m.runs, whole.runs);
    assert_eq!(m.shards, vec!["1/3", "2/3", "3/3"]);
    assert_eq!(m.properties[0].violations, whole.properties[0].violations);
    assert_eq!(m.properties[0].min_robustness, whole.properties[0].min_robustness);
    // The same shard twice is refused.
    assert!(merge(&[parts[0].clone(), parts[0].clone()]).is_err());
}

/// A small corner: unsafe only when both grip stiffness and strength are in the top 10 %
/// of their ranges (1 % of the family). Robustness is the distance, in coordinates, to
/// the corner along the nearer axis.
fn corner_runner(i: &Instance) -> Evaluation {
    let u1 = (stiffness(i) - 275.0) / 125.0;
    let u2 = (i.human.max_force.value() - 40.0) / 20.0;
    eval((0.8 - u1).max(0.8 - u2))
}

#[test]
fn search_needs_fewer_simulations_than_random_on_a_small_corner() {
    let s = family(CONTINUOUS);
    let first = |m: Method, seed: u64| {
        family::check(&s, "s", &corner_runner, &cfg(m, 300, seed, 2), &mut |_| {})
            .unwrap()
            .result
            .properties[0]
            .first_violation_run
    };
    let stats = |m: Method| {
        let mut runs: Vec<usize> = (1..=10).map(|seed| first(m, seed).unwrap_or(usize::MAX)).collect();
        runs.sort();
        (runs.iter().filter(|r| **r != usize::MAX).count(), runs[4])
    };
    let (fr_random, med_random) = stats(Method::Random);
    let (fr_search, med_search) = stats(Method::Search);
    eprintln!("random {fr_random}/10 median {med_random}; search {fr_search}/10 median {med_search}");
    assert!(fr_search >= fr_random, "search {fr_search}/10, random {fr_random}/10");
    assert!(
        2 * med_search <= med_random,
        "median simulations: search {med_search}, random {med_random}"
    );
}

/// Coordinates of the three continuous parameters of [`CONTINUOUS`] in [-1, 1].
fn coords(i: &Instance) -> (f64, f64, f64) {
    (
        (stiffness(i) - 275.0) / 125.0,
        (i.human.max_force.value() - 40.0) / 20.0,
        (i.human.reaction_delay.value() - 0.2) / 0.1,
    )
}

/// An interior corner: unsafe where stiffness and strength coordinates are both in
/// [0.5, 0.7] (1 % of the family), touching no face of the box.
fn interior_corner(i: &Instance) -> Evaluation {
    let (u1, u2, _) = coords(i);
    eval((0.5 - u1).max(u1 - 0.7).max(0.5 - u2).max(u2 - 0.7))
}

/// A slanted band: unsafe where u1 + u2 is within 0.05 of 0.6 (about 3.4 % of the family),
/// at 45° to every axis.
fn slanted_band(i: &Instance) -> Evaluation {
    let (u1, u2, _) = coords(i);
    eval((u1 + u2 - 0.6).abs() - 0.05)
}

/// Found (of 10 seeds) and the median simulations to the first violation (a miss counts as
/// more than the budget).
fn rate(runner: &(dyn Fn(&Instance) -> Evaluation + Sync), m: Method) -> (usize, usize) {
    let s = family(CONTINUOUS);
    let mut runs: Vec<usize> = (1..=10)
        .map(|seed| {
            family::check(&s, "s", runner, &cfg(m, 300, seed, 2), &mut |_| {})
                .unwrap()
                .result
                .properties[0]
                .first_violation_run
                .unwrap_or(usize::MAX)
        })
        .collect();
    runs.sort();
    (runs.iter().filter(|r| **r != usize::MAX).count(), runs[4])
}

#[test]
fn cma_finds_an_interior_corner_and_a_slanted_band_no_later_than_random() {
    for (name, runner) in [
        (
            "interior corner",
            &interior_corner as &(dyn Fn(&Instance) -> Evaluation + Sync),
        ),
        ("slanted band", &slanted_band),
    ] {
        let (fr_random, med_random) = rate(runner, Method::Random);
        let (fr_search, med_search) = rate(runner, Method::Search);
        let (fr_cma, med_cma) = rate(runner, Method::Cma);
        eprintln!(
            "{name}: random {fr_random}/10 median {med_random}; search {fr_search}/10 median {med_search}; cma {fr_cma}/10 median {med_cma}"
        );
        assert_eq!(fr_cma, 10, "{name}: cma found it in {fr_cma}/10 seeds");
        assert!(
            med_cma <= med_random,
            "{name}: cma median {med_cma}, random {med_random}"
        );
    }
}

#[test]
fn table_numbers_keep_four_significant_digits() {
    use dyad_explore::report::short;
    assert_eq!(short(0.1 + 2e-17), "0.1000");
    assert_eq!(short(0.123456), "0.1235");
    assert_eq!(short(259.9609375), "260.0");
    assert_eq!(short(12345.6), "12346");
    assert_eq!(short(-0.5209), "-0.5209");
    assert_eq!(short(0.0), "0");
}
