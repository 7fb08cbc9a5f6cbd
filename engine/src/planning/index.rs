//! A multi-level grid of balls over their first two coordinates, for the SNG's spatial
//! questions while the cover grows and the graph is built: is a sample inside a ball of the
//! cover, which balls overlap (the graph's edges), and which ball is nearest to an uncovered
//! point. (Which ball contains x on a tick is `sng::Plan`'s uniform grid, ordered by
//! cost-to-go so it stops at the first hit.)
//!
//! A 6-D cover mixes balls of a metre with balls of a centimetre (the door's jambs), so one
//! cell size is wrong for most of them: a ball of radius r lives, by its centre, on the
//! level whose cells are the smallest power of two times the base size that is ≥ r. A ball
//! on level ℓ that contains x has its centre within one cell of x's cell there (3 × 3
//! cells); two balls overlap only if their centres are within r_i + r_j ≤ 2 cells of the
//! larger one's level (5 × 5 cells), so each pair is found from its smaller ball. The
//! answers do not depend on the grid: it only prunes candidates that the caller tests.

use std::collections::HashMap;
use std::hash::BuildHasherDefault;

type Cells = HashMap<(i64, i64), Vec<u32>, BuildHasherDefault<CellHasher>>;

/// A multiply-rotate hash for cell keys (two integers): SipHash's DoS resistance buys
/// nothing here, and k(x) reads a hundred cells per tick. Deterministic, so iteration order
/// is the same in every process (the answers never depend on it anyway).
#[derive(Default)]
struct CellHasher(u64);

