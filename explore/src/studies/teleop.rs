//! S4's user study in simulation (§IV): simulated operators × both conditions (manual, guided)
//! × three trials, in a balanced order, with S4's measures per trial
//! (`dyad_engine::teleop::measures`) and a paired test per measure between the conditions:
//! Student's t on the paired differences for the continuous measures (time, energy, path
//! length, SPARC), the Wilcoxon signed-rank test for the counts (attempts, sorted).
//!
//! Operator `s` is one draw of the study file's family parameters (`Scenario::draw_subject`,
//! the rule of the other studies): the same person under both conditions. Trial `k` of
//! operator `s` runs with the seed `file seed + 1000·s + k` under both conditions, so a pair
//! differs by the condition only (common random numbers) [DECISION]. S4 split its 12
//! participants into two groups, manual first or guided first; the simulated operator does
//! not learn from one trial to the next, so the order cannot change a result here, and the
//! report records each trial's block (1 or 2) so that this can be checked. S4 tested the 36
//! trial pairs (t(36)); so does this study, pairing trial k of operator s under each
//! condition.

use dyad_dsl::model::Scenario;
use dyad_dsl::teleop::GuidanceMode;
use dyad_engine::teleop::measures::{Measures, from_trace};
use dyad_engine::{Resources, Sim};
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, StudentsT};

/// One trial of one operator under one condition.
#[derive(Clone, Debug, Serialize)]
pub struct TeleopTrial {
    /// `manual` or `guided`.
    pub condition: &'static str,
    /// The operator (0-based).
    pub subject: usize,
    /// The trial within the condition, 1-based.
    pub trial: u32,
    /// Which block of the session the condition was (1: first, 2: second).
    pub block: u32,
    /// S4's measures.
    pub measures: Measures,
    /// Whether every property of the file held.
    pub properties_hold: bool,
}

/// The two conditions, in S4's words.
pub const CONDITIONS: [(&str, GuidanceMode); 2] = [("manual", GuidanceMode::Manual), ("guided", GuidanceMode::Guided)];

/// The family under one condition.
fn under(sc: &Scenario, mode: GuidanceMode) -> Result<Scenario, String> {
    let mut s = sc.clone();
    let t = s
        .teleop
        .as_mut()
        .ok_or_else(|| format!("{} is not a teleoperation scenario", sc.id))?;
    t.guidance.mode = mode;
    Ok(s)
}

