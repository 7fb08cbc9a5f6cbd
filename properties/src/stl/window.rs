//! Sliding-window minimum and maximum in O(n), whatever the window width.
//!
//! For every sample k the window is the index range [l(k), r(k)] ∩ [0, n−1] with l and r
//! non-decreasing in k — true of every future window [k+A, k+B] and past window
//! [k−B, k−A] — so one monotone deque (van Herk/Gil–Werman style ascending minima) serves all
//! of them. An empty window gives `empty` (+∞ for a minimum, −∞ for a maximum: RTAMT's
//! conventions).

use std::collections::VecDeque;

/// Which extreme to take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extreme {
    /// Minimum (always, historically).
    Min,
    /// Maximum (eventually, once).
    Max,
}

/// `out[k] = extreme of x[j] for j in [k + lo, k + hi] ∩ [0, n−1]`; `hi = None` means the
/// window runs to the end of the trace. Offsets may be negative (past windows).
pub fn sliding(x: &[f64], lo: i64, hi: Option<i64>, which: Extreme) -> Vec<f64> {
    let n = x.len() as i64;
    let empty = match which {
        Extreme::Min => f64::INFINITY,
        Extreme::Max => f64::NEG_INFINITY,
    };
    let better = |a: f64, b: f64| match which {
        Extreme::Min => a <= b,
        Extreme::Max => a >= b,
    };
    let mut out = Vec::with_capacity(x.len());
    let mut dq: VecDeque<usize> = VecDeque::new();
    let mut next = 0i64; // next index to push
    for k in 0..n {
        let l = (k + lo).max(0);
        let r = match hi {
            Some(h) => (k + h).min(n - 1),
            None => n - 1,
        };
        while next <= r {
            let v = x[next as usize];
            while let Some(&b) = dq.back() {
                if better(v, x[b]) {
                    dq.pop_back();
                } else {
                    break;
                }
            }
            dq.push_back(next as usize);
            next += 1;
        }
        while let Some(&f) = dq.front() {
            if (f as i64) < l {
                dq.pop_front();
            } else {
                break;
            }
        }
        out.push(if l > r {
            empty
        } else {
            dq.front().map_or(empty, |&f| x[f])
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_match_a_direct_scan() {
        let x = [3.0, -1.0, 4.0, 1.0, -5.0, 9.0, 2.0, 6.0];
        for (lo, hi) in [
            (0, Some(0)),
            (0, Some(2)),
            (1, Some(3)),
            (-2, Some(0)),
            (-3, Some(-1)),
            (2, None),
            (-10, Some(10)),
        ] {
            for which in [Extreme::Min, Extreme::Max] {
                let fast = sliding(&x, lo, hi, which);
                for k in 0..x.len() as i64 {
                    let l = (k + lo).max(0);
                    let r = hi.map_or(x.len() as i64 - 1, |h| (k + h).min(x.len() as i64 - 1));
                    let vals: Vec<f64> = (l..=r).map(|j| x[j as usize]).collect();
                    let want = match which {
                        Extreme::Min => vals.iter().copied().fold(f64::INFINITY, f64::min),
                        Extreme::Max => vals.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    };
                    assert_eq!(fast[k as usize], want, "{lo} {hi:?} {which:?} k={k}");
                }
            }
        }
    }
}
