//! The sampling-based neighborhood graph (docs/algorithms.md §1; S0 §II-B; LaValle §8.5.1).
//!
//! A cover of free space by open balls, grown from uniform samples until `m` consecutive
//! samples land in already covered space (m = ⌈ln(1 − Pc)/ln α − 1⌉: then the covered
//! fraction is ≥ α with probability ≥ Pc under a uniform prior); a graph of overlapping
//! balls; Dijkstra from the goal for the cost-to-go of every ball; and the feedback
//! direction k(x) toward the portal into the next ball, which makes progress monotone in
//! the cost-to-go. The control law is S0 eq. 2 with the gain and saturation docs/algorithms.md
//! §1.4 decides.
//!
//! Points are slices of any length (2-D point object, planar pose, 6-D pose with a weighted
//! metric); `dist(q)` is the distance from `q` to the obstacles (≤ 0 inside one).

use super::index::BallIndex;
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::visit::EdgeRef;
use rand::Rng;

/// An open ball of the cover.
#[derive(Clone, Debug, PartialEq)]
pub struct Ball {
    /// Centre.
    pub c: Vec<f64>,
    /// Radius.
    pub r: f64,
}

/// Why a plan could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum SngError {
    /// No free sample in this many draws.
    NoFreeSpace(usize),
    /// The goal lies inside an obstacle.
    GoalInObstacle,
    /// The sampling box and the points disagree in dimension.
    Dimension,
}

impl std::fmt::Display for SngError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SngError::NoFreeSpace(n) => write!(
                f,
                "no free configuration in {n} samples: the obstacles fill the sampling box"
            ),
            SngError::GoalInObstacle => f.write_str("the goal lies inside an obstacle"),
            SngError::Dimension => f.write_str("the sampling box and the goal have different dimensions"),
        }
    }
}

impl std::error::Error for SngError {}

/// Consecutive covered samples that stop the cover: ⌈ln(1 − Pc)/ln α − 1⌉.
pub fn termination_count(alpha: f64, pc: f64) -> usize {
    ((1.0 - pc).ln() / alpha.ln() - 1.0).ceil().max(1.0) as usize
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// docs/algorithms.md §1.1 step 4's bounds on a new ball's radius: r = min(dist, max), and a
/// sample whose r < min is discarded, neither a success nor a failure (so space narrower
/// than `min` counts as obstacle for the coverage estimate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radius {
    /// r_min.
    pub min: f64,
    /// r_max.
    pub max: f64,
}

impl Radius {
    /// docs/algorithms.md's defaults: r_min = 0, r_max = ∞.
    pub const ANY: Radius = Radius {
        min: 0.0,
        max: f64::INFINITY,
    };
}

/// Most draws without a single free sample before the space is declared full.
pub const MAX_EMPTY_DRAWS: usize = 1_000_000;

/// Grows a cover of the free part of the box `[lo, hi]` (docs/algorithms.md §1.1).
pub fn cover(
    dist: &(dyn Fn(&[f64]) -> f64 + Sync),
    lo: &[f64],
    hi: &[f64],
    alpha: f64,
    pc: f64,
    radius: Radius,
    rng: &mut impl Rng,
) -> Result<Vec<Ball>, SngError> {
    cover_with(dist, lo, hi, alpha, pc, radius, rng, 1)
}

/// Samples drawn, and their distances computed in parallel, per round of
/// [`cover_parallel`]; the rounds are merged in draw order.
pub const BATCH: usize = 512;

/// [`cover`] with the distance queries and the containment tests of each round of
/// [`BATCH`] samples spread over rayon's threads (S0 parallelises its 6-D cover too).
/// The samples are drawn and merged in the same order as [`cover`] takes them, so the
/// cover is the same ball for ball whatever the number of threads.
pub fn cover_parallel(
    dist: &(dyn Fn(&[f64]) -> f64 + Sync),
    lo: &[f64],
    hi: &[f64],
    alpha: f64,
    pc: f64,
    radius: Radius,
    rng: &mut impl Rng,
) -> Result<Vec<Ball>, SngError> {
    cover_with(dist, lo, hi, alpha, pc, radius, rng, BATCH)
}