/// Runs `subjects` operators × both conditions × `trials` trials of the study family `sc`
/// (in parallel, in a fixed order); operator `s` is drawn from the stream seeded by `(seed, s)`.
pub fn run(
    sc: &Scenario,
    subjects: usize,
    trials: u32,
    seed: u64,
    threads: usize,
    resources: &Resources,
) -> Result<Vec<TeleopTrial>, String> {
    let conditions: Vec<(&'static str, Scenario)> = CONDITIONS
        .iter()
        .map(|(name, mode)| under(sc, *mode).map(|s| (*name, s)))
        .collect::<Result<_, _>>()?;
    let mut plan = Vec::new();
    for s in 0..subjects {
        // Group A (even operators) starts manual, group B guided.
        let order: [usize; 2] = if s % 2 == 0 { [0, 1] } else { [1, 0] };
        for (block, c) in order.iter().enumerate() {
            for k in 1..=trials {
                plan.push((s, *c, block as u32 + 1, k));
            }
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| format!("cannot start the simulation threads: {e}"))?;
    let out: Vec<Result<TeleopTrial, String>> = pool.install(|| {
        use rayon::prelude::*;
        plan.par_iter()
            .map(|&(s, c, block, k)| {
                let (name, family) = &conditions[c];
                let vals = family.draw_subject(seed, s);
                let inst = family.instantiate_with(family.seed.wrapping_add(1000 * s as u64 + k as u64), &vals);
                let n_items = inst.teleop.as_ref().map_or(0, |t| t.objects.len());
                let sim = Sim::new(&inst, resources).map_err(|e| format!("{} ({name}): {e}", sc.id))?;
                let result = sim.run();
                if !result.end.is_completed() {
                    return Err(format!("{} ({name}) operator {s} trial {k}: {:?}", sc.id, result.end));
                }
                let report = dyad_properties::check(&inst, &result.trace);
                Ok(TeleopTrial {
                    condition: name,
                    subject: s,
                    trial: k,
                    block,
                    measures: from_trace(&result.trace, n_items),
                    properties_hold: report.is_ok_and(|r| r.properties.iter().all(|v| v.holds)),
                })
            })
            .collect()
    });
    out.into_iter().collect()
}

/// A measure of the study: its name, unit, how it is read from a trial, and whether it is a
/// count (Wilcoxon) or continuous (t).
pub struct Measure {
    /// Name as the report prints it.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// The trial's value.
    pub get: fn(&Measures) -> f64,
    /// A count: tested with the Wilcoxon signed-rank test.
    pub count: bool,
}

/// S4's measures (§IV), in its order.
pub const MEASURES: &[Measure] = &[
    Measure {
        name: "completion time",
        unit: "s",
        get: |m| m.time,
        count: false,
    },
    Measure {
        name: "energy",
        unit: "J",
        get: |m| m.energy,
        count: false,
    },
    Measure {
        name: "trajectory length",
        unit: "m",
        get: |m| m.path_length,
        count: false,
    },
    Measure {
        name: "SPARC",
        unit: "",
        get: |m| m.sparc,
        count: false,
    },
    Measure {
        name: "grasping attempts",
        unit: "",
        get: |m| f64::from(m.attempts),
        count: true,
    },
    Measure {
        name: "correctly sorted",
        unit: "",
        get: |m| f64::from(m.sorted),
        count: true,
    },
];

/// The test between the conditions on one measure.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// The measure.
    pub measure: &'static str,
    /// Mean and s.e.m. under manual mode.
    pub manual: (f64, f64),
    /// Mean and s.e.m. under guided mode.
    pub guided: (f64, f64),
    /// `t` (paired t-test) or `W` (Wilcoxon signed-rank, the sum of the positive ranks of
    /// guided − manual).
    pub test: &'static str,
    /// The statistic.
    pub statistic: f64,
    /// Degrees of freedom (t) or the number of non-zero differences (W).
    pub df: f64,
    /// Two-sided p.
    pub p: f64,
}

/// Each measure's comparison over the trial pairs (operator, trial) present under both
/// conditions.
pub fn compare(trials: &[TeleopTrial]) -> Vec<Comparison> {
    let find = |c: &str, s: usize, k: u32| {
        trials
            .iter()
            .find(|t| t.condition == c && t.subject == s && t.trial == k)
    };
    let pairs: Vec<(&TeleopTrial, &TeleopTrial)> = trials
        .iter()
        .filter(|t| t.condition == "manual")
        .filter_map(|m| find("guided", m.subject, m.trial).map(|g| (m, g)))
        .collect();
    MEASURES
        .iter()
        .map(|m| {
            let a: Vec<f64> = pairs.iter().map(|(x, _)| (m.get)(&x.measures)).collect();
            let b: Vec<f64> = pairs.iter().map(|(_, y)| (m.get)(&y.measures)).collect();
            let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| y - x).collect();
            let (test, statistic, df, p) = if m.count {
                let (w, n, p) = wilcoxon(&d);
                ("W", w, n as f64, p)
            } else {
                let (t, df, p) = paired_t(&d);
                ("t", t, df, p)
            };
            Comparison {
                measure: m.name,
                manual: super::conflict::mean_sem(&a),
                guided: super::conflict::mean_sem(&b),
                test,
                statistic,
                df,
                p,
            }
        })
        .collect()
}

