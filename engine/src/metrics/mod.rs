//! The seed papers' evaluation measures, computed from a trace (docs/algorithms.md §8.7).
//!
//! S3 (co-manipulation): t_i = the first time the object speed |V| exceeds 2 % of its
//! maximum; t_f = the end of the task, which Dyad takes as the first time after which the
//! object stays within 3 cm of the human's final goal [DECISION: S3 ends a trial when the
//! object is parked at the target], or the end of the run when it never settles there;
//! V_AVE = mean |V|, F_H_AVE = mean |F_H|, P_AVE = mean |F_H·V| over [t_i, t_f];
//! TCT = t_f − t_i. Planar quantities (x, y), as S3 measured them. A `person` ends its own
//! trial ([`TaskEnd::Parked`]): t_f is then the first time the object has been within 3 cm of
//! the final goal for its parking dwell (S3's 2 s), the moment S3's screen said "parked".
//!
//! S0 (assistance): u_D = mean over the run of the disagreement (−u_h/|u_h|)·u_r when
//! u_h·u_r < 0 (else 0), with u_h the human force and u_r the robot's command; completion
//! time = the first time the object is within 3 cm of the final goal; x_RMS = the RMS
//! distance of the object path to the human's reference path τ_H over [0, completion] (the
//! whole run when the goal is not reached): in a multi-trial scenario τ_H is the object's
//! path in the last training trial (S0's τ_H5, [`metrics_with`]), otherwise the straight
//! path from the start to the final goal. The path is sampled at 100 Hz for the integral and
//! the reference thinned to at most 2000 points [DECISION: the measure changes by far less
//! than its differences between conditions].

pub mod sparc;

use dyad_trace::Trace;
use std::collections::BTreeMap;

/// Tolerance for "at the goal" (m).
pub const GOAL_TOLERANCE: f64 = 0.03;

/// Where a trial ends for S3's measures: who ends it decides.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TaskEnd {
    /// The first time after which the object stays within [`GOAL_TOLERANCE`] of the final
    /// goal (`intent-driven` never ends its trial, so the end is where the object settles).
    Settles,
    /// The first time the object has been within [`GOAL_TOLERANCE`] of the final goal for
    /// this long (s): a `person` parks there and stops pushing, as S3's subjects ended a trial
    /// once it showed "parked" (docs/human-models.md §3).
    Parked(f64),
}

impl TaskEnd {
    /// The rule for an instance's partner.
    pub fn of(inst: &dyad_dsl::Instance) -> TaskEnd {
        match inst.human.model {
            dyad_dsl::model::HumanModel::IntentDriven => TaskEnd::Settles,
            dyad_dsl::model::HumanModel::Person => TaskEnd::Parked(inst.human.insist.park_dwell.value()),
        }
    }
}

/// The measures of one run of `inst`, by name: S4's for a teleoperation task
/// (`crate::teleop::measures`), else [`metrics`] toward the human's final goal.
pub fn of_instance(inst: &dyad_dsl::Instance, trace: &Trace) -> BTreeMap<String, f64> {
    match &inst.teleop {
        Some(t) => crate::teleop::measures::from_trace(trace, t.objects.len()).by_name(),
        None => metrics(trace, final_goal(inst)),
    }
}

/// The measures of one run, by name (V_AVE, F_H_AVE, P_AVE, TCT, u_D, completion_time,
/// x_RMS, reached). Units: m/s, N, W, s, N, s, m, 0/1.
pub fn metrics(trace: &Trace, final_goal: Option<[f64; 3]>) -> BTreeMap<String, f64> {
    metrics_with(trace, final_goal, None)
}

/// [`metrics`] with the trial's end by `end`.
pub fn metrics_ending(trace: &Trace, final_goal: Option<[f64; 3]>, end: TaskEnd) -> BTreeMap<String, f64> {
    measures(trace, final_goal, None, end)
}

/// Distance from p to the polyline `path` (a single point when it has one).
pub fn distance_to_path(p: [f64; 2], path: &[[f64; 2]]) -> f64 {
    if path.len() == 1 {
        return (p[0] - path[0][0]).hypot(p[1] - path[0][1]);
    }
    let d2 = path
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dy * dy;
            let s = if len2 > 0.0 {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p[0] - a[0] - s * dx).powi(2) + (p[1] - a[1] - s * dy).powi(2)
        })
        .fold(f64::INFINITY, f64::min);
    d2.sqrt()
}

/// [`metrics`] with x_RMS against `reference` (τ_H) instead of the straight path.
pub fn metrics_with(
    trace: &Trace,
    final_goal: Option<[f64; 3]>,
    reference: Option<&[[f64; 2]]>,
) -> BTreeMap<String, f64> {
    measures(trace, final_goal, reference, TaskEnd::Settles)
}

