//! Every shipped scenario: it loads, and this build either runs it to completion or refuses
//! it with a setup error naming the controller it lacks.

use super::util::res;
use dyad_engine::Sim;
use std::path::PathBuf;

fn shipped() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .join("scenarios");
    dyad_dsl::load::scenario_files(&root)
}

#[test]
fn every_shipped_scenario_runs_or_is_refused_with_a_reason() {
    let mut ran = 0;
    for p in shipped() {
        let s = dyad_dsl::load_file(&p).unwrap().scenario;
        for inst in [s.nominal(), s.instantiate(1), s.instantiate(2)] {
            match Sim::new(&inst, res()) {
                Ok(sim) => {
                    let r = sim.run();
                    assert!(r.end.is_completed(), "{}: {:?}", p.display(), r.end);
                    assert_eq!(r.trace.len() as u64, inst.ticks() + 1);
                    ran += 1;
                }
                Err(e) => panic!("{}: cannot be set up: {e}", p.display()),
            }
        }
    }
    assert!(
        ran >= 96,
        "C1-C3 of ES1-ES3, the planted family, TS1-TS16, the five maze conditions and the door run: {ran}"
    );
}
