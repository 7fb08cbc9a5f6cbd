//! Criterion benchmarks of S4's pieces (docs/budgets.md): conditioning a 7-joint ProMP with
//! K = 10 on a via point and a goal (≤ 50 µs), the exact intent oracle over four candidates
//! of 101 phase points, the intent network's forward pass (≤ 20 µs per tick) and its greedy
//! rollout, its training per step, and SPARC of a 60 s joint-speed profile at 1 kHz.

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use dyad_engine::controllers::guidance::oracle::{Candidate, intent};
use dyad_engine::learning::dqn::{Config, train};
use dyad_engine::learning::promp::{Demonstration, ProMp};
use dyad_engine::math::V3;
use dyad_engine::metrics::sparc::sparc;
use std::hint::black_box;

/// Ten 2 s reaches of seven joints at 100 Hz, each a cosine profile to a goal that differs
/// per demonstration.
fn demos() -> Vec<Demonstration> {
    (0..10)
        .map(|n| {
            let t: Vec<f64> = (0..=200).map(|i| i as f64 * 0.01).collect();
            let q = t
                .iter()
                .map(|t| {
                    let u = 0.5 - 0.5 * (std::f64::consts::PI * t / 2.0).cos();
                    (0..7)
                        .map(|j| 0.1 * j as f64 + u * (0.5 + 0.03 * n as f64 - 0.05 * j as f64))
                        .collect()
                })
                .collect();
            Demonstration { t, q }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let d = demos();
    let p = ProMp::learn(&d, 7, 10).unwrap();
    let via = p.mean_at(0.5).iter().map(|q| q + 0.02).collect::<Vec<_>>();
    let goal = p.mean_at(1.0).iter().map(|q| q - 0.03).collect::<Vec<_>>();
    c.bench_function("s4/promp_condition_7x10_via_and_goal", |b| {
        b.iter(|| {
            let mut c = p.clone();
            c.condition_in_place(0.5, black_box(&via), None);
            c.condition_in_place(1.0, black_box(&goal), None);
            c
        })
    });
    c.bench_function("s4/promp_learn_10_demos_7x10", |b| {
        b.iter(|| ProMp::learn(black_box(&d), 7, 10))
    });

    let candidates: Vec<Candidate> = (0..4)
        .map(|id| Candidate::straight(id, V3::new(0.3, 0.0, 0.4), V3::new(0.5, -0.3 + 0.2 * id as f64, 0.1)))
        .collect();
    c.bench_function("s4/intent_oracle_4_candidates", |b| {
        b.iter(|| intent(black_box(&candidates), black_box(V3::new(0.41, 0.05, 0.22)), None))
    });

    let cfg = Config {
        steps: 5_000,
        warmup: 500,
        seed: 1,
        ..Config::default()
    };
    let (net, _) = train(&candidates, V3::new(0.2, -0.4, 0.0), V3::new(0.7, 0.4, 0.45), &cfg).unwrap();
    c.bench_function("s4/dqn_forward", |b| {
        b.iter(|| net.q(black_box(V3::new(0.41, 0.05, 0.22))))
    });
    c.bench_function("s4/dqn_intent_rollout_n20", |b| {
        b.iter(|| net.intent(black_box(&candidates), black_box(V3::new(0.41, 0.05, 0.22)), None, 20))
    });
    // Far from every path: the rollout runs all 20 steps.
    c.bench_function("s4/dqn_intent_rollout_far", |b| {
        b.iter(|| net.intent(black_box(&candidates), black_box(V3::new(0.7, 0.4, 0.45)), None, 20))
    });
    let small = Config {
        steps: 2_000,
        warmup: 500,
        seed: 1,
        ..Config::default()
    };
    c.bench_function("s4/dqn_train_2000_steps", |b| {
        b.iter(|| train(&candidates, V3::new(0.2, -0.4, 0.0), V3::new(0.7, 0.4, 0.45), &small).unwrap())
    });

    let speed: Vec<f64> = (0..60_000).map(|i| (i as f64 * 0.001 * 0.7).sin().abs()).collect();
    c.bench_function("s4/sparc_60s_1khz", |b| b.iter(|| sparc(black_box(&speed), 1000.0)));
}

/// S4's scene reduced to two cubes and two trays, manual mode, 25 s at 1 kHz.
fn trial(c: &mut Criterion) {
    use dyad_engine::teleop::trial::{run, two_cube_scene};
    use rand::SeedableRng;
    let setup = two_cube_scene(25.0).unwrap();
    let mut g = c.benchmark_group("s4");
    g.sample_size(10);
    g.bench_function("trial_manual_2_objects_25s_1kHz_panda", |b| {
        b.iter(|| run(&setup, rand_chacha::ChaCha8Rng::seed_from_u64(7)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench, trial);
criterion_main!(benches);
