//! The articulated arm against hand-computed statics, a commanded circle, a joint limit and
//! itself run twice.

use dyad_engine::math::{Pose, V3};
use dyad_engine::robots::urdf::Chain;
use dyad_engine::robots::{Arm, Robot};
use std::f64::consts::PI;

const G: V3 = V3::new(0.0, 0.0, -9.81);
const DT: f64 = 0.001;

fn builtin(name: &str, ee: V3) -> Arm {
    let chain = Chain::builtin(name).unwrap().unwrap();
    let home = chain.home();
    Arm::new(chain, Pose::IDENTITY, &home, ee, G, DT).unwrap()
}

/// Two links pitching about +y: link 1 is 0.5 m with 2 kg at 0.25 m, link 2 carries 1 kg at
/// 0.2 m and ends at the flange 0.4 m further (collision: a 5 cm cylinder along link 1, a
/// 5 cm capsule along link 2 from x = 0.5 to 0.9 m when straight); joint 1 is limited to
/// ±`limit` rad.
fn two_link(limit: f64) -> Chain {
    let text = format!(
        r#"<robot name="two-link">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0.25 0 0"/><mass value="2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/></inertial>
    <collision><origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.5"/></geometry></collision></link>
  <link name="l2"><inertial><origin xyz="0.2 0 0"/><mass value="1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.05" length="0.4"/></geometry></collision></link>
  <link name="flange"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/><limit lower="-{limit}" upper="{limit}" velocity="3" effort="200"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="3" effort="200"/></joint>
  <joint name="fj" type="fixed"><parent link="l2"/><child link="flange"/><origin xyz="0.4 0 0"/></joint>
</robot>"#
    );
    Chain::from_urdf(&text, None).unwrap()
}

/// The two-link arm held straight out along +x, its flange at (0.9, 0, 0).
fn straight_out(limit: f64) -> Arm {
    Arm::new(
        two_link(limit),
        Pose::IDENTITY,
        &[0.0, 0.0],
        V3::new(0.9, 0.0, 0.0),
        G,
        DT,
    )
    .unwrap()
}

/// Holding the two-link arm straight out with a 0.5 kg payload at the flange, the motors
/// apply the gravity torques computed by hand: τ₁ = −g (2·0.25 + 1·0.7 + 0.5·0.9),
/// τ₂ = −g (1·0.2 + 0.5·0.4) (about +y, which gravity along −z turns positive), and rapier's
/// multibody under those torques holds still.
#[test]
fn two_link_gravity_torques_hold_a_payload() {
    let mut a = straight_out(1.5);
    let start = a.ee().0;
    for _ in 0..1000 {
        a.load(V3::new(0.0, 0.0, -0.5 * 9.81), V3::ZERO);
        a.track(V3::ZERO, DT);
    }
    let tau = &a.joints().unwrap().tau;
    let want = [-9.81 * (0.5 + 0.7 + 0.45), -9.81 * (0.2 + 0.2)];
    assert!((tau[0] - want[0]).abs() < 1e-3, "τ₁ {} against {}", tau[0], want[0]);
    assert!((tau[1] - want[1]).abs() < 1e-3, "τ₂ {} against {}", tau[1], want[1]);
    assert!(
        (a.ee().0 - start).length() < 1e-4,
        "sagged {} m",
        (a.ee().0 - start).length()
    );
}

/// A commanded 5 cm circle at 0.5 Hz (0.16 m/s) in the horizontal plane is followed within
/// 2 mm (after the first 0.2 s) by the UR5, the Panda and the WAM; measured: 0.30, 0.24 and
/// 1.0 mm (the WAM's lag is the velocity loop's T_v on its heavier forearm).
#[test]
fn arms_follow_a_commanded_circle() {
    for (name, ee) in [
        ("ur5", V3::new(0.4, 0.1, 0.3)),
        ("panda", V3::new(0.5, 0.0, 0.3)),
        ("wam", V3::new(0.5, 0.0, 0.1)),
        // The planar device: its handle's plane is its base's z = 0.
        ("thrusttube-2dof", V3::new(0.1, -0.05, 0.0)),
    ] {
        let mut a = builtin(name, ee);
        let x0 = a.ee().0;
        assert!(
            (x0 - ee).length() < 1e-6,
            "{name} starts {} m from its grasp",
            (x0 - ee).length()
        );
        let w = 2.0 * PI * 0.5;
        let mut worst: f64 = 0.0;
        for k in 0..2000 {
            let t = k as f64 * DT;
            a.track(V3::new(-0.05 * w * (w * t).sin(), 0.05 * w * (w * t).cos(), 0.0), DT);
            let t1 = t + DT;
            let want = x0 + V3::new(0.05 * ((w * t1).cos() - 1.0), 0.05 * (w * t1).sin(), 0.0);
            if k >= 200 {
                worst = worst.max((a.ee().0 - want).length());
            }
        }
        assert!(worst < 2e-3, "{name} strayed {worst} m from the circle");
        assert!(a.margin() > 0.0 && !a.limited(), "{name} hit a limit");
    }
}

