//! S2's three reproduction tests in simulation (`dyad report transport`): the five
//! demonstrations, nominal reproduction with new frames, the partner pressing high then low,
//! and the partner letting go — each measured as S2 §V-B describes it, with the series its
//! Fig. 5 plots.
//!
//! Measures (docs/algorithms.md §3): the robot's press is `robot.load_force`; the carry is the
//! part of the run after the partner sets off (its first `goal:` entry) where the load moves
//! faster than 1 cm/s; a test's windows are the times its file's timeline sets, read from the
//! file (the partner's `squeeze:` and `release:` entries).

use dyad_dsl::model::Scenario;
use dyad_dsl::timeline::{Action, Trigger};
use dyad_engine::{Resources, Sim};
use dyad_trace::Trace;
use std::path::Path;

/// The load is being carried while it moves faster than this (m/s).
pub const CARRY_SPEED: f64 = 0.01;

/// One run's series for the figure (sampled at 100 Hz).
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Series {
    /// Time (s).
    pub t: Vec<f64>,
    /// The robot's press on the load (N).
    pub press: Vec<f64>,
    /// The partner's force along the squeeze axis, pressing positive (N).
    pub partner: Vec<f64>,
    /// The end effector in the horizontal plane (m).
    pub ee: Vec<[f64; 2]>,
    /// The attractor in the horizontal plane (m), when the controller has one.
    pub attractor: Vec<[f64; 2]>,
}

/// A demonstration's numbers.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DemoRow {
    /// The file's scenario name.
    pub name: String,
    /// Start-to-target distance (m).
    pub carry: f64,
    /// The press while carrying: mean, least and most (N).
    pub press: [f64; 3],
}

/// What the study measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Study {
    /// The demonstrations.
    pub demos: Vec<DemoRow>,
    /// Test 1: the press while carrying (mean, standard deviation, coefficient of variation).
    pub nominal_press: [f64; 3],
    /// Test 1: the demonstrations' coefficients of variation, least and most.
    pub demo_cv: [f64; 2],
    /// Test 1: the load's final distance from the target (m).
    pub nominal_miss: f64,
    /// Test 2: the partner's press in each phase (high, low, as demonstrated) as scripted (N).
    pub phases: [f64; 3],
    /// Test 2: the robot's press, mean over each phase's last second (N).
    pub phase_press: [f64; 3],
    /// Test 2: how far the end effector is behind the attractor along the squeeze axis, mean
    /// over each phase's last second (m).
    pub phase_yield: [f64; 3],
    /// Test 2: the largest distance between the end effector and the attractor along the
    /// carry (m).
    pub carry_deviation: f64,
    /// Test 3: when the partner let go (s, as scripted).
    pub release_at: f64,
    /// Test 3: how far the end effector moved in along the squeeze axis after the release (m).
    pub release_shift: f64,
    /// Test 3: the press before the release over K^P — the offset it held back (m).
    pub held_back: f64,
    /// Test 3: the largest distance of the end effector from the attractor along the squeeze
    /// axis from 1 s after the release (m).
    pub release_deviation: f64,
    /// Test 3: the largest press from 0.5 s after the release (N).
    pub release_press: f64,
    /// Test 3: the largest GMR spread across the squeeze axis over the same time (m).
    pub release_spread: f64,
    /// The series of test 1, test 2, test 3.
    pub series: [Series; 3],
}

/// Why the study cannot run.
#[derive(Debug)]
pub struct StudyError(pub String);

impl std::fmt::Display for StudyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StudyError {}

fn load(dir: &Path, name: &str) -> Result<Scenario, StudyError> {
    let p = dir.join(format!("{name}.yaml"));
    dyad_dsl::load_file(&p)
        .map(|l| l.scenario)
        .map_err(|e| StudyError(format!("{}:\n{}", p.display(), e.render(false))))
}