/// Student's paired t-test on the differences `d`: (t, degrees of freedom, two-sided p).
/// Differences that are all equal give t = 0 and p = 1 when they are zero, an infinite t and
/// p = 0 otherwise; fewer than two give NaN.
pub fn paired_t(d: &[f64]) -> (f64, f64, f64) {
    let n = d.len();
    if n < 2 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let mean = d.iter().sum::<f64>() / n as f64;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let df = (n - 1) as f64;
    if var == 0.0 {
        return if mean == 0.0 {
            (0.0, df, 1.0)
        } else {
            (mean.signum() * f64::INFINITY, df, 0.0)
        };
    }
    let t = mean / (var / n as f64).sqrt();
    let p = match StudentsT::new(0.0, 1.0, df) {
        Ok(dist) => 2.0 * (1.0 - dist.cdf(t.abs())),
        Err(_) => f64::NAN,
    };
    (t, df, p.clamp(0.0, 1.0))
}

/// Largest number of non-zero differences the signed-rank test counts exactly (SciPy's
/// limit too); beyond it the distribution's table would grow as n² and its counts past
/// what an f64 holds, and the normal approximation is used.
pub const EXACT_UP_TO: usize = 50;

/// The two-sided p of W+ = `w` under the normal approximation, with the variance reduced for
/// ties (`ranks2`: twice the ranks), without continuity correction (SciPy's `method='approx'`,
/// `correction=False`).
fn normal_p(w: f64, ranks2: &[usize]) -> f64 {
    use statrs::distribution::Normal;
    let n = ranks2.len() as f64;
    let mean = n * (n + 1.0) / 4.0;
    // Σ r² / 4 equals n(n+1)(2n+1)/24 without ties and is the tie-corrected variance with them.
    let var: f64 = ranks2.iter().map(|r| (*r as f64 / 2.0).powi(2)).sum::<f64>() / 4.0;
    if var <= 0.0 {
        return 1.0;
    }
    let z = (w - mean) / var.sqrt();
    match Normal::new(0.0, 1.0) {
        Ok(nd) => (2.0 * (1.0 - nd.cdf(z.abs()))).clamp(0.0, 1.0),
        Err(_) => f64::NAN,
    }
}