#[allow(clippy::too_many_arguments)]
fn cover_with(
    dist: &(dyn Fn(&[f64]) -> f64 + Sync),
    lo: &[f64],
    hi: &[f64],
    alpha: f64,
    pc: f64,
    radius: Radius,
    rng: &mut impl Rng,
    batch: usize,
) -> Result<Vec<Ball>, SngError> {
    use rayon::prelude::*;
    if lo.len() != hi.len() {
        return Err(SngError::Dimension);
    }
    let n = lo.len();
    let m = termination_count(alpha, pc);
    let mut balls: Vec<Ball> = Vec::new();
    let mut index = BallIndex::new(lo, hi);
    let (mut fails, mut empty) = (0usize, 0usize);
    let mut samples = vec![0.0; n * batch];
    while fails < m {
        for (k, x) in samples.iter_mut().enumerate() {
            *x = lo[k % n] + (hi[k % n] - lo[k % n]) * rng.random::<f64>();
        }
        // (distance, covered by a ball from an earlier round) per sample.
        let probe = |q: &[f64]| {
            let covered = index.any_around(q, |i| distance(q, &balls[i].c) < balls[i].r);
            (dist(q), covered)
        };
        let results: Vec<(f64, bool)> = if batch > 1 {
            samples.par_chunks(n).map(probe).collect()
        } else {
            samples.chunks(n).map(probe).collect()
        };
        let before = balls.len();
        for (q, (d, covered)) in samples.chunks(n).zip(results) {
            if fails >= m {
                break;
            }
            if d <= 0.0 {
                if balls.is_empty() {
                    empty += 1;
                    if empty >= MAX_EMPTY_DRAWS {
                        return Err(SngError::NoFreeSpace(empty));
                    }
                }
                continue;
            }
            if covered || balls[before..].iter().any(|b| distance(q, &b.c) < b.r) {
                fails += 1;
                continue;
            }
            let r = d.min(radius.max);
            if r < radius.min {
                continue;
            }
            balls.push(Ball { c: q.to_vec(), r });
            fails = 0;
        }
        for (i, b) in balls.iter().enumerate().skip(before) {
            index.insert(i, &b.c, b.r);
        }
    }
    Ok(balls)
}

/// Where a ball's plan goes next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Next {
    /// Into this ball.
    Ball(usize),
    /// Straight to the goal (the ball contains it).
    Goal,
    /// Nowhere: the ball is not connected to the goal.
    None,
}

/// A feedback plan: the cover, the goal, each ball's cost-to-go and successor.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The balls.
    pub balls: Vec<Ball>,
    /// The goal.
    pub goal: Vec<f64>,
    /// Cost-to-go of each ball (∞: disconnected).
    pub cost: Vec<f64>,
    /// Successor of each ball.
    pub next: Vec<Next>,
    index: BallIndex,
    grid: Grid,
}

/// A uniform grid over the first two coordinates listing, per cell, the balls whose
/// projection reaches into it: the balls containing x are among those of x's cell, so the
/// lookup reads a handful of balls instead of all of them (the budget is 1 µs per tick).
#[derive(Clone, Debug)]
struct Grid {
    lo: [f64; 2],
    cell: f64,
    n: [usize; 2],
    cells: Vec<Vec<u32>>,
}

/// Cells along the longer side of the grid.
const GRID_CELLS: f64 = 64.0;

impl Grid {
    fn new(balls: &[Ball]) -> Grid {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for b in balls {
            for k in 0..2.min(b.c.len()) {
                lo[k] = lo[k].min(b.c[k] - b.r);
                hi[k] = hi[k].max(b.c[k] + b.r);
            }
        }
        if balls.is_empty() || balls[0].c.len() < 2 || !(lo[0].is_finite() && lo[1].is_finite()) {
            return Grid {
                lo: [0.0; 2],
                cell: 1.0,
                n: [0, 0],
                cells: Vec::new(),
            };
        }
        let cell = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / GRID_CELLS).max(1e-9);
        let n = [
            ((hi[0] - lo[0]) / cell).ceil() as usize + 1,
            ((hi[1] - lo[1]) / cell).ceil() as usize + 1,
        ];
        let mut cells = vec![Vec::new(); n[0] * n[1]];
        for (i, b) in balls.iter().enumerate() {
            let a0 = ((b.c[0] - b.r - lo[0]) / cell).floor().max(0.0) as usize;
            let a1 = ((b.c[0] + b.r - lo[0]) / cell).floor() as usize;
            let b0 = ((b.c[1] - b.r - lo[1]) / cell).floor().max(0.0) as usize;
            let b1 = ((b.c[1] + b.r - lo[1]) / cell).floor() as usize;
            for gx in a0..=a1.min(n[0] - 1) {
                for gy in b0..=b1.min(n[1] - 1) {
                    cells[gx * n[1] + gy].push(i as u32);
                }
            }
        }
        Grid { lo, cell, n, cells }
    }

    /// The candidate balls at x, or `None` when x lies outside the grid (or the grid is empty).
    fn at(&self, x: &[f64]) -> Option<&[u32]> {
        if self.cells.is_empty() || x.len() < 2 {
            return None;
        }
        let gx = ((x[0] - self.lo[0]) / self.cell).floor();
        let gy = ((x[1] - self.lo[1]) / self.cell).floor();
        if !(gx >= 0.0 && gy >= 0.0) || gx as usize >= self.n[0] || gy as usize >= self.n[1] {
            return None;
        }
        Some(&self.cells[gx as usize * self.n[1] + gy as usize])
    }
}

