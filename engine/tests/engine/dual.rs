//! `mobile-2x7`: the base and two arms holding one grasp bar, against symmetry, statics and
//! a commanded motion.

use dyad_engine::math::{Pose, V3};
use dyad_engine::robots::dual::{HANDS, MODEL};
use dyad_engine::robots::urdf::{BUILTIN, Chain};
use dyad_engine::robots::{DualArm, Robot};

const G: V3 = V3::new(0.0, 0.0, -9.81);
const DT: f64 = 0.001;

fn text() -> &'static str {
    BUILTIN.iter().find(|(n, _)| *n == MODEL).unwrap().1
}

fn robot(grasp: V3) -> DualArm {
    DualArm::new(text(), Pose::IDENTITY, grasp, G, DT).unwrap()
}

/// The two hands from the robot's joint positions by each chain's own forward kinematics.
fn hands(r: &DualArm) -> [V3; 2] {
    let q = &r.joints().unwrap().q;
    [0, 1].map(|s| {
        let chain = Chain::from_urdf(text(), Some(HANDS[s])).unwrap();
        let mine: Vec<f64> = (0..10)
            .map(|k| if k < 3 { q[k] } else { q[3 + 7 * s + (k - 3)] })
            .collect();
        let t = chain.fk(&mine).unwrap().translation.vector;
        V3::new(t.x, t.y, t.z)
    })
}

/// Inverse kinematics puts the bar's midpoint at the grasp, the hands level across it, and
/// the multibody (its generalised coordinates in the robot's joint order) where the chains'
/// forward kinematics say.
#[test]
fn starts_with_the_bar_at_the_grasp_between_the_hands() {
    let grasp = V3::new(0.6, 0.0, 0.6);
    let r = robot(grasp);
    let [l, rr] = hands(&r);
    assert!((r.ee().0 - grasp).length() < 1e-6, "{:?}", r.ee().0);
    assert!(((l + rr) * 0.5 - grasp).length() < 1e-6);
    assert!((l - rr - V3::new(0.0, 0.44, 0.0)).length() < 1e-6, "{l:?} {rr:?}");
    assert!(r.loop_gap() < 1e-9);
    // The base has not moved; the arms mirror each other across the base's x–z plane: J1,
    // J3, J5 opposite, J2, J4, J6 equal (not J7: both flanges hold the same orientation,
    // which is not a mirror image).
    let q = &r.joints().unwrap().q;
    assert_eq!(&q[..3], &[0.0, 0.0, 0.0]);
    for i in 0..6 {
        let (a, b) = (q[3 + i], q[10 + i]);
        let want = if i % 2 == 0 { -a } else { a };
        assert!((b - want).abs() < 1e-6, "J{}: {a} {b}", i + 1);
    }
}

/// Holding 2.5 kg still for a second: the bar stays within a millimetre, the loop joint
/// stays closed, and the statics come out as they must — a vertical load asks nothing of
/// the base's horizontal axes or its vertical turning axis, and the mirrored arms carry it
/// with mirrored torques.
#[test]
fn holds_a_payload_still() {
    let grasp = V3::new(0.6, 0.0, 0.6);
    let mut r = robot(grasp);
    let weight = V3::new(0.0, 0.0, -2.5 * 9.81);
    for _ in 0..1000 {
        r.load(weight, V3::ZERO);
        r.track(V3::ZERO, DT);
    }
    assert!((r.ee().0 - grasp).length() < 1e-3, "{:?}", r.ee().0);
    assert!(r.loop_gap() < 1e-4, "{}", r.loop_gap());
    let tau = &r.joints().unwrap().tau;
    assert!(
        tau[0].abs() < 1.0 && tau[1].abs() < 1.0 && tau[2].abs() < 0.5,
        "{:?}",
        &tau[..3]
    );
    for i in 0..6 {
        let (a, b) = (tau[3 + i], tau[10 + i]);
        let want = if i % 2 == 0 { -a } else { a };
        assert!((b - want).abs() < 0.05 * a.abs().max(1.0), "J{}: {a} {b}", i + 1);
    }
    // The shoulders (J2) carry the payload's and the forearms' weight: tens of N·m each.
    assert!(tau[4].abs() > 5.0, "{}", tau[4]);
    assert!(!r.limited());
}

/// A long sideways motion is taken up by the base: the bar follows the command within a
/// centimetre, the base travels with it, and the arms stay near the posture they started
/// in.
#[test]
fn the_base_takes_up_a_long_motion() {
    let grasp = V3::new(0.6, 0.0, 0.6);
    let mut r = robot(grasp);
    let q0 = r.joints().unwrap().q.clone();
    for _ in 0..4000 {
        r.track(V3::new(0.0, 0.15, 0.0), DT);
    }
    let p = r.ee().0;
    assert!((p - (grasp + V3::new(0.0, 0.6, 0.0))).length() < 0.01, "{p:?}");
    let q = &r.joints().unwrap().q;
    assert!(q[1] > 0.5, "base y {}", q[1]);
    let posture = (3..17).map(|i| (q[i] - q0[i]).abs()).fold(0.0, f64::max);
    assert!(posture < 0.2, "{posture}");
    assert!(r.loop_gap() < 1e-3, "{}", r.loop_gap());
    let [l, rr] = hands(&r);
    assert!(((l + rr) * 0.5 - p).length() < 1e-3);
}

/// The names `/robot/joint_states` carries: the base's three, then each arm's seven.
#[test]
fn joints_are_named_base_then_left_then_right() {
    let names = dyad_engine::robots::joint_names(&dyad_dsl::model::RobotModel::Arm(MODEL));
    assert_eq!(names.len(), 17);
    assert_eq!(&names[..4], ["base_x", "base_y", "base_yaw", "left_joint1"]);
    assert_eq!(names[10], "right_joint1");
    assert_eq!(names[16], "right_joint7");
}
