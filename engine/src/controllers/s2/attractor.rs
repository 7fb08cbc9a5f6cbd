//! `tp-gmm-attractor`: S2's reproduction. The model's GMM for this run's start and target
//! frames is formed once (S2 eq. 4); every tick GMR at t gives the attractor ŷ and its
//! covariance (S2 eq. 5), and the command is the unit-mass acceleration of S2 eq. 2,
//! ẍ = K^P(ŷ − x) − K^V ẋ − F_e, with x, ẋ the end effector's and F_e the wrist reading (the
//! force the robot exerts on the load). Orientation is held, as in S2's experiments.

use super::{TaskFrame, frame, inward, load_force};
use crate::controllers::{Command, Controller, ControllerError, Observation};
use crate::learning::tpgmm::demo::Pose2;
use crate::learning::tpgmm::file::ModelFile;
use crate::learning::tpgmm::{CovarianceMode, Regression};
use crate::math::V3;
use dyad_dsl::Instance;
use dyad_dsl::controllers::{GmrCovariance, TpGmmParams};
use dyad_dsl::model::Role;
use dyad_trace::Layout;
use nalgebra::{DMatrix, DVector};

/// The reproduction controller.
pub struct TpGmmAttractor {
    gmr: Regression,
    mode: CovarianceMode,
    kp: f64,
    kv: f64,
    inward: V3,
    target: V3,
    mean: DVector<f64>,
    cov: DMatrix<f64>,
    load: f64,
    cols: (Option<usize>, Option<usize>, Option<usize>),
}

fn pose(f: TaskFrame) -> Pose2 {
    Pose2 {
        origin: [f.origin.x, f.origin.y, f.origin.z],
        yaw: f.yaw,
    }
}

impl TpGmmAttractor {
    /// The controller of an instance; the model's bytes come with the instance.
    pub fn new(inst: &Instance, p: &TpGmmParams, layout: &Layout) -> Result<TpGmmAttractor, ControllerError> {
        let file = p
            .model
            .as_ref()
            .ok_or(ControllerError::TpGmm(crate::learning::tpgmm::file::ModelError(
                "is not named (`model:`)".into(),
            )))?;
        let model = ModelFile::from_bytes(&file.bytes).map_err(ControllerError::TpGmm)?;
        let start = frame(inst, "start frame", p.start.as_ref(), &p.start_yaw)?;
        let target = frame(inst, "target frame", Some(&p.target), &p.target_yaw)?;
        let gmm = model.model().product(&[pose(start).frame(), pose(target).frame()]);
        let gmr = gmm.regression();
        let d = gmr.dim();
        Ok(TpGmmAttractor {
            gmr,
            mode: match p.covariance {
                GmrCovariance::Seed => CovarianceMode::Seed,
                GmrCovariance::Exact => CovarianceMode::Exact,
            },
            kp: p.stiffness.value(),
            kv: p.damping.value(),
            inward: inward(inst),
            target: target.origin,
            mean: DVector::zeros(d),
            cov: DMatrix::zeros(d, d),
            load: 0.0,
            cols: (
                layout.get("robot.tpgmm.attractor.x"),
                layout.get("robot.tpgmm.spread.x"),
                layout.get("robot.load_force"),
            ),
        })
    }
}

impl Controller for TpGmmAttractor {
    fn step(&mut self, obs: &Observation) -> Command {
        self.gmr.predict(obs.t, self.mode, &mut self.mean, &mut self.cov);
        let y = V3::new(self.mean[0], self.mean[1], self.mean[2]);
        let fe = V3::new(obs.wrist[0], obs.wrist[1], obs.wrist[2]);
        self.load = load_force(obs, self.inward);
        Command {
            force: (y - obs.ee_pos) * self.kp - obs.ee_vel * self.kv - fe,
            torque: V3::ZERO,
            role: obs.scripted.unwrap_or(Role::Proactive),
            has_target: true,
            target: self.target,
            prediction: 0,
        }
    }

    fn publish(&self, row: &mut [f64]) {
        if let Some(a) = self.cols.0 {
            row[a..a + 3].copy_from_slice(&[self.mean[0], self.mean[1], self.mean[2]]);
        }
        if let Some(s) = self.cols.1 {
            for i in 0..3 {
                row[s + i] = self.cov[(i, i)].max(0.0).sqrt();
            }
        }
        if let Some(l) = self.cols.2 {
            row[l] = self.load;
        }
    }
}
