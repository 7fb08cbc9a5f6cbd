//! `sng` with `space: pose`: S0 §V's 6-D feedback plan for carrying a board through a door.
//!
//! The robot reads the object's pose as it holds it (its gripper minus the grasp offset, its
//! wrist's orientation), takes q = (x, y, z, a_r·roll, a_r·pitch, a_r·yaw), and applies
//! S0 eq. 2 in those coordinates: u = K_v(ẋ_d k̂(q) − q̇), clipped to u_max. The first three
//! components are the force; the last three are generalised forces on the weighted angles,
//! returned as the world torque τ with Aᵀτ = a_r·u_rot ([`crate::math::torque_for`]), which
//! the 6-D virtual plant ([`crate::plant::PoseAdmittance`]) turns back into exactly u.
//!
//! `robot.sng.path_clearance` is the plan's own path from the start (the same plant, u_h = 0)
//! certified swept: between two samples no point of the object moves further than
//! [`PoseSpace::sweep`], so the published value is min over the samples of clearance − sweep
//! to the next one, a lower bound on the clearance of the continuous motion (positive means
//! proven collision-free) [deviation: the issue names parry shape casts, which are
//! translational; the bound covers the rotation too].

use super::plan;
use crate::controllers::{Command, Controller, ControllerError, Observation};
use crate::math::{V3, rates_for, rpy_axes, rpy_from_quat, torque_for};
use crate::planning::cspace::PoseSpace;
use crate::planning::sng::{self, Plan};
use crate::plant::PoseAdmittance;
use crate::resources::{PlannedPath, Resources};
use dyad_dsl::Instance;
use dyad_dsl::controllers::SngParams;
use dyad_dsl::model::{Plant, Role, VirtualParams, values};
use dyad_trace::Layout;
use std::sync::Arc;

/// The 6-D planner.
pub struct PosePlanner {
    plan: Arc<Plan>,
    radius: f64,
    gain: f64,
    speed: f64,
    max_force: f64,
    target: V3,
    cols: [usize; 3],
    path: std::sync::Arc<PlannedPath>,
    ball: f64,
    cost: f64,
}

/// Longest simulated plan (s).
const PLAN_HORIZON: f64 = 120.0;

impl PosePlanner {
    /// The planner of an instance whose `sng` controller plans the pose.
    pub fn new(
        inst: &Instance,
        p: &SngParams,
        layout: &Layout,
        resources: &Resources,
    ) -> Result<PosePlanner, ControllerError> {
        let Plant::Virtual(VirtualParams { mass, damping }) = &inst.robot.plant else {
            return Err(ControllerError::NeedsVirtualPlant {
                method: "a 6-D pose plan (`space: pose`)",
                verb: "moves",
            });
        };
        let goal = inst
            .environment
            .target(p.goal.value())
            .ok_or_else(|| ControllerError::UndefinedTarget {
                what: "SNG goal",
                name: p.goal.value().to_string(),
            })?;
        let g = values(&goal.at);
        let space = plan::pose_space(inst)?;
        let r = space.radius;
        // The goal pose: the target's position, the object's starting orientation.
        let rpy = values(&inst.object.rotation);
        let goal_q = [g[0], g[1], g[2], r * rpy[0], r * rpy[1], r * rpy[2]];
        let planned = plan::pose_plan(
            inst,
            &space,
            goal_q,
            p.alpha.value(),
            p.confidence.value(),
            p.min_radius.value(),
            resources,
        )?;
        let plan = planned.plan;
        let dt = 1.0 / inst.rate.value();
        let (gain, speed, max_force) = (p.gain.value(), p.speed.value(), p.max_force.value());
        // The plan's own path's clearance depends on the plan, the start, the plant and the law.
        let key = format!(
            "pose path\n{}start {:?} {rpy:?}\nplant {} {} {dt}\nlaw {gain} {speed} {max_force}",
            planned.key,
            values(&inst.object.at),
            mass.value(),
            damping.value()
        );
        let path = resources.planned_path(&key, || {
            let mut plant = PoseAdmittance::new(
                mass.value(),
                damping.value(),
                dt,
                r,
                crate::math::v3(values(&inst.object.at)),
                rpy,
            );
            let path = simulate(&plan, &mut plant, gain, speed, max_force, PLAN_HORIZON);
            let drawn: Vec<[f64; 3]> = path.iter().map(|q| [q[0], q[1], q[2]]).collect();
            PlannedPath::new(swept_clearance(&space, &path), &drawn)
        });
        let col = |n: &str| layout.get(n).unwrap_or(usize::MAX);
        Ok(PosePlanner {
            plan,
            radius: r,
            gain,
            speed,
            max_force,
            target: crate::math::v3(g),
            cols: [
                col("robot.sng.ball"),
                col("robot.sng.cost"),
                col("robot.sng.path_clearance"),
            ],
            path,
            ball: -1.0,
            cost: f64::INFINITY,
        })
    }
}

