//! The human's target from the settling direction of their force (S3 §2.3, docs/algorithms.md
//! §8.2): angles θ = atan2(F_y, F_x) of the human force, pushed into a FIFO of `n` samples
//! when |F| ≥ the force gate; settled when the mean absolute wrapped deviation from the
//! circular mean is below θ_THR; the target is where the ray from the object along the
//! mean direction leaves the virtual workspace circle |p| = R_ws around the robot base.

use std::collections::VecDeque;
use std::f64::consts::PI;

/// The estimator.
#[derive(Clone, Debug)]
pub struct Estimator {
    n: usize,
    threshold: f64,
    gate: f64,
    angles: VecDeque<f64>,
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f64) -> f64 {
    let mut x = (a + PI).rem_euclid(2.0 * PI) - PI;
    if x <= -PI {
        x += 2.0 * PI;
    }
    x
}

impl Estimator {
    /// `n` samples (S3: 30), threshold θ_THR (rad, 0.08), force gate (N, 1).
    pub fn new(n: usize, threshold: f64, gate: f64) -> Estimator {
        Estimator {
            n: n.max(1),
            threshold,
            gate,
            angles: VecDeque::with_capacity(n.max(1)),
        }
    }

    /// Adds a human force sample (x, y in the robot base frame, N).
    pub fn push(&mut self, fx: f64, fy: f64) {
        if (fx * fx + fy * fy).sqrt() < self.gate {
            return;
        }
        if self.angles.len() == self.n {
            self.angles.pop_front();
        }
        self.angles.push_back(fy.atan2(fx));
    }

    /// Forgets the samples (after a conflict, before re-estimating).
    pub fn clear(&mut self) {
        self.angles.clear();
    }

    /// The circular mean and the mean absolute deviation from it, once the FIFO is full.
    pub fn spread(&self) -> Option<(f64, f64)> {
        if self.angles.len() < self.n {
            return None;
        }
        let (s, c) = self
            .angles
            .iter()
            .fold((0.0, 0.0), |(s, c), a| (s + a.sin(), c + a.cos()));
        let mean = s.atan2(c);
        let dev = self.angles.iter().map(|a| wrap(a - mean).abs()).sum::<f64>() / self.n as f64;
        Some((mean, dev))
    }

    /// The settled direction (rad), if settled.
    pub fn settled(&self) -> Option<f64> {
        self.spread().filter(|(_, d)| *d < self.threshold).map(|(m, _)| m)
    }
}

/// Where the ray from `q` along angle `theta` leaves the circle of radius `r` around the
/// origin (`None` if `q` is outside the circle and the ray misses it or points away).
pub fn on_circle(q: [f64; 2], theta: f64, r: f64) -> Option<[f64; 2]> {
    let u = [theta.cos(), theta.sin()];
    let qu = q[0] * u[0] + q[1] * u[1];
    let disc = qu * qu - (q[0] * q[0] + q[1] * q[1] - r * r);
    if disc < 0.0 {
        return None;
    }
    let s = -qu + disc.sqrt();
    (s >= 0.0).then(|| [q[0] + s * u[0], q[1] + s * u[1]])
}

#[cfg(test)]
mod tests {
    use super::*;

    // docs/algorithms.md §8.2's sanity examples.
    #[test]
    fn the_worked_examples() {
        let mut e = Estimator::new(30, 0.08, 1.0);
        for k in 0..30 {
            let a: f64 = if k % 2 == 0 { 0.48 } else { 0.52 };
            e.push(10.0 * a.cos(), 10.0 * a.sin());
        }
        let (m, d) = e.spread().unwrap();
        assert!((m - 0.5).abs() < 1e-9 && (d - 0.02).abs() < 1e-9, "{m} {d}");
        assert!(e.settled().is_some());
        // Across the ±π wrap.
        let mut e = Estimator::new(30, 0.08, 1.0);
        for k in 0..30 {
            let a: f64 = if k < 15 { PI - 0.03 } else { -PI + 0.03 };
            e.push(a.cos(), a.sin());
        }
        let (m, d) = e.spread().unwrap();
        assert!((wrap(m - PI)).abs() < 1e-9 && (d - 0.03).abs() < 1e-9, "{m} {d}");
        let t = on_circle([0.4, 0.0], PI / 2.0, 0.5).unwrap();
        assert!((t[0] - 0.4).abs() < 1e-12 && (t[1] - 0.3).abs() < 1e-12, "{t:?}");
    }

    #[test]
    fn the_gate_and_the_fifo() {
        let mut e = Estimator::new(3, 0.08, 1.0);
        e.push(0.5, 0.0); // below the gate: ignored
        e.push(2.0, 0.0);
        e.push(2.0, 0.0);
        assert!(e.settled().is_none(), "two samples of three");
        e.push(2.0, 0.0);
        assert_eq!(e.settled(), Some(0.0));
        e.push(0.0, 2.0); // 0, 0, π/2: mean π/6-ish, deviation large
        assert!(e.settled().is_none());
        e.clear();
        assert!(e.spread().is_none());
    }
}
