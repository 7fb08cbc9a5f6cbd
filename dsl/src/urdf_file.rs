//! A URDF's text turned into urdf-rs's robot, trusting nothing in it. Every URDF Dyad reads
//! — a scenario's, `dyad robot show`/`fk`'s, a trace's attachment, a built-in — is parsed
//! here and nowhere else (a tidy test holds that), so that:
//!
//! - the XML's nesting depth is measured in one linear pass before the XML parser sees the
//!   text: urdf-rs's reader recurses per element, and 25,000 nested unknown elements in a
//!   170 KB file overflowed its stack;
//! - every number is finite and of a size a robot has (a NaN in a joint's `<origin>` passed
//!   once and panicked in the potential field), checked with the element and attribute named;
//! - the structure is a tree of unique names: duplicate links or joints, a joint that is its
//!   own parent, a link with two parents (urdf-rs keeps both and the chain was re-routed
//!   silently), negative velocity or effort limits are refused;
//! - an unexpanded xacro file is called one, not "the joints form a loop".

use std::collections::BTreeMap;

/// Deepest XML nesting read. A URDF is 5 deep (`robot/link/collision/geometry/mesh`);
/// vendor files with Gazebo or ros2_control extensions reach about 8.
pub const MAX_XML_DEPTH: usize = 64;

/// Largest distance, offset or size (m): a robot is not a kilometre long.
const MAX_LENGTH_M: f64 = 1000.0;

/// Largest mass (kg) and inertia component (kg·m²).
const MAX_MASS: f64 = 1.0e6;

/// Largest joint limit, angle or scale factor: joints "without limits" are written with
/// ±1e4-ish placeholders in vendor files, and a mesh may be scaled by 1000 (mm to m) or less.
const MAX_FACTOR: f64 = 1.0e6;

/// Largest velocity or effort limit (vendors write 1e4–1e5 for "unlimited").
const MAX_RATE: f64 = 1.0e12;

/// What is wrong with a URDF's text.
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfFileError {
    /// An unexpanded xacro file.
    Xacro,
    /// Elements nested deeper than [`MAX_XML_DEPTH`].
    TooDeep {
        /// The 1-based line where the limit was passed.
        line: usize,
    },
    /// The XML parser's (urdf-rs's) message.
    Xml(String),
    /// The file defines no link.
    NoLinks,
    /// A number that is not finite or not of a robot's size.
    Number {
        /// Where: "joint `j1` origin xyz[0]".
        at: String,
        /// The value.
        value: f64,
        /// The allowed range, as text with its unit.
        range: String,
    },
    /// Two links or two joints share a name.
    Duplicate {
        /// `link` or `joint`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// A joint whose parent link is its child link.
    OwnParent {
        /// The joint.
        joint: String,
    },
    /// A link that is the child of two joints.
    TwoParents {
        /// The link.
        link: String,
        /// The two joints.
        joints: [String; 2],
    },
}

impl std::fmt::Display for UrdfFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfFileError::Xacro => write!(
                f,
                "this is a xacro file, not a URDF: expand it first (`xacro FILE.urdf.xacro > FILE.urdf`)"
            ),
            UrdfFileError::TooDeep { line } => write!(
                f,
                "the XML is nested more than {MAX_XML_DEPTH} elements deep (line {line}); a URDF is about 5 deep"
            ),
            UrdfFileError::Xml(e) => write!(f, "not a URDF robot: {e}"),
            UrdfFileError::NoLinks => write!(f, "the file defines no <link>; a URDF robot has at least one"),
            UrdfFileError::Number { at, value, range } => {
                let big_or_tiny = value.abs() >= 1e6 || (*value != 0.0 && value.abs() < 1e-4);
                let value = if big_or_tiny {
                    format!("{value:e}")
                } else {
                    format!("{value}")
                };
                write!(f, "{at} is {value}; a URDF number here must be finite and {range}")
            }
            UrdfFileError::Duplicate { kind, name } => {
                write!(f, "two {kind}s are named `{name}`; names must be unique")
            }
            UrdfFileError::OwnParent { joint } => {
                write!(f, "joint `{joint}` has the same link as its parent and its child")
            }
            UrdfFileError::TwoParents { link, joints } => write!(
                f,
                "link `{link}` is the child of two joints, `{}` and `{}`; a URDF is a tree",
                joints[0], joints[1]
            ),
        }
    }
}

