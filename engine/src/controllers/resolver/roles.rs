//! The conflict resolver's role machine (S3 §2–3, docs/algorithms.md §8.1–8.4) as a pure
//! transition function, so that the controller and the model checker
//! (`dyad_properties::model`) run the same code.
//!
//! It ticks at the sensor rate (one step per new F/T sample). Inputs are what the
//! controller computes from the sensors: the voting buffer's emission this tick (if any),
//! whether the force-angle estimate is settled, whether the object is still
//! (|V| < 0.02·v_max). Rules, in order:
//! 1. a fade in progress advances one tick (the APF scale `s` falls linearly to 0 over
//!    `fade_ticks`, docs/algorithms.md §8.1);
//! 2. a **CD** emission (conflict in direction): follower, target dropped, fade starts if
//!    the robot was proactive, the estimate is cleared and re-armed (re-estimate at once);
//! 3. a **CP** emission (conflict in parking): the same, but estimation is disarmed until
//!    the object has been still for `rearm_ticks` consecutive ticks (2 s, docs/algorithms.md
//!    §8.2 [DECISION]); re-arming clears the estimate so it is made from fresh samples;
//! 4. otherwise a follower whose estimation is armed and settled becomes proactive toward
//!    the estimate (scale 1).
//!
//! A harmony (WH) emission changes nothing: harmony is the absence of conflict.

use dyad_dsl::model::Role;

/// The classifier's labels (S3: harmony WH, conflict in direction CD, conflict in parking CP).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Vote {
    /// Working in harmony.
    Harmony,
    /// Conflict in direction.
    Direction,
    /// Conflict in parking.
    Parking,
}

/// Timers, in sensor ticks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RoleParams {
    /// Length of the fade from proactive to follower.
    pub fade_ticks: u32,
    /// Stillness needed to re-arm estimation after a parking conflict.
    pub rearm_ticks: u32,
}

/// Stillness before re-arming after a parking conflict (s), docs/algorithms.md §8.2 [DECISION].
pub const REARM_S: f64 = 2.0;

impl RoleParams {
    /// The timers for a fade of `fade_s` seconds at `sensor_hz`.
    pub fn at_rate(fade_s: f64, sensor_hz: f64) -> RoleParams {
        RoleParams {
            fade_ticks: (fade_s * sensor_hz).round().max(1.0) as u32,
            rearm_ticks: (REARM_S * sensor_hz).round().max(1.0) as u32,
        }
    }
}

/// The machine's state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RoleState {
    /// The role.
    pub role: Role,
    /// Whether it holds a target estimate it pulls toward.
    pub has_target: bool,
    /// Ticks of fade left (0: not fading).
    pub fade_left: u32,
    /// Whether target estimation may produce a target.
    pub armed: bool,
    /// Consecutive still ticks while disarmed.
    pub still_for: u32,
}

impl RoleState {
    /// Where every run starts: a follower estimating the human's target (S3).
    pub const START: RoleState = RoleState {
        role: Role::Follower,
        has_target: false,
        fade_left: 0,
        armed: true,
        still_for: 0,
    };
}

/// One tick's inputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RoleInputs {
    /// The voting buffer's emission this tick, if it emitted.
    pub vote: Option<Vote>,
    /// Whether the target estimate is settled.
    pub settled: bool,
    /// Whether the object is still.
    pub still: bool,
}

/// One step. Returns the new state and whether the estimator must clear its samples.
pub fn step(s: RoleState, i: RoleInputs, p: RoleParams) -> (RoleState, bool) {
    let mut n = s;
    let mut clear = false;
    if n.role == Role::Follower && n.fade_left > 0 {
        n.fade_left -= 1;
    }
    match i.vote {
        Some(Vote::Direction) | Some(Vote::Parking) => {
            if n.role == Role::Proactive {
                n.fade_left = p.fade_ticks;
            }
            n.role = Role::Follower;
            n.has_target = false;
            n.armed = i.vote == Some(Vote::Direction);
            n.still_for = 0;
            clear = true;
        }
        Some(Vote::Harmony) | None => {
            if !n.armed {
                if i.still {
                    n.still_for += 1;
                    if n.still_for >= p.rearm_ticks {
                        n.armed = true;
                        n.still_for = 0;
                        clear = true;
                    }
                } else {
                    n.still_for = 0;
                }
            } else if n.role == Role::Follower && i.settled {
                n.role = Role::Proactive;
                n.has_target = true;
                n.fade_left = 0;
            }
        }
    }
    (n, clear)
}

/// The APF's role scale `s` ∈ [0, 1] in a state: 1 proactive, falling linearly to 0 over the
/// fade, 0 follower.
pub fn scale(s: &RoleState, p: RoleParams) -> f64 {
    match s.role {
        Role::Proactive => 1.0,
        Role::Follower => s.fade_left as f64 / p.fade_ticks.max(1) as f64,
    }
}