impl Plan {
    /// The navigation function over `balls` toward `goal` (docs/algorithms.md §1.2): a goal ball is
    /// added when no ball contains the goal.
    pub fn new(mut balls: Vec<Ball>, goal: &[f64], dist: &dyn Fn(&[f64]) -> f64) -> Result<Plan, SngError> {
        if balls.iter().any(|b| b.c.len() != goal.len()) {
            return Err(SngError::Dimension);
        }
        if !balls.iter().any(|b| distance(goal, &b.c) < b.r) {
            let d = dist(goal);
            if d <= 0.0 {
                return Err(SngError::GoalInObstacle);
            }
            balls.push(Ball { c: goal.to_vec(), r: d });
        }
        let n = balls.len();
        let (mut lo, mut hi) = (vec![f64::INFINITY; goal.len()], vec![f64::NEG_INFINITY; goal.len()]);
        for b in &balls {
            for k in 0..goal.len() {
                lo[k] = lo[k].min(b.c[k]);
                hi[k] = hi[k].max(b.c[k]);
            }
        }
        let mut index = BallIndex::new(&lo, &hi);
        for (i, b) in balls.iter().enumerate() {
            index.insert(i, &b.c, b.r);
        }
        // Overlapping pairs through the index, then added in (i, j) order: the graph is the
        // one an all-pairs scan builds.
        let mut pairs: Vec<(u32, u32, f64)> = Vec::new();
        for (i, b) in balls.iter().enumerate() {
            index.larger_near(&b.c, b.r, |j| {
                if j != i {
                    let d = distance(&b.c, &balls[j].c);
                    if d < b.r + balls[j].r {
                        let (a, z) = (i.min(j), i.max(j));
                        pairs.push((a as u32, z as u32, d)); // |a − b| = |b − a| exactly
                    }
                }
            });
        }
        pairs.sort_by_key(|p| (p.0, p.1));
        pairs.dedup_by_key(|p| (p.0, p.1));
        let mut g: UnGraph<(), f64> = UnGraph::with_capacity(n + 1, pairs.len() + n);
        let nodes: Vec<NodeIndex> = (0..=n).map(|_| g.add_node(())).collect();
        let goal_node = nodes[n];
        let mut next_pair = pairs.iter().peekable();
        for i in 0..n {
            while let Some(&&(a, z, d)) = next_pair.peek() {
                if a as usize != i {
                    break;
                }
                g.add_edge(nodes[i], nodes[z as usize], d);
                next_pair.next();
            }
            let dg = distance(&balls[i].c, goal);
            if dg < balls[i].r {
                g.add_edge(nodes[i], goal_node, dg);
            }
        }
        let costs = petgraph::algo::dijkstra(&g, goal_node, None, |e| *e.weight());
        let cost: Vec<f64> = (0..n)
            .map(|i| costs.get(&nodes[i]).copied().unwrap_or(f64::INFINITY))
            .collect();
        // Successor: the neighbour minimising w + V (the goal counts with V = 0); ties to the
        // smallest index, the goal last.
        let next = (0..n)
            .map(|i| {
                if !cost[i].is_finite() {
                    return Next::None;
                }
                let mut best = (f64::INFINITY, Next::None);
                let mut nbrs: Vec<(usize, f64)> = g
                    .edges(nodes[i])
                    .map(|e| {
                        let other = if e.source() == nodes[i] { e.target() } else { e.source() };
                        (other.index(), *e.weight())
                    })
                    .collect();
                nbrs.sort_by_key(|(j, _)| *j);
                for (j, w) in nbrs {
                    let (total, to) = if j == n {
                        (w, Next::Goal)
                    } else {
                        (w + cost[j], Next::Ball(j))
                    };
                    if total < best.0 {
                        best = (total, to);
                    }
                }
                best.1
            })
            .collect();
        let mut grid = Grid::new(&balls);
        // Each cell in the order locate's rule ranks balls (cost-to-go, then index), so the
        // first containing ball it meets is the answer.
        for c in &mut grid.cells {
            c.sort_by(|a, b| cost[*a as usize].total_cmp(&cost[*b as usize]).then(a.cmp(b)));
        }
        Ok(Plan {
            balls,
            goal: goal.to_vec(),
            cost,
            next,
            index,
            grid,
        })
    }

