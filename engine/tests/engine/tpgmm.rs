//! S2's TP-GMM against independent numbers: docs/algorithms.md §3's GMR and product examples
//! (gmr 2.0.3 and numpy), scikit-learn's EM (P = 1, A = I, b = 0 is ordinary GMM EM; the
//! fixture and the command that made it are in `tools/gmm_em_fixture.py`), S2 eq. 2's closed
//! form, and a family of straight-line demonstrations whose reproduction for new frames is
//! known exactly.

use dyad_engine::learning::tpgmm::demo::{Pose2, Recording, attractor};
use dyad_engine::learning::tpgmm::file::{ModelError, ModelFile};
use dyad_engine::learning::tpgmm::{CovarianceMode, Demo, FitConfig, Frame, Gmm, TpGmm, em, fit, local_observations};
use nalgebra::{DMatrix, DVector};

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

#[test]
fn gmr_reproduces_the_gmr_package_numbers_in_both_covariance_modes() {
    let gmm = Gmm {
        priors: vec![0.5, 0.5],
        mu: vec![DVector::from_vec(vec![0.0, 0.0]), DVector::from_vec(vec![1.0, 2.0])],
        sigma: vec![
            DMatrix::from_row_slice(2, 2, &[0.1, 0.05, 0.05, 0.1]),
            DMatrix::from_row_slice(2, 2, &[0.1, -0.02, -0.02, 0.05]),
        ],
    };
    let mut r = gmm.regression();
    let mut mean = DVector::zeros(1);
    let mut cov = DMatrix::zeros(1, 1);
    r.predict(0.4, CovarianceMode::Exact, &mut mean, &mut cov);
    close(r.activations()[0], 0.731059, 1e-6, "h1");
    close(r.activations()[1], 0.268941, 1e-6, "h2");
    close(mean[0], 0.716368, 1e-6, "mean");
    close(cov[(0, 0)], 0.791991, 1e-6, "exact variance");
    r.predict(0.4, CovarianceMode::Seed, &mut mean, &mut cov);
    close(mean[0], 0.716368, 1e-6, "mean (seed)");
    close(cov[(0, 0)], 0.043411, 1e-6, "seed variance");
}

#[test]
fn the_product_of_two_frames_matches_numpy() {
    let r90 = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0]);
    let frames = [
        Frame {
            a: DMatrix::identity(3, 3),
            b: DVector::zeros(3),
        },
        Frame {
            a: r90,
            b: DVector::from_vec(vec![0.0, 1.0, 0.0]),
        },
    ];
    let model = TpGmm {
        priors: vec![1.0],
        mu: vec![vec![
            DVector::from_vec(vec![0.5, 0.2, 0.0]),
            DVector::from_vec(vec![0.5, -0.1, 0.3]),
        ]],
        sigma: vec![vec![
            DMatrix::from_diagonal(&DVector::from_vec(vec![0.01, 0.04, 0.01])),
            DMatrix::from_diagonal(&DVector::from_vec(vec![0.01, 0.01, 0.09])),
        ]],
    };
    let g = model.product(&frames);
    for (got, want) in g.mu[0].iter().zip([0.5, 0.353846, -0.05]) {
        close(*got, want, 1e-6, "product mean");
    }
    let want = [0.005, 0.027692, 0.005];
    for r in 0..3 {
        for c in 0..3 {
            close(
                g.sigma[0][(r, c)],
                if r == c { want[r] } else { 0.0 },
                1e-6,
                "product covariance",
            );
        }
    }
}