/// Follows the plan in `plant` with u_h = 0 until the reference point is within
/// [`crate::metrics::GOAL_TOLERANCE`] of the goal, or `horizon` seconds; the poses at every
/// tick.
pub fn simulate(
    plan: &Plan,
    plant: &mut PoseAdmittance,
    gain: f64,
    speed: f64,
    max_force: f64,
    horizon: f64,
) -> Vec<[f64; 6]> {
    let steps = (horizon / plant.dt()).round() as u64;
    let mut path = vec![plant.q];
    for _ in 0..steps {
        let q = plant.q;
        if (0..3).map(|i| (q[i] - plan.goal[i]).powi(2)).sum::<f64>().sqrt() < crate::metrics::GOAL_TOLERANCE {
            break;
        }
        let u = sng::control(&plan.direction(&q), &plant.v, gain, speed, max_force);
        plant.step([u[0], u[1], u[2], u[3], u[4], u[5]]);
        path.push(plant.q);
    }
    path
}

/// min over the samples of clearance − sweep to the next sample (m): a lower bound on the
/// clearance of the whole continuous motion (module docs).
pub fn swept_clearance(space: &PoseSpace, path: &[[f64; 6]]) -> f64 {
    let mut best = f64::INFINITY;
    for (k, q) in path.iter().enumerate() {
        let sweep = path.get(k + 1).map_or(0.0, |p| space.sweep(q, p));
        best = best.min(space.clearance(q) - sweep);
    }
    best
}

impl Controller for PosePlanner {
    fn planned_path(&self) -> Option<std::sync::Arc<PlannedPath>> {
        Some(self.path.clone())
    }

    fn step(&mut self, obs: &Observation) -> Command {
        let r = self.radius;
        let rpy = rpy_from_quat(obs.object_rot);
        let q = [
            obs.object.x,
            obs.object.y,
            obs.object.z,
            r * rpy[0],
            r * rpy[1],
            r * rpy[2],
        ];
        // The reference point's velocity: the gripper's minus the rotation's share.
        let grasp_offset = obs.ee_pos - obs.object;
        let v = obs.ee_vel - obs.ee_angvel.cross(grasp_offset);
        let axes = rpy_axes(rpy);
        let rate = rates_for(axes, obs.ee_angvel).unwrap_or([0.0; 3]);
        let qdot = [v.x, v.y, v.z, r * rate[0], r * rate[1], r * rate[2]];
        let i = self.plan.locate(&q);
        self.ball = i.map_or(-1.0, |i| i as f64);
        self.cost = i.map_or(f64::INFINITY, |i| self.plan.cost[i]);
        let u = sng::control(
            &self.plan.direction_in(i, &q),
            &qdot,
            self.gain,
            self.speed,
            self.max_force,
        );
        let torque = torque_for(axes, [r * u[3], r * u[4], r * u[5]]).unwrap_or(V3::ZERO);
        Command {
            force: V3::new(u[0], u[1], u[2]),
            torque,
            role: obs.scripted.unwrap_or(Role::Proactive),
            has_target: true,
            target: self.target,
            prediction: 0,
        }
    }

    fn publish(&self, row: &mut [f64]) {
        let vals = [
            self.ball,
            if self.cost.is_finite() { self.cost } else { -1.0 },
            self.path.clearance,
        ];
        for (c, v) in self.cols.iter().zip(vals) {
            if let Some(slot) = row.get_mut(*c) {
                *slot = v;
            }
        }
    }
}
