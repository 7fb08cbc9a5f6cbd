//! Exhaustive model check of the conflict resolver's role machine
//! ([`dyad_engine::controllers::resolver::roles`]) with stateright.
//!
//! # What is checked
//! The model is the machine's own `step` function, ticked at the sensor rate, driven by
//! **every** sequence of abstract inputs: at each tick any of {no emission, WH, CD, CP} from
//! the voting buffer × estimate settled or not × object still or not (16 actions). The
//! state space is finite (the timers are bounded), so breadth-first search visits every
//! reachable state; the report says whether it completed. Properties (the model tracks
//! what they need beside the machine's state, computed from the inputs, not from the
//! machine):
//! - `never proactive without a target` — always ¬(proactive ∧ ¬has_target);
//! - `follower within N ticks of a CD or CP vote` — always (ticks since an unanswered
//!   conflict emission ≤ N), N = [`LATENCY_TICKS`];
//! - `not proactive before the re-arm after a CP vote` — after CP, until the object has
//!   been still for the re-arm time in a row (or a CD re-arms it), never proactive;
//! - `fade ends within T_fade` — once T_fade has passed since a conflict emission with no
//!   new proactive phase, the APF scale is 0;
//! - `scale within [0, 1]`;
//! - and reachability (`sometimes`), so that none of the above holds vacuously: proactive;
//!   proactive again after a CD; re-armed after a CP; a fade that ran to 0.
//!
//! # What this proves, and what it does not (docs/monitor.md §8)
//! It proves these properties of the discrete machine for every input sequence of any
//! length — a sound over-approximation of what the controller feeds it, since the real
//! estimator and classifier produce only some of those sequences. It says nothing about
//! the hybrid closed loop: whether the classifier emits CD when the human changes their
//! mind, how long the settling takes, the forces during a fade. Those are sampled by
//! `dyad check` on simulated runs (STL robustness over stated scenario families).

use dyad_dsl::model::Role;
use dyad_engine::controllers::resolver::roles::{RoleInputs, RoleParams, RoleState, Vote, scale, step};
use stateright::{Checker, Model, Property};

/// The latency bound checked: the machine is follower on the tick of the emission.
pub const LATENCY_TICKS: u32 = 0;

/// The machine and the observers its properties need.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct State {
    /// The machine.
    pub machine: RoleState,
    /// Ticks since a conflict emission the machine has not yet answered with follower.
    pub pending: Option<u32>,
    /// A CP emission is waiting for stillness (the model's own count, not the machine's).
    pub cp_wait: bool,
    /// Consecutive still ticks since that CP (capped at the re-arm time).
    pub still_run: u32,
    /// Ticks since the last conflict emission, until the next proactive phase (capped).
    pub since_conflict: Option<u32>,
    /// Seen: proactive again after a CD.
    pub reproactive_after_cd: bool,
    /// Seen: re-armed after a CP.
    pub rearmed_after_cp: bool,
    /// Whether a CD came since the last proactive phase.
    cd_since_proactive: bool,
}

/// The role machine with its timers.
#[derive(Clone, Debug)]
pub struct RoleModel {
    /// The timers.
    pub params: RoleParams,
    /// The transition function: [`step`] (tests hand in broken ones to see the check fail).
    pub step: fn(RoleState, RoleInputs, RoleParams) -> (RoleState, bool),
    /// N of "follower within N ticks of a CD or CP vote" ([`LATENCY_TICKS`]).
    pub latency_ticks: u32,
}

const VOTES: [Option<Vote>; 4] = [None, Some(Vote::Harmony), Some(Vote::Direction), Some(Vote::Parking)];

impl Model for RoleModel {
    type State = State;
    type Action = RoleInputs;

    fn init_states(&self) -> Vec<State> {
        vec![State {
            machine: RoleState::START,
            pending: None,
            cp_wait: false,
            still_run: 0,
            since_conflict: None,
            reproactive_after_cd: false,
            rearmed_after_cp: false,
            cd_since_proactive: false,
        }]
    }

    fn actions(&self, _: &State, actions: &mut Vec<RoleInputs>) {
        for vote in VOTES {
            for settled in [false, true] {
                for still in [false, true] {
                    actions.push(RoleInputs { vote, settled, still });
                }
            }
        }
    }

    fn next_state(&self, s: &State, i: RoleInputs) -> Option<State> {
        let p = self.params;
        let (machine, _) = (self.step)(s.machine, i, p);
        let mut n = s.clone();
        n.machine = machine;
        let conflict = matches!(i.vote, Some(Vote::Direction) | Some(Vote::Parking));
        n.pending = match (conflict, s.pending) {
            (true, _) => Some(0),
            (false, Some(k)) => Some((k + 1).min(self.latency_ticks + 1)),
            (false, None) => None,
        };
        if machine.role == Role::Follower {
            n.pending = None;
        }
        match i.vote {
            Some(Vote::Parking) => {
                n.cp_wait = true;
                n.still_run = 0;
            }
            Some(Vote::Direction) => {
                n.cp_wait = false;
                n.cd_since_proactive = true;
            }
            _ if s.cp_wait => {
                n.still_run = if i.still {
                    (s.still_run + 1).min(p.rearm_ticks)
                } else {
                    0
                };
                if n.still_run >= p.rearm_ticks {
                    n.cp_wait = false;
                }
            }
            _ => {}
        }
        if s.cp_wait && !n.cp_wait && i.vote != Some(Vote::Direction) && machine.armed {
            n.rearmed_after_cp = true;
        }
        n.since_conflict = if conflict {
            Some(0)
        } else if machine.role == Role::Proactive {
            None
        } else {
            s.since_conflict.map(|k| (k + 1).min(p.fade_ticks + 1))
        };
        if machine.role == Role::Proactive && s.machine.role == Role::Follower {
            if s.cd_since_proactive {
                n.reproactive_after_cd = true;
            }
            n.cd_since_proactive = false;
        }
        Some(n)
    }

