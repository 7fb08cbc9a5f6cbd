//! The channels' JSON Schemas: Foxglove's own for the well-known types (vendored from
//! `@foxglove/schemas` 2.1.0, see `engine/schemas/README.md`), Dyad's for the rest.

const FOXGLOVE: &str = include_str!("../../schemas/foxglove-schemas-2.1.0.json");

const TIME: &str = r#"{"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}},"required":["sec","nsec"]}"#;
const VEC3: &str = r#"{"type":"object","properties":{"x":{"type":["number","null"]},"y":{"type":["number","null"]},"z":{"type":["number","null"]}},"required":["x","y","z"]}"#;

fn dyad(name: &str) -> String {
    let (desc, props, required): (&str, String, &str) = match name {
        "dyad.Signals" => (
            "Every signal column of the run at one tick, in the order of the channel's `columns` metadata (SI units; enums as label index; vectors as .x .y .z; null = infinite)",
            format!(r#""timestamp":{TIME},"values":{{"type":"array","items":{{"type":["number","null"]}}}}"#),
            r#"["timestamp","values"]"#,
        ),
        "dyad.Wrench" => (
            "A wrench applied to the object: force (N) and torque (N·m), world axes",
            format!(r#""timestamp":{TIME},"frame_id":{{"type":"string"}},"force":{VEC3},"torque":{VEC3}"#),
            r#"["timestamp","frame_id","force","torque"]"#,
        ),
        "dyad.Role" => (
            "The robot's role",
            format!(r#""timestamp":{TIME},"role":{{"type":"string"}},"index":{{"type":"number"}}"#),
            r#"["timestamp","role","index"]"#,
        ),
        "dyad.Prediction" => (
            "The interaction classifier's voted output (none, WH, CD, CP)",
            format!(r#""timestamp":{TIME},"label":{{"type":"string"}},"index":{{"type":"number"}}"#),
            r#"["timestamp","label","index"]"#,
        ),
        "dyad.Intent" => (
            "The human's intent as executed",
            format!(
                r#""timestamp":{TIME},"goal":{{"type":"string"}},"changed":{{"type":"boolean"}},"grasping":{{"type":"boolean"}}"#
            ),
            r#"["timestamp","goal","changed","grasping"]"#,
        ),
        "dyad.Vector3Stamped" => (
            "A vector with a time and frame (the controller's force command, N)",
            format!(r#""timestamp":{TIME},"frame_id":{{"type":"string"}},"vector":{VEC3}"#),
            r#"["timestamp","frame_id","vector"]"#,
        ),
        "dyad.Robustness" => (
            "The robustness of a property's or assumption's body at this time: how far the condition its leading always/eventually quantifies over is from failing (negative: failing), in the units of its comparison",
            format!(
                r#""timestamp":{TIME},"property":{{"type":"string"}},"kind":{{"type":"string"}},"robustness":{{"type":"number"}}"#
            ),
            r#"["timestamp","property","kind","robustness"]"#,
        ),
        _ => (
            "The verdict on a property or assumption",
            format!(
                r#""timestamp":{TIME},"property":{{"type":"string"}},"kind":{{"type":"string"}},"holds":{{"type":"boolean"}},"robustness":{{"type":["number","string"]}},"at_s":{{"type":"number"}},"window_cut":{{"type":"boolean"}}"#
            ),
            r#"["timestamp","property","kind","holds","robustness","at_s","window_cut"]"#,
        ),
    };
    format!(
        r#"{{"title":"{name}","description":"{desc}","type":"object","properties":{{{props}}},"required":{required}}}"#
    )
}

/// The schema text of a schema name. A Foxglove schema is read from the vendored bundle
/// each time (a recording asks for four, once each: 45 kB of JSON, well under a
/// millisecond), so the engine keeps no process-wide state.
pub fn schema(name: &str) -> String {
    if name == "foxglove.JointStates" {
        // Not in the vendored @foxglove/schemas 2.1.0 bundle: written here with Foxglove's
        // field names (docs/traces.md §3), every field required.
        return format!(
            r#"{{"title":"foxglove.JointStates","description":"Joint positions (rad), velocities (rad/s), accelerations (rad/s²) and motor efforts (N·m), root to end effector","type":"object","properties":{{"timestamp":{TIME},"joints":{{"type":"array","items":{{"type":"object","properties":{{"name":{{"type":"string"}},"position":{{"type":["number","null"]}},"velocity":{{"type":["number","null"]}},"acceleration":{{"type":["number","null"]}},"effort":{{"type":["number","null"]}}}},"required":["name","position","velocity","acceleration","effort"]}}}}}},"required":["timestamp","joints"]}}"#
        );
    }
    if name.starts_with("foxglove.") {
        let all: serde_json::Value = serde_json::from_str(FOXGLOVE).unwrap_or(serde_json::Value::Null);
        return all.get(name).map(|v| v.to_string()).unwrap_or_default();
    }
    dyad(name)
}

/// Every schema name Dyad writes.
pub fn names() -> &'static [&'static str] {
    &[
        "dyad.Signals",
        "dyad.Wrench",
        "dyad.Role",
        "dyad.Prediction",
        "dyad.Intent",
        "dyad.Vector3Stamped",
        "dyad.Verdict",
        "dyad.Robustness",
        "foxglove.PoseInFrame",
        "foxglove.FrameTransforms",
        "foxglove.SceneUpdate",
        "foxglove.Log",
        "foxglove.JointStates",
    ]
}
