//! Controller kinds and their parameters, each declared once (`crate::params`): key, doc,
//! unit, default with its source in the seed papers (docs/algorithms.md), range.
//!
//! One variant per method of docs/algorithms.md. Whether the engine of this build can run a
//! kind is the engine's business: the scenario language knows them all, so scenario files
//! stay valid as methods land.

use crate::params::Field;
use crate::params::kinds::Word;
use crate::units::Dim;
use crate::values::{Name, Num, Vec3};
use crate::{block, block_enum, word_param};
use std::f64::consts::PI;

/// ξ, the gain of S3's hybrid potential field (eq. 2), for the APF and the conflict resolver.
const APF_GAIN: Field = Field::num("the APF gain ξ", Dim::STIFFNESS)
    .default(125.0, "S3")
    .above(0.0)
    .at_most(1e5);
/// d_t, the field's catchment radius.
const APF_CATCHMENT: Field = Field::num("the catchment radius d_t", Dim::LENGTH)
    .default(0.08, "S3")
    .above(0.0)
    .at_most(10.0);
/// d_s, the field's start ramp radius.
const APF_START_RAMP: Field = Field::num("the start ramp radius d_s", Dim::LENGTH)
    .default(0.04, "S3")
    .above(0.0)
    .at_most(10.0);

block! {
    /// S3 C1: a pure follower (no parameters).
    pub struct PassiveParams / RawPassive {}
}

block! {
    /// Hybrid APF toward a fixed target (S3 eq. 2, docs/algorithms.md §8.1).
    pub struct ApfParams / RawApf {
        /// The fixed target, a name from `environment.targets`.
        target: Name = Field::name("APF target").required(),
        /// ξ, the field's gain.
        gain: Num = APF_GAIN,
        /// d_t, the catchment radius.
        catchment: Num = APF_CATCHMENT,
        /// d_s, the start ramp radius.
        start_ramp: Num = APF_START_RAMP,
    }
}

block! {
    /// S3 C3, the conflict resolver: target estimation, the potential field, the interaction
    /// classifier and role switching (docs/algorithms.md §8.1–8.4, §5).
    pub struct ResolverParams / RawResolver {
        /// ξ, the potential field's gain.
        gain: Num = APF_GAIN,
        /// d_t, the catchment radius.
        catchment: Num = APF_CATCHMENT,
        /// d_s, the start ramp radius.
        start_ramp: Num = APF_START_RAMP,
        /// n, the force-angle samples the settling test looks at.
        window: Num = Field::count("the settling window n").default(30.0, "S3").at_least(2.0).at_most(10_000.0),
        /// θ_THR, the spread below which the force direction has settled.
        settle_threshold: Num = Field::num("the settling threshold θ_THR", Dim::ANGLE).default(0.08, "S3").above(0.0).at_most(PI),
        /// F_min, the force below which a sample says nothing about the direction.
        force_gate: Num = Field::num("the force gate", Dim::FORCE).default(1.0, "[DECISION] docs/algorithms.md §8.2").at_least(0.0).at_most(1000.0),
        /// R_ws, the radius of the virtual workspace circle the target estimate lies on.
        workspace_radius: Num = Field::num("the workspace radius R_ws", Dim::LENGTH).default(0.5, "[DECISION] docs/algorithms.md §8.2").above(0.0).at_most(10.0),
        /// The centre of the workspace circle (m, world): an arm mounted behind the task
        /// keeps the task's circle with it.
        workspace_centre: Option<Vec3> = Field::num("the workspace circle's centre", Dim::LENGTH).at_least(-1000.0).at_most(1000.0).source("the robot's base (S3)"),
        /// T_fade, how long the field takes to fade out or in at a role switch.
        fade: Num = Field::num("the fade time", Dim::TIME).default(0.5, "[DECISION] docs/algorithms.md §8.1").at_least(0.0).at_most(10.0),
        /// The voting window (predictions).
        vote_window: Num = Field::count("the voting window").default(20.0, "S3 §3.2.1").at_least(1.0).at_most(1000.0),
        /// The voting hop (predictions).
        vote_hop: Num = Field::count("the voting hop").default(10.0, "S3 §3.2.1").at_least(1.0).at_most(1000.0),
        /// The classifier model file (`dyad train conflict-classifier` writes one), relative to
        /// the scenario; an instance pins it to its SHA-256.
        model: Option<ModelFile> = Field::name("the classifier model").source("the shipped model"),
    }
}

