//! SPARC, the spectral arc length of a speed profile (Balasubramanian et al. 2015; S4's
//! smoothness measure; docs/algorithms.md §6): the length of the normalised magnitude
//! spectrum's curve up to an adaptive cut-off. Closer to 0 is smoother.

use realfft::RealFftPlanner;

/// Zero padding: nfft = 2^(⌈log₂ n⌉ + PADLEVEL).
pub const PADLEVEL: u32 = 4;
/// The highest frequency considered (Hz).
pub const CUTOFF: f64 = 10.0;
/// The normalised magnitude below which the spectrum's ends are dropped.
pub const AMPLITUDE_THRESHOLD: f64 = 0.05;
/// Longest profile accepted (samples): 2^24 padded bins at most, ~270 MB of complex numbers
/// would be the next step, so a longer profile is refused rather than allocated.
pub const MAX_SAMPLES: usize = 1 << 20;

/// SPARC of `speed` (≥ 0, one sample per 1/`fs` s) with the defaults above. NaN when it is
/// undefined: an empty or all-zero profile, a profile longer than [`MAX_SAMPLES`], a
/// non-finite sample or rate.
pub fn sparc(speed: &[f64], fs: f64) -> f64 {
    sparc_with(speed, fs, PADLEVEL, CUTOFF, AMPLITUDE_THRESHOLD)
}

/// SPARC with explicit parameters. The cut-off is clamped to the Nyquist frequency fs/2
/// [DECISION: the reference code would otherwise include mirrored bins].
pub fn sparc_with(speed: &[f64], fs: f64, padlevel: u32, fc: f64, amp_th: f64) -> f64 {
    let n = speed.len();
    if n == 0 || n > MAX_SAMPLES || !(fs.is_finite() && fs > 0.0) || speed.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    if speed.iter().all(|v| *v == 0.0) {
        return f64::NAN;
    }
    let nfft = 1usize << ((n as f64).log2().ceil() as u32 + padlevel);
    let mut input = speed.to_vec();
    input.resize(nfft, 0.0);
    // A real input's spectrum is conjugate-symmetric: bins 0..=nfft/2 hold all of it, which
    // is what the real-to-complex transform computes, in half the time of a complex one.
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(nfft);
    let mut spectrum = fft.make_output_vec();
    if fft.process(&mut input, &mut spectrum).is_err() {
        return f64::NAN;
    }
    let fc = fc.min(fs / 2.0);
    // Bins up to the cut-off: f_k = k·fs/nfft ≤ fc (≤ nfft/2 since fc ≤ fs/2).
    let last_bin = ((fc * nfft as f64 / fs).floor() as usize).min(spectrum.len() - 1);
    let mags: Vec<f64> = spectrum[..=last_bin].iter().map(|c| c.norm()).collect();
    // The whole spectrum's maximum (M_0 for a non-negative profile; the mirrored half holds
    // the same magnitudes, so the half spectrum's maximum is the whole one's).
    let top = spectrum.iter().map(|c| c.norm()).fold(0.0, f64::max);
    if top == 0.0 {
        return f64::NAN;
    }
    let m: Vec<f64> = mags.iter().map(|v| v / top).collect();
    let (Some(first), Some(last)) = (
        m.iter().position(|v| *v >= amp_th),
        m.iter().rposition(|v| *v >= amp_th),
    ) else {
        return f64::NAN;
    };
    if last == first {
        return 0.0;
    }
    let df = fs / nfft as f64;
    let span = (last - first) as f64 * df;
    -(first + 1..=last)
        .map(|k| {
            let a = df / span;
            let b = m[k] - m[k - 1];
            (a * a + b * b).sqrt()
        })
        .sum::<f64>()
}

/// S4's "average over joints" [DECISION]: SPARC of each joint's speed |q̇_j| (`joint_speeds[j]`
/// is joint j's profile), then the arithmetic mean over the joints where it is defined; NaN
/// when it is defined for none.
pub fn mean_joint_sparc(joint_speeds: &[Vec<f64>], fs: f64) -> f64 {
    let values: Vec<f64> = joint_speeds
        .iter()
        .map(|v| sparc(&v.iter().map(|x| x.abs()).collect::<Vec<_>>(), fs))
        .filter(|s| s.is_finite())
        .collect();
    if values.is_empty() {
        f64::NAN
    } else {
        values.iter().sum::<f64>() / values.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/algorithms.md §6's sanity numbers (a numpy re-implementation of the reference code;
    /// the first is the reference docstring's −1.41403).
    #[test]
    fn sparc_matches_the_sanity_numbers() {
        let t: Vec<f64> = (0..200).map(|i| -1.0 + i as f64 * 0.01).collect();
        let bell: Vec<f64> = t.iter().map(|t| (-5.0 * t * t).exp()).collect();
        assert!(
            (sparc(&bell, 100.0) - -1.414031).abs() < 1e-6,
            "{}",
            sparc(&bell, 100.0)
        );

        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
        let bumps: Vec<f64> = t
            .iter()
            .map(|t| (-((t - 0.6) / 0.15f64).powi(2)).exp() + (-((t - 1.4) / 0.15f64).powi(2)).exp())
            .collect();
        assert!(
            (sparc(&bumps, 100.0) - -3.300289).abs() < 1e-6,
            "{}",
            sparc(&bumps, 100.0)
        );

        let jerk: Vec<f64> = (0..=100)
            .map(|i| {
                let s = i as f64 / 100.0;
                30.0 * s * s - 60.0 * s.powi(3) + 30.0 * s.powi(4)
            })
            .collect();
        assert!(
            (sparc(&jerk, 100.0) - -1.405829).abs() < 1e-6,
            "{}",
            sparc(&jerk, 100.0)
        );

        assert!(
            (sparc(&[1.0; 50], 100.0) - -2.300543).abs() < 1e-6,
            "{}",
            sparc(&[1.0; 50], 100.0)
        );
    }

    #[test]
    fn the_edge_cases_are_defined() {
        assert!(sparc(&[], 100.0).is_nan());
        assert!(sparc(&[0.0; 20], 100.0).is_nan());
        assert!(sparc(&[1.0, f64::NAN], 100.0).is_nan());
        assert!(sparc(&[1.0; 4], 0.0).is_nan());
        // One sample: nfft = 16; a flat spectrum at 1.0 from bin 0 to the cut-off.
        let one = sparc(&[1.0], 100.0);
        assert!(one.is_finite() && one < 0.0, "{one}");
        // Two bumps are less smooth than one.
        let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
        let one_bump: Vec<f64> = t.iter().map(|t| (-((t - 1.0) / 0.3f64).powi(2)).exp()).collect();
        let two: Vec<f64> = t
            .iter()
            .map(|t| (-((t - 0.6) / 0.15f64).powi(2)).exp() + (-((t - 1.4) / 0.15f64).powi(2)).exp())
            .collect();
        assert!(sparc(&one_bump, 100.0) > sparc(&two, 100.0));
    }

    #[test]
    fn the_joint_mean_skips_joints_that_never_move() {
        let t: Vec<f64> = (0..200).map(|i| -1.0 + i as f64 * 0.01).collect();
        let bell: Vec<f64> = t.iter().map(|t| -(-5.0 * t * t).exp()).collect();
        let m = mean_joint_sparc(&[bell, vec![0.0; 200]], 100.0);
        assert!((m - -1.414031).abs() < 1e-6, "{m}");
        assert!(mean_joint_sparc(&[vec![0.0; 5]], 100.0).is_nan());
    }
}
