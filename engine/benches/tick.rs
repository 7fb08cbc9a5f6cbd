//! Criterion benchmarks of the simulation loop (docs/budgets.md: object-level tick
//! ≤ 10 µs median; a 20 s scenario at 1 kHz ≤ 0.25 s on one core).

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use std::collections::BTreeMap;

/// The resources the benchmark's runs share, as `dyad check`'s do.
fn res() -> &'static dyad_engine::Resources {
    static R: std::sync::OnceLock<dyad_engine::Resources> = std::sync::OnceLock::new();
    R.get_or_init(dyad_engine::Resources::new)
}

fn instance(duration: f64) -> dyad_dsl::Instance {
    let s = dyad_dsl::load_str("d", dyad_dsl::DEFAULT_SCENARIO).unwrap().scenario;
    let mut v = BTreeMap::new();
    v.insert("duration".to_string(), dyad_dsl::Value::Num(duration));
    s.instantiate_with(1, &v)
}

/// Runs `inst` recorded into `out` and finishes the file.
fn recorded_run<W: std::io::Write + std::io::Seek>(
    inst: &dyad_dsl::Instance,
    layout: &dyad_trace::Layout,
    build: &dyad_engine::record::Build,
    out: W,
) -> W {
    let mut rec = dyad_engine::record::Recorder::new(out, inst, layout, build).unwrap();
    let r = dyad_engine::Sim::new(inst, res())
        .unwrap()
        .run_with(&mut |k, row| rec.tick(k, row).unwrap());
    let summary = dyad_engine::record::RunSummary {
        outcome: "holds".into(),
        fault: false,
        ticks: r.trace.len() as u64,
        failed: vec![],
        first_failure_ns: None,
    };
    rec.finish(&summary, &[], 0).unwrap()
}

fn bench(c: &mut Criterion) {
    let one = instance(1.0);
    // 1001 ticks: divide by 1001 for the per-tick cost (setup included, ~1 % of it).
    c.bench_function("engine/run_1s_1kHz (1001 ticks)", |b| {
        b.iter(|| dyad_engine::Sim::new(&one, res()).unwrap().run())
    });
    // Recording: the same 1 s run into an in-memory MCAP file (zstd, 1 MiB chunks).
    let layout = dyad_trace::Layout::for_instance(&one);
    let build = dyad_engine::record::Build {
        version: "bench".into(),
        commit: "bench".into(),
    };
    c.bench_function("engine/run_1s_1kHz_recorded (1001 ticks)", |b| {
        b.iter(|| recorded_run(&one, &layout, &build, std::io::Cursor::new(Vec::new())))
    });
    // The same into a file, as `dyad run --record` writes it (a `BufWriter` over the file:
    // no growing in-memory buffer, the kernel's page cache instead).
    let path = std::env::temp_dir().join(format!("dyad-bench-{}.mcap", std::process::id()));
    let file = || std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    c.bench_function("engine/run_1s_1kHz_recorded_file (1001 ticks)", |b| {
        b.iter(|| recorded_run(&one, &layout, &build, file()))
    });
    // A 10 s run bare and recorded to a file: their difference over 10 000 ticks is the
    // recording's cost per tick without the per-file setup (schemas, attachments, summary)
    // that the 1 s runs above spread over 1001 ticks.
    let ten = instance(10.0);
    let layout10 = dyad_trace::Layout::for_instance(&ten);
    let mut g = c.benchmark_group("engine");
    g.sample_size(20);
    g.bench_function("run_10s_1kHz", |b| {
        b.iter(|| dyad_engine::Sim::new(&ten, res()).unwrap().run())
    });
    g.bench_function("run_10s_1kHz_recorded_file", |b| {
        b.iter(|| recorded_run(&ten, &layout10, &build, file()))
    });
    g.finish();
    let _ = std::fs::remove_file(&path);
    let twenty = instance(20.0);
    let mut g = c.benchmark_group("engine");
    g.sample_size(10);
    g.bench_function("run_20s_1kHz", |b| {
        b.iter(|| dyad_engine::Sim::new(&twenty, res()).unwrap().run())
    });
    g.finish();
    arm(c);
    resolver(c);
}

