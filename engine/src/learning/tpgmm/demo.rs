//! A demonstration as recorded — the end effector's motion, the force it exerted on the load
//! and the task's start and target frames — and its attractor path (S2 eq. 2).
//!
//! S2 models the end effector as a unit mass driven by a virtual spring–damper toward an
//! attractor y: ẍ = K^P(y − x) − K^V ẋ − F_e, F_e the force the end effector exerts on the
//! environment (the wrist sensor's reading of the grasp). A demonstration gives x, ẋ, ẍ and
//! F_e, so y = x + (K^P)⁻¹(ẍ + K^V ẋ + F_e), K^P = 500 I, K^V = 60 I (S2 §V-A).
//!
//! A recording at the simulation rate is resampled to [`DEMO_RATE_HZ`] (S2's demonstrations
//! are ~10 s at 100 Hz; docs/algorithms.md §3's speed budget assumes it) by taking every
//! r-th sample, and ẍ is the central difference of ẋ over those samples (one-sided at the
//! ends) [DECISION: the simulation's 1 kHz wrist spring rings at ~16 Hz; a 10 ms difference
//! of the velocity averages it instead of amplifying it].

use super::{Demo, Frame};
use nalgebra::DVector;

/// The rate demonstrations are learned at (Hz).
pub const DEMO_RATE_HZ: f64 = 100.0;

/// S2's attractor stiffness K^P (N/m per unit mass).
pub const STIFFNESS: f64 = 500.0;
/// S2's attractor damping K^V (N·s/m per unit mass).
pub const DAMPING: f64 = 60.0;

/// A pose frame of the task: an object's position (m) and yaw about z (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose2 {
    /// Position (m).
    pub origin: [f64; 3],
    /// Yaw (rad).
    pub yaw: f64,
}

impl Pose2 {
    /// S2's frame of this pose.
    pub fn frame(&self) -> Frame {
        Frame::object(self.origin, self.yaw)
    }
}

/// A recorded demonstration at a uniform period.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// Sample period (s).
    pub period: f64,
    /// End-effector position x (m), per sample.
    pub x: Vec<[f64; 3]>,
    /// Its velocity ẋ (m/s).
    pub xd: Vec<[f64; 3]>,
    /// Its acceleration ẍ (m/s²), when recorded (a CSV may give it); otherwise differenced.
    pub xdd: Option<Vec<[f64; 3]>>,
    /// The force F_e the end effector exerts on the load (N).
    pub fe: Vec<[f64; 3]>,
    /// The start frame.
    pub start: Pose2,
    /// The target frame.
    pub target: Pose2,
}

/// y = x + (K^P)⁻¹(ẍ + K^V ẋ + F_e) for isotropic gains (S2 eq. 2 solved for y).
pub fn attractor(x: [f64; 3], xd: [f64; 3], xdd: [f64; 3], fe: [f64; 3], kp: f64, kv: f64) -> [f64; 3] {
    std::array::from_fn(|i| x[i] + (xdd[i] + kv * xd[i] + fe[i]) / kp)
}

impl Recording {
    /// The resampling stride for [`DEMO_RATE_HZ`] (1 when recorded at or below it).
    pub fn stride(&self) -> usize {
        ((1.0 / (self.period * DEMO_RATE_HZ)).round() as usize).max(1)
    }

    /// The demonstration S2 learns from: ξ_n = [t_n; y_n] with y from S2 eq. 2 at gains
    /// `kp`, `kv`, in the start and target frames. `None` when it has fewer than two samples.
    pub fn to_demo(&self, kp: f64, kv: f64) -> Option<Demo> {
        let n = self.x.len().min(self.xd.len()).min(self.fe.len());
        if n < 2 {
            return None;
        }
        let r = self.stride();
        let idx: Vec<usize> = (0..n).step_by(r).collect();
        let dt = self.period * r as f64;
        let data = idx
            .iter()
            .enumerate()
            .map(|(m, &k)| {
                let xdd = match &self.xdd {
                    Some(a) if k < a.len() => a[k],
                    _ => {
                        let (lo, hi) = (m.saturating_sub(1), (m + 1).min(idx.len() - 1));
                        let span = (hi - lo) as f64 * dt;
                        std::array::from_fn(|i| (self.xd[idx[hi]][i] - self.xd[idx[lo]][i]) / span)
                    }
                };
                let y = attractor(self.x[k], self.xd[k], xdd, self.fe[k], kp, kv);
                DVector::from_vec(vec![k as f64 * self.period, y[0], y[1], y[2]])
            })
            .collect();
        Some(Demo {
            data,
            frames: vec![self.start.frame(), self.target.frame()],
        })
    }
}