pub use crate::files::ModelFile;

/// The configuration space an SNG planner covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SngSpace {
    /// The object's reference point in the horizontal plane at its starting height (S0's
    /// 2-DoF maze).
    #[default]
    Plane,
    /// The object's full pose, position and roll/pitch/yaw (S0 §V's 6-D transport).
    Pose,
}

impl Word for SngSpace {
    const WORDS: &'static [(&'static str, SngSpace)] = &[("plane", SngSpace::Plane), ("pose", SngSpace::Pose)];
    const WHAT: &'static str = "SNG space";
    const DEFAULT: Option<SngSpace> = Some(SngSpace::Plane);
    fn expected() -> String {
        "plane (the object's point in the horizontal plane) or pose (its full 6-D pose)".into()
    }
}

word_param!(SngSpace);

impl SngSpace {
    /// As written in `space:`.
    pub fn as_str(self) -> &'static str {
        self.word()
    }
}

block! {
    /// S0 a), the SNG feedback planner (S0 §II-B, docs/algorithms.md §1).
    pub struct SngParams / RawSng {
        /// The goal, a name from `environment.targets`.
        goal: Name = Field::name("goal").required(),
        /// What the cover covers: `plane`, the object's reference point in the horizontal
        /// plane, or `pose`, its full 6-D pose, so the plan may tilt it (S0 §V).
        space: SngSpace = Field::name("the SNG space").unless_default().source("plane"),
        /// α, the coverage the cover must reach.
        alpha: Num = Field::num("the coverage α", Dim::NONE).default(0.99, "S0").above(0.0).at_most(0.999_999),
        /// Pc, the confidence that it did.
        confidence: Num = Field::num("the confidence Pc", Dim::NONE).default(0.99, "S0").above(0.0).at_most(0.999_999),
        /// ẋ_d, the desired speed along the plan.
        speed: Num = Field::num("the desired speed", Dim::VELOCITY).default(0.025, "S0 Table I").above(0.0).at_most(10.0),
        /// K_v, the gain of S0 eq. 2.
        gain: Num = Field::num("the gain K_v", Dim::DAMPING).default(400.0, "[DECISION] docs/algorithms.md §1.4").above(0.0).at_most(1e5),
        /// u_max, the force limit of S0 eq. 2.
        max_force: Num = Field::num("the force limit u_max", Dim::FORCE).default(20.0, "[DECISION] docs/algorithms.md §1.4").above(0.0).at_most(1e4),
        /// r_min: a sample whose ball would be smaller is discarded, so gaps narrower than
        /// this count as obstacle in the coverage estimate (in the space's weighted metric).
        min_radius: Num = Field::num("the smallest ball r_min", Dim::LENGTH).default(0.0, "[DECISION] docs/algorithms.md §1.1").at_least(0.0).at_most(1e3).unless_default(),
    }
}

block! {
    /// S0 b), the time-based HMM learner (S0 §II-C, docs/algorithms.md §2).
    pub struct ThmmParams / RawThmm {
        /// N, the number of states.
        states: Num = Field::count("the number of states").default(10.0, "[DECISION] docs/algorithms.md §2").at_least(2.0).at_most(100.0),
        /// Δ, how far ahead of the current time the reference is read.
        lookahead: Num = Field::num("the look-ahead Δ", Dim::TIME).default(0.1, "[DECISION] docs/algorithms.md §2").at_least(0.0).at_most(10.0),
        /// K_p, the learner's stiffness.
        stiffness: Num = Field::num("the stiffness K_p", Dim::STIFFNESS).default(300.0, "S0 Table I").at_least(0.0).at_most(1e5),
        /// K_d, the learner's damping.
        damping: Num = Field::num("the damping K_d", Dim::DAMPING).default(60.0, "S0 Table I").at_least(0.0).at_most(1e5),
    }
}

