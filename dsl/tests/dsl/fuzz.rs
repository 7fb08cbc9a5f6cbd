//! Nothing in the crate panics on any input: random bytes and random mutations of the
//! shipped scenarios only ever give values or diagnostics.

use super::util::shipped;
use dyad_dsl::load_str;
use proptest::prelude::*;

fn corpus() -> Vec<String> {
    let mut v: Vec<String> = shipped().iter().map(|p| std::fs::read_to_string(p).unwrap()).collect();
    v.push(dyad_dsl::DEFAULT_SCENARIO.to_string());
    v
}

/// A mutation with YAML- and grammar-significant pieces.
fn mutate(text: &str, ops: &[(usize, u8, u8)]) -> String {
    mutate_with(text, ops, YAML_PIECES)
}

/// YAML- and grammar-significant pieces.
const YAML_PIECES: &[&str] = &[
    ":", "-", " ", "\n", "\t", "[", "]", "{", "}", ",", "\"", "'", "&a", "*a", "#", "!", "|", ">", "(", ")", "N", "m",
    "s", "1e999", "nan", "-1", "0", "uniform(", "choice(", "always", "->", "<=", "..", "\u{0}", "é", "~", "?", "%",
    "@", "`",
];

/// Replaces, inserts or deletes one piece per op (position, operation, which piece).
fn mutate_with(text: &str, ops: &[(usize, u8, u8)], pieces: &[&str]) -> String {
    let mut s = text.as_bytes().to_vec();
    for &(pos, op, piece) in ops {
        if s.is_empty() {
            break;
        }
        let p = pos % s.len();
        let piece = pieces[piece as usize % pieces.len()].as_bytes();
        match op % 3 {
            0 => {
                s.splice(p..(p + 1).min(s.len()), piece.iter().copied());
            }
            1 => {
                s.splice(p..p, piece.iter().copied());
            }
            _ => {
                let end = (p + 1 + piece.len()).min(s.len());
                s.drain(p..end);
            }
        }
    }
    String::from_utf8_lossy(&s).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = load_str("fuzz.yaml", &text);
    }

    #[test]
    fn mutated_scenarios_never_panic(
        which in 0usize..32,
        ops in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 1..6),
    ) {
        let c = corpus();
        let text = mutate(&c[which % c.len()], &ops);
        match load_str("mutant.yaml", &text) {
            Ok(l) => {
                // A mutant that still validates must still round-trip.
                let inst = l.scenario.nominal();
                let back = load_str("back.yaml", &inst.to_yaml()).map(|b| b.scenario.nominal());
                prop_assert_eq!(back.ok(), Some(inst));
            }
            Err(e) => {
                prop_assert!(!e.diagnostics.is_empty());
                let _ = e.render(false);
                let _ = e.to_json();
            }
        }
    }

    #[test]
    fn random_and_damaged_meshes_never_panic(
        which in 0usize..5,
        cut in any::<usize>(),
        flips in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..8),
        noise in proptest::collection::vec(any::<u8>(), 0..300),
    ) {
        // The shipped meshes (ASCII and binary STL, OBJ), cut short and with bytes flipped,
        // and random bytes under each extension: vertices or an error, never a panic.
        let dir = super::util::repo().join("scenarios/robots/elbow6_description/meshes");
        let names = ["base.stl", "upper_arm.stl", "forearm.stl", "wrist_roll.stl", "wrist_flange.obj"];
        let mut bytes = std::fs::read(dir.join(names[which])).unwrap();
        bytes.truncate(cut % (bytes.len() + 1));
        for (at, x) in &flips {
            if !bytes.is_empty() {
                let i = at % bytes.len();
                bytes[i] ^= x;
            }
        }
        let _ = dyad_dsl::mesh::vertices(names[which], &bytes);
        for ext in ["a.stl", "a.obj", "a.dae", "a"] {
            let _ = dyad_dsl::mesh::vertices(ext, &noise);
        }
    }

    #[test]
    fn random_formula_text_never_panics(text in "[a-z().<>=!&|\\[\\], 0-9-]{0,60}") {
        let v = dyad_dsl::formula::ScenarioVocabulary::for_controller("apf", &["B"], &[]);
        let _ = dyad_dsl::formula::parse_formula(&text, &v);
        let _ = dyad_dsl::parse::parse_scalar(&text);
    }
}

#[test]
fn deeply_nested_formulas_are_refused_not_overflowed() {
    let v = dyad_dsl::formula::ScenarioVocabulary::for_controller("apf", &["B"], &[]);
    let text = format!("{}t > 1{}", "(".repeat(2000), ")".repeat(2000));
    let r = std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || dyad_dsl::formula::parse_formula(&text, &v).is_err())
        .unwrap()
        .join()
        .unwrap();
    assert!(r);
}

/// XML- and number-significant pieces for URDF mutations.
fn mutate_xml(text: &str, ops: &[(usize, u8, u8)]) -> String {
    const PIECES: &[&str] = &[
        "<",
        ">",
        "/",
        "\"",
        "'",
        "=",
        " ",
        "NaN",
        "inf",
        "-1",
        "1e308",
        "0 0 0",
        "<x>",
        "</x>",
        "</link>",
        "<link name=\"a\"/>",
        "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"a\"/></joint>",
        "<!--",
        "-->",
        "<![CDATA[",
        "]]>",
        "&amp;",
        "&#0;",
        "xacro:",
        "<robot>",
        "</robot>",
    ];
    mutate_with(text, ops, PIECES)
}

/// Every number urdf-rs gives for a robot, flattened.
fn numbers(r: &urdf_rs::Robot) -> Vec<f64> {
    let mut v = Vec::new();
    let pose = |p: &urdf_rs::Pose, v: &mut Vec<f64>| {
        v.extend(p.xyz.0);
        v.extend(p.rpy.0);
    };
    for l in &r.links {
        pose(&l.inertial.origin, &mut v);
        let i = &l.inertial.inertia;
        v.extend([l.inertial.mass.value, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz]);
        for c in &l.collision {
            pose(&c.origin, &mut v);
        }
    }
    for j in &r.joints {
        pose(&j.origin, &mut v);
        v.extend(j.axis.xyz.0);
        v.extend([j.limit.lower, j.limit.upper, j.limit.velocity, j.limit.effort]);
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]
    #[test]
    fn mutated_urdfs_are_parsed_or_refused_and_never_carry_a_bad_number(
        ops in proptest::collection::vec((any::<usize>(), any::<u8>(), any::<u8>()), 1..8),
        depth in 0usize..200,
    ) {
        // The shipped user URDF with `depth` unknown elements nested inside it: parsed up to
        // the limit, refused past it, never a stack overflow.
        let base = std::fs::read_to_string(super::util::repo().join("scenarios/robots/elbow6.urdf")).unwrap();
        let at = base.rfind("</robot>").unwrap();
        let deep = format!("{}{}{}{}", &base[..at], "<x>".repeat(depth), "</x>".repeat(depth), &base[at..]);
        // `<robot>` is one level: the elements reach depth + 1.
        prop_assert_eq!(dyad_dsl::urdf_file::parse(&deep).is_ok(), depth < dyad_dsl::urdf_file::MAX_XML_DEPTH);
        // With XML-significant pieces spliced in: a robot whose every number is finite, or
        // an error.
        match dyad_dsl::urdf_file::parse(&mutate_xml(&base, &ops)) {
            Ok(r) => prop_assert!(numbers(&r).iter().all(|x| x.is_finite()), "{:?}", numbers(&r)),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
