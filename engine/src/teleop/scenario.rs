//! A teleoperation scenario (`teleop:`) as a run: the instance's block becomes a trial
//! [`Setup`], and each of the trial's ticks a row of the trace, in the columns
//! `dyad_trace::Layout::for_instance` gives a teleoperation task (`dyad_dsl::signals`,
//! publisher `teleop`).
//!
//! Guided mode needs the scene's primitives: the file `teleop.guidance.primitives` names
//! (`dyad train promp` writes it), or, without one, the demonstrator's on this instance's own
//! scene ([`demos`]), learned once per scene and kept in [`Resources`]. The intent engine is
//! the trained networks `teleop.guidance.intent` names (`dyad train intent-dqn`), or without
//! them the exact nearest-phase oracle (docs/algorithms.md §8.5).

use super::demos::{self, DemoError};
use super::device::{Mapping, TOUCH_X};
use super::file::{IntentFile, PrimitivesFile};
use super::scene::{FRANKA_HAND, Item, Layout as Scene, Table, Tray};
use super::trial::{Guided, Primitives, Sample, Setup, TrialError, run_with};
use crate::controllers::guidance::{self, Phase};
use crate::humans::operator::OperatorParams;
use crate::math::V3;
use crate::resources::Resources;
use crate::robots::RobotError;
use crate::robots::urdf::{Chain, UrdfError};
use dyad_dsl::Instance;
use dyad_dsl::teleop::{GuidanceMode, Teleop};
use dyad_trace::{Layout, Trace};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// Why a teleoperation instance cannot run.
#[derive(Clone, Debug, PartialEq)]
pub enum TeleopError {
    /// The trial cannot be set up (the arm, or primitives that do not fit the scene).
    Trial(TrialError),
    /// The primitives could not be demonstrated or learned.
    Demonstration(DemoError),
    /// The primitives file is not one, or not for this scene.
    Primitives(String),
}