block! {
    /// A planner and a learner combined (S0 §III): plan-initialised learning, homotopy, MCDM.
    pub struct FusionParams / RawFusion {
        /// The planner.
        sng: SngParams = Field::name("the planner `sng`").required(),
        /// The learner.
        thmm: ThmmParams = Field::name("the learner `thmm`").source("the learner's defaults"),
    }
}

/// The covariance GMR reports (docs/algorithms.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GmrCovariance {
    /// S2 eq. 5: Σ̂ = Σ h_i² Σ_i^{y|t}.
    #[default]
    Seed,
    /// Moment matching of the mixture.
    Exact,
}

impl Word for GmrCovariance {
    const WORDS: &'static [(&'static str, GmrCovariance)] =
        &[("seed", GmrCovariance::Seed), ("exact", GmrCovariance::Exact)];
    const WHAT: &'static str = "GMR covariance";
    const DEFAULT: Option<GmrCovariance> = Some(GmrCovariance::Seed);
    fn expected() -> String {
        "seed (S2 eq. 5's Σ h² form) or exact (moment matching)".into()
    }
}

word_param!(GmrCovariance);

/// K^P, S2's attractor stiffness (per unit mass).
const S2_STIFFNESS: Field = Field::num("the attractor stiffness K^P", Dim::STIFFNESS)
    .default(500.0, "S2 §V-A")
    .above(0.0)
    .at_most(1e5);
/// K^V, S2's attractor damping (per unit mass).
const S2_DAMPING: Field = Field::num("the attractor damping K^V", Dim::DAMPING)
    .default(60.0, "S2 §V-A")
    .at_least(0.0)
    .at_most(1e5);
/// A frame's yaw about z.
const FRAME_YAW: Field = Field::num("a frame's yaw", Dim::ANGLE)
    .default(0.0, "the world's axes")
    .at_least(-2.0 * PI)
    .at_most(2.0 * PI)
    .unless_default();

block! {
    /// S2's reproduction: GMR on time of a TP-GMM (docs/algorithms.md §3) for this run's
    /// start and target frames gives the attractor ŷ, and the end effector follows
    /// ẍ = K^P(ŷ − x) − K^V ẋ − F_e (S2 eq. 2) on the operational plant.
    pub struct TpGmmParams / RawTpGmm {
        /// The model file (`dyad train tp-gmm` writes one), relative to the scenario; an
        /// instance pins it to its SHA-256.
        model: Option<ModelFile> = Field::name("the TP-GMM model").required(),
        /// The start frame's origin, a name from `environment.targets` (default: where the
        /// object starts, so a family that moves the object moves the frame).
        start: Option<Name> = Field::name("start frame").source("the object's starting position"),
        /// The start frame's yaw.
        start_yaw: Num = FRAME_YAW,
        /// The target frame's origin.
        target: Name = Field::name("target frame").required(),
        /// The target frame's yaw.
        target_yaw: Num = FRAME_YAW,
        /// K^P.
        stiffness: Num = S2_STIFFNESS,
        /// K^V.
        damping: Num = S2_DAMPING,
        /// Which covariance `robot.tpgmm.spread` reports.
        covariance: GmrCovariance = Field::name("the GMR covariance").unless_default().source("seed"),
    }
}

