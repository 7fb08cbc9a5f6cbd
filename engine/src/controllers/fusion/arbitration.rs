//! S0's two ways of fusing the planner's and the learner's forces (docs/algorithms.md §2, §8.6).
//!
//! - [`homotopy`]: u_r = γ u_learn + (1 − γ) u_plan, γ the learner's certainty (S0 §III-B2).
//! - [`mcdm`]: the learner's force when the planner does not object to it (cosine utility
//!   U(u) = uᵀu_plan/(|u||u_plan|) ≥ 0), else the learner's force rotated onto the boundary
//!   U = 0 with its magnitude kept — the most learner-like force on the planner's efficient
//!   frontier (S0 eq. 4; closed form of docs/algorithms.md §8.6, any dimension).

/// Below this norm a force counts as zero (N).
const EPS: f64 = 1e-9;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// γ u_learn + (1 − γ) u_plan.
pub fn homotopy(gamma: f64, u_learn: &[f64], u_plan: &[f64]) -> Vec<f64> {
    let g = gamma.clamp(0.0, 1.0);
    u_learn.iter().zip(u_plan).map(|(l, p)| g * l + (1.0 - g) * p).collect()
}

/// MCDM fusion with the cosine planning utility. `xdot` breaks the tie when the learner
/// pulls exactly against the planner: the learner's force turns toward the velocity's part
/// orthogonal to the plan, or toward the first axis orthogonalised to it [DECISION §8.6].
pub fn mcdm(u_learn: &[f64], u_plan: &[f64], xdot: &[f64]) -> Vec<f64> {
    let (nl, np) = (norm(u_learn), norm(u_plan));
    if nl < EPS {
        return vec![0.0; u_learn.len()];
    }
    if np < EPS || dot(u_learn, u_plan) >= 0.0 {
        return u_learn.to_vec();
    }
    let p: Vec<f64> = u_plan.iter().map(|x| x / np).collect();
    let perp = |v: &[f64]| -> Vec<f64> {
        let s = dot(v, &p);
        v.iter().zip(&p).map(|(a, b)| a - s * b).collect()
    };
    let mut u = perp(u_learn);
    if norm(&u) < EPS * nl {
        u = perp(xdot);
        if norm(&u) < EPS {
            // The first axis not parallel to the plan.
            u = (0..p.len())
                .map(|k| {
                    let e: Vec<f64> = (0..p.len()).map(|j| (j == k) as u8 as f64).collect();
                    perp(&e)
                })
                .find(|v| norm(v) > 1e-6)
                .unwrap_or_else(|| vec![0.0; p.len()]);
        }
    }
    let nu = norm(&u);
    if nu < EPS {
        return vec![0.0; u_learn.len()];
    }
    u.iter().map(|x| nl * x / nu).collect()
}

/// The same fusion by search (docs/algorithms.md §8.6): bisection on the great circle from û_learn
/// to û_plan for the first direction the utility `utility` accepts (≥ 0), at |u_learn|.
/// For utilities other than the cosine, and as an independent check of [`mcdm`].
pub fn mcdm_search(u_learn: &[f64], u_plan: &[f64], utility: &dyn Fn(&[f64]) -> f64) -> Vec<f64> {
    let (nl, np) = (norm(u_learn), norm(u_plan));
    if nl < EPS {
        return vec![0.0; u_learn.len()];
    }
    if np < EPS || utility(u_learn) >= 0.0 {
        return u_learn.to_vec();
    }
    let l: Vec<f64> = u_learn.iter().map(|x| x / nl).collect();
    let p: Vec<f64> = u_plan.iter().map(|x| x / np).collect();
    let omega = dot(&l, &p).clamp(-1.0, 1.0).acos();
    let at = |s: f64| -> Vec<f64> {
        let (a, b) = (((1.0 - s) * omega).sin(), (s * omega).sin());
        l.iter().zip(&p).map(|(x, y)| (a * x + b * y) / omega.sin()).collect()
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if utility(&at(mid)) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    at(hi).iter().map(|x| nl * x).collect()
}

#[cfg(test)]
// The expected values are docs/algorithms.md's sanity numbers, digit for digit.
#[allow(clippy::approx_constant)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64], tol: f64) {
        assert!(a.iter().zip(b).all(|(x, y)| (x - y).abs() < tol), "{a:?} vs {b:?}");
    }

    fn cosine(plan: &[f64]) -> impl Fn(&[f64]) -> f64 + '_ {
        move |u: &[f64]| dot(u, plan) / (norm(u) * norm(plan))
    }

    // docs/algorithms.md §8.6's sanity numbers (numpy).
    #[test]
    fn planar_examples() {
        close(&mcdm(&[-1.0, 1.0], &[1.0, 0.0], &[0.0, 0.0]), &[0.0, 1.414214], 1e-6);
        close(&mcdm(&[1.0, 2.0], &[1.0, 0.0], &[0.0, 0.0]), &[1.0, 2.0], 1e-15);
        close(
            &mcdm_search(&[-1.0, 1.0], &[1.0, 0.0], &cosine(&[1.0, 0.0])),
            &[0.0, 1.414214],
            1e-6,
        );
        // The 1° grid: the best direction on the frontier with |u_learn|.
        let (l, p) = ([-1.0, 1.0], [1.0, 0.0]);
        let best = (0..360)
            .map(|d| {
                let a = (d as f64).to_radians();
                [2f64.sqrt() * a.cos(), 2f64.sqrt() * a.sin()]
            })
            .filter(|u| dot(u, &p) >= -1e-12)
            .max_by(|a, b| dot(a, &l).total_cmp(&dot(b, &l)))
            .unwrap();
        close(&best, &[0.0, 1.414214], 1e-6);
    }

    #[test]
    fn six_dimensional_example() {
        let plan = [1.0, 0.0, 0.0, 0.0, 0.0, 0.2];
        let learn = [-2.0, 1.0, 0.0, 0.5, 0.0, 0.0];
        let want = [-0.148757, 1.933837, 0.0, 0.966919, 0.0, 0.743784];
        let u = mcdm(&learn, &plan, &[0.0; 6]);
        close(&u, &want, 1e-6);
        assert!((norm(&u) - 2.291288).abs() < 1e-6);
        assert!(dot(&u, &plan).abs() < 1e-12);
        close(&mcdm_search(&learn, &plan, &cosine(&plan)), &want, 1e-6);
    }

    #[test]
    fn zero_and_opposite_forces() {
        assert_eq!(mcdm(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0]), vec![0.0, 0.0]);
        assert_eq!(mcdm(&[0.5, -1.0], &[0.0, 0.0], &[0.0, 0.0]), vec![0.5, -1.0]);
        // Exactly opposite: turns toward the velocity's orthogonal part, magnitude kept.
        close(&mcdm(&[-2.0, 0.0], &[1.0, 0.0], &[0.3, -0.1]), &[0.0, -2.0], 1e-12);
        // … or toward the first axis orthogonal to the plan.
        close(&mcdm(&[-2.0, 0.0], &[1.0, 0.0], &[0.0, 0.0]), &[0.0, 2.0], 1e-12);
        close(&homotopy(0.25, &[4.0, 0.0], &[0.0, 8.0]), &[1.0, 6.0], 1e-12);
        close(&homotopy(2.0, &[4.0, 0.0], &[0.0, 8.0]), &[4.0, 0.0], 1e-12);
    }
}