/// Driving the two-link arm's flange up past joint 1's limit (±0.5 rad) stops the joint at
/// the limit and reports it: `limited` and a margin of 0.
#[test]
fn commanding_past_a_joint_limit_saturates_and_reports() {
    let mut a = straight_out(0.5);
    let mut saw_limit = false;
    for _ in 0..4000 {
        // Straight down in z: joint 1 pitches positive about +y until its limit.
        a.track(V3::new(0.0, 0.0, -0.3), DT);
        saw_limit |= a.limited();
    }
    let q1 = a.joints().unwrap().q[0];
    assert!(q1 <= 0.5 + 1e-3 && q1 > 0.5 - 1e-2, "joint 1 at {q1} rad");
    assert!(saw_limit && a.limited(), "the limit was not reported");
    assert!(a.margin() < 1e-2, "margin {}", a.margin());
}

/// A flange that cannot be reached is a setup error naming the robot and the fix.
#[test]
fn an_unreachable_grasp_is_refused() {
    let chain = Chain::builtin("ur5").unwrap().unwrap();
    let home = chain.home();
    let e = Arm::new(chain, Pose::IDENTITY, &home, V3::new(2.0, 0.0, 0.3), G, DT)
        .err()
        .unwrap();
    let e = e.to_string();
    assert!(
        e.contains("ur5 cannot put its end-effector link `flange`") && e.contains("move the robot's base"),
        "{e}"
    );
}

/// The same commands give the same joint trajectory, bit for bit.
#[test]
fn arm_runs_are_bit_identical() {
    let run = || {
        let mut a = builtin("ur5", V3::new(0.4, 0.1, 0.3));
        let mut bits = Vec::new();
        for k in 0..3000 {
            let t = k as f64 * DT;
            a.load(V3::new(0.0, 2.0 * t.sin(), -24.5), V3::ZERO);
            a.track(V3::new(0.1 * (3.0 * t).cos(), 0.05, 0.02 * t.sin()), DT);
            let j = a.joints().unwrap();
            bits.extend(j.q.iter().chain(&j.qd).chain(&j.tau).map(|x| x.to_bits()));
        }
        bits
    };
    assert_eq!(run(), run());
}

/// A UR5 holding the 2.5 kg box alone (the human lets go at once) reads m·g at its wrist
/// F/T sensor and the weight's moment about the grasp (τ_y = −0.15 m·g), as the cartesian
/// robot does, while its joints hold the flange within 1 mm.
#[test]
fn a_ur5_holding_the_box_reads_m_g_at_the_wrist() {
    use super::util::{col, instance, run, scenario};
    let text = scenario(
        "    reaction_delay: 0 s\n    intent:\n      - { at: 0 s, release: true }",
        "    controller: { kind: passive }",
        "",
    )
    .replace("    model: cartesian\n", "    model: ur5\n    base: [-0.2 m, 0, 0]\n");
    let r = run(&instance(&text));
    assert!(r.end.is_completed());
    let (m, g) = (2.5, 9.81);
    let (fz, fx, ty) = (
        col(&r, "robot.wrench.force.z"),
        col(&r, "robot.wrench.force.x"),
        col(&r, "robot.wrench.torque.y"),
    );
    for k in (300..r.trace.len()).step_by(97) {
        assert!((fz[k] - m * g).abs() < 0.01 * m * g, "tick {k}: {}", fz[k]);
        assert!(fx[k].abs() < 0.01 * m * g, "tick {k}: {}", fx[k]);
    }
    let last = r.trace.len() - 1;
    assert!((ty[last] + 0.15 * m * g).abs() < 0.02 * 0.15 * m * g, "{}", ty[last]);
    let z = col(&r, "robot.ee.pose.z");
    assert!((z[last] - z[0]).abs() < 1e-3, "the flange sank {} m", z[0] - z[last]);
    // The shoulder carries the box and the arm: a torque, well inside its 150 N·m.
    let shoulder = col(&r, "robot.joints.tau.j2");
    assert!(
        shoulder[last].abs() > 1.0 && shoulder[last].abs() < 150.0,
        "{}",
        shoulder[last]
    );
}

