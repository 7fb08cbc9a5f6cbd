//! S0's controllers in the shipped maze: the learner carried across trials, trials that are
//! pure functions of the instance, and the plan's own path checked against the obstacles.

use super::util::res;
use dyad_engine::controllers::fusion::{controller::Planner, plan};
use dyad_engine::session::Session;

fn maze(condition: &str) -> dyad_dsl::Instance {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    dyad_dsl::load_file(&root.join(format!("scenarios/maze/{condition}.yaml")))
        .unwrap()
        .scenario
        .nominal()
}

fn command_norm_max(r: &dyad_engine::RunResult) -> f64 {
    let (x, y) = (
        r.trace.column("robot.command.x").unwrap(),
        r.trace.column("robot.command.y").unwrap(),
    );
    x.iter().zip(y).map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max)
}

#[test]
fn the_learner_learns_from_assisted_trials_only_and_keeps_what_it_learned() {
    let inst = maze("thmm");
    assert_eq!((inst.trials.training, inst.trials.count), (5, 5));
    let mut s = Session::new(&inst, res());
    let mut forces = Vec::new();
    while let Some(r) = s.run_next(&mut |_, _| {}) {
        let r = r.unwrap();
        assert!(r.result.end.is_completed());
        forces.push(command_norm_max(&r.result));
        // Training trials teach nothing; each assisted trial adds one demonstration.
        let want = r.trial.index.saturating_sub(5) as usize;
        assert_eq!(s.memory().demos.len(), want, "after trial {}", r.trial.index);
        if r.trial.index == 7 {
            break;
        }
    }
    // Trials 1-5 (training) and 6 (no model yet) are unassisted; trial 7 is assisted by the
    // model trained on trial 6.
    assert!(forces[..6].iter().all(|f| *f == 0.0), "{forces:?}");
    assert!(forces[6] > 0.1, "{forces:?}");
    let m = s.memory().model.as_ref().unwrap();
    assert!(m.log_likelihood.is_finite() && m.rho.iter().all(|r| r.is_finite()));
    assert!((m.rho.iter().sum::<f64>() - 1.0).abs() < 1e-9);
}

#[test]
fn a_trial_is_the_same_whether_or_not_the_trials_before_it_were_watched() {
    let inst = maze("mcdm");
    let mut a = Session::new(&inst, res());
    let mut last = None;
    for _ in 0..7 {
        last = Some(a.run_next(&mut |_, _| {}).unwrap().unwrap());
    }
    let mut b = Session::new(&inst, res());
    b.skip_to(7).unwrap();
    let again = b.run_next(&mut |_, _| {}).unwrap().unwrap();
    let last = last.unwrap();
    assert_eq!(last.trial, again.trial);
    assert_eq!(last.result.trace.len(), again.result.trace.len());
    for name in ["object.pose.x", "robot.command.y", "robot.thmm.certainty"] {
        let (p, q) = (
            last.result.trace.column(name).unwrap(),
            again.result.trace.column(name).unwrap(),
        );
        assert!(p.iter().zip(q).all(|(x, y)| x.to_bits() == y.to_bits()), "{name}");
    }
}

#[test]
fn the_plans_own_path_is_collision_free_and_a_path_through_the_block_is_not() {
    let inst = maze("sng");
    let planned = plan::plan(&inst, [0.075, 0.40], 0.99, 0.99, res()).unwrap();
    let p = planned.plan.clone();
    let space = plan::space(&inst).unwrap();
    assert_eq!(space.radius, 0.01);
    let planner = Planner {
        plan: p.clone(),
        plan_key: planned.key.clone(),
        gain: 400.0,
        speed: 0.025,
        max_force: 20.0,
    };
    let demo = planner.simulate([0.525, 0.075], 100.0, 400.0, 1e-3);
    let end = demo.last().unwrap();
    assert!(
        (end[1] - 0.075).hypot(end[2] - 0.40) < 0.031,
        "the plan ends at {:?} after {} s",
        &end.as_slice()[1..3],
        end[0]
    );
    // S0 eq. 1 with u = K_v(ẋ_d − ẋ): the plan's cruise speed is K_v ẋ_d/(D + K_v) = 12.5 mm/s.
    let mid = &demo[demo.len() / 2];
    assert!((mid[3].hypot(mid[4]) - 0.0125).abs() < 1e-3, "{}", mid[3].hypot(mid[4]));
    let path: Vec<[f64; 2]> = demo.iter().map(|o| [o[1], o[2]]).collect();
    let c = plan::path_clearance(&inst, &path);
    assert!(c > 0.0 && c < 0.1, "{c}");
    // The plan takes the top of the block (y > 0.30 m somewhere between x 0.225 and 0.375).
    assert!(path.iter().any(|q| (0.225..0.375).contains(&q[0]) && q[1] > 0.30));
    // Two points on either side of the block: each is clear, the step between them is not.
    let through = [[0.20, 0.15], [0.40, 0.15]];
    assert!(plan::path_clearance(&inst, &through) <= 0.0);
    let one = plan::path_clearance(&inst, &through[..1]);
    assert!((one - 0.015).abs() < 1e-9, "{one}");
}