block! {
    /// S2 §V-A's teacher, simulated: the robot is guided (a unit mass moved by the teacher's
    /// hand and the load) along a minimum-jerk path between the grasp's start and target
    /// positions, lifted by `lift` at mid-way, while the teacher presses the load with
    /// `squeeze` — a demonstration to record and learn from.
    pub struct DemonstratorParams / RawDemonstrator {
        /// Where the load starts, a name from `environment.targets` (default: where the
        /// object starts).
        start: Option<Name> = Field::name("start frame").source("the object's starting position"),
        /// The start frame's yaw.
        start_yaw: Num = FRAME_YAW,
        /// Where the load goes.
        target: Name = Field::name("target frame").required(),
        /// The target frame's yaw.
        target_yaw: Num = FRAME_YAW,
        /// How long the carry takes.
        duration: Num = Field::num("the carry's duration", Dim::TIME).default(8.0, "[DECISION] S2's demonstrations take seconds").above(0.0).at_most(3600.0),
        /// How long it waits before setting off.
        delay: Num = Field::num("the wait before the carry", Dim::TIME).default(1.0, "[DECISION] S2's partners first grasp the load").at_least(0.0).at_most(3600.0),
        /// How hard the teacher presses the load toward its reference point.
        squeeze: Num = Field::num("the teacher's squeeze force", Dim::FORCE).default(10.0, "[DECISION] a firm two-handed press").at_least(0.0).at_most(1000.0),
        /// The path's rise at mid-way (its shape).
        lift: Num = Field::num("the path's lift", Dim::LENGTH).default(0.0, "a straight carry").at_least(-1.0).at_most(1.0),
        /// The teacher's hand stiffness on the path.
        stiffness: Num = Field::num("the teacher's stiffness", Dim::STIFFNESS).default(500.0, "[DECISION] S2's K^P, so demonstrations and reproductions share a bandwidth").above(0.0).at_most(1e5),
        /// The teacher's hand damping.
        damping: Num = Field::num("the teacher's damping", Dim::DAMPING).default(60.0, "[DECISION] S2's K^V").at_least(0.0).at_most(1e5),
    }
}

block_enum! {
    /// The controller under test, selected by `kind:`; parameters default to the seed
    /// papers' values.
    pub enum Controller / RawController, tag = "kind" {
        /// S3 C1: a pure follower.
        Passive(PassiveParams) = "passive",
        /// S3 C2: hybrid APF toward a fixed target.
        Apf(ApfParams) = "apf",
        /// S3 C3: target estimation, APF, classifier, role switching.
        ConflictResolver(ResolverParams) = "conflict-resolver",
        /// S0 a): SNG feedback planning.
        Sng(SngParams) = "sng",
        /// S0 b): tHMM learning from demonstration.
        Thmm(ThmmParams) = "thmm",
        /// S0 c): learner initialised with a simulated plan.
        PlanInit(FusionParams) = "plan-init",
        /// S0 d): γ-blend of plan and learner.
        Homotopy(FusionParams) = "homotopy",
        /// S0 e): MCDM fusion on the efficient frontier.
        Mcdm(FusionParams) = "mcdm",
        /// S2: the TP-GMM attractor.
        TpGmmAttractor(TpGmmParams) = "tp-gmm-attractor",
        /// S2 §V-A: the simulated teacher of the demonstrations.
        Demonstrator(DemonstratorParams) = "demonstrator",
    }
}

impl Controller {
    /// The model file the controller runs, when it names one (a resolver's classifier, a
    /// TP-GMM): an instance carries its bytes and a trace attaches them.
    pub fn model_file(&self) -> Option<&ModelFile> {
        match self {
            Controller::ConflictResolver(p) => p.model.as_ref(),
            Controller::TpGmmAttractor(p) => p.model.as_ref(),
            _ => None,
        }
    }

    /// Whether the kind is an S2 method (they default to the operational plant).
    pub fn is_s2(&self) -> bool {
        matches!(self, Controller::TpGmmAttractor(_) | Controller::Demonstrator(_))
    }

    /// The kind as written in a scenario.
    pub fn kind(&self) -> &'static str {
        self.word()
    }

    /// Whether the kind is an S0 method (they default to the virtual-admittance plant).
    pub fn is_s0(&self) -> bool {
        matches!(
            self,
            Controller::Sng(_)
                | Controller::Thmm(_)
                | Controller::PlanInit(_)
                | Controller::Homotopy(_)
                | Controller::Mcdm(_)
        )
    }
}
