//! Criterion benchmarks of S2's learner and reproduction (docs/budgets.md): GMR per tick with
//! K = 5, D = 4 (≤ 5 µs), EM on five demonstrations of 10 s at 100 Hz (≤ 0.5 s), and a 15 s
//! reproduction on `wam` at 1 kHz, physics and all (≤ 1 s).

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use dyad_engine::learning::tpgmm::demo::{Pose2, Recording};
use dyad_engine::learning::tpgmm::file::ModelFile;
use dyad_engine::learning::tpgmm::{CovarianceMode, Demo, FitConfig, fit};
use nalgebra::{DMatrix, DVector};
use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Five 10 s carries at 100 Hz: a minimum-jerk-like sine profile between frames that differ
/// per demonstration, pressing 10 N across.
fn demos() -> Vec<Demo> {
    (0..5)
        .map(|i| {
            let f = i as f64;
            let (s, t) = ([0.45, -0.2 - 0.02 * f, 0.25], [0.45 + 0.01 * f, 0.2 + 0.03 * f, 0.25]);
            let n = 1001;
            let x: Vec<[f64; 3]> = (0..n)
                .map(|k| {
                    let u = 0.5 - 0.5 * (std::f64::consts::PI * k as f64 / (n - 1) as f64).cos();
                    std::array::from_fn(|a| s[a] + u * (t[a] - s[a]))
                })
                .collect();
            let xd: Vec<[f64; 3]> = (0..n)
                .map(|k| {
                    let du =
                        0.5 * std::f64::consts::PI / 10.0 * (std::f64::consts::PI * k as f64 / (n - 1) as f64).sin();
                    std::array::from_fn(|a| du * (t[a] - s[a]))
                })
                .collect();
            Recording {
                period: 0.01,
                x,
                xd,
                xdd: None,
                fe: vec![[10.0, 0.0, 9.81]; n],
                start: Pose2 { origin: s, yaw: 0.0 },
                target: Pose2 { origin: t, yaw: 0.0 },
            }
            .to_demo(500.0, 60.0)
            .unwrap()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("tpgmm");
    let shipped = std::fs::read(repo().join("scenarios/transport/s2.tpgmm")).unwrap();
    let model = ModelFile::from_bytes(&shipped).unwrap().model();
    let frames = [
        Pose2 {
            origin: [0.47, -0.22, 0.25],
            yaw: 0.0,
        }
        .frame(),
        Pose2 {
            origin: [0.43, 0.18, 0.25],
            yaw: 0.0,
        }
        .frame(),
    ];
    let mut r = model.product(&frames).regression();
    let (mut m, mut cov) = (DVector::zeros(3), DMatrix::zeros(3, 3));
    let mut t = 0.0;
    g.bench_function("gmr_per_tick_k5_d4", |b| {
        b.iter(|| {
            t = (t + 0.001) % 11.0;
            r.predict(t, CovarianceMode::Seed, &mut m, &mut cov);
            m[0]
        })
    });
    let d = demos();
    g.sample_size(10);
    g.bench_function("em_five_demos_10s_100hz", |b| {
        b.iter(|| fit(&d, &FitConfig::default()).unwrap().log_likelihood.len())
    });
    let mut s = dyad_dsl::load_file(&repo().join("scenarios/transport/s2-reproduce.yaml"))
        .unwrap()
        .scenario;
    s.duration = dyad_dsl::values::Num::fixed(15.0, dyad_dsl::units::Dim::TIME, s.duration.span);
    let inst = s.nominal();
    let res = dyad_engine::Resources::new();
    g.bench_function("reproduction_15s_wam_1khz", |b| {
        b.iter(|| dyad_engine::Sim::new(&inst, &res).unwrap().run().trace.len())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