fn door(controller: Option<&str>) -> dyad_dsl::Instance {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let path = root.join("scenarios/door/board-6d.yaml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if let Some(c) = controller {
        // The same room and partner with another controller (the plan's own signals and
        // properties go with it).
        let start = text.find("    controller:\n").unwrap();
        let end = text.find("    plant:").unwrap();
        text.replace_range(start..end, &format!("    controller: {{ kind: {c} }}\n"));
        let props = text.find("properties:").unwrap();
        text.truncate(props);
        text.push_str("properties:\n  - { name: collision-free, formula: \"always clearance(object) > 0 m\" }\n");
    }
    dyad_dsl::load_str(path.to_str().unwrap(), &text)
        .unwrap()
        .scenario
        .nominal()
}

#[test]
fn the_6d_plan_tilts_the_board_through_the_door_and_stays_clear() {
    let inst = door(None);
    let r = dyad_engine::Sim::new(&inst, res()).unwrap().run();
    assert!(r.end.is_completed(), "{:?}", r.end);
    let (x, roll) = (
        r.trace.column("object.pose.x").unwrap(),
        r.trace.column("object.rpy.x").unwrap(),
    );
    let clearance = r.trace.column("clearance(object)").unwrap();
    // The 1 m side through the 0.8 m door: in the doorway (the board's centre within the
    // 0.15 m partition's faces) it must be rolled by at least acos(0.8 / 1) = 36.87°, and it is.
    let in_door: Vec<f64> = x
        .iter()
        .zip(roll)
        .filter(|(x, _)| (**x - 5.0).abs() < 0.075)
        .map(|(_, r)| r.abs().to_degrees())
        .collect();
    assert!(!in_door.is_empty(), "the board never reached the door");
    let least = in_door.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        least > (0.8f64).acos().to_degrees(),
        "rolled only {least:.1}° in the doorway"
    );
    // Level at the start and again at the goal, clear everywhere, through to the other room.
    assert!(roll[0].abs() < 1e-9);
    assert!(
        roll.last().unwrap().abs().to_degrees() < 5.0,
        "{}",
        roll.last().unwrap()
    );
    assert!(clearance.iter().all(|c| *c > 0.0));
    assert!(*x.last().unwrap() > 6.9, "ended at x = {}", x.last().unwrap());
    // The plan's own path (u_h = 0) is certified clear too.
    let pc = r.trace.column("robot.sng.path_clearance").unwrap();
    assert!(pc[0] > 0.0, "{}", pc[0]);
}

#[test]
fn without_the_plan_the_partner_drives_the_level_board_into_the_door_frame() {
    // The tilt is the plan's: the same partner with a passive robot hits the jamb.
    let inst = door(Some("passive"));
    let r = dyad_engine::Sim::new(&inst, res()).unwrap().run();
    let clearance = r.trace.column("clearance(object)").unwrap();
    let x = r.trace.column("object.pose.x").unwrap();
    let hit = clearance
        .iter()
        .position(|c| *c <= 0.0)
        .expect("the level board passed the door");
    // It touches when its front edge (0.25 m ahead of the centre) reaches the partition's
    // near face at x = 4.925 m.
    assert!((x[hit] - (4.925 - 0.25)).abs() < 0.01, "touched at x = {}", x[hit]);
}
