//! The fixed-step loop: sense, decide, act, step the physics, record.
//!
//! Tick k (t = k·T), in this order: (1) if the grasp spring is stretched past the robot's
//! force limit, the gripper is held back ([`crate::coupling`]); (2) the state is read and the
//! coupling wrench computed; (3) the state signals and derived columns are written; (4) the
//! human fires due intent entries and computes its force; (5) the sensors sample (held
//! between samples); (6) the controller reads them and commands a force; (7) the row is
//! recorded and checked for divergence; (8) the plant turns F_H + F into the gripper's next
//! motion, the human and coupling forces are applied and rapier steps. The last tick (k = N)
//! is recorded without stepping, so a run of duration D at rate R has N + 1 = D·R + 1 samples.
//!
//! Divergence — a non-finite value anywhere in the row, the object faster than 50 m/s, an
//! arm's joint faster than 50 rad/s (or m/s), or the object penetrating an obstacle by more
//! than 5 cm — ends the run with [`RunEnd::Fault`] naming
//! the signal, the tick and the time; the trace up to that tick is kept.

use crate::Resources;
use crate::controllers::{self, Controller, Memory, Observation};
use crate::coupling::{BodyState, Coupling, Payload};
use crate::humans::{Adaptation, Human};
use crate::math::Pose;
use crate::math::{V3, quat_from_rpy, rpy_from_quat, v3};
use crate::plant::{Admittance, OperationalPlant, PoseAdmittance, VirtualAdmittance};
use crate::robots::urdf::Chain;
use crate::robots::{Arm, Cartesian, DiffDrive, DualArm, Robot};
use crate::sensors::SampleHold;
use crate::world::World;
use dyad_dsl::Instance;
use dyad_dsl::model::{AdmittanceParams, Plant, RobotModel, Role, VirtualParams, values};
use dyad_dsl::signals::{Body, Derived, Point as DPoint};
use dyad_dsl::source::Span;
use dyad_trace::{Layout, Trace};
use rand_chacha::ChaCha8Rng;

/// Largest object speed before the run is called diverged (m/s).
pub const MAX_SPEED: f64 = 50.0;
/// Deepest penetration before the run is called diverged (m).
pub const MAX_PENETRATION: f64 = 0.05;
/// A joint turning faster than this (rad/s, or m/s for a prismatic one) means the arm's
/// dynamics diverged: no arm the engine models is rated above a few rad/s.
pub const MAX_JOINT_SPEED: f64 = 50.0;

/// Which trial of a scenario a run is (1-based; `training` trials come first, unassisted).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Trial {
    /// 1-based index among all trials, training included.
    pub index: u32,
    /// Whether the controller acts (false: a training trial, the robot follows).
    pub assisted: bool,
}

impl Trial {
    /// The only trial of an ordinary scenario.
    pub const FIRST: Trial = Trial {
        index: 1,
        assisted: true,
    };

    /// Trial `index` (1-based) of an instance.
    pub fn of(inst: &Instance, index: u32) -> Trial {
        Trial {
            index,
            assisted: index > inst.trials.training,
        }
    }

    /// The name of a random stream in this trial: the first trial keeps the stream's own name
    /// (so single-trial runs are as before), later ones append `#k`.
    pub fn stream(&self, name: &str) -> String {
        if self.index <= 1 {
            name.to_string()
        } else {
            format!("{name}#{}", self.index)
        }
    }
}

/// Why an instance cannot be simulated by this build, and where in the scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct SetupError {
    /// What is wrong.
    pub reason: SetupReason,
    /// Where in the scenario (the field or block that asks for it).
    pub span: Span,
}

/// What stops an instance from being simulated.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SetupReason {
    /// The object starts inside an obstacle.
    ObjectInObstacle {
        /// How deep (m).
        depth: f64,
    },
    /// The robot cannot be built, or cannot hold the grasp where the object starts.
    Robot(crate::robots::RobotError),
    /// The controller cannot run this scenario.
    Controller(crate::controllers::ControllerError),
    /// The human's timeline cannot be compiled.
    Human(crate::humans::HumanError),
    /// The run would hold more than a run may ([`dyad_trace::memory`]).
    Memory(dyad_trace::memory::RunMemory),
    /// A teleoperation task cannot be set up.
    Teleop(crate::teleop::scenario::TeleopError),
}

