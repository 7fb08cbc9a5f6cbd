//! Sliding-window minimum and maximum in O(n), whatever the window width.
//!
//! For every sample k the window is the index range [k + lo, k + hi] ∩ [0, n−1] — a future
//! window [k+A, k+B] or a past one [k−B, k−A]. The van Herk / Gil–Werman algorithm computes
//! all of them with three comparisons per sample: pad the signal with the operator's
//! identity so that every window has the same width w, split it into blocks of w, take
//! running extremes backward (h) inside a block and forward (g) inside the next, and read a
//! window starting at offset i of a block as ext(h[i], g[i − 1]). Clipped windows see the
//! padding, which is why an empty window gives +∞ for a minimum and −∞ for a maximum
//! (RTAMT's conventions). Unbounded windows are prefix/suffix scans.

/// Which extreme to take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extreme {
    /// Minimum (always, historically).
    Min,
    /// Maximum (eventually, once).
    Max,
}

impl Extreme {
    fn identity(self) -> f64 {
        match self {
            Extreme::Min => f64::INFINITY,
            Extreme::Max => f64::NEG_INFINITY,
        }
    }
}

/// `out[k] = extreme of x[j] for j in [k + lo, k + hi] ∩ [0, n−1]`; `hi = None` means the
/// window runs to the end of the trace. Offsets may be negative (past windows).
pub fn sliding(x: &[f64], lo: i64, hi: Option<i64>, which: Extreme) -> Vec<f64> {
    // Monomorphised per extreme so the inner loops carry no branch on `which`.
    match which {
        Extreme::Min => sliding_impl::<true>(x, lo, hi),
        Extreme::Max => sliding_impl::<false>(x, lo, hi),
    }
}

/// The smaller (or larger) of two values. Robustness values are never NaN (the monitor
/// refuses NaN inputs), so a plain comparison is exact here and avoids `f64::min`'s NaN
/// handling, which costs several cycles in the serial chains below.
#[inline(always)]
pub(crate) fn pick<const MIN: bool>(a: f64, b: f64) -> f64 {
    if MIN {
        if a < b { a } else { b }
    } else if a > b {
        a
    } else {
        b
    }
}

fn sliding_impl<const MIN: bool>(x: &[f64], lo: i64, hi: Option<i64>) -> Vec<f64> {
    let which = if MIN { Extreme::Min } else { Extreme::Max };
    let n = x.len() as i64;
    let id = which.identity();
    if n == 0 {
        return Vec::new();
    }
    let Some(hi) = hi else {
        // Suffix extreme from k + lo.
        let mut suffix = vec![id; n as usize + 1];
        for i in (0..n as usize).rev() {
            suffix[i] = pick::<MIN>(x[i], suffix[i + 1]);
        }
        return (0..n).map(|k| suffix[(k + lo).clamp(0, n) as usize]).collect();
    };
    // Clip the offsets: every window lies inside [−(n−1), 2(n−1)] of the trace anyway.
    let lo = lo.max(-(n - 1));
    let hi = hi.min(n - 1);
    if lo > n - 1 || hi < -(n - 1) || hi < lo {
        return vec![id; n as usize];
    }
    let w = (hi - lo + 1) as usize;
    let nn = n as usize;
    let off = (-lo).max(0) as usize; // padding before the signal
    // The padded signal: x inside the trace, the identity outside.
    let p = |i: usize| if i >= off && i < off + nn { x[i - off] } else { id };
    // Window k covers p[s, s + w − 1] with s = first + k. Blocks of w are processed one at a
    // time with two buffers of w (backward extremes of this block, forward extremes of the
    // next), so memory traffic stays one pass over the signal and one over the output.
    let first = (lo + off as i64) as usize;
    let last = first + nn - 1;
    let mut out = Vec::with_capacity(nn);
    let mut h = vec![id; w];
    let mut g = vec![id; w];
    let mut bs = first / w * w;
    while bs <= last {
        let mut acc = id;
        for i in (0..w).rev() {
            acc = pick::<MIN>(acc, p(bs + i));
            h[i] = acc;
        }
        let mut acc = id;
        for (i, gi) in g.iter_mut().enumerate() {
            acc = pick::<MIN>(acc, p(bs + w + i));
            *gi = acc;
        }
        // Window [s, s + w − 1] = [s, bs + w − 1] ∪ [bs + w, s + w − 1].
        for s in bs.max(first)..=(bs + w - 1).min(last) {
            let i = s - bs;
            out.push(if i == 0 { h[0] } else { pick::<MIN>(h[i], g[i - 1]) });
        }
        bs += w;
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