fn simulate(sc: &Scenario, resources: &Resources) -> Result<Trace, StudyError> {
    let inst = sc.nominal();
    let sim = Sim::new(&inst, resources).map_err(|e| StudyError(format!("{}: {e}", sc.id)))?;
    let r = sim.run();
    if !r.end.is_completed() {
        return Err(StudyError(format!("{}: the run did not complete: {:?}", sc.id, r.end)));
    }
    Ok(r.trace)
}

fn col<'a>(t: &'a Trace, name: &str) -> Result<&'a [f64], StudyError> {
    t.column(name)
        .ok_or_else(|| StudyError(format!("the run has no `{name}`")))
}

/// Mean, standard deviation, least, most.
fn stats(v: &[f64]) -> [f64; 4] {
    let n = v.len().max(1) as f64;
    let m = v.iter().sum::<f64>() / n;
    let sd = (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n).sqrt();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    [m, sd, lo, hi]
}

/// The press while the load is carried: after the partner sets off, while the load moves.
fn carry_press(sc: &Scenario, t: &Trace) -> Result<Vec<f64>, StudyError> {
    let off = sc
        .human
        .intent
        .iter()
        .find_map(|e| match (&e.trigger, &e.action) {
            (Trigger::At(at), Action::Goal(_)) => Some(at.value()),
            _ => None,
        })
        .unwrap_or(0.0);
    let press = col(t, "robot.load_force")?;
    let tt = col(t, "t")?;
    let (vx, vy, vz) = (
        col(t, "object.vel.x")?,
        col(t, "object.vel.y")?,
        col(t, "object.vel.z")?,
    );
    Ok((0..press.len())
        .filter(|&k| tt[k] >= off && (vx[k] * vx[k] + vy[k] * vy[k] + vz[k] * vz[k]).sqrt() > CARRY_SPEED)
        .map(|k| press[k])
        .collect())
}

fn series(t: &Trace, inward: [f64; 2]) -> Result<Series, StudyError> {
    let dt: f64 = t.dt;
    let stride = ((0.01 / dt).round() as usize).max(1);
    let tt = col(t, "t")?;
    let press = col(t, "robot.load_force")?;
    let (hx, hy) = (col(t, "human.force.x")?, col(t, "human.force.y")?);
    let (ex, ey) = (col(t, "robot.ee.pose.x")?, col(t, "robot.ee.pose.y")?);
    let att = t
        .column("robot.tpgmm.attractor.x")
        .zip(t.column("robot.tpgmm.attractor.y"));
    let mut s = Series::default();
    for k in (0..tt.len()).step_by(stride) {
        s.t.push(tt[k]);
        s.press.push(press[k]);
        // The partner presses against the robot: its force along −inward.
        s.partner.push(-(hx[k] * inward[0] + hy[k] * inward[1]));
        s.ee.push([ex[k], ey[k]]);
        if let Some((ax, ay)) = att {
            s.attractor.push([ax[k], ay[k]]);
        }
    }
    Ok(s)
}

/// The times and presses of a file's `squeeze:` entries and its release, as scripted.
fn script(sc: &Scenario) -> (Vec<(f64, f64)>, Option<f64>) {
    let mut squeezes = Vec::new();
    let mut release = None;
    for e in &sc.human.intent {
        let Trigger::At(at) = &e.trigger else { continue };
        match &e.action {
            Action::Squeeze(f) => squeezes.push((at.value(), f.value())),
            Action::Release => release = Some(at.value()),
            _ => {}
        }
    }
    (squeezes, release)
}

fn window_mean(t: &[f64], v: &[f64], from: f64, to: f64) -> f64 {
    let xs: Vec<f64> = t
        .iter()
        .zip(v)
        .filter(|(ti, _)| **ti >= from && **ti < to)
        .map(|(_, x)| *x)
        .collect();
    stats(&xs)[0]
}