impl std::fmt::Display for SetupReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetupReason::ObjectInObstacle { depth } => write!(
                f,
                "the object starts {depth:.4} m inside an obstacle; move it or the obstacle"
            ),
            SetupReason::Robot(e) => write!(f, "{e}"),
            SetupReason::Controller(e) => write!(f, "{e}"),
            SetupReason::Human(e) => write!(f, "{e}"),
            SetupReason::Teleop(e) => write!(f, "{e}"),
            SetupReason::Memory(m) => write!(
                f,
                "the longest run would hold {m}, above the {:.2} GB a run may hold",
                dyad_trace::memory::MAX_RUN_BYTES / 1e9
            ),
        }
    }
}

impl SetupError {
    /// The reason in one sentence.
    pub fn message(&self) -> String {
        self.reason.to_string()
    }

    /// The kind of problem, as the scenario language's diagnostics name it.
    pub fn kind(&self) -> dyad_dsl::ErrorKind {
        use crate::controllers::ControllerError as C;
        use crate::controllers::fusion::plan::PlanError as P;
        use crate::robots::RobotError as R;
        use dyad_dsl::ErrorKind as K;
        match &self.reason {
            SetupReason::ObjectInObstacle { .. } => K::Placement,
            SetupReason::Robot(R::Unreachable { .. } | R::BaseUnderGrasp { .. } | R::HandleHeight { .. }) => {
                K::Placement
            }
            SetupReason::Robot(_) => K::BadUrdf,
            SetupReason::Controller(C::UndefinedTarget { .. })
            | SetupReason::Human(crate::humans::HumanError::UndefinedTarget(_)) => K::UndefinedName,
            SetupReason::Controller(C::Plan(P::GoalNotFree { .. } | P::GoalPoseNotFree { .. })) => K::Placement,
            SetupReason::Controller(C::Classifier(_)) => K::BadModel,
            SetupReason::Controller(C::Count { .. }) => K::OutOfRange,
            SetupReason::Controller(_) => K::Unsupported,
            SetupReason::Human(_) => K::Internal,
            SetupReason::Memory(_) => K::Limit,
            SetupReason::Teleop(crate::teleop::scenario::TeleopError::Primitives(_)) => K::BadModel,
            SetupReason::Teleop(crate::teleop::scenario::TeleopError::Trial(
                crate::teleop::trial::TrialError::Robot(R::Urdf(_)),
            )) => K::BadUrdf,
            SetupReason::Teleop(_) => K::Placement,
        }
    }

    /// A one-line fix for the user.
    pub fn help(&self) -> &'static str {
        match &self.reason {
            SetupReason::ObjectInObstacle { .. } => "move `object.at`, or the obstacle it overlaps",
            SetupReason::Robot(crate::robots::RobotError::Urdf(_)) => {
                "check the robot with `dyad robot show MODEL` (or the URDF file)"
            }
            SetupReason::Robot(_) => "move the robot's `base`, the object, or the grasp",
            SetupReason::Controller(_) => {
                "see `dyad explain` for what the scenario asks for; the README lists what this build runs"
            }
            SetupReason::Human(_) => "see `dyad explain` for the human's timeline",
            SetupReason::Memory(_) => "shorten the duration or lower the rate (or check fewer properties per scenario)",
            SetupReason::Teleop(crate::teleop::scenario::TeleopError::Primitives(_)) => {
                "write the primitives for this scene with `dyad train promp`"
            }
            SetupReason::Teleop(_) => {
                "move the objects, the trays or `teleop.mapping.offset` within the arm's reach, or lengthen `duration`"
            }
        }
    }
}

impl std::fmt::Display for SetupError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.reason)
    }
}

