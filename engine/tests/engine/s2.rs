//! S2's pieces in the loop against closed forms: the partner's press, the operational plant.

use super::util::{col, instance, run, scenario};
use dyad_engine::math::V3;
use dyad_engine::plant::OperationalPlant;

#[test]
fn the_partner_presses_toward_the_load_with_its_squeeze_and_a_squeeze_entry_changes_it() {
    let human = "    squeeze: 10 N
    intent:
      - { at: 0 s, goal: B }
      - { at: 1 s, squeeze: 30 N }";
    let inst = instance(&scenario(human, "    controller: { kind: passive }", ""));
    let r = run(&inst);
    let (fx, fy, fz) = (
        col(&r, "human.force.x"),
        col(&r, "human.force.y"),
        col(&r, "human.force.z"),
    );
    // Tick 0: the object rests on its reference, so the spring is slack and the force is the
    // press alone: 10 N from the grasp (+x of the object) toward its reference point (−x).
    assert!(
        (fx[0] + 10.0).abs() < 1e-9 && fy[0].abs() < 1e-9 && fz[0].abs() < 1e-9,
        "{} {} {}",
        fx[0],
        fy[0],
        fz[0]
    );
    // The entry at 1 s takes effect after the 0.15 s reaction: the press steps by 20 N there.
    let k = 1150;
    let step = fx[k] - fx[k - 1];
    let before = fx[k - 1] - fx[k - 2];
    assert!(
        (step - before + 20.0).abs() < 0.05,
        "step {step} (the tick before moved {before})"
    );
}

#[test]
fn the_operational_plant_integrates_the_commanded_acceleration() {
    // A unit mass under a constant 2 m/s² along x and −1 m/s² along z for 250 ticks of 1 ms:
    // v = a·t = (0.5, 0, −0.25) m/s.
    let mut p = OperationalPlant::new(1e-3);
    let mut v = V3::ZERO;
    for _ in 0..250 {
        v = p.step(V3::new(2.0, 0.0, -1.0));
    }
    assert!((v - V3::new(0.5, 0.0, -0.25)).length() < 1e-12, "{v:?}");
    p.reset(V3::new(0.1, 0.0, 0.0));
    assert_eq!(p.step(V3::ZERO), V3::new(0.1, 0.0, 0.0));
}