    fn properties(&self) -> Vec<Property<Self>> {
        vec![
            Property::always("never proactive without a target", |_, s: &State| {
                s.machine.role != Role::Proactive || s.machine.has_target
            }),
            Property::always(
                "follower within N ticks of a CD or CP vote",
                |m: &RoleModel, s: &State| s.pending.is_none_or(|k| k <= m.latency_ticks),
            ),
            Property::always("not proactive before the re-arm after a CP vote", |_, s: &State| {
                !(s.cp_wait && s.machine.role == Role::Proactive)
            }),
            Property::always("fade ends within T_fade", |m: &RoleModel, s: &State| {
                s.since_conflict
                    .is_none_or(|k| k < m.params.fade_ticks || scale(&s.machine, m.params) == 0.0)
            }),
            Property::always("scale within [0, 1]", |m: &RoleModel, s: &State| {
                let x = scale(&s.machine, m.params);
                (0.0..=1.0).contains(&x)
            }),
            Property::sometimes("proactive", |_, s: &State| s.machine.role == Role::Proactive),
            Property::sometimes("proactive again after a CD", |_, s: &State| s.reproactive_after_cd),
            Property::sometimes("re-armed after a CP", |_, s: &State| s.rearmed_after_cp),
            Property::sometimes("a fade runs to 0", |m: &RoleModel, s: &State| {
                s.since_conflict == Some(m.params.fade_ticks) && scale(&s.machine, m.params) == 0.0
            }),
        ]
    }
}

/// One property's outcome.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PropertyOutcome {
    /// Its name.
    pub name: String,
    /// `always` or `sometimes`.
    pub kind: String,
    /// `always`: no reachable state breaks it; `sometimes`: a reachable state satisfies it.
    pub holds: bool,
    /// The path (inputs per tick) to the breaking state (`always`) or to the witness
    /// (`sometimes`).
    pub path: Option<Vec<String>>,
}

/// What the model check did and found.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModelReport {
    /// The machine checked.
    pub machine: String,
    /// Fade length (sensor ticks).
    pub fade_ticks: u32,
    /// Re-arm stillness (sensor ticks).
    pub rearm_ticks: u32,
    /// The latency bound (ticks).
    pub latency_ticks: u32,
    /// Distinct states visited.
    pub states: usize,
    /// Deepest path explored (ticks).
    pub depth: usize,
    /// The depth limit, if one was set.
    pub depth_limit: Option<usize>,
    /// Whether every reachable state (within the limit) was visited.
    pub complete: bool,
    /// Each property.
    pub properties: Vec<PropertyOutcome>,
}

impl ModelReport {
    /// Whether every `always` property holds and every `sometimes` one is reachable.
    pub fn passed(&self) -> bool {
        self.properties.iter().all(|p| p.holds)
    }
}

fn show(i: &RoleInputs) -> String {
    let v = match i.vote {
        None => "-",
        Some(Vote::Harmony) => "WH",
        Some(Vote::Direction) => "CD",
        Some(Vote::Parking) => "CP",
    };
    format!(
        "vote {v}{}{}",
        if i.settled { ", settled" } else { "" },
        if i.still { ", still" } else { "" }
    )
}

/// Checks the conflict resolver's role machine with `params`, breadth first on `threads`
/// threads, to `depth_limit` ticks (or until every reachable state is visited).
pub fn check_roles(params: RoleParams, depth_limit: Option<usize>, threads: usize) -> ModelReport {
    check_model(
        RoleModel {
            params,
            step,
            latency_ticks: LATENCY_TICKS,
        },
        depth_limit,
        threads,
    )
}

/// [`check_roles`] for any transition function.
pub fn check_model(model: RoleModel, depth_limit: Option<usize>, threads: usize) -> ModelReport {
    let (params, latency_ticks) = (model.params, model.latency_ticks);
    let props = model.properties();
    let mut builder = model.checker().threads(threads.max(1));
    if let Some(d) = depth_limit {
        builder = builder.target_max_depth(d);
    }
    let checker = builder.spawn_bfs().join();
    let properties = props
        .iter()
        .map(|p| {
            let found = checker.discovery(p.name);
            let always = matches!(p.expectation, stateright::Expectation::Always);
            PropertyOutcome {
                name: p.name.to_string(),
                kind: if always { "always" } else { "sometimes" }.into(),
                holds: if always { found.is_none() } else { found.is_some() },
                path: found.map(|path| path.into_actions().iter().map(show).collect()),
            }
        })
        .collect();
    ModelReport {
        machine: "conflict-resolver roles (engine/src/controllers/resolver/roles.rs)".into(),
        fade_ticks: params.fade_ticks,
        rearm_ticks: params.rearm_ticks,
        latency_ticks,
        states: checker.unique_state_count(),
        depth: checker.max_depth(),
        depth_limit,
        complete: checker.is_done() && depth_limit.is_none_or(|d| checker.max_depth() < d),
        properties,
    }
}
