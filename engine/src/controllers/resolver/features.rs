//! The 30 haptic interaction features (docs/algorithms.md §5; S3 eqs. 3–5, after Noohi & Žefran
//! and Al-Saadi et al.). The ratio forms are docs/algorithms.md's [RECONSTRUCTED] ones, kept in
//! this one module so they can be swapped if the original text becomes available.
//!
//! For one plane and one quantity, with the human's and the robot's vectors v_H, v_R acting
//! on the object and v_S = v_H + v_R: α = v_H·v_S/|v_S|², β = v_R·v_S/|v_S|² (α + β = 1), and
//! - M_E_H = α|v_S|/|v_H|, M_E_R = β|v_S|/|v_R| (individual efficiencies, cosines),
//! - M_TE = |v_S|/(|v_H| + |v_R|) (team efficiency),
//! - M_NE = 1/(|α| + |β|) (negotiation efficiency),
//! - M_S = 1 − |α − β| (similarity).
//!
//! Feature index = 10p + 5q + f with plane p ∈ {xy, xz, yz}, quantity q ∈ {force, torque},
//! f ∈ {E_H, E_R, TE, NE, S}.

/// Number of features per sample.
pub const N_FEATURES: usize = 30;

/// Below this magnitude (N or N·m) a vector counts as zero.
pub const EPS: f64 = 1e-9;

/// The planes, as component pairs: xy, xz, yz.
pub const PLANES: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];

fn norm2(v: [f64; 2]) -> f64 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}

/// The five features of one plane and quantity: [M_E_H, M_E_R, M_TE, M_NE, M_S].
pub fn plane(vh: [f64; 2], vr: [f64; 2]) -> [f64; 5] {
    let vs = [vh[0] + vr[0], vh[1] + vr[1]];
    let (nh, nr, ns) = (norm2(vh), norm2(vr), norm2(vs));
    if ns < EPS || nh + nr < EPS {
        return [0.0; 5];
    }
    let s2 = ns * ns;
    let alpha = (vh[0] * vs[0] + vh[1] * vs[1]) / s2;
    let beta = (vr[0] * vs[0] + vr[1] * vs[1]) / s2;
    let eff = |share: f64, n: f64| if n < EPS { 0.0 } else { share * ns / n };
    [
        eff(alpha, nh),
        eff(beta, nr),
        ns / (nh + nr),
        1.0 / (alpha.abs() + beta.abs()),
        1.0 - (alpha - beta).abs(),
    ]
}

/// A wrench on the object in the object frame with its torque moved to the object origin:
/// τ + r × F, where `r` is the sensor origin in the object frame.
pub fn at_origin(w: [f64; 6], r: [f64; 3]) -> [f64; 6] {
    let f = [w[0], w[1], w[2]];
    let c = [
        r[1] * f[2] - r[2] * f[1],
        r[2] * f[0] - r[0] * f[2],
        r[0] * f[1] - r[1] * f[0],
    ];
    [w[0], w[1], w[2], w[3] + c[0], w[4] + c[1], w[5] + c[2]]
}

/// The 30 features of a human and a robot wrench (force, torque), both acting on the
/// object, in the object frame, torques about the object origin.
pub fn features(human: [f64; 6], robot: [f64; 6]) -> [f64; N_FEATURES] {
    let mut out = [0.0; N_FEATURES];
    for (p, (a, b)) in PLANES.iter().enumerate() {
        for q in 0..2 {
            let o = 3 * q;
            let f = plane([human[o + a], human[o + b]], [robot[o + a], robot[o + b]]);
            out[10 * p + 5 * q..10 * p + 5 * q + 5].copy_from_slice(&f);
        }
    }
    out
}

#[cfg(test)]
// The expected values are docs/algorithms.md's sanity numbers, digit for digit.
#[allow(clippy::approx_constant)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() < 5e-7, "{a:?} vs {b:?}");
        }
    }

    // docs/algorithms.md §5's numpy sanity examples.
    #[test]
    fn the_worked_examples() {
        close(
            &plane([3.0, 1.0], [1.0, -1.0]),
            &[0.948683, 0.707107, 0.874032, 1.0, 0.5],
        );
        close(&plane([3.0, 0.0], [-1.0, 0.0]), &[1.0, -1.0, 0.5, 0.5, -1.0]);
        close(&plane([2.0, 0.0], [-2.0, 0.0]), &[0.0; 5]);
        let f = features([3.0, 1.0, 2.0, 0.0, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0, 0.0, 0.0]);
        close(&f[0..5], &[0.948683, 0.707107, 0.874032, 1.0, 0.5]);
        close(&f[10..15], &[0.992278, 0.894427, 0.971032, 1.0, 0.4]);
        close(&f[20..25], &[0.894427, 0.0, 0.618034, 1.0, 0.0]);
        // No torque anywhere: the torque features are 0.
        close(&f[5..10], &[0.0; 5]);
    }

    #[test]
    fn torque_transport() {
        let w = at_origin([0.0, 2.0, 0.0, 0.0, 0.0, 0.1], [0.15, 0.0, 0.0]);
        close(&w, &[0.0, 2.0, 0.0, 0.0, 0.0, 0.4]);
    }

    #[test]
    fn features_stay_in_their_ranges() {
        let mut x = 0.3f64;
        for _ in 0..1000 {
            x = (x * 3.7 + 0.1).fract();
            let vh = [x * 10.0 - 5.0, (x * 7.0).fract() * 10.0 - 5.0];
            let vr = [(x * 11.0).fract() * 10.0 - 5.0, (x * 13.0).fract() * 10.0 - 5.0];
            let m = plane(vh, vr);
            assert!((-1.0..=1.0 + 1e-12).contains(&m[0]) && (-1.0..=1.0 + 1e-12).contains(&m[1]));
            assert!((0.0..=1.0 + 1e-12).contains(&m[2]));
            assert!(m[3] > 0.0 && m[3] <= 1.0 + 1e-12);
            assert!(m[4] <= 1.0 + 1e-12);
        }
    }
}