/// The planar 2-DoF device: its prismatic axes carry no weight (the frame does), a
/// commanded z or turn is not fought (its rows are outside the device's reach), and a grasp
/// off its plane is refused at set-up with the reason.
#[test]
fn the_planar_device_moves_in_its_plane_only() {
    let mut a = builtin("thrusttube-2dof", V3::new(0.2, 0.1, 0.0));
    for _ in 0..500 {
        a.load(V3::new(0.0, 0.0, -50.0), V3::new(1.0, 0.0, 0.0));
        a.track(V3::new(0.0, 0.0, 0.3), DT);
    }
    let j = a.joints().unwrap();
    // The x and y axes' own masses and the load need no force to hold still: 50 N down and
    // a 1 N·m turn land on the frame.
    assert!(j.tau.iter().all(|t| t.abs() < 1e-6), "{:?}", j.tau);
    let (p, v) = a.ee();
    assert!((p - V3::new(0.2, 0.1, 0.0)).length() < 1e-9, "{p:?}");
    assert!(v.length() < 1e-9);
    // Straight along y past the 0.30 m stroke: stops at the end and says so.
    for _ in 0..1000 {
        a.track(V3::new(0.0, 0.5, 0.0), DT);
    }
    assert!(
        (a.joints().unwrap().q[1] - 0.3).abs() < 1e-3,
        "{:?}",
        a.joints().unwrap().q
    );
    assert!(a.limited() && a.margin() < 0.01);
    let chain = Chain::builtin("thrusttube-2dof").unwrap().unwrap();
    let e = Arm::new(chain, Pose::IDENTITY, &[0.0, 0.0], V3::new(0.1, 0.0, 0.05), G, DT)
        .err()
        .unwrap();
    assert!(e.to_string().contains("cannot put its end-effector link"), "{e}");
}

/// `robot.clearance` measures the links beyond the first joint's: held straight out, the
/// two-link arm's second link (a 5 cm capsule from x = 0.5 to 0.9 m) is 0.30 − 0.05 = 0.25 m
/// above a floor whose top is at z = −0.30 m and 1.00 − 0.95 = 0.05 m from a wall at
/// x = 1.00 m; a block overlapping only the first link (turning on the mount) does not count.
#[test]
fn link_clearance_is_the_distance_from_the_moving_links() {
    use rapier3d_f64::parry::{query, shape::Cuboid};
    let a = straight_out(1.5);
    let obstacle = |half: V3, at: V3| {
        move |s: &dyn rapier3d_f64::parry::shape::Shape,
              p: &Pose,
              _: &rapier3d_f64::parry::bounding_volume::Aabb,
              below: f64| {
            below.min(
                query::distance(p, s, &Pose::from_translation(at), &Cuboid::new(half))
                    .unwrap()
                    .distance,
            )
        }
    };
    let floor = obstacle(V3::new(5.0, 5.0, 0.5), V3::new(0.0, 0.0, -0.80));
    assert!((a.clearance(&floor) - 0.25).abs() < 1e-9, "{}", a.clearance(&floor));
    let wall = obstacle(V3::new(0.5, 5.0, 5.0), V3::new(1.50, 0.0, 0.0));
    assert!((a.clearance(&wall) - 0.05).abs() < 1e-9, "{}", a.clearance(&wall));
    let by_link1 = obstacle(V3::new(0.1, 0.1, 0.1), V3::new(0.25, 0.0, 0.1));
    // (It overlaps link 1's cylinder; to link 2's capsule it is 0.50 − 0.35 − 0.05 away.)
    assert!(
        (a.clearance(&by_link1) - 0.10).abs() < 1e-9,
        "{}",
        a.clearance(&by_link1)
    );
    // A cartesian robot or a chain without collision shapes has nothing to measure.
    let tt = builtin("thrusttube-2dof", V3::new(0.0, 0.0, 0.0));
    assert_eq!(tt.clearance(&floor), f64::INFINITY);
}