/// Runs the study on the files in `dir`: `s2-demo-1` … `s2-demo-5`, `s2-reproduce`,
/// `s2-push-high-low`, `s2-release`.
pub fn run(dir: &Path, resources: &Resources) -> Result<Study, StudyError> {
    let mut demos = Vec::new();
    let mut demo_cv = [f64::INFINITY, f64::NEG_INFINITY];
    for k in 1..=5 {
        let sc = load(dir, &format!("s2-demo-{k}"))?;
        let trace = simulate(&sc, resources)?;
        let p = carry_press(&sc, &trace)?;
        let [m, sd, lo, hi] = stats(&p);
        demo_cv = [demo_cv[0].min(sd / m), demo_cv[1].max(sd / m)];
        let inst = sc.nominal();
        let carry = match &inst.robot.controller {
            dyad_dsl::controllers::Controller::Demonstrator(d) => {
                let s = d
                    .start
                    .as_ref()
                    .and_then(|n| inst.environment.target(n.value()))
                    .map_or(inst.object.at.clone(), |t| t.at.clone());
                let tg = inst.environment.target(d.target.value()).map(|t| t.at.clone());
                let (s, tg) = (
                    dyad_dsl::model::values(&s),
                    tg.map(|t| dyad_dsl::model::values(&t)).unwrap_or_default(),
                );
                ((tg[0] - s[0]).powi(2) + (tg[1] - s[1]).powi(2) + (tg[2] - s[2]).powi(2)).sqrt()
            }
            _ => return Err(StudyError(format!("{}: not a `demonstrator` run", sc.id))),
        };
        demos.push(DemoRow {
            name: sc.id.clone(),
            carry,
            press: [m, lo, hi],
        });
    }
    let nominal = load(dir, "s2-reproduce")?;
    let high_low = load(dir, "s2-push-high-low")?;
    let release = load(dir, "s2-release")?;
    let inward_of = |sc: &Scenario| {
        let g = dyad_dsl::model::values(&sc.nominal().robot.grasp.point);
        let n = (g[0] * g[0] + g[1] * g[1]).sqrt().max(f64::MIN_POSITIVE);
        [-g[0] / n, -g[1] / n]
    };
    // Test 1.
    let t1 = simulate(&nominal, resources)?;
    let [m, sd, ..] = stats(&carry_press(&nominal, &t1)?);
    let inst1 = nominal.nominal();
    let target = match &inst1.robot.controller {
        dyad_dsl::controllers::Controller::TpGmmAttractor(p) => inst1.environment.target(p.target.value()),
        _ => None,
    }
    .ok_or_else(|| StudyError("s2-reproduce: not a `tp-gmm-attractor` run with a target".into()))?;
    let tgt = dyad_dsl::model::values(&target.at);
    let last = t1.len() - 1;
    let pos = t1
        .vector("object.pose", last)
        .ok_or_else(|| StudyError("the run has no object pose".into()))?;
    let nominal_miss = ((pos[0] - tgt[0]).powi(2) + (pos[1] - tgt[1]).powi(2) + (pos[2] - tgt[2]).powi(2)).sqrt();
    // Test 2.
    let t2 = simulate(&high_low, resources)?;
    let (squeezes, _) = script(&high_low);
    if squeezes.len() < 3 {
        return Err(StudyError(
            "s2-push-high-low: expected three `squeeze:` entries (high, low, as demonstrated)".into(),
        ));
    }
    let inward = inward_of(&high_low);
    let tt = col(&t2, "t")?;
    let along =
        |x: &[f64], y: &[f64]| -> Vec<f64> { x.iter().zip(y).map(|(a, b)| a * inward[0] + b * inward[1]).collect() };
    let ee_in = along(col(&t2, "robot.ee.pose.x")?, col(&t2, "robot.ee.pose.y")?);
    let att_in = along(
        col(&t2, "robot.tpgmm.attractor.x")?,
        col(&t2, "robot.tpgmm.attractor.y")?,
    );
    let lag: Vec<f64> = att_in.iter().zip(&ee_in).map(|(a, e)| a - e).collect();
    let press2 = col(&t2, "robot.load_force")?;
    let end = tt[tt.len() - 1];
    let mut phase_press = [0.0; 3];
    let mut phase_yield = [0.0; 3];
    for i in 0..3 {
        let until = squeezes.get(i + 1).map_or(end, |s| s.0);
        phase_press[i] = window_mean(tt, press2, until - 1.0, until);
        phase_yield[i] = window_mean(tt, &lag, until - 1.0, until);
    }
    let across = [-inward[1], inward[0]];
    let (ex, ey) = (col(&t2, "robot.ee.pose.x")?, col(&t2, "robot.ee.pose.y")?);
    let (ax, ay) = (
        col(&t2, "robot.tpgmm.attractor.x")?,
        col(&t2, "robot.tpgmm.attractor.y")?,
    );
    let carry_deviation = (0..tt.len())
        .filter(|&k| tt[k] >= squeezes[0].0)
        .map(|k| ((ex[k] - ax[k]) * across[0] + (ey[k] - ay[k]) * across[1]).abs())
        .fold(0.0, f64::max);
    // Test 3.
    let t3 = simulate(&release, resources)?;
    let (_, rel) = script(&release);
    let release_at = rel.ok_or_else(|| StudyError("s2-release: expected a `release:` entry".into()))?;
    let inward3 = inward_of(&release);
    let tt3 = col(&t3, "t")?;
    let along3 =
        |x: &[f64], y: &[f64]| -> Vec<f64> { x.iter().zip(y).map(|(a, b)| a * inward3[0] + b * inward3[1]).collect() };
    let ee3 = along3(col(&t3, "robot.ee.pose.x")?, col(&t3, "robot.ee.pose.y")?);
    let att3 = along3(
        col(&t3, "robot.tpgmm.attractor.x")?,
        col(&t3, "robot.tpgmm.attractor.y")?,
    );
    let k_rel = tt3.iter().position(|t| *t >= release_at).unwrap_or(0);
    // How far it moved in, relative to the attractor (which itself moves along the path).
    let offset = |k: usize| att3[k] - ee3[k];
    let release_shift = (k_rel..tt3.len())
        .map(|k| offset(k_rel) - offset(k))
        .fold(0.0, f64::max);
    let kp = match &release.nominal().robot.controller {
        dyad_dsl::controllers::Controller::TpGmmAttractor(p) => p.stiffness.value(),
        _ => dyad_engine::learning::tpgmm::demo::STIFFNESS,
    };
    let held_back = col(&t3, "robot.load_force")?[k_rel] / kp;
    let (ex3, ey3) = (col(&t3, "robot.ee.pose.x")?, col(&t3, "robot.ee.pose.y")?);
    let (ax3, ay3) = (
        col(&t3, "robot.tpgmm.attractor.x")?,
        col(&t3, "robot.tpgmm.attractor.y")?,
    );
    let (sx, sy) = (col(&t3, "robot.tpgmm.spread.x")?, col(&t3, "robot.tpgmm.spread.y")?);
    let after: Vec<usize> = (0..tt3.len()).filter(|&k| tt3[k] >= release_at + 1.0).collect();
    let release_deviation = after
        .iter()
        .map(|&k| ((ex3[k] - ax3[k]) * inward3[0] + (ey3[k] - ay3[k]) * inward3[1]).abs())
        .fold(0.0, f64::max);
    let press3 = col(&t3, "robot.load_force")?;
    let release_press = (0..tt3.len())
        .filter(|&k| tt3[k] >= release_at + 0.5)
        .map(|k| press3[k])
        .fold(f64::NEG_INFINITY, f64::max);
    let release_spread = after
        .iter()
        .map(|&k| (sx[k] * inward3[0]).hypot(sy[k] * inward3[1]))
        .fold(0.0, f64::max);
    Ok(Study {
        demos,
        nominal_press: [m, sd, sd / m],
        demo_cv,
        nominal_miss,
        phases: [squeezes[0].1, squeezes[1].1, squeezes[2].1],
        phase_press,
        phase_yield,
        carry_deviation,
        release_at,
        release_shift,
        held_back,
        release_deviation,
        release_press,
        release_spread,
        series: [
            series(&t1, inward_of(&nominal))?,
            series(&t2, inward)?,
            series(&t3, inward3)?,
        ],
    })
}