#[test]
fn with_one_identity_frame_em_is_scikit_learns_gmm_em() {
    let fx: serde_json::Value = serde_json::from_str(include_str!("../fixtures/gmm_em_sklearn.json")).unwrap();
    let rows = |v: &serde_json::Value| -> Vec<Vec<f64>> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
            .collect()
    };
    let data: Vec<DVector<f64>> = rows(&fx["data"]).into_iter().map(DVector::from_vec).collect();
    let demo = Demo {
        data,
        frames: vec![Frame {
            a: DMatrix::identity(3, 3),
            b: DVector::zeros(3),
        }],
    };
    let x = local_observations(&[demo]).unwrap();
    let init = &fx["init"];
    let weights: Vec<f64> = init["weights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_f64().unwrap())
        .collect();
    let means = rows(&init["means"]);
    let covs: Vec<Vec<Vec<f64>>> = init["covariances"].as_array().unwrap().iter().map(rows).collect();
    let model = TpGmm {
        priors: weights,
        mu: means.into_iter().map(|m| vec![DVector::from_vec(m)]).collect(),
        sigma: covs
            .iter()
            .map(|c| vec![DMatrix::from_fn(3, 3, |r, k| c[r][k])])
            .collect(),
    };
    let n = fx["iterations"].as_u64().unwrap() as usize;
    let cfg = FitConfig {
        states: 3,
        min_iter: n,
        max_iter: n,
        tol: f64::NEG_INFINITY,
        reg: fx["reg"].as_f64().unwrap(),
        init_reg: 1e-4,
    };
    let (fitted, ll) = em(model, &x, &cfg);
    assert_eq!(ll.len(), n);
    close(
        ll[n - 1],
        fx["lower_bound"].as_f64().unwrap(),
        1e-9,
        "average log-likelihood",
    );
    let w: Vec<f64> = fx["weights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_f64().unwrap())
        .collect();
    let mu = rows(&fx["means"]);
    let cov: Vec<Vec<Vec<f64>>> = fx["covariances"].as_array().unwrap().iter().map(rows).collect();
    for i in 0..3 {
        close(fitted.priors[i], w[i], 1e-9, "weight");
        for d in 0..3 {
            close(fitted.mu[i][0][d], mu[i][d], 1e-9, "mean");
            for e in 0..3 {
                close(fitted.sigma[i][0][(d, e)], cov[i][d][e], 1e-9, "covariance");
            }
        }
    }
    // Each iteration of EM never lowers the likelihood.
    assert!(ll.windows(2).all(|p| p[1] >= p[0] - 1e-12), "{ll:?}");
}

#[test]
fn the_attractor_of_a_resting_squeeze_sits_f_over_kp_inside_the_load() {
    // At rest, S2 eq. 2 gives y = x + F_e/K^P: 10 N into the load at 500 N/m is 2 cm.
    let y = attractor([0.3, 0.1, 0.2], [0.0; 3], [0.0; 3], [10.0, 0.0, -5.0], 500.0, 60.0);
    close(y[0], 0.32, 1e-15, "x");
    close(y[1], 0.1, 1e-15, "y");
    close(y[2], 0.19, 1e-15, "z");
    // Moving at 0.1 m/s with no force: K^V ẋ / K^P = 60·0.1/500 = 1.2 cm ahead.
    let y = attractor([0.0; 3], [0.1, 0.0, 0.0], [0.0; 3], [0.0; 3], 500.0, 60.0);
    close(y[0], 0.012, 1e-15, "ahead");
}

/// Straight carries: the attractor goes in T = 4 s from a fixed point of the start frame
/// (5 cm along its x axis) to a fixed point of the target frame (5 cm back along its x
/// axis), frames turned by their yaw — so for new frames the reproduction must start and end
/// at those points of the new frames.
fn line_demo(start: Pose2, target: Pose2, rate: f64) -> Recording {
    let n = (4.0 * rate) as usize + 1;
    let at = |f: &Pose2, d: f64| -> [f64; 3] {
        [
            f.origin[0] + d * f.yaw.cos(),
            f.origin[1] + d * f.yaw.sin(),
            f.origin[2],
        ]
    };
    let (a, b) = (at(&start, 0.05), at(&target, -0.05));
    let p = |s: f64| -> [f64; 3] { std::array::from_fn(|i| (1.0 - s) * a[i] + s * b[i]) };
    Recording {
        period: 1.0 / rate,
        x: (0..n).map(|k| p(k as f64 / (n - 1) as f64)).collect(),
        xd: vec![[0.0; 3]; n],
        xdd: Some(vec![[0.0; 3]; n]),
        fe: vec![[0.0; 3]; n],
        start,
        target,
    }
}

fn pose(x: f64, y: f64, yaw: f64) -> Pose2 {
    Pose2 {
        origin: [x, y, 0.1],
        yaw,
    }
}

#[test]
fn a_model_of_straight_carries_starts_and_ends_in_the_new_frames() {
    let demos: Vec<Demo> = [
        (pose(0.0, 0.0, 0.0), pose(0.6, 0.0, 0.3)),
        (pose(0.1, 0.1, 0.5), pose(0.5, 0.4, -0.2)),
        (pose(0.0, -0.1, -0.4), pose(0.6, 0.2, 0.6)),
        (pose(0.2, 0.0, 0.2), pose(0.5, -0.3, 0.0)),
        (pose(-0.1, 0.0, -0.1), pose(0.6, 0.3, -0.5)),
    ]
    .iter()
    .map(|(s, t)| line_demo(*s, *t, 100.0).to_demo(500.0, 60.0).unwrap())
    .collect();
    // New frames: the start turned 90°, so its x axis points along world y.
    let (s, t) = (pose(0.05, 0.05, std::f64::consts::FRAC_PI_2), pose(0.55, 0.1, 0.1));
    let want0 = [0.05, 0.10];
    let want1 = [0.55 - 0.05 * 0.1f64.cos(), 0.1 - 0.05 * 0.1f64.sin()];
    // A K-state mixture is a piecewise-linear fit of the time course, so the ends come out
    // within a tolerance that shrinks as K grows (measured 8.2/14.7 mm at K = 5, 2.7/3.0 mm
    // at K = 12).
    let mut errors = Vec::new();
    for k in [5, 12] {
        let f = fit(
            &demos,
            &FitConfig {
                states: k,
                ..FitConfig::default()
            },
        )
        .unwrap();
        assert_eq!(f.model.states(), k);
        assert!(f.log_likelihood.len() >= 5 && f.log_likelihood.len() <= 100);
        let g = f.model.product(&[s.frame(), t.frame()]);
        let mut r = g.regression();
        let (mut m, mut c) = (DVector::zeros(3), DMatrix::zeros(3, 3));
        r.predict(0.0, CovarianceMode::Seed, &mut m, &mut c);
        let e0 = (m[0] - want0[0]).hypot(m[1] - want0[1]);
        close(m[2], 0.1, 1e-6, "height");
        r.predict(4.0, CovarianceMode::Seed, &mut m, &mut c);
        let e1 = (m[0] - want1[0]).hypot(m[1] - want1[1]);
        errors.push((e0, e1));
    }
    assert!(errors[0].0 < 0.012 && errors[0].1 < 0.02, "K = 5: {:?}", errors[0]);
    assert!(errors[1].0 < 0.004 && errors[1].1 < 0.004, "K = 12: {:?}", errors[1]);
    assert!(errors[1].0 < errors[0].0 && errors[1].1 < errors[0].1, "{errors:?}");
}

#[test]
fn a_model_file_reads_back_bit_for_bit_and_a_damaged_one_is_refused() {
    let demos: Vec<Demo> = [
        (pose(0.0, 0.0, 0.0), pose(0.6, 0.0, 0.0)),
        (pose(0.1, 0.1, 0.2), pose(0.5, 0.4, 0.0)),
    ]
    .iter()
    .map(|(s, t)| line_demo(*s, *t, 100.0).to_demo(500.0, 60.0).unwrap())
    .collect();
    let f = fit(
        &demos,
        &FitConfig {
            states: 3,
            ..FitConfig::default()
        },
    )
    .unwrap();
    let mut file = ModelFile {
        dyad: "test".into(),
        frames: vec!["start".into(), "target".into()],
        stiffness: 500.0,
        damping: 60.0,
        duration: 4.0,
        demos: vec![],
        log_likelihood: f.log_likelihood.clone(),
        priors: vec![],
        mu: vec![],
        sigma: vec![],
    };
    file.set_model(&f.model);
    let bytes = file.to_bytes();
    let back = ModelFile::from_bytes(&bytes).unwrap();
    assert_eq!(back.model(), f.model);
    let mut damaged = bytes.clone();
    let at = damaged.len() / 2;
    damaged[at] = if damaged[at] == b'1' { b'2' } else { b'1' };
    let ModelError(why) = ModelFile::from_bytes(&damaged).unwrap_err();
    assert!(why.contains("damaged") || why.contains("not valid"), "{why}");
    assert!(ModelFile::from_bytes(b"DYADRF\0\n....").is_err());
    assert!(ModelFile::from_bytes(&bytes[..bytes.len() / 3]).is_err());
}
