//! Criterion benchmarks of the STL monitor (docs/budgets.md: ≥ 50 M samples/s for
//! `always (x <= c)` and for bounded always/eventually/until, independent of the window).
//! The trace is the 100,000-sample shape of docs/monitor.md §5's RTAMT measurements.

// criterion's macros generate undocumented public functions.
#![allow(missing_docs)]

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dyad_dsl::formula::parse_formula;
use dyad_properties::stl::robustness;
use dyad_trace::{Layout, Trace};

struct Csv;

impl dyad_dsl::formula::Vocabulary for Csv {
    fn signal(&self, _: &str) -> Option<dyad_dsl::formula::NameInfo> {
        Some(dyad_dsl::formula::NameInfo::Scalar(None))
    }
    fn signal_names(&self) -> Vec<String> {
        vec![]
    }
    fn is_point(&self, _: &str) -> bool {
        false
    }
    fn is_body(&self, _: &str) -> bool {
        false
    }
    fn point_names(&self) -> Vec<String> {
        vec![]
    }
}

fn trace(n: usize) -> Trace {
    let x: Vec<f64> = (0..n)
        .map(|k| 30.0 * ((k as f64) * 0.001).sin() + 5.0 * ((k as f64) * 0.37).cos())
        .collect();
    let y: Vec<f64> = (0..n).map(|k| ((k / 700) % 2) as f64).collect();
    Trace::from_columns(Layout::from_names(["x".to_string(), "y".to_string()]), 0.01, vec![x, y])
}

fn bench(c: &mut Criterion) {
    let n = 100_000;
    let t = trace(n);
    let mut g = c.benchmark_group("stl");
    g.throughput(Throughput::Elements(n as u64));
    for (name, text) in [
        ("always x<=c", "always (x <= 40)"),
        ("always[0,5s] (500 samples)", "always[0 s, 5 s] (x <= 40)"),
        ("eventually[0,5s] (500 samples)", "eventually[0 s, 5 s] (x >= 34)"),
        ("until[0,5s] (500 samples)", "(x <= 40) until[0 s, 5 s] (y >= 0.5)"),
        ("until[0,50s] (5000 samples)", "(x <= 40) until[0 s, 50 s] (y >= 0.5)"),
        (
            "response latency (as in docs/monitor.md §5)",
            "always (rise (y >= 0.5) -> eventually[0 s, 0.5 s] (x >= 0))",
        ),
    ] {
        let f = parse_formula(text, &Csv).unwrap();
        g.bench_function(name, |b| b.iter(|| robustness(&f, &t).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
