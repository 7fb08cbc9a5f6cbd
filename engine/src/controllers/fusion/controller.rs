//! The S0 controllers, conditions a)–e) of S0 §IV: `sng` (u_r = u_plan), `thmm`
//! (u_r = u_learn), `plan-init` (the learner, its first demonstration a simulated plan),
//! `homotopy` (γ-blend) and `mcdm` (cost-based fusion).
//!
//! Without a trained model the learner has no opinion: `thmm` and `plan-init` follow
//! (u_r = 0, role follower), `homotopy` is the planner (γ = 0), and `mcdm` is the planner too
//! [DECISION, docs/algorithms.md §8.6: a rule "u_learn = 0 → u_r = 0" is for a learner that asks to
//! stay, not for one that has seen nothing].

use super::arbitration;
use super::learner::{Learner, Memory};
use super::plan;
use crate::controllers::{Command, Controller, ControllerError, Observation};
use crate::math::V3;
use crate::planning::sng::{self, Plan};
use crate::resources::{PlannedPath, Resources};
use dyad_dsl::Instance;
use dyad_dsl::controllers::{Controller as Spec, SngParams, ThmmParams};
use dyad_dsl::model::{Plant, Role, VirtualParams, values};
use dyad_trace::Layout;
use std::sync::Arc;

/// Which of S0's conditions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// a) planning.
    Sng,
    /// b) learning.
    Thmm,
    /// c) learning initialised with a simulated plan.
    PlanInit,
    /// d) homotopy blending.
    Homotopy,
    /// e) MCDM fusion.
    Mcdm,
}

/// The SNG plan with S0 eq. 2's law.
pub struct Planner {
    /// The plan.
    pub plan: Arc<Plan>,
    /// The key that names it (`plan::Planned::key`).
    pub plan_key: String,
    /// K_v (N·s/m).
    pub gain: f64,
    /// ẋ_d (m/s).
    pub speed: f64,
    /// u_max (N).
    pub max_force: f64,
}

impl Planner {
    fn new(inst: &Instance, p: &SngParams, resources: &Resources) -> Result<Planner, ControllerError> {
        let goal = inst
            .environment
            .target(p.goal.value())
            .ok_or_else(|| ControllerError::UndefinedTarget {
                what: "SNG goal",
                name: p.goal.value().to_string(),
            })?;
        let g = values(&goal.at);
        let planned = plan::plan(inst, [g[0], g[1]], p.alpha.value(), p.confidence.value(), resources)?;
        Ok(Planner {
            plan: planned.plan,
            plan_key: planned.key,
            gain: p.gain.value(),
            speed: p.speed.value(),
            max_force: p.max_force.value(),
        })
    }

    /// u_plan at position x, velocity v.
    pub fn force(&self, x: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        self.force_in(self.plan.locate(&x), x, v)
    }

    /// [`simulated_plan`] from `x0` to the plan's goal in S0's virtual plant (M, D) at `dt`,
    /// until the object is within [`crate::metrics::GOAL_TOLERANCE`] of the goal.
    pub fn simulate(&self, x0: [f64; 2], mass: f64, damping: f64, dt: f64) -> Vec<nalgebra::DVector<f64>> {
        let g = &self.plan.goal;
        simulated_plan(
            &|x, v| self.force(x, v),
            x0,
            [g[0], g[1]],
            mass,
            damping,
            dt,
            crate::metrics::GOAL_TOLERANCE,
        )
    }

    fn force_in(&self, ball: Option<usize>, x: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let u = sng::control(
            &self.plan.direction_in(ball, &x),
            &v,
            self.gain,
            self.speed,
            self.max_force,
        );
        [u[0], u[1]]
    }
}