impl std::error::Error for UrdfFileError {}

/// Parses and checks a URDF's text.
pub fn parse(text: &str) -> Result<urdf_rs::Robot, UrdfFileError> {
    let xacro = text.contains("xmlns:xacro") || text.contains("<xacro:");
    if let Some(line) = too_deep(text) {
        return Err(UrdfFileError::TooDeep { line });
    }
    let robot = match urdf_rs::read_from_string(text) {
        Ok(r) => r,
        Err(_) if xacro => return Err(UrdfFileError::Xacro),
        Err(e) => return Err(UrdfFileError::Xml(e.to_string())),
    };
    if robot.links.is_empty() {
        return Err(if xacro {
            UrdfFileError::Xacro
        } else {
            UrdfFileError::NoLinks
        });
    }
    numbers(&robot)?;
    structure(&robot)?;
    Ok(robot)
}

/// The line where the nesting first passes [`MAX_XML_DEPTH`], in one pass over the text:
/// comments, CDATA, processing instructions and declarations are skipped, quoted attribute
/// values may hold `>`, and `<a/>` opens nothing.
fn too_deep(text: &str) -> Option<usize> {
    let b = text.as_bytes();
    let (mut i, mut depth) = (0, 0usize);
    let line = |i: usize| b[..i].iter().filter(|&&c| c == b'\n').count() + 1;
    let skip_to = |from: usize, end: &[u8]| {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // An opening tag: to its `>`, outside quotes.
            let (mut j, mut quote) = (i + 1, None);
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if j < b.len() && b[j - 1] != b'/' {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Some(line(i));
                }
            }
            i = j + 1;
        }
    }
    None
}

/// Checks one number against `[lo, hi]`.
fn check(at: impl FnOnce() -> String, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), UrdfFileError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        return Ok(());
    }
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(UrdfFileError::Number {
        at: at(),
        value,
        range: format!("between {lo} and {hi}{unit}"),
    })
}

fn pose(at: &str, p: &urdf_rs::Pose) -> Result<(), UrdfFileError> {
    for k in 0..3 {
        check(
            || format!("{at} origin xyz[{k}]"),
            p.xyz[k],
            -MAX_LENGTH_M,
            MAX_LENGTH_M,
            "m",
        )?;
        check(
            || format!("{at} origin rpy[{k}]"),
            p.rpy[k],
            -MAX_FACTOR,
            MAX_FACTOR,
            "rad",
        )?;
    }
    Ok(())
}

fn geometry(at: &str, g: &urdf_rs::Geometry) -> Result<(), UrdfFileError> {
    let size = |what: &str, v: f64| check(|| format!("{at} {what}"), v, 0.0, MAX_LENGTH_M, "m");
    match g {
        urdf_rs::Geometry::Box { size: s } => (0..3).try_for_each(|k| size(&format!("box size[{k}]"), s[k])),
        urdf_rs::Geometry::Cylinder { radius, length } | urdf_rs::Geometry::Capsule { radius, length } => {
            size("radius", *radius)?;
            size("length", *length)
        }
        urdf_rs::Geometry::Sphere { radius } => size("radius", *radius),
        urdf_rs::Geometry::Mesh { scale, .. } => match scale {
            Some(s) => {
                (0..3).try_for_each(|k| check(|| format!("{at} mesh scale[{k}]"), s[k], -MAX_FACTOR, MAX_FACTOR, ""))
            }
            None => Ok(()),
        },
    }
}

