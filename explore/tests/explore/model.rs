//! The role machine against docs/algorithms.md §8.1, §8.2 and §8.4, and its model check, including broken
//! machines the check must catch.

use dyad_dsl::model::Role;
use dyad_engine::controllers::resolver::roles::{RoleInputs, RoleParams, RoleState, Vote, scale, step};
use dyad_explore::model::{RoleModel, check_model, check_roles};

const QUIET: RoleInputs = RoleInputs {
    vote: None,
    settled: false,
    still: false,
};

fn with(vote: Option<Vote>, settled: bool, still: bool) -> RoleInputs {
    RoleInputs { vote, settled, still }
}

#[test]
fn timers_come_from_the_papers_rates() {
    // T_fade = 0.5 s and 2 s of stillness at S3's 125 Hz sensor rate.
    let p = RoleParams::at_rate(0.5, 125.0);
    assert_eq!(p.fade_ticks, 63); // 62.5 rounded
    assert_eq!(p.rearm_ticks, 250);
}

#[test]
fn settle_then_direction_conflict_fades_linearly_and_reestimates() {
    let p = RoleParams {
        fade_ticks: 4,
        rearm_ticks: 3,
    };
    let (s, _) = step(RoleState::START, with(None, true, false), p);
    assert_eq!((s.role, s.has_target, scale(&s, p)), (Role::Proactive, true, 1.0));
    let (mut s, clear) = step(s, with(Some(Vote::Direction), false, false), p);
    assert!(clear, "a CD clears the estimate");
    assert_eq!((s.role, s.has_target, s.armed), (Role::Follower, false, true));
    // s falls 1 → 0 linearly over the fade: 1, 3/4, 2/4, 1/4, 0.
    let mut seen = vec![scale(&s, p)];
    for _ in 0..5 {
        s = step(s, QUIET, p).0;
        seen.push(scale(&s, p));
    }
    assert_eq!(seen, vec![1.0, 0.75, 0.5, 0.25, 0.0, 0.0]);
    // Armed: a settled estimate makes it proactive again.
    assert_eq!(step(s, with(None, true, false), p).0.role, Role::Proactive);
}

#[test]
fn a_parking_conflict_waits_for_stillness_before_reestimating() {
    let p = RoleParams {
        fade_ticks: 2,
        rearm_ticks: 3,
    };
    let (s, _) = step(RoleState::START, with(None, true, false), p);
    let (mut s, _) = step(s, with(Some(Vote::Parking), false, false), p);
    assert!(!s.armed);
    // Settled but moving: stays follower. Two still ticks, one moving tick: the count restarts.
    for i in [
        with(None, true, false),
        with(None, true, true),
        with(None, true, true),
        with(None, true, false),
    ] {
        s = step(s, i, p).0;
        assert_eq!(s.role, Role::Follower);
    }
    for _ in 0..2 {
        s = step(s, with(None, true, true), p).0;
        assert!(!s.armed);
    }
    let (s2, clear) = step(s, with(None, true, true), p);
    assert!(
        s2.armed && clear,
        "third consecutive still tick re-arms and clears the estimate"
    );
    assert_eq!(s2.role, Role::Follower, "not on the re-arm tick itself");
    assert_eq!(step(s2, with(None, true, false), p).0.role, Role::Proactive);
}

#[test]
fn the_model_check_of_the_papers_timers_completes_and_holds() {
    let r = check_roles(RoleParams::at_rate(0.5, 125.0), None, 2);
    assert!(r.complete, "{r:?}");
    assert!(r.passed(), "{:#?}", r.properties);
    assert_eq!(r.properties.len(), 9);
    // Reachability witnesses exist: the re-arm needs at least 250 still ticks after the CP.
    let rearm = r.properties.iter().find(|p| p.name == "re-armed after a CP").unwrap();
    assert!(rearm.path.as_ref().unwrap().len() > 250);
    assert!(r.states > 250 * 63, "{} states", r.states);
}

/// A machine that forgets to disarm estimation on CP.
fn no_disarm(s: RoleState, i: RoleInputs, p: RoleParams) -> (RoleState, bool) {
    let (mut n, c) = step(s, i, p);
    if i.vote == Some(Vote::Parking) {
        n.armed = true;
    }
    (n, c)
}

/// A machine that ignores conflicts while its fade is still running.
fn sticky(s: RoleState, i: RoleInputs, p: RoleParams) -> (RoleState, bool) {
    if s.role == Role::Proactive && i.vote == Some(Vote::Direction) && s.fade_left == 0 && s.still_for == 0 && i.still {
        return (s, false);
    }
    step(s, i, p)
}

/// A machine that goes proactive without taking the target.
fn targetless(s: RoleState, i: RoleInputs, p: RoleParams) -> (RoleState, bool) {
    let (mut n, c) = step(s, i, p);
    if n.role == Role::Proactive && i.still {
        n.has_target = false;
    }
    (n, c)
}

#[test]
fn broken_machines_are_caught_with_a_path() {
    let p = RoleParams {
        fade_ticks: 5,
        rearm_ticks: 6,
    };
    for (step, broken) in [
        (
            no_disarm as fn(_, _, _) -> _,
            "not proactive before the re-arm after a CP vote",
        ),
        (sticky, "follower within N ticks of a CD or CP vote"),
        (targetless, "never proactive without a target"),
    ] {
        let r = check_model(
            RoleModel {
                params: p,
                step,
                latency_ticks: 0,
            },
            None,
            1,
        );
        let prop = r.properties.iter().find(|q| q.name == broken).unwrap();
        assert!(!prop.holds, "{broken} should fail");
        assert!(!prop.path.as_ref().unwrap().is_empty());
    }
}
