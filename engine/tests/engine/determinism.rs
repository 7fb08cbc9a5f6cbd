//! A run is a pure function of the instance: bit-identical twice, different across seeds.

use super::util::run;
use dyad_dsl::load_str;

fn bits(r: &dyad_engine::RunResult) -> Vec<u64> {
    let mut v = Vec::new();
    for i in 0..r.trace.layout.width() {
        v.extend(r.trace.column_at(i).iter().map(|x| x.to_bits()));
    }
    v
}

#[test]
fn the_same_instance_gives_bit_identical_traces() {
    let s = load_str("d", dyad_dsl::DEFAULT_SCENARIO).unwrap().scenario;
    let inst = s.instantiate(42);
    let a = run(&inst);
    let b = run(&inst);
    assert_eq!(bits(&a), bits(&b));
    let c = run(&s.instantiate(43));
    assert_ne!(bits(&a), bits(&c), "different seeds differ");
}

#[test]
fn the_noise_seed_alone_changes_the_run() {
    let s = load_str("d", dyad_dsl::DEFAULT_SCENARIO).unwrap().scenario;
    let mut a = s.nominal();
    let b = s.nominal();
    assert_eq!(bits(&run(&a)), bits(&run(&b)));
    a = s.instantiate_with(99, &Default::default());
    assert_ne!(bits(&run(&a)), bits(&run(&b)), "same parameters, another noise stream");
}

/// The case: a 20 s ES2 run on the UR5 (multibody, IK, motors; 20 001 ticks) gives
/// the same trace twice, every column bit for bit, and runs to its end.
#[test]
fn a_20_s_ur5_run_is_bit_identical_twice() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenarios/conflict/es2-c2-ur5.yaml");
    let s = dyad_dsl::load_file(std::path::Path::new(path)).unwrap().scenario;
    let mut v = std::collections::BTreeMap::new();
    v.insert("duration".to_string(), dyad_dsl::Value::Num(20.0));
    let inst = s.instantiate_with(1, &v);
    let a = run(&inst);
    assert!(matches!(a.end, dyad_engine::RunEnd::Completed), "{:?}", a.end);
    assert_eq!(a.trace.len(), 20_001);
    assert!(a.trace.layout.get("robot.joints.tau.j6").is_some());
    assert_eq!(bits(&a), bits(&run(&inst)));
}
