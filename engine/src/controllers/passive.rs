//! `passive`: S3 condition C1, a pure follower. It adds nothing; the admittance filter moves
//! the robot with the human's force alone.

use super::{Command, Controller, Observation};
use crate::math::V3;
use dyad_dsl::model::Role;

/// The passive follower.
#[derive(Clone, Copy, Debug)]
pub struct Passive;

impl Controller for Passive {
    fn step(&mut self, obs: &Observation) -> Command {
        Command {
            force: V3::ZERO,
            torque: V3::ZERO,
            role: obs.scripted.unwrap_or(Role::Follower),
            has_target: false,
            target: V3::ZERO,
            prediction: 0,
        }
    }

    fn publish(&self, _row: &mut [f64]) {}
}

/// A training trial: the scenario's controller runs and publishes its signals (so a formula
/// over them reads the same in every trial), but the robot only follows and learns nothing.
pub struct Unassisted(pub Box<dyn Controller>);

impl Controller for Unassisted {
    fn step(&mut self, obs: &Observation) -> Command {
        let _ = self.0.step(obs);
        Passive.step(obs)
    }

    fn publish(&self, row: &mut [f64]) {
        self.0.publish(row);
    }
}
