//! Every shipped scenario: it loads, and this build either runs it to completion or refuses
//! it with a setup error naming the controller it lacks.

use dyad_engine::Sim;
use std::path::PathBuf;

fn shipped() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .join("scenarios");
    let mut v = Vec::new();
    fn walk(d: &std::path::Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out)
            } else if p.extension().is_some_and(|x| x == "yaml")
                && !p.file_name().unwrap().to_str().unwrap().starts_with('_')
            {
                out.push(p)
            }
        }
    }
    walk(&root, &mut v);
    v.sort();
    v
}

#[test]
fn every_shipped_scenario_runs_or_is_refused_with_a_reason() {
    let mut ran = 0;
    for p in shipped() {
        let s = dyad_dsl::load_file(&p).unwrap().scenario;
        for inst in [s.nominal(), s.instantiate(1), s.instantiate(2)] {
            match Sim::new(&inst) {
                Ok(sim) => {
                    let r = sim.run();
                    assert!(r.end.is_completed(), "{}: {:?}", p.display(), r.end);
                    assert_eq!(r.trace.len() as u64, inst.ticks() + 1);
                    ran += 1;
                }
                Err(e) => assert!(e.message.contains("not implemented"), "{}: {}", p.display(), e.message),
            }
        }
    }
    assert!(ran >= 18, "C1 and C2 run: {ran}");
}
