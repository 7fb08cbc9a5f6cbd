//! Shrinking: from a counterexample to the simplest instance found that still fails the
//! same way.
//!
//! In order, each step kept only if the failure survives it:
//! 1. every coordinate back to nominal, one at a time (fewer things different from the file);
//! 2. each remaining continuous coordinate bisected toward nominal (smaller magnitudes,
//!    switch times closer to the file's), six halvings;
//! 3. each remaining discrete coordinate to the value closest to nominal that still fails;
//! 4. the schedule: the human's intent switches dropped one at a time, last first (fewer
//!    switches).
//!
//! Every step is one simulation; the budget caps them, and the result says how many it
//! took. Steps 1–3 move in the family's coordinates; step 4 edits the concrete instance,
//! so the result may lie outside the family (it is still a scenario `dyad run` reproduces).

use crate::evaluation::Evaluation;
use crate::explorer::Explorer;
use crate::space::{Coord, Point};
use dyad_dsl::Instance;

/// The result of shrinking.
#[derive(Clone, Debug)]
pub struct Shrunk {
    /// The point after steps 1–3.
    pub point: Point,
    /// The instance after step 4.
    pub instance: Instance,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Simulations spent.
    pub runs: usize,
    /// Intent switches dropped (their indices in the original file).
    pub dropped_switches: Vec<usize>,
}

/// Shrinks `start` (whose evaluation `start_eval` fails by `fails`) within `budget` runs.
pub fn shrink(
    explorer: &Explorer<'_>,
    start: Point,
    start_eval: Evaluation,
    budget: usize,
    fails: &(dyn Fn(&Evaluation) -> bool + Sync),
) -> Shrunk {
    let mut runs = 0usize;
    let mut best = start;
    let mut best_eval = start_eval;
    let attempt = |p: &Point, runs: &mut usize| -> Option<Evaluation> {
        if *runs >= budget {
            return None;
        }
        *runs += 1;
        let e = explorer.evaluate(std::slice::from_ref(p)).remove(0);
        fails(&e).then_some(e)
    };
    // 1. Back to nominal.
    let nominal = explorer.space.nominal();
    for d in 0..best.len() {
        if best[d] == nominal[d] {
            continue;
        }
        let mut p = best.clone();
        p[d] = nominal[d];
        if let Some(e) = attempt(&p, &mut runs) {
            best = p;
            best_eval = e;
        }
    }
    // 2. Bisect continuous coordinates toward 0.
    for d in 0..best.len() {
        let Coord::U(u) = best[d] else { continue };
        if u == 0.0 {
            continue;
        }
        let (mut good, mut bad) = (0.0, u); // `good` holds, `bad` fails
        for _ in 0..6 {
            let mid = 0.5 * (good + bad);
            let mut p = best.clone();
            p[d] = Coord::U(mid);
            match attempt(&p, &mut runs) {
                Some(e) => {
                    bad = mid;
                    best = p;
                    best_eval = e;
                }
                None => good = mid,
            }
            if runs >= budget {
                break;
            }
        }
    }
    // 3. Discrete coordinates toward 0.
    for d in 0..best.len() {
        let Coord::I(i) = best[d] else { continue };
        for j in 1..i {
            let mut p = best.clone();
            p[d] = Coord::I(j);
            if let Some(e) = attempt(&p, &mut runs) {
                best = p;
                best_eval = e;
                break;
            }
        }
    }
    // 4. Fewer intent switches.
    let mut instance = explorer.instance(&best);
    let mut dropped = Vec::new();
    let n = instance.human.intent.len();
    for i in (1..n).rev() {
        if runs >= budget {
            break;
        }
        let Some(candidate) = instance.without_intent(i) else {
            continue;
        };
        runs += 1;
        let e = explorer.evaluate_instance(&candidate);
        if fails(&e) {
            instance = candidate;
            best_eval = e;
            dropped.push(i);
        }
    }
    Shrunk {
        point: best,
        instance,
        evaluation: best_eval,
        runs,
        dropped_switches: dropped,
    }
}
