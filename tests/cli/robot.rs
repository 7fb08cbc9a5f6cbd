//! `dyad robot show` and `dyad robot fk`.

use super::util::{dyad, tmp};

#[test]
fn show_lists_joints_limits_and_masses() {
    let r = dyad(&["robot", "show", "panda", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["dof"], 7);
    assert_eq!(j["ee_link"], "flange");
    assert_eq!(j["joints"][3]["upper"], -0.0698);
    assert_eq!(j["joints"][6]["effort"], 12.0);
    let text = dyad(&["robot", "show", "ur5"]).stdout;
    assert!(text.contains("robot     ur5 (6 DoF, 21.049 kg)"), "{text}");
    // The collision primitives robot.clearance measures: the UR5's upper arm is a 5 cm
    // capsule as long as a2 (0.425 m).
    assert!(
        text.contains("collision link2          capsule  radius 0.0500 m, length 0.4250 m"),
        "{text}"
    );
    assert!(
        text.contains("robot.clearance measures the links after `link1`"),
        "{text}"
    );
    let j: serde_json::Value = serde_json::from_str(&dyad(&["robot", "show", "ur5", "--json"]).stdout).unwrap();
    assert_eq!(j["collisions"][2]["link"], "link2");
    assert_eq!(j["collisions"][2]["shapes"][0]["kind"], "capsule");
    assert_eq!(j["collisions"][2]["shapes"][0]["length_m"], 0.425);
}

#[test]
fn fk_prints_the_flange_pose() {
    // UR5 at zero: x = a2 + a3, y = −(d4 + d6), z = d1 − d5, flange rotated +90° about x.
    let r = dyad(&["robot", "fk", "ur5", "--q", "0,0,0,0,0,0"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Vec<f64> = r.stdout.split_whitespace().map(|s| s.parse().unwrap()).collect();
    let want = [-0.81725, -0.19145, -0.005491, 0.5f64.sqrt(), 0.5f64.sqrt(), 0.0, 0.0];
    assert!(v.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12), "{v:?}");
    // A user URDF: two prismatic axes (a planar haptic device); the flange follows q exactly.
    let d = tmp("robot-urdf");
    let f = d.join("xy.urdf");
    std::fs::write(
        &f,
        "<robot name='xy'><link name='base'/><link name='cart'/><link name='handle'/>\
         <joint name='x' type='prismatic'><parent link='base'/><child link='cart'/><axis xyz='1 0 0'/>\
         <limit lower='-0.2' upper='0.2' velocity='1' effort='100'/></joint>\
         <joint name='y' type='prismatic'><parent link='cart'/><child link='handle'/><axis xyz='0 1 0'/>\
         <origin xyz='0 0 0.1'/><limit lower='-0.2' upper='0.2' velocity='1' effort='100'/></joint></robot>",
    )
    .unwrap();
    let r = dyad(&["robot", "fk", f.to_str().unwrap(), "--q", "0.05,-0.1", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["position_m"], serde_json::json!([0.05, -0.1, 0.1]));
    // Outside the limits: computed, with a warning naming the joint.
    let r = dyad(&["robot", "fk", f.to_str().unwrap(), "--q", "0.5,0"]);
    assert_eq!(r.code, 0);
    assert!(
        r.stderr.contains("x = 0.5 is outside its limits [-0.2, 0.2]"),
        "{}",
        r.stderr
    );
}

#[test]
fn bad_models_and_positions_exit_2_with_the_fix() {
    let r = dyad(&["robot", "fk", "ur10", "--q", "0"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr
            .contains("built-in models are mobile-2x7, panda, thrusttube-2dof, ur5, ur5e, wam, telepresence"),
        "{}",
        r.stderr
    );
    let r = dyad(&["robot", "fk", "wam", "--q", "0,0,0"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("7 joints but 3 positions"), "{}", r.stderr);
    let d = tmp("robot-bad");
    let f = d.join("broken.urdf");
    std::fs::write(&f, "<robot name='b'><link name='a'/><link name='b'/></robot>").unwrap();
    let r = dyad(&["robot", "show", f.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("2 root links"), "{}", r.stderr);
    // A missing file is named.
    let missing = d.join("nowhere.urdf");
    let r = dyad(&["robot", "show", missing.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("cannot read") && r.stderr.contains("nowhere.urdf"),
        "{}",
        r.stderr
    );
}

/// `telepresence` has no URDF: `show` gives the base's parameters, `fk` refuses with the
/// reason, and a base that cannot face the grasp is refused before the run.
#[test]
fn telepresence_is_a_base_without_joints() {
    let r = dyad(&["robot", "show", "telepresence", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["dof"], 0);
    assert_eq!(j["track_m"], 0.4);
    assert_eq!(j["handle_ahead_m"], 0.3);
    let r = dyad(&["robot", "fk", "telepresence", "--q", "0"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("has no joints"), "{}", r.stderr);
    // The base straight below the handle: no direction to face.
    let dir = tmp("telepresence-base");
    let text = std::fs::read_to_string(super::util::repo().join("scenarios/robots/telepresence-tray.yaml"))
        .unwrap()
        .replace("base: [-1.0 m, 0, 0]", "base: [-0.25 m, 0, 0]");
    let f = dir.join("below.yaml");
    std::fs::write(&f, text).unwrap();
    let r = dyad(&["run", f.to_str().unwrap()]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    assert!(r.stderr.contains("put the base behind the grasp"), "{}", r.stderr);
    assert!(r.stderr.contains("below.yaml"), "{}", r.stderr);
}

/// `mobile-2x7` has two end effectors: `show` and `fk` take one arm's chain (the base's
/// three joints, then the arm's seven) by `--ee-link`.
#[test]
fn the_dual_arm_platform_is_shown_one_arm_at_a_time() {
    let r = dyad(&["robot", "show", "mobile-2x7"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("left_flange, right_flange") && r.stderr.contains("--ee-link"),
        "{}",
        r.stderr
    );
    let j: serde_json::Value =
        serde_json::from_str(&dyad(&["robot", "show", "mobile-2x7", "--ee-link", "left_flange", "--json"]).stdout)
            .unwrap();
    assert_eq!(j["dof"], 10);
    assert_eq!(j["joints"][0]["name"], "base_x");
    // All joints at zero: the right mount (0.2, −0.22, 0.42) m, then the Panda's zero pose —
    // x = a4 + a5 + a7 = 0.088 m, z = d1 + d3 + d5 − d_flange = 0.926 m, the flange turned
    // half a turn about x (pointing down). (J4 = 0 is outside its range: a warning.)
    let r = dyad(&[
        "robot",
        "fk",
        "mobile-2x7",
        "--ee-link",
        "right_flange",
        "--q",
        "0,0,0,0,0,0,0,0,0,0",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Vec<f64> = r.stdout.split_whitespace().map(|s| s.parse().unwrap()).collect();
    let want = [0.288, -0.22, 1.346, 0.0, 1.0, 0.0, 0.0];
    assert!(v.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12), "{v:?}");
}

/// A URDF with mesh collisions: `robot show` finds its meshes through `package://` and lists
/// each as the extent of its convex hull — for elbow6's upper arm, a tessellated 5 cm
/// capsule 0.40 m long, 0.10 × 0.10 × 0.50 m; a missing mesh exits 2 naming link and file.
#[test]
fn show_measures_mesh_collisions_as_their_hulls() {
    let repo = super::util::repo();
    let urdf = repo.join("scenarios/robots/elbow6_description/urdf/elbow6.urdf");
    let r = dyad(&["robot", "show", urdf.to_str().unwrap(), "--ee-link", "tcp", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let upper = &j["collisions"][2];
    assert_eq!(upper["link"], "upper_arm");
    assert_eq!(upper["shapes"][0]["kind"], "hull");
    for (axis, want) in [("x_m", 0.10), ("y_m", 0.10), ("z_m", 0.50)] {
        let got = upper["shapes"][0][axis].as_f64().unwrap();
        assert!((got - want).abs() < 1e-6, "{axis}: {got}");
    }
    let d = tmp("robot-mesh");
    let pkg = d.join("elbow6_description");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::copy(&urdf, pkg.join("urdf/elbow6.urdf")).unwrap();
    let r = dyad(&[
        "robot",
        "show",
        pkg.join("urdf/elbow6.urdf").to_str().unwrap(),
        "--ee-link",
        "tcp",
    ]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stderr.contains("link `base_link`") && r.stderr.contains("meshes/base.stl"),
        "{}",
        r.stderr
    );
}