    /// The ball whose plan applies at x: the containing ball of least cost-to-go (ties: the
    /// smallest index); none where x is uncovered.
    pub fn locate(&self, x: &[f64]) -> Option<usize> {
        // Outside the grid no ball contains x; inside, the cell lists its balls by (cost,
        // index), so the first that contains x is the one of least cost-to-go.
        self.grid.at(x)?.iter().map(|i| *i as usize).find(|&i| {
            let b = &self.balls[i];
            distance(x, &b.c) < b.r
        })
    }

    /// The feedback direction k(x) (docs/algorithms.md §1.3; not normalised; zero at the goal or
    /// where the plan cannot reach it).
    pub fn direction(&self, x: &[f64]) -> Vec<f64> {
        self.direction_in(self.locate(x), x)
    }

    /// k(x) when [`Plan::locate`] gave `ball` (callers that also publish the ball look it up
    /// once).
    pub fn direction_in(&self, ball: Option<usize>, x: &[f64]) -> Vec<f64> {
        let toward = |p: &[f64]| -> Vec<f64> { p.iter().zip(x).map(|(a, b)| a - b).collect() };
        let Some(i) = ball else {
            // Uncovered: head for the nearest ball.
            let near = self
                .index
                .nearest(x, |i| distance(x, &self.balls[i].c) - self.balls[i].r);
            return near.map_or(vec![0.0; x.len()], |k| toward(&self.balls[k].c));
        };
        match self.next[i] {
            Next::None => vec![0.0; x.len()],
            Next::Goal => {
                let k = toward(&self.goal);
                if k.iter().map(|v| v * v).sum::<f64>().sqrt() < 1e-9 {
                    vec![0.0; x.len()]
                } else {
                    k
                }
            }
            Next::Ball(j) => {
                let (bi, bj) = (&self.balls[i], &self.balls[j]);
                let d = distance(&bi.c, &bj.c);
                let lo = (-bi.r).max(d - bj.r);
                let hi = bi.r.min(d + bj.r);
                let s = 0.5 * (lo + hi) / d;
                let portal: Vec<f64> = bi.c.iter().zip(&bj.c).map(|(a, b)| a + s * (b - a)).collect();
                toward(&portal)
            }
        }
    }
}