fn measures(
    trace: &Trace,
    final_goal: Option<[f64; 3]>,
    reference: Option<&[[f64; 2]]>,
    end: TaskEnd,
) -> BTreeMap<String, f64> {
    let mut m = BTreeMap::new();
    let n = trace.len();
    if n == 0 {
        return m;
    }
    let col = |name: &str| trace.column(name).unwrap_or(&[]);
    let (vx, vy) = (col("object.vel.x"), col("object.vel.y"));
    let (fx, fy) = (col("human.force.x"), col("human.force.y"));
    let (px, py, pz) = (col("object.pose.x"), col("object.pose.y"), col("object.pose.z"));
    let (ux, uy) = (col("robot.command.x"), col("robot.command.y"));
    let speed: Vec<f64> = (0..n).map(|k| vx[k].hypot(vy[k])).collect();
    let vmax = speed.iter().copied().fold(0.0, f64::max);
    let ti = speed.iter().position(|s| *s > 0.02 * vmax && vmax > 0.0).unwrap_or(0);
    let near = |k: usize| match final_goal {
        Some(g) => ((px[k] - g[0]).powi(2) + (py[k] - g[1]).powi(2) + (pz[k] - g[2]).powi(2)).sqrt() <= GOAL_TOLERANCE,
        None => false,
    };
    // The first tick from which the object stays near the goal until the end, or the
    // person's parking.
    let mut tf = n - 1;
    let mut reached = false;
    if let TaskEnd::Parked(dwell) = end {
        let need = (dwell / trace.dt).round() as usize;
        let mut run = 0usize;
        for k in 0..n {
            run = if near(k) { run + 1 } else { 0 };
            if run > need {
                tf = k;
                reached = true;
                break;
            }
        }
    } else if near(n - 1) {
        reached = true;
        let mut k = n - 1;
        while k > 0 && near(k - 1) {
            k -= 1;
        }
        tf = k;
    }
    let tf = tf.max(ti);
    let span = (tf - ti + 1) as f64;
    let mean = |f: &dyn Fn(usize) -> f64| (ti..=tf).map(f).sum::<f64>() / span;
    m.insert("V_AVE".into(), mean(&|k| speed[k]));
    m.insert("F_H_AVE".into(), mean(&|k| fx[k].hypot(fy[k])));
    m.insert("P_AVE".into(), mean(&|k| (fx[k] * vx[k] + fy[k] * vy[k]).abs()));
    m.insert("TCT".into(), (tf - ti) as f64 * trace.dt);
    m.insert("reached".into(), reached as u8 as f64);
    let u_d = (0..n)
        .map(|k| {
            let dot = fx[k] * ux[k] + fy[k] * uy[k];
            let nh = fx[k].hypot(fy[k]);
            if dot < 0.0 && nh > 0.0 { -dot / nh } else { 0.0 }
        })
        .sum::<f64>()
        / n as f64;
    m.insert("u_D".into(), u_d);
    if let Some(g) = final_goal {
        let first = (0..n).find(|&k| near(k));
        m.insert(
            "completion_time".into(),
            first.map_or(f64::NAN, |k| k as f64 * trace.dt),
        );
        let path: Vec<[f64; 2]> = match reference {
            Some(r) if !r.is_empty() => {
                let step = r.len().div_ceil(2000).max(1);
                let mut p: Vec<[f64; 2]> = r.iter().step_by(step).copied().collect();
                p.push(r[r.len() - 1]);
                p
            }
            _ => vec![[px[0], py[0]], [g[0], g[1]]],
        };
        let end = first.unwrap_or(n - 1);
        let stride = ((0.01 / trace.dt).round() as usize).max(1);
        let ks: Vec<usize> = (0..=end).step_by(stride).collect();
        let ms = ks
            .iter()
            .map(|&k| distance_to_path([px[k], py[k]], &path).powi(2))
            .sum::<f64>()
            / ks.len() as f64;
        m.insert("x_RMS".into(), ms.sqrt());
    }
    m
}

/// The human's final goal: the target of the last `goal`/`park` entry of the timeline.
pub fn final_goal(inst: &dyad_dsl::Instance) -> Option<[f64; 3]> {
    use dyad_dsl::model::Action;
    inst.human.intent.iter().rev().find_map(|e| match &e.action {
        Action::Goal(n) | Action::Park(n) => inst
            .environment
            .target(n.value())
            .map(|t| dyad_dsl::model::values(&t.at)),
        _ => None,
    })
}

/// The conflict-resolution latency of a trace: from the first tick `human.intent_changed`
/// fires to the first tick at or after it with `robot.role == follower` (s); `None` when the
/// intent never changes or the robot never follows after the change (S3's C2).
pub fn conflict_latency(trace: &Trace) -> Option<f64> {
    let changed = trace.column("human.intent_changed")?;
    let role = trace.column("robot.role")?;
    let k0 = changed.iter().position(|c| *c > 0.5)?;
    let k1 = (k0..role.len()).find(|&k| role[k] < 0.5)?;
    Some((k1 - k0) as f64 * trace.dt)
}