/// Every number urdf-rs read, checked.
fn numbers(robot: &urdf_rs::Robot) -> Result<(), UrdfFileError> {
    for l in &robot.links {
        let at = format!("link `{}`", l.name);
        let i = &l.inertial;
        pose(&format!("{at} inertial"), &i.origin)?;
        check(|| format!("{at} mass"), i.mass.value, 0.0, MAX_MASS, "kg")?;
        let m = &i.inertia;
        for (k, v) in [
            ("ixx", m.ixx),
            ("ixy", m.ixy),
            ("ixz", m.ixz),
            ("iyy", m.iyy),
            ("iyz", m.iyz),
            ("izz", m.izz),
        ] {
            check(|| format!("{at} inertia {k}"), v, -MAX_MASS, MAX_MASS, "kg·m²")?;
        }
        for (n, c) in l.collision.iter().enumerate() {
            pose(&format!("{at} collision {n}"), &c.origin)?;
            geometry(&format!("{at} collision {n}"), &c.geometry)?;
        }
        for (n, v) in l.visual.iter().enumerate() {
            pose(&format!("{at} visual {n}"), &v.origin)?;
            geometry(&format!("{at} visual {n}"), &v.geometry)?;
        }
    }
    for j in &robot.joints {
        let at = format!("joint `{}`", j.name);
        pose(&at, &j.origin)?;
        for k in 0..3 {
            check(
                || format!("{at} axis xyz[{k}]"),
                j.axis.xyz[k],
                -MAX_FACTOR,
                MAX_FACTOR,
                "",
            )?;
        }
        let l = &j.limit;
        check(
            || format!("{at} limit lower"),
            l.lower,
            -MAX_FACTOR,
            MAX_FACTOR,
            "(rad or m)",
        )?;
        check(
            || format!("{at} limit upper"),
            l.upper,
            -MAX_FACTOR,
            MAX_FACTOR,
            "(rad or m)",
        )?;
        check(
            || format!("{at} limit velocity"),
            l.velocity,
            0.0,
            MAX_RATE,
            "(rad/s or m/s)",
        )?;
        check(|| format!("{at} limit effort"), l.effort, 0.0, MAX_RATE, "(N·m or N)")?;
        if let Some(d) = &j.dynamics {
            check(|| format!("{at} dynamics damping"), d.damping, 0.0, MAX_RATE, "")?;
            check(|| format!("{at} dynamics friction"), d.friction, 0.0, MAX_RATE, "")?;
        }
        if let Some(m) = &j.mimic {
            for (k, v) in [("multiplier", m.multiplier), ("offset", m.offset)] {
                if let Some(v) = v {
                    check(|| format!("{at} mimic {k}"), v, -MAX_FACTOR, MAX_FACTOR, "")?;
                }
            }
        }
        if let Some(s) = &j.safety_controller {
            for (k, v) in [
                ("soft_lower_limit", s.soft_lower_limit),
                ("soft_upper_limit", s.soft_upper_limit),
                ("k_position", s.k_position),
                ("k_velocity", s.k_velocity),
            ] {
                check(|| format!("{at} safety_controller {k}"), v, -MAX_RATE, MAX_RATE, "")?;
            }
        }
        if let Some(c) = &j.calibration {
            for (k, v) in [("rising", c.rising), ("falling", c.falling)] {
                if let Some(v) = v {
                    check(|| format!("{at} calibration {k}"), v, -MAX_FACTOR, MAX_FACTOR, "")?;
                }
            }
        }
    }
    Ok(())
}