/// S0 eq. 2 with gain `kv` and saturation `u_max`: u = K_v(ẋ_d k/|k| − ẋ), clipped; −K_v ẋ
/// when k = 0.
pub fn control(k: &[f64], xdot: &[f64], kv: f64, speed: f64, u_max: f64) -> Vec<f64> {
    let nk = k.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut u: Vec<f64> = k
        .iter()
        .zip(xdot)
        .map(|(ki, vi)| {
            if nk > 0.0 {
                kv * (speed * ki / nk - vi)
            } else {
                -kv * vi
            }
        })
        .collect();
    let nu = u.iter().map(|v| v * v).sum::<f64>().sqrt();
    if nu > u_max {
        for v in &mut u {
            *v *= u_max / nu;
        }
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn unit(v: &[f64]) -> Vec<f64> {
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        v.iter().map(|x| x / n).collect()
    }

    fn close(a: &[f64], b: &[f64], tol: f64) {
        assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < tol), "{a:?} vs {b:?}");
    }

    // docs/algorithms.md §1's sanity numbers.
    #[test]
    fn termination_counts() {
        assert_eq!(termination_count(0.99, 0.99), 458);
        assert_eq!(termination_count(0.985, 0.985), 277);
        assert_eq!(termination_count(0.98, 0.95), 148);
    }

    #[test]
    fn the_hand_made_cover() {
        let balls: Vec<Ball> = [1.0, 2.5, 4.0]
            .iter()
            .map(|x| Ball {
                c: vec![*x, 1.0],
                r: 1.0,
            })
            .collect();
        let free = |_: &[f64]| 10.0;
        let p = Plan::new(balls, &[4.2, 1.0], &free).unwrap();
        close(&p.cost, &[3.2, 1.7, 0.2], 1e-12);
        assert_eq!(p.next, vec![Next::Ball(1), Next::Ball(2), Next::Goal]);
        close(&unit(&p.direction(&[0.5, 1.2])), &[0.987441, -0.157991], 1e-6);
        close(&unit(&p.direction(&[1.8, 1.0])), &[1.0, 0.0], 1e-12);
        close(&unit(&p.direction(&[4.0, 1.5])), &[0.371391, -0.928477], 1e-6);
        close(&unit(&p.direction(&[8.0, 1.0])), &[-1.0, 0.0], 1e-12);
        let u = control(&p.direction(&[0.5, 1.2]), &[0.01, 0.0], 400.0, 0.025, 20.0);
        close(&u, &[5.874406, -1.579905], 1e-6);
    }

    #[test]
    fn a_cover_around_a_disc_stays_free_and_reaches_the_goal() {
        // Disc obstacle radius 1 at (5, 5) in the box [0, 10]²; the walls count as obstacles.
        let disc = |q: &[f64]| ((q[0] - 5.0).powi(2) + (q[1] - 5.0).powi(2)).sqrt() - 1.0;
        assert!((disc(&[2.0, 2.0]) - 3.242641).abs() < 1e-6); // docs/algorithms.md: √18 − 1
        let dist = |q: &[f64]| disc(q).min(q[0]).min(q[1]).min(10.0 - q[0]).min(10.0 - q[1]);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let balls = cover(&dist, &[0.0, 0.0], &[10.0, 10.0], 0.99, 0.99, Radius::ANY, &mut rng).unwrap();
        for b in &balls {
            assert!(b.r <= dist(&b.c) + 1e-12, "a ball reaches into an obstacle");
        }
        let p = Plan::new(balls, &[9.0, 9.0], &dist).unwrap();
        // Follow k(x) from (1, 1) with small steps: never enters the disc, ends at the goal.
        let mut x = vec![1.0, 1.0];
        for _ in 0..20_000 {
            let k = p.direction(&x);
            let n = k.iter().map(|v| v * v).sum::<f64>().sqrt();
            if n < 1e-3 {
                break;
            }
            let step = 0.01f64.min(n);
            x = x.iter().zip(&k).map(|(a, b)| a + step * b / n).collect();
            assert!(dist(&x) > 0.0, "the path left free space at {x:?}");
        }
        assert!(distance(&x, &[9.0, 9.0]) < 1e-2, "ended at {x:?}");
    }

    #[test]
    fn locate_is_the_containing_ball_of_least_cost_then_index() {
        // Against a scan of every ball, at points covered, uncovered and outside the grid.
        let dist = |q: &[f64]| {
            let d = ((q[0] - 5.0).powi(2) + (q[1] - 5.0).powi(2)).sqrt() - 1.0;
            d.min(q[0]).min(q[1]).min(10.0 - q[0]).min(10.0 - q[1])
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let balls = cover(
            &dist,
            &[0.0, 0.0, 0.0],
            &[10.0, 10.0, 1.0],
            0.95,
            0.95,
            Radius::ANY,
            &mut rng,
        )
        .unwrap();
        let p = Plan::new(balls, &[9.0, 9.0, 0.5], &dist).unwrap();
        for _ in 0..3000 {
            let x: Vec<f64> = (0..3)
                .map(|k| rng.random::<f64>() * [12.0, 12.0, 1.0][k] - [1.0, 1.0, 0.0][k])
                .collect();
            let brute = (0..p.balls.len())
                .filter(|&i| distance(&x, &p.balls[i].c) < p.balls[i].r)
                .min_by(|a, b| p.cost[*a].total_cmp(&p.cost[*b]).then(a.cmp(b)));
            assert_eq!(p.locate(&x), brute, "at {x:?}");
        }
    }

    #[test]
    fn the_parallel_cover_is_the_sequential_one() {
        // Rounds of BATCH samples merged in draw order give the same balls as one sample at a
        // time, also when the cover ends in the middle of a round.
        let dist = |q: &[f64]| {
            let d = ((q[0] - 5.0).powi(2) + (q[1] - 5.0).powi(2) + (q[2] - 1.0).powi(2)).sqrt() - 1.0;
            d.min(q[0]).min(q[1]).min(10.0 - q[0]).min(10.0 - q[1])
        };
        for seed in [1, 2, 3] {
            let (lo, hi) = ([0.0, 0.0, 0.0], [10.0, 10.0, 2.0]);
            let mut a = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut b = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let s = cover(&dist, &lo, &hi, 0.97, 0.97, Radius::ANY, &mut a).unwrap();
            let p = cover_parallel(&dist, &lo, &hi, 0.97, 0.97, Radius::ANY, &mut b).unwrap();
            assert!(s.len() > 50);
            assert_eq!(s, p, "seed {seed}");
        }
    }
}
