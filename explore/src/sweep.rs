//! Sweep: every combination of the discrete parameters (`choice(…)`, `grid(…)`, a choice of
//! targets), continuous ones at their nominal values. Refused, with the count, when the
//! product exceeds the budget: a sweep that silently stops halfway covers nothing evenly.

use crate::config::Config;
use crate::explorer::{BATCH, ExploreError, Explorer};
use crate::space::{Coord, Kind, Point};

/// The `i`-th point of the product (mixed radix, first dimension fastest).
pub fn point(explorer: &Explorer<'_>, mut i: u64) -> Point {
    explorer
        .space
        .dims
        .iter()
        .map(|d| match &d.kind {
            Kind::Continuous(_) => Coord::U(0.0),
            Kind::Discrete(v) => {
                let n = v.len().max(1) as u64;
                let c = Coord::I((i % n) as usize);
                i /= n;
                c
            }
        })
        .collect()
}

/// Runs the sweep (this shard's share of it).
pub fn run(explorer: &mut Explorer<'_>, cfg: &Config) -> Result<(), ExploreError> {
    if explorer
        .space
        .dims
        .iter()
        .all(|d| matches!(d.kind, Kind::Continuous(_)))
    {
        return Err(ExploreError::Unsuitable(
            "nothing to sweep: the family has no choice(…) or grid(…) parameter; use --method random or search".into(),
        ));
    }
    let total = explorer.space.discrete_product();
    if total > cfg.budget as u64 {
        return Err(ExploreError::SweepTooLarge {
            points: total,
            budget: cfg.budget,
        });
    }
    let mine: Vec<u64> = (0..total).filter(|i| cfg.shard.owns(*i)).collect();
    for chunk in mine.chunks(BATCH) {
        let points: Vec<Point> = chunk.iter().map(|i| point(explorer, *i)).collect();
        explorer.explore(&points);
    }
    Ok(())
}