impl std::error::Error for SetupError {}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunEnd {
    /// Every tick was simulated.
    Completed,
    /// The simulation diverged.
    Fault {
        /// The tick it was detected at.
        tick: u64,
        /// Its time (s).
        t: f64,
        /// What diverged.
        what: String,
    },
}

impl RunEnd {
    /// Whether the run completed.
    pub fn is_completed(&self) -> bool {
        matches!(self, RunEnd::Completed)
    }
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Every signal at every simulated tick.
    pub trace: Trace,
    /// How it ended.
    pub end: RunEnd,
    /// The path the controller planned from the start, where it plans one (what a trace
    /// draws on `/robot/plan`; shared, not copied, between runs of one plan).
    pub planned_path: Option<std::sync::Arc<crate::PlannedPath>>,
}

enum PlantState {
    Admittance(Admittance),
    Virtual(VirtualAdmittance),
    /// The virtual plant on the whole pose, for a 6-D plan (`space: pose`).
    Pose(PoseAdmittance),
    /// S2's unit mass in operational space.
    Operational(OperationalPlant),
}

#[derive(Clone, Copy)]
enum Point {
    Object,
    Ee,
    Hand,
    Fixed(V3),
}

struct Cols {
    t: usize,
    pose: usize,
    rpy: usize,
    vel: usize,
    angvel: usize,
    hforce: usize,
    htorque: usize,
    hand: usize,
    goal: usize,
    changed: usize,
    grasping: usize,
    wforce: usize,
    wtorque: usize,
    ee: usize,
    ee_vel: usize,
    command: usize,
    role: usize,
    prediction: usize,
    has_target: usize,
    target: usize,
    clearance: usize,
    margin: usize,
    /// `robot.clearance` (articulated robots only).
    robot_clearance: usize,
    /// `robot.base.x` (then `.y`, `.heading`), for a robot that drives.
    base: usize,
    /// First columns of `robot.joints.q`, `.qd`, `.tau` (j1; the others follow).
    joints: [usize; 3],
}

/// A simulation of one instance: a carrying task's loop, or a teleoperation task's
/// (`crate::teleop::scenario`).
pub struct Sim(Kind);

enum Kind {
    Carry(Box<Carry>),
    Teleop(Box<crate::teleop::scenario::TeleopSim>),
}

impl Sim {
    /// Builds the world of an instance, or explains why this build cannot run it.
    /// For a multi-trial instance this is its first trial (a training trial, when it has
    /// some, runs the passive follower); [`Sim::trial`] with [`Trial::FIRST`] builds the
    /// controller itself, which is how setup errors are found before a session starts.
    pub fn new(inst: &Instance, resources: &Resources) -> Result<Sim, SetupError> {
        Sim::trial(
            inst,
            &Trial::of(inst, 1),
            Memory::default(),
            Adaptation::default(),
            resources,
        )
    }

    /// Builds trial `trial` of a multi-trial instance, its controller starting from `memory`
    /// (what the earlier trials taught it) and a `person` partner from `adaptation` (what it
    /// adapted to in them). The human's noise has a stream per trial, so the same person
    /// repeats the task without repeating it exactly; trial 1 of a scenario without training
    /// trials is [`Sim::new`]. `resources` holds what runs share (plans, classifiers,
    /// primitives). A teleoperation task is one trial.
    pub fn trial(
        inst: &Instance,
        trial: &Trial,
        memory: Memory,
        adaptation: Adaptation,
        resources: &Resources,
    ) -> Result<Sim, SetupError> {
        if let Some(t) = &inst.teleop {
            let layout = Layout::for_instance(inst);
            check_memory(inst, &layout, inst.duration.value() * inst.rate.value())?;
            let sim = crate::teleop::scenario::TeleopSim::new(inst, t, resources).map_err(|e| SetupError {
                reason: SetupReason::Teleop(e),
                span: t.base[0].span,
            })?;
            return Ok(Sim(Kind::Teleop(Box::new(sim))));
        }
        Carry::trial(inst, trial, memory, adaptation, resources).map(|c| Sim(Kind::Carry(Box::new(c))))
    }