/// The articulated budget: a 20 s ES2 run (C2) on the UR5 at 1 kHz ≤ 1 s on one core,
/// next to the same run on the cartesian robot, on the Panda (the UR5 file with its model
/// swapped: same base, task and human), on S0's mobile manipulator, and at 500 Hz.
fn arm(c: &mut Criterion) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let twenty = |f: &str, model: &str, rate: &str| {
        let text = std::fs::read_to_string(root.join(f))
            .unwrap()
            .replace("model: ur5\n", &format!("model: {model}\n"))
            .replace("rate: 1 kHz", &format!("rate: {rate}"));
        let s = dyad_dsl::load_str(f, &text).unwrap().scenario;
        let mut v = BTreeMap::new();
        v.insert("duration".to_string(), dyad_dsl::Value::Num(20.0));
        s.instantiate_with(1, &v)
    };
    let ur5 = "scenarios/conflict/es2-c2-ur5.yaml";
    let mobile = "scenarios/conflict/es2-c2-mobile.yaml";
    let mut g = c.benchmark_group("arm");
    g.sample_size(10);
    for (name, file, model, rate) in [
        ("es2_c2_20s_1kHz_ur5", ur5, "ur5", "1 kHz"),
        ("es2_c2_20s_500Hz_ur5", ur5, "ur5", "500 Hz"),
        ("es2_c2_20s_1kHz_panda", ur5, "panda", "1 kHz"),
        ("es2_c2_20s_500Hz_panda", ur5, "panda", "500 Hz"),
        // S0's platform: its own file (the base stands beside the table, not on its origin).
        ("es2_c2_20s_1kHz_mobile-2x7", mobile, "mobile-2x7", "1 kHz"),
        ("es2_c2_20s_500Hz_mobile-2x7", mobile, "mobile-2x7", "500 Hz"),
        (
            "es2_c2_20s_1kHz_cartesian",
            "scenarios/conflict/es2-c2.yaml",
            "cartesian",
            "1 kHz",
        ),
    ] {
        let inst = twenty(file, model, rate);
        assert_eq!(inst.robot.model.name(), model, "{name}");
        g.bench_function(name, |b| b.iter(|| dyad_engine::Sim::new(&inst, res()).unwrap().run()));
    }
    g.finish();
}

/// S3's conflict resolver: one F/T sample's work (features, 100-tree forest, voting) and a
/// whole ES2 run under C3 against the same run under C2 (the per-tick cost of the resolver
/// is the difference divided by the ticks).
fn resolver(c: &mut Criterion) {
    use dyad_engine::controllers::resolver::{features, model, roles::Vote, voting::VotingBuffer};
    let forest = model::builtin(res()).unwrap();
    let human = features::at_origin([3.1, 1.2, 0.4, 0.0, 0.0, 0.0], [0.15, 0.0, 0.0]);
    let robot = features::at_origin([2.2, 0.3, -0.2, 0.01, 0.02, 0.05], [-0.15, 0.0, 0.0]);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let load = |f: &str| dyad_dsl::load_file(&root.join(f)).unwrap().scenario.nominal();
    // Real samples: every F/T sample of training trial TS11 (CD, WH and CP phases), cycled.
    let (rows, _) =
        dyad_engine::controllers::resolver::train::samples(&load("scenarios/conflict/training/ts11.yaml"), res())
            .unwrap();
    let mut vb = VotingBuffer::new(20, 10);
    let mut i = 0;
    c.bench_function("resolver/sample (features + forest + voting, TS11 samples)", |b| {
        b.iter(|| {
            i = (i + 1) % rows.len();
            let _ = features::features(std::hint::black_box(human), std::hint::black_box(robot));
            let v = match forest.predict(&rows[i]) {
                2 => Vote::Direction,
                3 => Vote::Parking,
                _ => Vote::Harmony,
            };
            vb.push(v)
        })
    });
    let (c2, c3) = (
        load("scenarios/conflict/es2-c2.yaml"),
        load("scenarios/conflict/es2-c3.yaml"),
    );
    let mut g = c.benchmark_group("resolver");
    g.sample_size(10);
    g.bench_function("es2_c2_15s (15001 ticks)", |b| {
        b.iter(|| dyad_engine::Sim::new(&c2, res()).unwrap().run())
    });
    g.bench_function("es2_c3_15s (15001 ticks)", |b| {
        b.iter(|| dyad_engine::Sim::new(&c3, res()).unwrap().run())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
