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
    assert!(r.contains("is a character device, not a regular file"), "{r}");
}

/// A copy of the shipped elbow6 package (`scenarios/robots/elbow6_description`) under a
/// workspace `ws/src/`, and `s.yaml` beside `ws/` naming its URDF.
fn package(tag: &str) -> (PathBuf, PathBuf) {
    let d = std::env::temp_dir().join(format!("dyad-mesh-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let pkg = d.join("ws/src/elbow6_description");
    let from = repo().join("scenarios/robots/elbow6_description");
    for sub in ["urdf", "meshes"] {
        std::fs::create_dir_all(pkg.join(sub)).unwrap();
        for f in std::fs::read_dir(from.join(sub)).unwrap() {
            let f = f.unwrap().path();
            std::fs::copy(&f, pkg.join(sub).join(f.file_name().unwrap())).unwrap();
        }
    }
    let s = base().replace(
        "model: cartesian",
        "model: { urdf: ws/src/elbow6_description/urdf/elbow6.urdf, ee_link: tcp }",
    );
    std::fs::write(d.join("s.yaml"), s).unwrap();
    (d, pkg)
}

#[test]
fn package_uris_resolve_from_the_urdf_s_folder_and_the_meshes_travel_with_the_instance() {
    let (d, pkg) = package("ok");
    let s = load_file(&d.join("s.yaml")).unwrap().scenario;
    let u = urdf(&s.robot.model).clone();
    let names: Vec<&str> = u.meshes.iter().map(|m| m.uri.as_str()).collect();
    assert_eq!(
        names,
        [
            "package://elbow6_description/meshes/base.stl",
            "package://elbow6_description/meshes/upper_arm.stl",
            "package://elbow6_description/meshes/forearm.stl",
            "package://elbow6_description/meshes/wrist_roll.stl",
            "package://elbow6_description/meshes/wrist_flange.obj",
        ]
    );
    for m in &u.meshes {
        let file = pkg.join("meshes").join(m.uri.rsplit('/').next().unwrap());
        assert_eq!(std::fs::canonicalize(&file).unwrap(), std::path::Path::new(&m.path));
        assert_eq!(&*m.bytes, std::fs::read(&file).unwrap().as_slice());
        // Every vertex of elbow6's meshes lies on its primitive: at most 0.20 m from the axis
        // and 0.33 m along it (the upper arm's capsule: 0.2 + 0.05 m half-length, 5 cm radius).
        assert!(m.points.len() >= 24, "{}: {} vertices", m.uri, m.points.len());
        assert!(
            m.points
                .iter()
                .all(|p| p[0].hypot(p[1]) <= 0.0800001 && p[2].abs() <= 0.2500001)
        );
    }
    // Cloned into a folder of another name, the package is found by its package.xml.
    let renamed = d.join("elsewhere/elbow6-main");
    std::fs::create_dir_all(renamed.join("urdf")).unwrap();
    std::fs::copy(
        repo().join("scenarios/robots/elbow6_description/package.xml"),
        renamed.join("package.xml"),
    )
    .unwrap();
    assert_eq!(
        dyad_dsl::mesh::resolve(
            "package://elbow6_description/meshes/base.stl",
            &renamed.join("urdf/x.urdf")
        )
        .unwrap(),
        std::fs::canonicalize(&renamed).unwrap().join("meshes/base.stl")
    );
    // Another package of the same workspace finds it as its `src/` sibling.
    let other = d.join("ws/src/other_robot/urdf/other.urdf");
    assert_eq!(
        dyad_dsl::mesh::resolve("package://elbow6_description/meshes/base.stl", &other).unwrap(),
        d.join("ws/src/elbow6_description/meshes/base.stl")
    );
    // The instance names each mesh's hash; read back from disk it equals the original, and
    // with the files gone it loads from the bytes a trace carries.
    let yaml = s.nominal().to_yaml();
    assert!(
        yaml.contains("mesh_sha256") && yaml.contains(&u.meshes[0].sha256),
        "{yaml}"
    );
    assert_eq!(
        load_str("instance.yaml", &yaml).unwrap().scenario.nominal(),
        s.nominal()
    );
    let carried: std::collections::BTreeMap<String, Vec<u8>> =
        u.meshes.iter().map(|m| (m.uri.clone(), m.bytes.to_vec())).collect();
    std::fs::remove_dir_all(&pkg).unwrap();
    assert!(load_str("instance.yaml", &yaml).is_err(), "the package is gone");
    let given = dyad_dsl::load::load_str_with_files("instance.yaml", &yaml, Some(&u.text), &carried).unwrap();
    assert_eq!(given.scenario.nominal(), s.nominal());
    // A trace without one of them is refused, naming the mesh.
    let mut short = carried.clone();
    short.remove("package://elbow6_description/meshes/forearm.stl");
    let e = dyad_dsl::load::load_str_with_files("instance.yaml", &yaml, Some(&u.text), &short).unwrap_err();
    let r = e.render(false);
    assert!(
        r.contains("`forearm`") && r.contains("forearm.stl") && r.contains("no copy"),
        "{r}"
    );
}

#[test]
fn a_missing_damaged_or_changed_mesh_names_the_link_the_file_and_the_fix() {
    // The mesh file is gone.
    let (d, pkg) = package("gone");
    std::fs::remove_file(pkg.join("meshes/forearm.stl")).unwrap();
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Io, "{r}");
    assert!(
        r.contains("link `forearm`") && r.contains("meshes/forearm.stl") && r.contains("does not exist"),
        "{r}"
    );
    assert!(e.locations()[0].contains("s.yaml:"), "{:?}", e.locations());

    // No folder of the package anywhere above the URDF.
    let (d, pkg) = package("nopkg");
    let text = std::fs::read_to_string(pkg.join("urdf/elbow6.urdf")).unwrap();
    std::fs::write(
        pkg.join("urdf/elbow6.urdf"),
        text.replace("package://elbow6_description/", "package://elbow7_description/"),
    )
    .unwrap();
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::Io, "{r}");
    assert!(
        r.contains("no folder of package `elbow7_description`") && r.contains("ROS_PACKAGE_PATH"),
        "{r}"
    );

    // A binary STL cut short: the header promises more triangles than the file holds.
    let (d, pkg) = package("cut");
    let f = pkg.join("meshes/upper_arm.stl");
    let bytes = std::fs::read(&f).unwrap();
    std::fs::write(&f, &bytes[..bytes.len() / 2]).unwrap();
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::BadUrdf, "{r}");
    assert!(
        r.contains("link `upper_arm`") && r.contains("not a whole STL file"),
        "{r}"
    );

    // A COLLADA file, as ROS visuals often are: refused with the fix.
    let (d, pkg) = package("dae");
    std::fs::write(pkg.join("meshes/base.dae"), "<COLLADA/>").unwrap();
    let text = std::fs::read_to_string(pkg.join("urdf/elbow6.urdf")).unwrap();
    std::fs::write(
        pkg.join("urdf/elbow6.urdf"),
        text.replace("meshes/base.stl", "meshes/base.dae"),
    )
    .unwrap();
    let e = load_file(&d.join("s.yaml")).unwrap_err();
    let r = e.render(false);
    assert!(
        r.contains("link `base_link`") && r.contains("export this collision mesh as STL or OBJ"),
        "{r}"
    );

    // A mesh changed after the instance was saved.
    let (d, pkg) = package("changed");
    let s = load_file(&d.join("s.yaml")).unwrap().scenario;
    let yaml = s.nominal().to_yaml();
    let f = pkg.join("meshes/wrist_flange.obj");
    let mut text = std::fs::read_to_string(&f).unwrap();
    text.push_str("# edited\n");
    std::fs::write(&f, text).unwrap();
    let e = load_str("instance.yaml", &yaml).unwrap_err();
    let r = e.render(false);
    assert_eq!(e.diagnostics[0].kind, ErrorKind::BadUrdf, "{r}");
    assert!(
        r.contains("wrist_flange.obj") && r.contains("changed since the instance was saved"),
        "{r}"
    );
}

#[test]
fn plain_relative_and_file_uris_resolve_too() {
    let urdf = Path::new("/robots/arm/urdf/arm.urdf");
    let r = |u: &str| dyad_dsl::mesh::resolve(u, urdf).unwrap();
    assert_eq!(r("../meshes/a.stl"), Path::new("/robots/arm/urdf/../meshes/a.stl"));
    assert_eq!(r("file:///opt/m/a.stl"), Path::new("/opt/m/a.stl"));
    assert_eq!(r("/opt/m/a.stl"), Path::new("/opt/m/a.stl"));
    let e = dyad_dsl::mesh::resolve("package://only_a_name", urdf).unwrap_err();
    assert!(e.contains("package://PACKAGE/PATH"), "{e}");
}