    /// The columns this run records.
    pub fn layout(&self) -> &Layout {
        match &self.0 {
            Kind::Carry(c) => &c.layout,
            Kind::Teleop(t) => t.layout(),
        }
    }

    /// Runs every tick and returns the trace.
    pub fn run(self) -> RunResult {
        self.run_with(&mut |_, _| {})
    }

    /// Runs every tick, handing each recorded row to `sink` as it is produced (the MCAP
    /// recorder), and returns the trace.
    pub fn run_with(self, sink: &mut dyn FnMut(u64, &[f64])) -> RunResult {
        match self.0 {
            Kind::Carry(mut c) => c.run_loop(sink),
            Kind::Teleop(t) => teleop_result(t.run_with(sink)),
        }
    }

    /// Runs the trial and returns its trace, what the controller learned in it and what the
    /// person adapted to (a teleoperation task learns nothing across trials).
    pub fn run_trial(self, sink: &mut dyn FnMut(u64, &[f64])) -> (RunResult, Memory, Adaptation) {
        match self.0 {
            Kind::Carry(mut c) => {
                let r = c.run_loop(sink);
                let m = c.controller.end_trial();
                (r, m, c.human.adaptation_after())
            }
            Kind::Teleop(t) => (
                teleop_result(t.run_with(sink)),
                Memory::default(),
                Adaptation::default(),
            ),
        }
    }
}

/// A teleoperation run's trace and early stop as a [`RunResult`].
fn teleop_result((trace, fault): (Trace, Option<crate::teleop::scenario::Fault>)) -> RunResult {
    RunResult {
        trace,
        end: fault.map_or(RunEnd::Completed, |f| RunEnd::Fault {
            tick: f.tick,
            t: f.t,
            what: f.what,
        }),
        planned_path: None,
    }
}

/// A carrying task's simulation.
struct Carry {
    layout: Layout,
    world: World,
    robot: Box<dyn Robot>,
    plant: PlantState,
    controller: Box<dyn Controller>,
    human: Human,
    coupling: Coupling,
    human_sensor: SampleHold,
    wrist_sensor: SampleHold,
    rng: ChaCha8Rng,
    dt: f64,
    ticks: u64,
    roles: Vec<(f64, Role)>,
    cols: Cols,
    derived: Vec<(usize, Point, Point)>,
}

fn write3(row: &mut [f64], i: usize, v: V3) {
    row[i] = v.x;
    row[i + 1] = v.y;
    row[i + 2] = v.z;
}

/// What [`Sim::new`] refuses before simulating, found for the whole family without building
/// a world, so `dyad validate` says it before `dyad run` does: a user's robot description (its
/// URDF's chain, inertias and collision meshes; a built-in model is checked by the test
/// suite instead), and a longest run that would hold more memory than a run may.
pub fn preflight(scenario: &dyad_dsl::Scenario) -> Result<(), SetupError> {
    let robot = &scenario.robot;
    if let dyad_dsl::model::RobotModel::Urdf(_) = &robot.model
        && let Some(Err(e)) = Chain::for_model(&robot.model)
    {
        return Err(SetupError {
            reason: SetupReason::Robot(crate::robots::RobotError::Urdf(e)),
            span: robot.base[0].span,
        });
    }
    let nominal = scenario.nominal();
    check_memory(&nominal, &Layout::for_instance(&nominal), scenario.most_ticks())
}

/// Refuses a run of `inst` lasting `ticks` ticks that would hold more than a run may.
fn check_memory(inst: &Instance, layout: &Layout, ticks: f64) -> Result<(), SetupError> {
    let m = dyad_trace::memory::estimate(inst, layout, ticks);
    if m.too_large() {
        return Err(SetupError {
            reason: SetupReason::Memory(m),
            span: inst.duration.span,
        });
    }
    Ok(())
}