/// Unique names, no joint its own parent, no link with two parents.
fn structure(robot: &urdf_rs::Robot) -> Result<(), UrdfFileError> {
    let mut links = std::collections::BTreeSet::new();
    for l in &robot.links {
        if !links.insert(l.name.as_str()) {
            return Err(UrdfFileError::Duplicate {
                kind: "link",
                name: l.name.clone(),
            });
        }
    }
    let mut joints = std::collections::BTreeSet::new();
    let mut parent_of: BTreeMap<&str, &str> = BTreeMap::new();
    for j in &robot.joints {
        if !joints.insert(j.name.as_str()) {
            return Err(UrdfFileError::Duplicate {
                kind: "joint",
                name: j.name.clone(),
            });
        }
        if j.parent.link == j.child.link {
            return Err(UrdfFileError::OwnParent { joint: j.name.clone() });
        }
        if let Some(first) = parent_of.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(UrdfFileError::TwoParents {
                link: j.child.link.clone(),
                joints: [first.to_string(), j.name.clone()],
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const ARM: &str = r#"<robot name="r">
  <link name="base"/>
  <link name="tip"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="tip"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/></joint>
</robot>"#;

    #[test]
    fn a_plain_arm_passes() {
        let r = parse(ARM).unwrap();
        assert_eq!((r.links.len(), r.joints.len()), (2, 1));
    }

    #[test]
    fn depth_is_counted_past_comments_quotes_and_empty_elements() {
        // 3 deep: robot, link, and the comment's and attribute's `<` count for nothing.
        let t = r#"<?xml version="1.0"?><!-- <a><b><c> --><robot name="a>b"><link name="x"><![CDATA[<<<]]><visual/></link></robot>"#;
        assert_eq!(too_deep(t), None);
        let deep = format!(
            "<robot>{}{}</robot>",
            "<a>".repeat(MAX_XML_DEPTH),
            "</a>".repeat(MAX_XML_DEPTH)
        );
        assert_eq!(too_deep(&deep), Some(1));
        let ok = format!("{}{}", "<a>".repeat(MAX_XML_DEPTH), "</a>".repeat(MAX_XML_DEPTH));
        assert_eq!(too_deep(&ok), None);
    }

    #[test]
    fn a_deep_file_is_refused_before_the_parser_recurses() {
        let n = 25_000;
        let t = format!(
            "<robot name=\"r\"><link name=\"a\"/>{}{}</robot>",
            "<x>".repeat(n),
            "</x>".repeat(n)
        );
        assert_eq!(parse(&t).unwrap_err(), UrdfFileError::TooDeep { line: 1 });
    }

    #[test]
    fn non_finite_and_huge_numbers_are_named() {
        for (from, to, at) in [
            ("xyz=\"0 0 0.5\"", "xyz=\"0 NaN 0.5\"", "joint `j` origin xyz[1]"),
            ("xyz=\"0 0 0.5\"", "xyz=\"0 0 1e308\"", "joint `j` origin xyz[2]"),
            ("velocity=\"1\"", "velocity=\"-1\"", "joint `j` limit velocity"),
            ("effort=\"10\"", "effort=\"inf\"", "joint `j` limit effort"),
            ("<mass value=\"1\"/>", "<mass value=\"-2\"/>", "link `tip` mass"),
        ] {
            let e = parse(&ARM.replace(from, to)).unwrap_err();
            match &e {
                UrdfFileError::Number { at: got, .. } => assert_eq!(got, at, "{e}"),
                other => panic!("{to}: {other}"),
            }
        }
    }

    #[test]
    fn the_structure_must_be_a_tree_of_unique_names() {
        let dup = ARM.replace("<link name=\"tip\">", "<link name=\"base\">");
        assert!(matches!(
            parse(&dup),
            Err(UrdfFileError::Duplicate { kind: "link", .. })
        ));
        let own = ARM.replace("<child link=\"tip\"/>", "<child link=\"base\"/>");
        assert!(matches!(parse(&own), Err(UrdfFileError::OwnParent { .. })));
        let two = ARM.replace(
            "</robot>",
            r#"<joint name="k" type="fixed"><parent link="base"/><child link="tip"/></joint></robot>"#,
        );
        assert_eq!(
            parse(&two).unwrap_err(),
            UrdfFileError::TwoParents {
                link: "tip".into(),
                joints: ["j".into(), "k".into()]
            }
        );
        let twice = ARM.replace(
            "</robot>",
            r#"<joint name="j" type="fixed"><parent link="tip"/><child link="base"/></joint></robot>"#,
        );
        assert!(matches!(
            parse(&twice),
            Err(UrdfFileError::Duplicate { kind: "joint", .. })
        ));
    }

    #[test]
    fn a_xacro_file_is_called_one() {
        let x = r#"<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r"><xacro:include filename="arm.xacro"/><xacro:arm/></robot>"#;
        assert_eq!(parse(x).unwrap_err(), UrdfFileError::Xacro);
    }
}
