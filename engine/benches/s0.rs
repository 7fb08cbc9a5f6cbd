//! Criterion benchmarks of S0's pieces against the budgets of the S0 issue (and S0 Table II):
//! SNG direction lookup ≤ 1 µs, the 2-D map ≤ 1 s, Viterbi + GMR per tick ≤ 20 µs, EM after
//! a demonstration ≤ 1 s, the 6-D door map at α = Pc = 0.985 ≤ 60 s on 2 cores. On the
//! shipped maze (scenarios/maze) and door (scenarios/door/board-6d.yaml).

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use dyad_engine::controllers::fusion::controller::Planner;
use dyad_engine::controllers::fusion::learner::{Learner, Memory};
use dyad_engine::controllers::fusion::plan;
use dyad_engine::session::Session;

/// The resources the benchmark's runs share, as `dyad check`'s do.
fn res() -> &'static dyad_engine::Resources {
    static R: std::sync::OnceLock<dyad_engine::Resources> = std::sync::OnceLock::new();
    R.get_or_init(dyad_engine::Resources::new)
}

fn maze(condition: &str) -> dyad_dsl::Instance {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    dyad_dsl::load_file(&root.join(format!("scenarios/maze/{condition}.yaml")))
        .unwrap()
        .scenario
        .nominal()
}

fn door(c: &mut Criterion) {
    use dyad_engine::controllers::fusion::pose;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let inst = dyad_dsl::load_file(&root.join("scenarios/door/board-6d.yaml"))
        .unwrap()
        .scenario
        .nominal();
    let space = plan::pose_space(&inst).unwrap();
    let key = plan::pose_key(&inst, &space, 0.985, 0.985, 0.04);
    let mut g = c.benchmark_group("s0");
    g.sample_size(10);
    g.bench_function("sng/cover_6d_door (alpha = Pc = 0.985, r_min 4 cm, both cores)", |b| {
        b.iter(|| plan::build_pose_cover(&space, &key, 0.985, 0.985, 0.04).unwrap())
    });
    g.finish();
    let r = space.radius;
    let p = plan::pose_plan(&inst, &space, [7.0, 5.0, 1.0, 0.0, 0.0, 0.0], 0.985, 0.985, 0.04, res())
        .unwrap()
        .plan;
    let mut plant = dyad_engine::plant::PoseAdmittance::new(
        40.0,
        100.0,
        1e-3,
        r,
        dyad_engine::math::V3::new(3.0, 5.0, 1.0),
        [0.0; 3],
    );
    let path = pose::simulate(&p, &mut plant, 100.0, 0.25, 40.0, 60.0);
    let mut i = 0;
    c.bench_function(
        &format!("s0/sng/direction_6d (along the plan's path, {} balls)", p.balls.len()),
        |b| {
            b.iter(|| {
                i = (i + 1) % path.len();
                p.direction(&path[i])
            })
        },
    );
}

fn bench(c: &mut Criterion) {
    door(c);
    let inst = maze("sng");
    let space = plan::space(&inst).unwrap();
    let key = plan::key(&inst, &space, 0.99, 0.99);
    let mut g = c.benchmark_group("s0");
    g.sample_size(10);
    g.bench_function("sng/cover_2d (alpha = Pc = 0.99)", |b| {
        b.iter(|| plan::build_cover(&space, &key, 0.99, 0.99).unwrap())
    });
    g.finish();
    let planned = plan::plan(&inst, [0.075, 0.40], 0.99, 0.99, res()).unwrap();
    let p = planned.plan.clone();
    // Lookups along the plan's own path from the start (where a run asks).
    let planner = Planner {
        plan: p.clone(),
        plan_key: planned.key.clone(),
        gain: 400.0,
        speed: 0.025,
        max_force: 20.0,
    };
    let demo = planner.simulate([0.525, 0.075], 100.0, 400.0, 1e-3);
    let points: Vec<[f64; 2]> = demo.iter().map(|o| [o[1], o[2]]).collect();
    // And points of the field, covered or not (inside the block a lookup scans every ball).
    let field: Vec<[f64; 2]> = (0..256)
        .map(|i| {
            [
                0.6 * ((i * 37) % 256) as f64 / 256.0,
                0.45 * ((i * 91) % 256) as f64 / 256.0,
            ]
        })
        .collect();
    let mut j = 0;
    c.bench_function("s0/sng/direction (anywhere in the field, one point)", |b| {
        b.iter(|| {
            j = (j + 1) % field.len();
            p.direction(&field[j])
        })
    });
    let mut i = 0;
    c.bench_function("s0/sng/direction (along the plan's path, one point)", |b| {
        b.iter(|| {
            i = (i + 1) % points.len();
            p.direction(&points[i])
        })
    });
    // Five demonstrations of the participant (the trials of the thmm condition).
    let thmm = maze("thmm");
    let mut s = Session::new(&thmm, res());
    while s.run_next(&mut |_, _| {}).is_some() {}
    let memory: Memory = s.memory().clone();
    let demos = memory.demos.clone();
    let samples: usize = demos.iter().map(|d| d.len()).sum();
    let mut g = c.benchmark_group("s0");
    g.sample_size(10);
    g.bench_function(
        format!("thmm/em_after_5th_demo ({} demos, {samples} samples)", demos.len()),
        |b| {
            b.iter(|| {
                let mut m = Memory {
                    demos: demos[..4].to_vec(),
                    model: memory.model.clone(),
                };
                m.learn(demos[4].clone(), 10).unwrap();
                m
            })
        },
    );
    g.finish();
    let mut learner = Learner::new(10, 0.1, 300.0, 60.0, 1e-3, memory);
    let demo = &demos[0];
    let mut k = 0;
    c.bench_function("s0/thmm/tick (online Viterbi + GMR + certainty)", |b| {
        b.iter(|| {
            k = (k + 1) % demo.len();
            let o = &demo[k];
            learner.step(o[0], [o[1], o[2]], [o[3], o[4]], [o[5], o[6]])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