impl Carry {
    /// Builds trial `trial` of a multi-trial instance, its controller starting from `memory`
    /// (what the earlier trials taught it) and a `person` partner from `adaptation` (what it
    /// adapted to in them). The human's noise has a stream per trial, so the same person
    /// repeats the task without repeating it exactly; trial 1 of a scenario without training
    /// trials is [`Sim::new`]. `resources` holds what runs share (plans, classifiers).
    fn trial(
        inst: &Instance,
        trial: &Trial,
        memory: Memory,
        adaptation: Adaptation,
        resources: &Resources,
    ) -> Result<Carry, SetupError> {
        let fail = |reason: SetupReason, span: Span| SetupError { reason, span };
        let layout = Layout::for_instance(inst);
        check_memory(inst, &layout, inst.duration.value() * inst.rate.value())?;
        let robot_fail = |e: crate::robots::RobotError| fail(SetupReason::Robot(e), inst.robot.base[0].span);
        let dt = 1.0 / inst.rate.value();
        let controller = controllers::build(inst, &layout, memory, trial.assisted, resources)
            .map_err(|e| fail(SetupReason::Controller(e), inst.robot.controller_span))?;
        let draws = dyad_dsl::instance::param_rng(inst.seed, &trial.stream("partners.human.person"));
        let human = Human::new(inst, &layout, dt, draws, adaptation)
            .map_err(|e| fail(SetupReason::Human(e), inst.human.intent[0].span))?;
        let world = World::new(inst, dt);
        let start = world.clearance();
        if start < -crate::world::ALLOWED_PENETRATION {
            return Err(fail(
                SetupReason::ObjectInObstacle { depth: -start },
                inst.object.mass.span,
            ));
        }
        let body = world.body();
        let mass = body.mass();
        let inertia = body.mass_properties().local_mprops.principal_inertia();
        let i_min = inertia.x.min(inertia.y).min(inertia.z);
        let i_max = inertia.x.max(inertia.y).max(inertia.z);
        let hold = quat_from_rpy(values(&inst.object.rotation));
        let grasp = v3(values(&inst.robot.grasp.point));
        let gravity = v3(values(&inst.environment.gravity));
        let coupling = Coupling::new(
            Payload { mass, i_min, i_max },
            grasp,
            hold,
            gravity,
            dt,
            inst.robot.limits.force.value(),
        );
        // Start in equilibrium: the grasp spring already carries the object's weight.
        let ee0 = coupling.grasp_point(v3(values(&inst.object.at)), hold) - gravity * (mass / coupling.stiffness());
        let lim = &inst.robot.limits;
        let base = v3(values(&inst.robot.base));
        let robot: Box<dyn Robot> = match inst.robot.model {
            RobotModel::Cartesian => Box::new(Cartesian::new(
                ee0,
                base,
                lim.velocity.value(),
                lim.acceleration.value(),
                lim.workspace.value(),
            )),
            RobotModel::Telepresence => Box::new(DiffDrive::new(ee0, base).map_err(robot_fail)?),
            RobotModel::Arm(name) if name == crate::robots::dual::MODEL => {
                let text = crate::robots::urdf::BUILTIN
                    .iter()
                    .find(|(n, _)| *n == name)
                    .map_or("", |(_, t)| t);
                Box::new(DualArm::new(text, Pose::from_translation(base), ee0, gravity, dt).map_err(robot_fail)?)
            }
            RobotModel::Arm(_) | RobotModel::Urdf(_) => {
                let chain = Chain::for_model(&inst.robot.model)
                    .unwrap_or_else(|| {
                        Err(crate::robots::urdf::UrdfError::NoBuiltin(
                            inst.robot.model.name().into(),
                        ))
                    })
                    .map_err(|e| robot_fail(crate::robots::RobotError::Urdf(e)))?;
                let home = chain.home();
                Box::new(Arm::new(chain, Pose::from_translation(base), &home, ee0, gravity, dt).map_err(robot_fail)?)
            }
        };
        let plant = match &inst.robot.plant {
            Plant::Admittance(AdmittanceParams { gain, time_constant }) => {
                PlantState::Admittance(Admittance::new(gain.value(), time_constant.value(), dt))
            }
            Plant::Virtual(VirtualParams { mass, damping }) if crate::controllers::fusion::plans_pose(inst) => {
                PlantState::Pose(PoseAdmittance::new(
                    mass.value(),
                    damping.value(),
                    dt,
                    crate::planning::cspace::body_radius(&crate::world::parry_shape(&inst.object.shape)),
                    v3(values(&inst.object.at)),
                    values(&inst.object.rotation),
                ))
            }
            Plant::Operational(_) => PlantState::Operational(OperationalPlant::new(dt)),
            Plant::Virtual(VirtualParams { mass, damping }) => PlantState::Virtual(VirtualAdmittance::new(
                mass.value(),
                damping.value(),
                dt,
                [ee0.x, ee0.y],
            )),
        };
        if crate::controllers::fusion::plans_pose(inst) && !matches!(plant, PlantState::Pose(_)) {
            return Err(fail(
                SetupReason::Controller(crate::controllers::ControllerError::NeedsVirtualPlant {
                    method: "a 6-D pose plan (`space: pose`)",
                    verb: "moves",
                }),
                inst.robot.controller_span,
            ));
        }
        let period = SampleHold::period_for(inst.robot.sensor_rate.value(), inst.rate.value());
        let g = |n: &str| layout.get(n).unwrap_or(usize::MAX);
        let cols = Cols {
            t: g("t"),
            pose: g("object.pose.x"),
            rpy: g("object.rpy.x"),
            vel: g("object.vel.x"),
            angvel: g("object.angvel.x"),
            hforce: g("human.force.x"),
            htorque: g("human.torque.x"),
            hand: g("human.hand.x"),
            goal: g("human.goal"),
            changed: g("human.intent_changed"),
            grasping: g("human.grasping"),
            wforce: g("robot.wrench.force.x"),
            wtorque: g("robot.wrench.torque.x"),
            ee: g("robot.ee.pose.x"),
            ee_vel: g("robot.ee.vel.x"),
            command: g("robot.command.x"),
            role: g("robot.role"),
            prediction: g("robot.prediction"),
            has_target: g("robot.has_target"),
            target: g("robot.target_estimate.x"),
            clearance: g("clearance(object)"),
            margin: g("robot.limits.margin"),
            robot_clearance: g("robot.clearance"),
            base: g("robot.base.x"),
            joints: [
                g("robot.joints.q.j1"),
                g("robot.joints.qd.j1"),
                g("robot.joints.tau.j1"),
            ],
        };
        // The derived columns the instance's formulas read: `dist(a, b)` between two points
        // (`clearance(object)` is always published, above).
        let mut derived = Vec::new();
        for d in dyad_trace::derived(inst) {
            if let Derived::Dist(a, b) = &d {
                let point = |p: &DPoint| match p {
                    DPoint::Body(Body::Object) => Point::Object,
                    DPoint::Body(Body::RobotEe) => Point::Ee,
                    DPoint::Body(Body::HumanHand) => Point::Hand,
                    DPoint::Target(t) => Point::Fixed(
                        inst.environment
                            .target(t)
                            .map_or(V3::splat(f64::NAN), |t| v3(values(&t.at))),
                    ),
                };
                derived.push((g(&d.column()), point(a), point(b)));
            }
        }
        let mut roles: Vec<(f64, Role)> = inst.robot.roles.iter().map(|r| (r.at.value(), r.role)).collect();
        roles.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(Carry {
            rng: dyad_dsl::instance::param_rng(inst.seed, &trial.stream("partners.human")),
            layout,
            world,
            robot,
            plant,
            controller,
            human,
            coupling,
            human_sensor: SampleHold::new(period),
            wrist_sensor: SampleHold::new(period),
            dt,
            ticks: inst.ticks(),
            roles,
            cols,
            derived,
        })
    }

