//! Controller kinds and their typed parameters, with the seed papers' defaults.
//!
//! One variant per method of ALGORITHMS.md. Defaults and their sources are in the field
//! tables of [`crate::validate`] (`APF_GAIN` …), so `dyad explain` can show every default
//! that applied. Whether the engine of this build can run a kind is the engine's business:
//! the scenario language knows them all, so scenario files stay valid as methods land.

use crate::model::{Name, Num};

/// Hybrid APF (S3 eq. 2, ALGORITHMS.md §8.1).
#[derive(Clone, Debug, PartialEq)]
pub struct ApfParams {
    /// Fixed target (C2) — absent for the conflict resolver, which estimates it.
    pub target: Option<Name>,
    /// ξ (N/m), default 125 (S3).
    pub gain: Num,
    /// d_t (m), default 0.08 (S3).
    pub catchment: Num,
    /// d_s (m), default 0.04 (S3).
    pub start_ramp: Num,
}

/// The S3 conflict resolver (ALGORITHMS.md §8.1–8.4, §5).
#[derive(Clone, Debug, PartialEq)]
pub struct ResolverParams {
    /// The potential field it pulls with.
    pub apf: ApfParams,
    /// n, force-angle FIFO length, default 30 (S3).
    pub window: Num,
    /// θ_THR (rad), default 0.08 (S3).
    pub settle_threshold: Num,
    /// F_min (N), default 1 ([DECISION] §8.2).
    pub force_gate: Num,
    /// R_ws (m), default 0.5 ([DECISION] §8.2).
    pub workspace_radius: Num,
    /// The workspace circle's centre (m, world); `None`: the robot's base (S3).
    pub workspace_centre: Option<crate::model::Vec3>,
    /// T_fade (s), default 0.5 ([DECISION] §8.1).
    pub fade: Num,
    /// Voting window (predictions), default 20 (S3 §3.2.1).
    pub vote_window: Num,
    /// Voting hop (predictions), default 10 (S3 §3.2.1).
    pub vote_hop: Num,
    /// The classifier model file the scenario names (default: the shipped model), read when
    /// the scenario was loaded.
    pub model: Option<ModelFile>,
}

/// A file a scenario names, as the language read it: its bytes travel with the instance
/// (and its traces), so a run and its replay do not depend on the file staying as it was.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelFile {
    /// The path, absolute when the scenario has a folder (as written otherwise).
    pub path: String,
    /// The file's bytes.
    pub bytes: std::sync::Arc<[u8]>,
    /// SHA-256 of the bytes, lowercase hex.
    pub sha256: String,
}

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

impl SngSpace {
    /// As written in `space:`.
    pub fn as_str(self) -> &'static str {
        match self {
            SngSpace::Plane => "plane",
            SngSpace::Pose => "pose",
        }
    }
}

/// SNG feedback planner (S0 §II-B, ALGORITHMS.md §1).
#[derive(Clone, Debug, PartialEq)]
pub struct SngParams {
    /// Goal target.
    pub goal: Name,
    /// What the cover covers, default the plane.
    pub space: SngSpace,
    /// Coverage α, default 0.99 (S0).
    pub alpha: Num,
    /// Confidence Pc, default 0.99 (S0).
    pub confidence: Num,
    /// ẋ_d (m/s), default 0.025 (S0 Table I).
    pub speed: Num,
    /// K_v (N·s/m), default 400 ([DECISION] §1.4).
    pub gain: Num,
    /// u_max (N), default 20 ([DECISION] §1.4).
    pub max_force: Num,
    /// r_min (m; in the space's weighted metric), default 0 ([DECISION] §1.1).
    pub min_radius: Num,
}

/// tHMM learner (S0 §II-C, ALGORITHMS.md §2).
#[derive(Clone, Debug, PartialEq)]
pub struct ThmmParams {
    /// N states, default 10 ([DECISION]).
    pub states: Num,
    /// Δ (s), default 0.1 ([DECISION]).
    pub lookahead: Num,
    /// K_p (N/m), default 300 (S0 Table I).
    pub stiffness: Num,
    /// K_d (N·s/m), default 60 (S0 Table I).
    pub damping: Num,
}

/// A planner and a learner combined (S0 §III).
#[derive(Clone, Debug, PartialEq)]
pub struct FusionParams {
    /// Planner.
    pub sng: SngParams,
    /// Learner.
    pub thmm: ThmmParams,
}

/// The controller under test.
#[derive(Clone, Debug, PartialEq)]
pub enum Controller {
    /// S3 C1: pure follower.
    Passive,
    /// S3 C2: APF toward a fixed target.
    Apf(ApfParams),
    /// S3 C3: conflict detection and role switching.
    ConflictResolver(ResolverParams),
    /// S0 a).
    Sng(SngParams),
    /// S0 b).
    Thmm(ThmmParams),
    /// S0 c).
    PlanInit(FusionParams),
    /// S0 d).
    Homotopy(FusionParams),
    /// S0 e).
    Mcdm(FusionParams),
}

/// Every controller kind, as written in `kind:`.
pub const KINDS: &[&str] = &[
    "apf",
    "conflict-resolver",
    "homotopy",
    "mcdm",
    "passive",
    "plan-init",
    "sng",
    "thmm",
];

impl Controller {
    /// The kind as written in a scenario.
    pub fn kind(&self) -> &'static str {
        match self {
            Controller::Passive => "passive",
            Controller::Apf(_) => "apf",
            Controller::ConflictResolver(_) => "conflict-resolver",
            Controller::Sng(_) => "sng",
            Controller::Thmm(_) => "thmm",
            Controller::PlanInit(_) => "plan-init",
            Controller::Homotopy(_) => "homotopy",
            Controller::Mcdm(_) => "mcdm",
        }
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