impl std::hash::Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(u64::from(*b));
        }
    }

    fn write_i64(&mut self, v: i64) {
        self.write_u64(v as u64);
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

/// The balls of one level: a plain list while there are few (reading them beats hashing
/// nine cells), by cell once there are more than [`FLAT`].
#[derive(Clone, Debug, Default)]
struct Level {
    all: Vec<u32>,
    keys: Vec<(i64, i64)>,
    cells: Cells,
}

/// Most balls a level keeps as a plain list.
const FLAT: usize = 24;

impl Level {
    fn flat(&self) -> bool {
        self.all.len() <= FLAT
    }

    /// Calls `f` with the balls of the (2k + 1)² cells around `at` (all of them when flat).
    fn near(&self, at: (i64, i64), k: i64, f: &mut impl FnMut(u32)) {
        if self.flat() {
            self.all.iter().for_each(|i| f(*i));
            return;
        }
        for dx in -k..=k {
            for dy in -k..=k {
                if let Some(v) = self.cells.get(&(at.0 + dx, at.1 + dy)) {
                    v.iter().for_each(|i| f(*i));
                }
            }
        }
    }
}

/// Balls by level and cell.
#[derive(Clone, Debug)]
pub struct BallIndex {
    origin: [f64; 2],
    base: f64,
    levels: Vec<Level>,
}

/// Finest cells per side of the indexed region.
const FINEST: f64 = 4096.0;

impl BallIndex {
    /// An empty index for balls whose centres lie roughly in `[lo, hi]` (first two
    /// coordinates; points with fewer coordinates all share one cell).
    pub fn new(lo: &[f64], hi: &[f64]) -> BallIndex {
        let (origin, extent) = if lo.len() >= 2 && hi.len() >= 2 {
            ([lo[0], lo[1]], (hi[0] - lo[0]).max(hi[1] - lo[1]))
        } else {
            ([0.0; 2], 1.0)
        };
        let base = if extent.is_finite() && extent > 0.0 {
            extent / FINEST
        } else {
            1e-3
        };
        BallIndex {
            origin,
            base,
            levels: Vec::new(),
        }
    }

    fn level(&self, r: f64) -> usize {
        if r.is_nan() || r <= self.base {
            return 0;
        }
        ((r / self.base).log2().ceil() as usize).min(62)
    }

    fn size(&self, level: usize) -> f64 {
        self.base * (1u64 << level) as f64
    }

    fn cell(&self, level: usize, c: &[f64]) -> (i64, i64) {
        if c.len() < 2 {
            return (0, 0);
        }
        let s = self.size(level);
        (
            ((c[0] - self.origin[0]) / s).floor() as i64,
            ((c[1] - self.origin[1]) / s).floor() as i64,
        )
    }

    /// Adds ball `i` with centre `c` and radius `r`.
    pub fn insert(&mut self, i: usize, c: &[f64], r: f64) {
        let level = self.level(r);
        if self.levels.len() <= level {
            self.levels.resize_with(level + 1, Level::default);
        }
        let key = self.cell(level, c);
        let l = &mut self.levels[level];
        l.all.push(i as u32);
        l.keys.push(key);
        if l.all.len() == FLAT + 1 {
            // The level outgrew its list: file the earlier balls by cell too.
            for (j, k) in l.all.iter().zip(&l.keys) {
                l.cells.entry(*k).or_default().push(*j);
            }
        } else if !l.flat() {
            l.cells.entry(key).or_default().push(i as u32);
        }
    }

    /// Calls `f` with every ball that may contain `x` (a superset; the caller tests).
    pub fn around(&self, x: &[f64], mut f: impl FnMut(usize)) {
        for (level, l) in self.levels.iter().enumerate() {
            if !l.all.is_empty() {
                l.near(self.cell(level, x), 1, &mut |i| f(i as usize));
            }
        }
    }

    /// Whether any indexed ball contains `x` (`contains(i)` tests ball i).
    pub fn any_around(&self, x: &[f64], contains: impl Fn(usize) -> bool) -> bool {
        for (level, l) in self.levels.iter().enumerate() {
            if l.all.is_empty() {
                continue;
            }
            if l.flat() {
                if l.all.iter().any(|i| contains(*i as usize)) {
                    return true;
                }
                continue;
            }
            let (gx, gy) = self.cell(level, x);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if let Some(v) = l.cells.get(&(gx + dx, gy + dy))
                        && v.iter().any(|i| contains(*i as usize))
                    {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// Calls `f` with every ball on the level of radius `r` or above that may overlap the
    /// ball (c, r): with [`BallIndex::insert`]ed balls, each overlapping pair is reported from
    /// the side of its smaller ball (from both when they share a level).
    pub fn larger_near(&self, c: &[f64], r: f64, mut f: impl FnMut(usize)) {
        for level in self.level(r)..self.levels.len() {
            let l = &self.levels[level];
            if !l.all.is_empty() {
                l.near(self.cell(level, c), 2, &mut |i| f(i as usize));
            }
        }
    }

    /// The ball minimising `score(i)` = |x − c_i| − r_i (ties: the smallest index), exactly,
    /// or `None` when the index is empty. `score` must be that function of the inserted
    /// balls: a centre at Chebyshev ring k ≥ 2 around x's cell on level ℓ is at least
    /// (k − 1)·s_ℓ from x, and its radius at most s_ℓ, so rings stop once (k − 2)·s_ℓ
    /// reaches the best score; a level whose rings would outnumber its cells is read whole.
    pub fn nearest(&self, x: &[f64], score: impl Fn(usize) -> f64) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        let offer = |i: usize, best: &mut Option<(f64, usize)>| {
            let s = score(i);
            if best.is_none_or(|(b, j)| s < b || (s == b && i < j)) {
                *best = Some((s, i));
            }
        };
        for (level, l) in self.levels.iter().enumerate() {
            if l.all.is_empty() {
                continue;
            }
            let size = self.size(level);
            let (gx, gy) = self.cell(level, x);
            let mut k: i64 = 0;
            loop {
                let ring_cells = (2 * k + 1) * (2 * k + 1);
                if l.flat() || ring_cells as usize > l.cells.len() {
                    // Cheaper to read the level whole.
                    l.all.iter().for_each(|i| offer(*i as usize, &mut best));
                    break;
                }
                for dx in -k..=k {
                    for dy in -k..=k {
                        if dx.abs() != k && dy.abs() != k {
                            continue;
                        }
                        if let Some(v) = l.cells.get(&(gx + dx, gy + dy)) {
                            v.iter().for_each(|i| offer(*i as usize, &mut best));
                        }
                    }
                }
                // Everything unread on this level scores at least (k + 1 − 2)·size.
                if best.is_some_and(|(b, _)| (k - 1) as f64 * size >= b) {
                    break;
                }
                k += 1;
            }
        }
        best.map(|(_, i)| i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn dist(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
    }

    #[test]
    fn finds_what_a_scan_finds() {
        // Balls of radii from 1 mm to 2 m in 4-D; containment and overlap agree with brute force.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let balls: Vec<(Vec<f64>, f64)> = (0..600)
            .map(|_| {
                let c: Vec<f64> = (0..4).map(|_| rng.random::<f64>() * 10.0).collect();
                let r = 10f64.powf(-3.0 + 3.3 * rng.random::<f64>());
                (c, r)
            })
            .collect();
        let mut idx = BallIndex::new(&[0.0; 4], &[10.0; 4]);
        for (i, (c, r)) in balls.iter().enumerate() {
            idx.insert(i, c, *r);
        }
        for _ in 0..2000 {
            let x: Vec<f64> = (0..4).map(|_| rng.random::<f64>() * 12.0 - 1.0).collect();
            let brute: Vec<usize> = (0..balls.len())
                .filter(|&i| dist(&x, &balls[i].0) < balls[i].1)
                .collect();
            let mut found = Vec::new();
            idx.around(&x, |i| {
                if dist(&x, &balls[i].0) < balls[i].1 {
                    found.push(i)
                }
            });
            found.sort();
            assert_eq!(found, brute);
            assert_eq!(
                idx.any_around(&x, |i| dist(&x, &balls[i].0) < balls[i].1),
                !brute.is_empty()
            );
        }
        for _ in 0..500 {
            let x: Vec<f64> = (0..4).map(|_| rng.random::<f64>() * 30.0 - 10.0).collect();
            let score = |i: usize| dist(&x, &balls[i].0) - balls[i].1;
            let brute = (0..balls.len()).min_by(|a, b| score(*a).total_cmp(&score(*b)));
            assert_eq!(idx.nearest(&x, score), brute);
        }
        let mut pairs = Vec::new();
        for (i, (c, r)) in balls.iter().enumerate() {
            idx.larger_near(c, *r, |j| {
                if j != i && dist(c, &balls[j].0) < r + balls[j].1 {
                    pairs.push((i.min(j), i.max(j)));
                }
            });
        }
        pairs.sort();
        pairs.dedup();
        let mut brute = Vec::new();
        for i in 0..balls.len() {
            for j in i + 1..balls.len() {
                if dist(&balls[i].0, &balls[j].0) < balls[i].1 + balls[j].1 {
                    brute.push((i, j));
                }
            }
        }
        assert!(brute.len() > 100);
        assert_eq!(pairs, brute);
    }
}