    fn scripted_role(&self, t: f64) -> Option<Role> {
        self.roles
            .iter()
            .rev()
            .find(|(at, _)| *at <= t + 1e-12)
            .map(|(_, r)| *r)
    }

    fn run_loop(&mut self, sink: &mut dyn FnMut(u64, &[f64])) -> RunResult {
        let n = self.ticks;
        let mut trace = Trace::new(self.layout.clone(), self.dt, n as usize + 1);
        let mut row = vec![0.0; self.layout.width()];
        let names: Vec<String> = self.layout.names().to_vec();
        for k in 0..=n {
            let t = k as f64 * self.dt;
            let c = &self.cols;
            // (1) force limit.
            let (pos, rot) = {
                let b = self.world.body();
                (b.translation(), *b.rotation())
            };
            let (ee, _) = self.robot.ee();
            if let Some(held) = self.coupling.stall(ee, pos, rot) {
                let b = self.world.body();
                let g = self.coupling.grasp_point(pos, rot);
                let vg = b.linvel() + b.angvel().cross(g - b.center_of_mass());
                self.robot.stall(held, vg);
                match &mut self.plant {
                    PlantState::Admittance(a) => a.reset(vg),
                    PlantState::Virtual(v) => v.reset([held.x, held.y], [vg.x, vg.y]),
                    PlantState::Pose(p) => p.reset_rate(b.linvel(), b.angvel()),
                    PlantState::Operational(o) => o.reset(vg),
                }
            }
            // (2) state.
            let b = self.world.body();
            let body = BodyState {
                pos,
                rot,
                com: b.center_of_mass(),
                linvel: b.linvel(),
                angvel: b.angvel(),
            };
            let linvel = body.linvel;
            let (ee, ee_vel) = self.robot.ee();
            let wrist = self.robot.wrist();
            let w = self.coupling.wrench(ee, ee_vel, wrist, &body);
            // (3) state signals.
            row[c.t] = t;
            write3(&mut row, c.pose, pos);
            write3(&mut row, c.rpy, v3(rpy_from_quat(rot)));
            write3(&mut row, c.vel, linvel);
            write3(&mut row, c.angvel, body.angvel);
            write3(&mut row, c.ee, ee);
            write3(&mut row, c.ee_vel, ee_vel);
            let hand = pos + rot * self.human.grasp();
            write3(&mut row, c.hand, hand);
            let clearance = self.world.clearance();
            row[c.clearance] = clearance;
            row[c.margin] = self.robot.margin();
            if c.robot_clearance != usize::MAX {
                let world = &self.world;
                row[c.robot_clearance] = self
                    .robot
                    .clearance(&|shape, pose, aabb, below| world.clearance_of(shape, pose, aabb, below));
            }
            if c.base != usize::MAX
                && let Some((x, y, heading)) = self.robot.base()
            {
                row[c.base..c.base + 3].copy_from_slice(&[x, y, heading]);
            }
            if let Some(j) = self.robot.joints() {
                for (start, values) in c.joints.iter().zip([&j.q, &j.qd, &j.tau]) {
                    if *start != usize::MAX {
                        row[*start..*start + values.len()].copy_from_slice(values);
                    }
                }
            }
            for (col, a, bp) in &self.derived {
                let p = |x: &Point| match x {
                    Point::Object => pos,
                    Point::Ee => ee,
                    Point::Hand => hand,
                    Point::Fixed(v) => *v,
                };
                row[*col] = (p(a) - p(bp)).length();
            }
            // (4) human.
            self.human.update_intent(t, &row);
            let h = self.human.act(t, &body, &mut self.rng);
            // (5) sensors.
            let hr = self
                .human_sensor
                .read(k, [h.force.x, h.force.y, h.force.z, 0.0, 0.0, 0.0]);
            let wr = self
                .wrist_sensor
                .read(k, [w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z]);
            // (6) controller.
            let obs = Observation {
                t,
                dt: self.dt,
                human: hr,
                wrist: wr,
                ee_pos: ee,
                ee_vel,
                object: ee - rot * self.coupling.grasp,
                object_rot: self.coupling.held(wrist.0),
                ee_angvel: wrist.1,
                scripted: self.scripted_role(t),
            };
            let cmd = self.controller.step(&obs);
            // (7) record.
            write3(&mut row, c.hforce, h.force);
            write3(&mut row, c.htorque, V3::ZERO);
            row[c.goal] = self.human.goal() as f64;
            row[c.changed] = self.human.intent_changed() as u8 as f64;
            row[c.grasping] = self.human.grasping() as u8 as f64;
            write3(&mut row, c.wforce, V3::new(wr[0], wr[1], wr[2]));
            write3(&mut row, c.wtorque, V3::new(wr[3], wr[4], wr[5]));
            write3(&mut row, c.command, cmd.force);
            row[c.role] = cmd.role.index() as f64;
            row[c.prediction] = cmd.prediction as f64;
            row[c.has_target] = cmd.has_target as u8 as f64;
            write3(&mut row, c.target, cmd.target);
            self.controller.publish(&mut row);
            trace.push(&row);
            sink(k, &row);
            // clearance is +inf in a world without obstacles; nothing else may be non-finite.
            if let Some(i) = (0..row.len())
                .find(|&i| row[i].is_nan() || (row[i].is_infinite() && i != c.clearance && i != c.robot_clearance))
            {
                return self.fault(trace, k, t, format!("`{}` became {}", names[i], row[i]));
            }
            if linvel.length() > MAX_SPEED {
                return self.fault(
                    trace,
                    k,
                    t,
                    format!(
                        "the object moves at {:.1} m/s (more than {MAX_SPEED} m/s)",
                        linvel.length()
                    ),
                );
            }
            if let Some((i, v)) = self
                .robot
                .joints()
                .and_then(|j| j.qd.iter().enumerate().find(|(_, v)| v.abs() > MAX_JOINT_SPEED))
            {
                return self.fault(
                    trace,
                    k,
                    t,
                    format!(
                        "joint j{} of the arm turns at {v:.0} (more than {MAX_JOINT_SPEED} rad/s or m/s): its dynamics diverged",
                        i + 1
                    ),
                );
            }
            if clearance < -MAX_PENETRATION {
                return self.fault(
                    trace,
                    k,
                    t,
                    format!("the object penetrates an obstacle by {:.3} m", -clearance),
                );
            }
            if k == n {
                break;
            }
            // (8) act and step.
            let total = [hr[0] + cmd.force.x, hr[1] + cmd.force.y, hr[2] + cmd.force.z];
            let v_ref = match &mut self.plant {
                PlantState::Admittance(a) => v3(a.step(total)),
                // S2: the command is the unit mass's acceleration; the human acts through the
                // load, which the controller reads at the wrist.
                PlantState::Operational(o) => o.step(cmd.force),
                PlantState::Virtual(v) => {
                    let (_, vel) = v.step(total);
                    V3::new(vel[0], vel[1], 0.0)
                }
                PlantState::Pose(p) => {
                    // The human's handle force acts at its grasp: its moment about the object's
                    // reference point joins the controller's torque.
                    let f_h = V3::new(hr[0], hr[1], hr[2]);
                    let u = p.generalised(f_h + cmd.force, (hand - pos).cross(f_h) + cmd.torque);
                    let (v_c, omega) = p.step(u);
                    self.robot.turn(omega, self.dt);
                    let rot_p = quat_from_rpy(p.rpy());
                    v_c + omega.cross(rot_p * self.coupling.grasp)
                }
            };
            // The grasp spring pulls the gripper as it pulls the object, reversed.
            self.robot.load(-w.force, -w.torque);
            self.robot.track(v_ref, self.dt);
            let grasp_point = self.coupling.grasp_point(pos, rot);
            let body = &mut self.world.physics.bodies[self.world.object];
            body.reset_forces(false);
            body.reset_torques(false);
            body.add_force_at_point(w.force, grasp_point, true);
            body.add_torque(w.torque, true);
            body.add_force_at_point(h.force, hand, true);
            self.world.physics.step();
        }
        RunResult {
            trace,
            end: RunEnd::Completed,
            planned_path: self.controller.planned_path(),
        }
    }

    fn fault(&self, trace: Trace, tick: u64, t: f64, what: String) -> RunResult {
        RunResult {
            trace,
            end: RunEnd::Fault { tick, t, what },
            planned_path: self.controller.planned_path(),
        }
    }
}