impl std::fmt::Display for TeleopError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TeleopError::Trial(e) => write!(f, "{e}"),
            TeleopError::Demonstration(e) => write!(f, "{e}"),
            TeleopError::Primitives(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for TeleopError {}

fn v3(v: &dyad_dsl::model::Vec3) -> V3 {
    V3::new(v[0].value(), v[1].value(), v[2].value())
}

/// The operator's parameters of the block.
pub fn operator_params(t: &Teleop) -> OperatorParams {
    let o = &t.operator;
    OperatorParams {
        stiffness: o.stiffness.value(),
        damping: o.damping.value(),
        peak_speed: o.peak_speed.value(),
        time_spread: o.time_spread.value(),
        perception: V3::new(
            o.perception_lateral.value(),
            o.perception_lateral.value(),
            o.perception_height.value(),
        ),
        hover: o.hover.value(),
        dwell: o.dwell.value(),
        yield_time: o.yield_time.value(),
        noise: (o.noise_force.value(), o.noise_time.value()),
    }
}

/// The guidance law's parameters of the block.
pub fn guidance_params(t: &Teleop) -> guidance::Params {
    let g = &t.guidance;
    guidance::Params {
        gain: g.gain.value(),
        threshold: g.threshold.value().round() as u32,
        break_time: g.break_time.value(),
        smoothing: g.smoothing.value(),
    }
}

/// The trial an instance describes, in manual mode (guided mode adds its primitives).
pub fn manual_setup(inst: &Instance, t: &Teleop) -> Result<Setup, TeleopError> {
    let chain = Chain::builtin("panda")
        .unwrap_or(Err(UrdfError::NoBuiltin("panda".into())))
        .map_err(|e| TeleopError::Trial(TrialError::Robot(RobotError::Urdf(e))))?;
    let table = &t.table;
    Ok(Setup {
        layout: Scene {
            table: Table {
                top: table.at[2].value(),
                centre: [table.at[0].value(), table.at[1].value()],
                size: [table.length.value(), table.width.value()],
            },
            items: t
                .objects
                .iter()
                .map(|o| Item {
                    name: o.name.clone(),
                    size: v3(&o.size),
                    mass: o.mass.value(),
                    at: v3(&o.at),
                    yaw: o.yaw.value(),
                })
                .collect(),
            trays: t
                .trays
                .iter()
                .map(|x| Tray {
                    name: x.name.clone(),
                    at: v3(&x.at),
                    size: v3(&x.size),
                })
                .collect(),
            hand: FRANKA_HAND,
            gravity: v3(&inst.environment.gravity),
        },
        chain,
        base: v3(&t.base),
        device: TOUCH_X,
        mapping: Mapping {
            scale: t.mapping.scale.value(),
            offset: v3(&t.mapping.offset),
        },
        operator: operator_params(t),
        plan: t.plan(),
        changes: t.changes.iter().map(|c| (c.at.value(), c.object)).collect(),
        moves: t.moves.iter().map(|m| (m.at.value(), m.object, v3(&m.to))).collect(),
        guided: None,
        duration: inst.duration.value(),
        dt: 1.0 / inst.rate.value(),
    })
}

/// The demonstrator's primitives of `setup`'s scene: `n` demonstrations per object and tray
/// (seeded by `seed`), and how many each target got.
pub fn demonstrated(setup: &Setup, n: usize, seed: u64) -> Result<(Primitives, Vec<usize>, Vec<usize>), DemoError> {
    let (objects, trays) = demos::demonstrate(setup, n, seed)?;
    let prims = demos::learn(&objects, &trays, setup.chain.dof())?;
    Ok((
        prims,
        objects.iter().map(Vec::len).collect(),
        trays.iter().map(Vec::len).collect(),
    ))
}

/// The names of a setup's objects and trays, in order.
pub fn names(setup: &Setup) -> (Vec<String>, Vec<String>) {
    (
        setup.layout.items.iter().map(|i| i.name.clone()).collect(),
        setup.layout.trays.iter().map(|t| t.name.clone()).collect(),
    )
}

/// The seed of an instance's demonstrations (a stream of its own).
pub fn demo_seed(inst: &Instance) -> u64 {
    use rand::Rng;
    dyad_dsl::instance::param_rng(inst.seed, "teleop.demonstrations").random()
}

/// The trial an instance describes, with its primitives in guided mode.
pub fn setup(inst: &Instance, t: &Teleop, resources: &Resources) -> Result<Setup, TeleopError> {
    let mut s = manual_setup(inst, t)?;
    if t.guidance.mode == GuidanceMode::Guided {
        let (objects, trays) = names(&s);
        let primitives = match &t.guidance.primitives {
            Some(file) => {
                let f = PrimitivesFile::from_bytes(&file.bytes).map_err(|e| TeleopError::Primitives(e.to_string()))?;
                Arc::new(
                    f.primitives(&objects, &trays)
                        .map_err(|e| TeleopError::Primitives(e.to_string()))?,
                )
            }
            None => {
                let n = t.guidance.demonstrations.value().round() as usize;
                let seed = demo_seed(inst);
                // The scene, the operator and the seed decide the demonstrations.
                let key = format!("{:?}|{:?}|{:?}|{n}|{seed}", s.layout, s.mapping, s.operator);
                resources
                    .primitives(&key, || demonstrated(&s, n, seed).map(|(p, _, _)| p))
                    .map_err(TeleopError::Demonstration)?
            }
        };
        let network = match &t.guidance.intent {
            Some(file) => {
                let f = IntentFile::from_bytes(&file.bytes).map_err(TeleopError::Primitives)?;
                Some(Arc::new(f.networks(&objects, &trays).map_err(TeleopError::Primitives)?))
            }
            None => None,
        };
        s.guided = Some(Guided {
            params: guidance_params(t),
            primitives,
            network,
        });
    }
    Ok(s)
}

/// Column indices of a teleoperation trace.
struct Cols {
    t: usize,
    stylus: usize,
    command: usize,
    force: usize,
    hand: usize,
    goal: usize,
    changed: usize,
    guidance: usize,
    phase: usize,
    intent: usize,
    against: usize,
    compared: usize,
    agrees: usize,
    tool: usize,
    contact: usize,
    holding: usize,
    attempts: usize,
    placed: usize,
    sorted: usize,
    dropped: usize,
    clearance: usize,
    /// `robot.joints.q.j1` (then `.qd`, `.tau`).
    joints: [usize; 3],
}

/// A teleoperation instance ready to run.
pub struct TeleopSim {
    setup: Setup,
    layout: Layout,
    rng: ChaCha8Rng,
    cols: Cols,
}

impl TeleopSim {
    /// Builds the run of `inst` (a teleoperation instance).
    pub fn new(inst: &Instance, t: &Teleop, resources: &Resources) -> Result<TeleopSim, TeleopError> {
        let setup = setup(inst, t, resources)?;
        let layout = Layout::for_instance(inst);
        let col = |name: &str| layout.get(name).unwrap_or(usize::MAX);
        let cols = Cols {
            t: col("t"),
            stylus: col("device.stylus.x"),
            command: col("device.command.x"),
            force: col("device.force.x"),
            hand: col("operator.force.x"),
            goal: col("operator.goal"),
            changed: col("operator.changed"),
            guidance: col("guidance.force.x"),
            phase: col("guidance.phase"),
            intent: col("guidance.intent"),
            against: col("guidance.against"),
            compared: col("guidance.compared"),
            agrees: col("guidance.agrees"),
            tool: col("remote.tool.x"),
            contact: col("remote.contact.x"),
            holding: col("remote.holding"),
            attempts: col("remote.attempts"),
            placed: col("remote.placed"),
            sorted: col("remote.sorted"),
            dropped: col("remote.dropped"),
            clearance: col("remote.table_clearance"),
            joints: [
                col("robot.joints.q.j1"),
                col("robot.joints.qd.j1"),
                col("robot.joints.tau.j1"),
            ],
        };
        let rng = dyad_dsl::instance::param_rng(inst.seed, "teleop.operator");
        Ok(TeleopSim {
            setup,
            layout,
            rng,
            cols,
        })
    }

    /// The columns this run records.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The trial this run steps.
    pub fn setup(&self) -> &Setup {
        &self.setup
    }

    /// Runs every tick, handing each row to `sink`, and returns the trace and, when the run
    /// stopped early, the tick, time and reason.
    pub fn run_with(self, sink: &mut dyn FnMut(u64, &[f64])) -> (Trace, Option<Fault>) {
        let ticks = (self.setup.duration / self.setup.dt).round() as usize;
        let mut trace = Trace::new(self.layout.clone(), self.setup.dt, ticks + 1);
        let mut row = vec![0.0; self.layout.width()];
        let c = &self.cols;
        let mut k = 0u64;
        let mut fault = None;
        let result = run_with(&self.setup, self.rng, &mut |s: &Sample| {
            if fault.is_some() {
                return;
            }
            if let Some(what) = diverged(s) {
                fault = Some(Fault { tick: k, t: s.t, what });
                return;
            }
            fill(&mut row, c, s);
            trace.push(&row);
            sink(k, &row);
            k += 1;
        });
        let fault = match (result, fault) {
            (_, Some(f)) => Some(f),
            (Ok(_), None) => None,
            (Err(e), None) => Some(Fault {
                tick: k,
                t: k as f64 * self.setup.dt,
                what: e.to_string(),
            }),
        };
        (trace, fault)
    }
}

/// Where and why a run stopped before its end.
#[derive(Clone, Debug, PartialEq)]
pub struct Fault {
    /// The tick.
    pub tick: u64,
    /// Its time (s).
    pub t: f64,
    /// What went wrong.
    pub what: String,
}

/// What made a tick unusable, if anything: a non-finite state.
fn diverged(s: &Sample) -> Option<String> {
    let finite = |v: V3| v.x.is_finite() && v.y.is_finite() && v.z.is_finite();
    if !finite(s.tool) || !finite(s.stylus.0) || !finite(s.hand) || !finite(s.feedback) {
        return Some("the stylus or the remote tool left the finite numbers".into());
    }
    if s.q.iter().chain(&s.qd).chain(&s.tau).any(|x| !x.is_finite()) {
        return Some("the arm's joint state left the finite numbers".into());
    }
    if s.items.iter().any(|p| !finite(p.translation)) {
        return Some("an object's pose left the finite numbers".into());
    }
    None
}

fn put(row: &mut [f64], i: usize, v: V3) {
    if i != usize::MAX {
        row[i] = v.x;
        row[i + 1] = v.y;
        row[i + 2] = v.z;
    }
}

fn set(row: &mut [f64], i: usize, x: f64) {
    if i != usize::MAX {
        row[i] = x;
    }
}

/// A candidate as a `TargetEnum` label index: 0 is `none`, then the objects, then the trays.
fn label(id: Option<usize>) -> f64 {
    id.map_or(0.0, |i| (i + 1) as f64)
}

fn fill(row: &mut [f64], c: &Cols, s: &Sample) {
    set(row, c.t, s.t);
    put(row, c.stylus, s.stylus.0);
    put(row, c.command, s.feedback);
    put(row, c.force, s.rendered);
    put(row, c.hand, s.hand);
    set(row, c.goal, label(s.goal));
    set(row, c.changed, if s.changed { 1.0 } else { 0.0 });
    put(row, c.guidance, s.guidance);
    set(
        row,
        c.phase,
        match s.phase {
            Phase::Idle => 0.0,
            Phase::Guiding => 1.0,
            Phase::Releasing => 2.0,
            Phase::Broken => 3.0,
        },
    );
    set(row, c.intent, label(s.intent));
    // Holding toward another target: guiding, not the release's decaying tail (which lets
    // go by construction, docs/algorithms.md §8.5).
    let against = s.phase == Phase::Guiding && s.guidance != V3::ZERO && s.intent.is_some() && s.intent != s.goal;
    set(row, c.against, if against { 1.0 } else { 0.0 });
    set(row, c.compared, if s.oracle.is_some() { 1.0 } else { 0.0 });
    set(row, c.agrees, if s.oracle == Some(true) { 1.0 } else { 0.0 });
    put(row, c.tool, s.tool);
    put(row, c.contact, s.contact);
    set(row, c.holding, if s.held.is_some() { 1.0 } else { 0.0 });
    set(row, c.attempts, s.attempts as f64);
    set(row, c.placed, s.placed as f64);
    set(row, c.sorted, s.sorted as f64);
    set(row, c.dropped, s.dropped as f64);
    set(row, c.clearance, s.table_clearance);
    for (j, values) in [&s.q, &s.qd, &s.tau].into_iter().enumerate() {
        if c.joints[j] != usize::MAX {
            for (i, x) in values.iter().enumerate() {
                row[c.joints[j] + i] = *x;
            }
        }
    }
}