/// The Wilcoxon signed-rank test on the differences `d`: zeros dropped (Wilcoxon's rule),
/// ties given their mean rank; W is the sum of the positive differences' ranks; the two-sided
/// p is exact up to [`EXACT_UP_TO`] differences (normal beyond), from the distribution of W over every sign assignment of these ranks (counted
/// by dynamic programming over twice the ranks, which are whole with ties' half ranks).
/// (W, non-zero differences, p); no non-zero difference gives p = 1.
pub fn wilcoxon(d: &[f64]) -> (f64, usize, f64) {
    let mut nz: Vec<f64> = d.iter().copied().filter(|x| *x != 0.0 && x.is_finite()).collect();
    let n = nz.len();
    if n == 0 {
        return (0.0, 0, 1.0);
    }
    nz.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    // Twice the mean ranks, so ties' half ranks are whole.
    let mut ranks2 = vec![0usize; n];
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && nz[j + 1].abs() == nz[i].abs() {
            j += 1;
        }
        // Ranks i+1 ..= j+1, mean (i + j + 2)/2, doubled.
        for r in &mut ranks2[i..=j] {
            *r = i + j + 2;
        }
        i = j + 1;
    }
    let w2: usize = nz.iter().zip(&ranks2).filter(|(x, _)| **x > 0.0).map(|(_, r)| *r).sum();
    if n > EXACT_UP_TO {
        return ((w2 as f64) / 2.0, n, normal_p(w2 as f64 / 2.0, &ranks2));
    }
    let total: usize = ranks2.iter().sum();
    // counts[s]: sign assignments whose doubled positive-rank sum is s (as f64: 2^n grows).
    let mut counts = vec![0.0f64; total + 1];
    counts[0] = 1.0;
    for r in &ranks2 {
        for s in (*r..=total).rev() {
            counts[s] += counts[s - r];
        }
    }
    let all: f64 = counts.iter().sum();
    let below: f64 = counts[..=w2].iter().sum::<f64>() / all;
    let above: f64 = counts[w2..].iter().sum::<f64>() / all;
    ((w2 as f64) / 2.0, n, (2.0 * below.min(above)).min(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected values from SciPy 1.17.1 (`scipy.stats.ttest_rel`, `scipy.stats.wilcoxon` with
    // `method='exact'`), computed once and written here.

    #[test]
    fn the_paired_t_test_matches_scipy() {
        // ttest_rel(b, a) with a = [1, 2, 3, 4, 5, 6], b = a + [0.5, 1.2, -0.3, 0.8, 0.1, 0.9]:
        // t = 2.3590713, p = 0.0648257 (df = 5).
        let d = [0.5, 1.2, -0.3, 0.8, 0.1, 0.9];
        let (t, df, p) = paired_t(&d);
        assert!((t - 2.359_071_3).abs() < 1e-6, "{t}");
        assert_eq!(df, 5.0);
        assert!((p - 0.064_825_7).abs() < 1e-6, "{p}");
        assert_eq!(paired_t(&[0.0, 0.0, 0.0]), (0.0, 2.0, 1.0));
    }

    #[test]
    fn the_signed_rank_test_matches_scipy_with_ties_and_zeros() {
        // wilcoxon([1, -2, 3, 4, -5, 6, 7, 8], method='exact'): SciPy reports the smaller sum,
        // W− = 7 (so W+ = 36 − 7 = 29), and p = 0.1484375 (two-sided).
        let (w, n, p) = wilcoxon(&[1.0, -2.0, 3.0, 4.0, -5.0, 6.0, 7.0, 8.0]);
        assert_eq!((w, n), (29.0, 8));
        assert!((p - 0.148_437_5).abs() < 1e-12, "{p}");
        // All positive, n = 5: p = 2/32 = 0.0625.
        let (_, _, p) = wilcoxon(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert!((p - 0.0625).abs() < 1e-12, "{p}");
        // Zeros dropped; ties share their mean rank: d = [0, 1, -1, 2, 2] → ranks 1.5, 1.5, 3.5,
        // 3.5; W+ = 8.5 of 10 (SciPy's W− = 1.5), p = 0.375.
        let (w, n, p) = wilcoxon(&[0.0, 1.0, -1.0, 2.0, 2.0]);
        assert_eq!((w, n), (8.5, 4));
        assert!((p - 0.375).abs() < 1e-12, "{p}");
        assert_eq!(wilcoxon(&[0.0, 0.0]), (0.0, 0, 1.0));
        // Beyond 50 differences, the normal approximation: d_i = ±(i + 1), negative every third,
        // d_10 = d_11 = 12 (a tie): SciPy's wilcoxon(method='approx', correction=False) gives
        // W− = 590 (W+ = 1830 − 590 = 1240) and p = 0.016732702.
        let mut d: Vec<f64> = (0..60)
            .map(|i| if i % 3 == 0 { -(i as f64 + 1.0) } else { i as f64 + 1.0 })
            .collect();
        d[10] = d[11];
        let (w, n, p) = wilcoxon(&d);
        assert_eq!((w, n), (1240.0, 60));
        assert!((p - 0.016_732_702).abs() < 1e-8, "{p}");
        // A study far past the exact table's reach stays bounded and finite.
        let big: Vec<f64> = (0..100_000).map(|i| if i % 2 == 0 { 1.0 } else { -2.0 }).collect();
        let (_, n, p) = wilcoxon(&big);
        assert_eq!(n, 100_000);
        assert!(p.is_finite() && (0.0..=1.0).contains(&p), "{p}");
    }
}