/// Simulates S0 eq. 1 with u_h = 0 and u_r = u_plan from `x0` (docs/algorithms.md §2 plan-based
/// initialisation) and records it as a demonstration at the learner's rate: until the object
/// is within `tolerance` of the goal, or 120 s [deviation, docs/algorithms.md §2: not only to the goal
/// ball; running on to the goal makes the simulated demonstration end where a human's does].
pub fn simulated_plan(
    planner_force: &dyn Fn([f64; 2], [f64; 2]) -> [f64; 2],
    x0: [f64; 2],
    goal: [f64; 2],
    mass: f64,
    damping: f64,
    dt: f64,
    tolerance: f64,
) -> Vec<nalgebra::DVector<f64>> {
    let stride = ((1.0 / (super::learner::DEMO_RATE * dt)).round() as u64).max(1);
    let (mut x, mut v) = (x0, [0.0; 2]);
    let mut demo = Vec::new();
    let steps = (120.0 / dt).round() as u64;
    for k in 0..=steps {
        if k.is_multiple_of(stride) {
            demo.push(nalgebra::DVector::from_column_slice(&[
                k as f64 * dt,
                x[0],
                x[1],
                v[0],
                v[1],
                0.0,
                0.0,
            ]));
        }
        if (x[0] - goal[0]).hypot(x[1] - goal[1]) < tolerance {
            break;
        }
        let u = planner_force(x, v);
        for i in 0..2 {
            v[i] += dt / mass * (u[i] - damping * v[i]);
            x[i] += dt * v[i];
        }
    }
    demo
}

/// A planning–learning fusion controller: one of S0's conditions a)–e).
pub struct Fusion {
    mode: Mode,
    planner: Option<Planner>,
    learner: Option<Learner>,
    target: V3,
    cols: [usize; 5],
    path: Option<Arc<PlannedPath>>,
    ball: f64,
    cost: f64,
}

impl Fusion {
    /// The controller of an instance, starting from what earlier trials taught it.
    /// `assisted: false` (a training trial, where it only publishes) skips plan-init's
    /// simulated demonstration and its EM, which nothing would use.
    pub fn new(
        inst: &Instance,
        layout: &Layout,
        memory: Memory,
        assisted: bool,
        resources: &Resources,
    ) -> Result<Fusion, ControllerError> {
        let (mode, sng, thmm): (Mode, Option<&SngParams>, Option<&ThmmParams>) = match &inst.robot.controller {
            Spec::Sng(p) => (Mode::Sng, Some(p), None),
            Spec::Thmm(p) => (Mode::Thmm, None, Some(p)),
            Spec::PlanInit(p) => (Mode::PlanInit, Some(&p.sng), Some(&p.thmm)),
            Spec::Homotopy(p) => (Mode::Homotopy, Some(&p.sng), Some(&p.thmm)),
            Spec::Mcdm(p) => (Mode::Mcdm, Some(&p.sng), Some(&p.thmm)),
            // Only S0's kinds are built here (`controllers::build`); the others follow.
            _ => (Mode::Sng, None, None),
        };
        let dt = 1.0 / inst.rate.value();
        let planner = sng.map(|p| Planner::new(inst, p, resources)).transpose()?;
        let mut memory = memory;
        let learner = match thmm {
            None => None,
            Some(t) => {
                let states = t.states.value().round() as usize;
                if mode == Mode::PlanInit
                    && assisted
                    && memory.demos.is_empty()
                    && let Some(pl) = &planner
                {
                    let Plant::Virtual(VirtualParams { mass, damping }) = &inst.robot.plant else {
                        return Err(ControllerError::NeedsVirtualPlant {
                            method: "plan-init",
                            verb: "simulates",
                        });
                    };
                    let at = values(&inst.object.at);
                    let demo = pl.simulate([at[0], at[1]], mass.value(), damping.value(), dt);
                    memory.learn(demo, states).map_err(ControllerError::PlanInit)?;
                }
                Some(Learner::new(
                    states,
                    t.lookahead.value(),
                    t.stiffness.value(),
                    t.damping.value(),
                    dt,
                    memory,
                ))
            }
        };
        // The plan's own path from the start (u_h = 0) and its clearance, once per plan and
        // plant (exploration builds this controller thousands of times). It depends on the
        // plan (its cover's key and goal), the start, the plant and the law's gains.
        let path = match (&planner, &inst.robot.plant) {
            (Some(pl), Plant::Virtual(VirtualParams { mass, damping })) => {
                let at = values(&inst.object.at);
                let key = format!(
                    "planar path\n{}start {:?}\nplant {} {} {dt}\nlaw {} {} {}",
                    pl.plan_key,
                    at,
                    mass.value(),
                    damping.value(),
                    pl.gain,
                    pl.speed,
                    pl.max_force
                );
                Some(resources.planned_path(&key, || {
                    let demo = pl.simulate([at[0], at[1]], mass.value(), damping.value(), dt);
                    let path: Vec<[f64; 2]> = demo.iter().map(|o| [o[1], o[2]]).collect();
                    let drawn: Vec<[f64; 3]> = path.iter().map(|p| [p[0], p[1], at[2]]).collect();
                    PlannedPath::new(plan::path_clearance(inst, &path), &drawn)
                }))
            }
            _ => None,
        };
        let target = planner
            .as_ref()
            .map_or(V3::ZERO, |p| V3::new(p.plan.goal[0], p.plan.goal[1], 0.0));
        let g = |n: &str| layout.get(n).unwrap_or(usize::MAX);
        Ok(Fusion {
            mode,
            planner,
            learner,
            target,
            cols: [
                g("robot.sng.ball"),
                g("robot.sng.cost"),
                g("robot.thmm.certainty"),
                g("robot.thmm.state"),
                g("robot.sng.path_clearance"),
            ],
            path,
            ball: -1.0,
            cost: f64::INFINITY,
        })
    }
}

