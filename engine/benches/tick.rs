//! Criterion benchmarks of the simulation loop (DESIGN.md budgets: object-level tick
//! ≤ 10 µs median; a 20 s scenario at 1 kHz ≤ 0.25 s on one core).

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use std::collections::BTreeMap;

fn instance(duration: f64) -> dyad_dsl::Instance {
    let s = dyad_dsl::load_str("d", dyad_dsl::DEFAULT_SCENARIO).unwrap().scenario;
    let mut v = BTreeMap::new();
    v.insert("duration".to_string(), dyad_dsl::Value::Num(duration));
    s.instantiate_with(1, &v)
}

fn bench(c: &mut Criterion) {
    let one = instance(1.0);
    // 1001 ticks: divide by 1001 for the per-tick cost (setup included, ~1 % of it).
    c.bench_function("engine/run_1s_1kHz (1001 ticks)", |b| {
        b.iter(|| dyad_engine::Sim::new(&one).unwrap().run())
    });
    // Recording: the same 1 s run into an in-memory MCAP file (zstd, 1 MiB chunks).
    let layout = dyad_engine::Layout::for_instance(&one);
    let build = dyad_engine::record::Build {
        version: "bench".into(),
        commit: "bench".into(),
    };
    c.bench_function("engine/run_1s_1kHz_recorded (1001 ticks)", |b| {
        b.iter(|| {
            let mut rec =
                dyad_engine::record::Recorder::new(std::io::Cursor::new(Vec::new()), &one, &layout, &build).unwrap();
            let r = dyad_engine::Sim::new(&one)
                .unwrap()
                .run_with(&mut |k, row| rec.tick(k, row).unwrap());
            let summary = dyad_engine::record::RunSummary {
                outcome: "holds".into(),
                ticks: r.trace.len() as u64,
                failed: vec![],
                first_failure_ns: None,
            };
            rec.finish(&summary, &[], 0).unwrap()
        })
    });
    let twenty = instance(20.0);
    let mut g = c.benchmark_group("engine");
    g.sample_size(10);
    g.bench_function("run_20s_1kHz", |b| {
        b.iter(|| dyad_engine::Sim::new(&twenty).unwrap().run())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
