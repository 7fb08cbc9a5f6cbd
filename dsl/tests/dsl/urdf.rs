//! `model: { urdf: PATH, ee_link: NAME }`: the user's own robot is read when the scenario
//! is, its joints decide the per-joint signals, and every problem names the field.

use crate::util::{base, repo};
use dyad_dsl::model::RobotModel;
use dyad_dsl::{ErrorKind, load_file, load_str};
use std::path::{Path, PathBuf};

/// A folder holding `s.yaml` (the base scenario with `model` and an extra property) and
/// the shipped elbow6 URDF as `arm.urdf`.
fn folder(tag: &str, model: &str, property: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dyad-urdf-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::copy(repo().join("scenarios/robots/elbow6.urdf"), d.join("arm.urdf")).unwrap();
    let mut s = base().replace("model: cartesian", &format!("model: {model}"));
    if !property.is_empty() {
        s.push_str(&format!("  - {{ name: p, formula: \"{property}\" }}\n"));
    }
    std::fs::write(d.join("s.yaml"), s).unwrap();
    d
}

fn urdf(m: &RobotModel) -> &dyad_dsl::model::UrdfModel {
    match m {
        RobotModel::Urdf(u) => u,
        other => panic!("expected a URDF robot, got {other:?}"),
    }
}

#[test]
fn a_user_urdf_loads_with_its_joints_text_and_hash() {
    let d = folder(
        "ok",
        "{ urdf: arm.urdf, ee_link: tcp }",
        "always abs(robot.joints.tau.j6) < 15 N*m",
    );
    let s = load_file(&d.join("s.yaml")).unwrap().scenario;
    let u = urdf(&s.robot.model);
    // elbow6: six revolute joints, then two fixed ones (flange, tool) up to `tcp`.
    assert_eq!(u.motions, [dyad_dsl::model::JointMotion::Revolute; 6]);
    assert_eq!(s.robot.model.joints(), 6);
    assert_eq!(u.ee_link, "tcp");
    assert!(Path::new(&u.path).is_absolute(), "{}", u.path);
    let text = std::fs::read_to_string(d.join("arm.urdf")).unwrap();
    assert_eq!(&*u.text, text.as_str());
    // The hash as coreutils' sha256sum prints it for the file.
    let out = std::process::Command::new("sha256sum")
        .arg(d.join("arm.urdf"))
        .output()
        .unwrap();
    let want = String::from_utf8(out.stdout).unwrap();
    assert_eq!(u.sha256, want.split_whitespace().next().unwrap());
    // Up to `flange` the chain has the same six joints; up to `forearm`, three.
    let d2 = folder("forearm", "{ urdf: arm.urdf, ee_link: forearm }", "");
    assert_eq!(load_file(&d2.join("s.yaml")).unwrap().scenario.robot.model.joints(), 3);
}

#[test]
fn a_joint_the_urdf_does_not_have_is_an_unknown_signal() {
    let d = folder(
        "j7",
        "{ urdf: arm.urdf, ee_link: tcp }",
        "always abs(robot.joints.tau.j7) < 15 N*m",
    );
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    assert_eq!(e.diagnostics[0].kind, ErrorKind::UnknownSignal, "{}", e.render(false));
}

#[test]
fn an_unknown_link_a_missing_file_and_a_changed_file_name_the_field() {
    let d = folder("link", "{ urdf: arm.urdf, ee_link: tpc }", "");
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::UnknownVariant, "{r}");
    assert!(r.contains("no link named `tpc`") && r.contains("tcp"), "{r}");
    // Line 13, column 39: the `tpc` itself.
    assert!(e.locations()[0].ends_with("s.yaml:13:39"), "{:?}", e.locations());

    let d = folder("missing", "{ urdf: nowhere.urdf, ee_link: tcp }", "");
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Io, "{r}");
    assert!(
        r.contains("nowhere.urdf") && r.contains("relative to the scenario file"),
        "{r}"
    );

    let wrong = "0".repeat(64);
    let d = folder(
        "sha",
        &format!("{{ urdf: arm.urdf, ee_link: tcp, sha256: \"{wrong}\" }}"),
        "",
    );
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::BadUrdf, "{r}");
    assert!(r.contains("changed since the instance was saved"), "{r}");

    std::fs::write(d.join("arm.urdf"), "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    let d2 = d.clone();
    std::fs::write(
        d2.join("s.yaml"),
        base().replace("model: cartesian", "model: { urdf: arm.urdf, ee_link: a }"),
    )
    .unwrap();
    let e = load_file(&d2.join("s.yaml")).unwrap_err();
    assert_eq!(e.diagnostics[0].kind, ErrorKind::BadUrdf, "{}", e.render(false));
}

#[test]
fn an_instance_carries_the_hash_and_replays_from_given_text() {
    let d = folder("inst", "{ urdf: arm.urdf, ee_link: tcp }", "");
    let s = load_file(&d.join("s.yaml")).unwrap().scenario;
    let yaml = s.nominal().to_yaml();
    let u = urdf(&s.robot.model).clone();
    assert!(yaml.contains(&u.sha256), "{yaml}");
    // Read back from disk (the absolute path) and from given text (a trace's attachment):
    // both equal the original instance.
    let back = load_str("instance.yaml", &yaml).unwrap().scenario;
    assert_eq!(back.nominal(), s.nominal());
    std::fs::remove_file(d.join("arm.urdf")).unwrap();
    assert!(load_str("instance.yaml", &yaml).is_err(), "the file is gone");
    let given = dyad_dsl::load::load_str_with_urdf("instance.yaml", &yaml, Some(&u.text)).unwrap();
    assert_eq!(given.scenario.nominal(), s.nominal());
    // Other text than the instance was made with is refused.
    let e = dyad_dsl::load::load_str_with_urdf("instance.yaml", &yaml, Some(&format!("{} ", u.text))).unwrap_err();
    assert_eq!(e.diagnostics[0].kind, ErrorKind::BadUrdf);
}

#[test]
fn a_relative_urdf_in_text_without_a_folder_is_refused() {
    let s = base().replace("model: cartesian", "model: { urdf: arm.urdf, ee_link: tcp }");
    let e = load_str("x.yaml", &s).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Io, "{r}");
    assert!(r.contains("give an absolute path"), "{r}");
}

#[test]
fn a_user_urdf_s_joints_are_listed_root_first_with_their_motion() {
    use dyad_dsl::model::JointMotion::{Prismatic, Revolute};
    let d = folder(
        "pr",
        "{ urdf: arm.urdf, ee_link: tip }",
        "always robot.joints.q.j1 < 0.5 m",
    );
    // A rail (prismatic) carrying a revolute joint, then a fixed tip.
    std::fs::write(
        d.join("arm.urdf"),
        r#"<robot name="rail"><link name="a"/><link name="b"/><link name="c"/><link name="tip"/>
<joint name="r" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
<joint name="s" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
<joint name="t" type="fixed"><parent link="c"/><child link="tip"/></joint></robot>"#,
    )
    .unwrap();
    let s = load_file(&d.join("s.yaml")).unwrap().scenario;
    assert_eq!(s.robot.model.joint_motions(), [Prismatic, Revolute]);
}

#[test]
fn a_device_file_as_urdf_is_refused_not_read_forever() {
    let d = folder("dev", "{ urdf: /dev/zero, ee_link: tcp }", "");
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Io, "{r}");
    assert!(r.contains("larger than"), "{r}");
}