impl Controller for Fusion {
    fn planned_path(&self) -> Option<Arc<PlannedPath>> {
        self.path.clone()
    }

    fn step(&mut self, obs: &Observation) -> Command {
        let x = [obs.object.x, obs.object.y];
        let v = [obs.ee_vel.x, obs.ee_vel.y];
        let plan_u = self.planner.as_ref().map(|p| {
            let i = p.plan.locate(&x);
            self.ball = i.map_or(-1.0, |i| i as f64);
            self.cost = i.map_or(f64::INFINITY, |i| p.plan.cost[i]);
            p.force_in(i, x, v)
        });
        let advice = self
            .learner
            .as_mut()
            .map(|l| l.step(obs.t, x, v, [obs.human[0], obs.human[1]]));
        let learn = advice.map(|a| a.force);
        let trained = advice.is_some_and(|a| a.trained);
        let u: [f64; 2] = match (self.mode, plan_u, learn) {
            (Mode::Sng, Some(p), _) => p,
            (Mode::Thmm | Mode::PlanInit, _, Some(l)) => l,
            (Mode::Homotopy, Some(p), Some(l)) => {
                let gamma = advice.map_or(0.0, |a| a.certainty);
                let h = arbitration::homotopy(gamma, &l, &p);
                [h[0], h[1]]
            }
            (Mode::Mcdm, Some(p), Some(l)) if trained => {
                let m = arbitration::mcdm(&l, &p, &v);
                [m[0], m[1]]
            }
            (Mode::Mcdm, Some(p), _) => p,
            _ => [0.0; 2],
        };
        let active = match self.mode {
            Mode::Thmm | Mode::PlanInit => trained,
            _ => true,
        };
        Command {
            force: V3::new(u[0], u[1], 0.0),
            torque: V3::ZERO,
            role: obs
                .scripted
                .unwrap_or(if active { Role::Proactive } else { Role::Follower }),
            has_target: self.planner.is_some(),
            target: self.target,
            prediction: 0,
        }
    }

    fn publish(&self, row: &mut [f64]) {
        let vals = [
            self.ball,
            if self.cost.is_finite() { self.cost } else { -1.0 },
            self.learner.as_ref().map_or(0.0, |l| l.certainty),
            self.learner.as_ref().map_or(0.0, |l| l.state as f64),
            match &self.path {
                Some(p) if p.clearance.is_finite() => p.clearance,
                _ => -1.0,
            },
        ];
        for (c, v) in self.cols.iter().zip(vals) {
            if let Some(slot) = row.get_mut(*c) {
                *slot = v;
            }
        }
    }

    fn end_trial(&mut self) -> Memory {
        self.learner.take().map(Learner::finish).unwrap_or_default()
    }
}
