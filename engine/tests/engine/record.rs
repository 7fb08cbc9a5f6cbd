//! MCAP recording: round trips, summary statistics, topic/time reads, Foxglove schemas,
//! damaged files.

use super::util::res;
use dyad_engine::Sim;
use dyad_engine::record::read::{inspect, signal_columns};
use dyad_engine::record::{Build, Recorder, RunSummary, record_to_file};
use dyad_trace::Layout;

fn instance() -> dyad_dsl::Instance {
    shortened("es2-c2", 3.0)
}

/// The nominal instance of `scenarios/conflict/FILE.yaml` cut to `duration` seconds.
fn shortened(file: &str, duration: f64) -> dyad_dsl::Instance {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenarios/conflict/{file}.yaml"));
    let s = dyad_dsl::load_file(&p).unwrap().scenario;
    let mut v = std::collections::BTreeMap::new();
    v.insert("duration".to_string(), dyad_dsl::Value::Num(duration));
    s.instantiate_with(s.seed, &v)
}

fn build() -> Build {
    Build {
        version: "test".into(),
        commit: "none".into(),
    }
}

fn record(inst: &dyad_dsl::Instance) -> (dyad_engine::RunResult, Vec<u8>) {
    let layout = Layout::for_instance(inst);
    let mut rec = Recorder::new(std::io::Cursor::new(Vec::new()), inst, &layout, &build()).unwrap();
    let r = Sim::new(inst, res())
        .unwrap()
        .run_with(&mut |k, row| rec.tick(k, row).unwrap());
    let summary = RunSummary {
        outcome: "holds".into(),
        fault: false,
        ticks: r.trace.len() as u64,
        failed: vec![],
        first_failure_ns: None,
    };
    let bytes = rec
        .finish(&summary, &[], (r.trace.len() as u64 - 1) * inst.dt_ns())
        .unwrap()
        .into_inner();
    (r, bytes)
}

#[test]
fn a_recording_round_trips_with_its_summary_metadata_and_attachment() {
    let inst = instance();
    let (run, bytes) = record(&inst);
    let i = inspect(&bytes);
    assert!(i.complete && i.error.is_none(), "{:?}", i.error);
    let n = run.trace.len() as u64;
    for t in [
        "/signals",
        "/object/pose",
        "/robot/ee",
        "/human/wrench",
        "/robot/wrench",
        "/robot/role",
        "/robot/prediction",
        "/human/intent",
        "/robot/command",
    ] {
        assert_eq!(i.topics[t].1, n, "{t}");
    }
    assert_eq!(i.topics["/scene"].1, n.div_ceil(20), "50 Hz of 1 kHz");
    let summary: std::collections::BTreeMap<String, u64> = i.topics.iter().map(|(t, (_, c))| (t.clone(), *c)).collect();
    assert_eq!(
        i.summary_counts.as_ref().unwrap(),
        &summary,
        "statistics match what was written"
    );
    assert_eq!(i.time_range, Some((0, (n - 1) * 1_000_000)));
    let meta = &i.metadata["dyad.run"];
    assert_eq!(meta["scenario_id"], "es2-c2");
    assert_eq!(meta["instance_sha256"], inst.sha256());
    assert_eq!(meta["dt_ns"], "1000000");
    assert_eq!(i.metadata["dyad.result"]["outcome"], "holds");
    assert_eq!(i.attachments["instance.yaml"], inst.to_yaml().as_bytes());
    // Per channel: sequences count up from 0 and log times never go back.
    let mut last: std::collections::BTreeMap<&str, (u32, u64)> = Default::default();
    for m in &i.messages {
        assert_eq!(m.log_time, m.publish_time);
        if let Some((s, t)) = last.get(m.topic.as_str()) {
            assert_eq!(m.sequence, s + 1);
            assert!(m.log_time >= *t);
        } else {
            assert_eq!(m.sequence, 0);
        }
        last.insert(&m.topic, (m.sequence, m.log_time));
    }
}

#[test]
fn topic_and_time_window_reads_return_what_was_written() {
    let inst = instance();
    let (run, bytes) = record(&inst);
    let i = inspect(&bytes);
    let window: Vec<_> = i
        .messages
        .iter()
        .filter(|m| m.topic == "/robot/wrench" && (1_000_000_000..2_000_000_000).contains(&m.log_time))
        .collect();
    assert_eq!(window.len(), 1000);
    let fx = run.trace.column("robot.wrench.force.x").unwrap();
    for m in window {
        let v: serde_json::Value = m.json().unwrap();
        let k = (m.log_time / 1_000_000) as usize;
        assert_eq!(
            v["force"]["x"].as_f64().unwrap().to_bits(),
            fx[k].to_bits(),
            "exact floats at tick {k}"
        );
        assert_eq!(
            v["timestamp"]["sec"].as_u64().unwrap() * 1_000_000_000 + v["timestamp"]["nsec"].as_u64().unwrap(),
            m.log_time
        );
    }
    // /signals rebuilds every column bit for bit.
    let (names, cols, period) = signal_columns(&bytes).unwrap();
    assert_eq!(period, 1e-3);
    assert_eq!(names, run.trace.layout.names());
    for (j, name) in names.iter().enumerate() {
        let want = run.trace.column(name).unwrap();
        assert!(
            want.iter().zip(&cols[j]).all(|(a, b)| a.to_bits() == b.to_bits()),
            "{name}"
        );
    }
}

#[test]
fn well_known_messages_satisfy_the_published_foxglove_schemas() {
    let inst = instance();
    let (_, bytes) = record(&inst);
    let all: serde_json::Value =
        serde_json::from_str(include_str!("../../schemas/foxglove-schemas-2.1.0.json")).unwrap();
    let i = inspect(&bytes);
    let mut checked = std::collections::BTreeSet::new();
    for m in &i.messages {
        if let Some(schema) = all.get(&m.schema) {
            let v = jsonschema::validator_for(schema).unwrap();
            let msg: serde_json::Value = m.json().unwrap();
            let errors: Vec<String> = v.iter_errors(&msg).map(|e| e.to_string()).collect();
            assert!(errors.is_empty(), "{} on {}: {errors:?}", m.schema, m.topic);
            checked.insert(m.schema.clone());
            if checked.len() == 4 && m.topic == "/log" {
                break;
            }
        }
    }
    for s in [
        "foxglove.SceneUpdate",
        "foxglove.FrameTransforms",
        "foxglove.PoseInFrame",
        "foxglove.Log",
    ] {
        assert!(checked.contains(s), "no {s} message checked");
    }
    // Every message decodes through the descriptor its own channel carries, with no field
    // that descriptor does not declare: the structs that write the messages and the
    // descriptors the file declares agree (for `dyad.*`, both are Dyad's; for the rest, the
    // SDK's).
    for (topic, (encoding, schema_encoding, data)) in &i.encodings {
        assert_eq!(
            (encoding.as_str(), schema_encoding.as_str()),
            ("protobuf", "protobuf"),
            "{topic}"
        );
        let pool = prost_reflect::DescriptorPool::decode(&data[..]).unwrap();
        let name = &i.topics[topic].0;
        let desc = pool
            .get_message_by_name(name)
            .unwrap_or_else(|| panic!("{name} is not in {topic}'s descriptor"));
        for m in i.messages.iter().filter(|m| &m.topic == topic).take(50) {
            let d = prost_reflect::DynamicMessage::decode(desc.clone(), &m.data[..]).unwrap();
            assert_eq!(d.unknown_fields().count(), 0, "{topic}");
        }
    }
    // And their values are the run's: the wrench, role and command columns, tick by tick.
    let (names, cols, _) = signal_columns(&bytes).unwrap();
    let col = |n: &str| &cols[names.iter().position(|x| x == n).unwrap()];
    for (topic, field, signal) in [
        ("/human/wrench", "force", "human.force"),
        ("/robot/wrench", "torque", "robot.wrench.torque"),
        ("/robot/command", "vector", "robot.command"),
    ] {
        for m in i.messages.iter().filter(|m| m.topic == topic) {
            let (v, k) = (m.json().unwrap(), (m.log_time / inst.dt_ns()) as usize);
            for a in ["x", "y", "z"] {
                let want = col(&format!("{signal}.{a}"))[k];
                // Equal as numbers: proto3 leaves out a scalar equal to its default, so -0.0
                // arrives as 0.0.
                assert_eq!(v[field][a].as_f64().unwrap(), want, "{topic} {a} tick {k}");
            }
        }
    }
    for m in i.messages.iter().filter(|m| m.topic == "/robot/role") {
        let k = (m.log_time / inst.dt_ns()) as usize;
        assert_eq!(m.json().unwrap()["index"].as_f64(), Some(col("robot.role")[k]));
    }
}

#[test]
fn files_are_written_through_a_temporary_name() {
    let inst = instance();
    let dir = std::env::temp_dir().join("dyad-record-file");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let layout = Layout::for_instance(&inst);
    record_to_file(&path, &inst, &layout, &build(), |sink| {
        let r = Sim::new(&inst, res()).unwrap().run_with(sink);
        (
            RunSummary {
                outcome: "holds".into(),
                fault: false,
                ticks: r.trace.len() as u64,
                failed: vec![],
                first_failure_ns: None,
            },
            vec![],
            0,
            r.planned_path,
        )
    })
    .unwrap();
    assert!(path.exists() && !dir.join("run.mcap.tmp").exists());
    assert!(inspect(&std::fs::read(&path).unwrap()).complete);
}

#[test]
fn damaged_files_are_read_as_far_as_they_go_and_never_panic() {
    let inst = instance();
    let (_, bytes) = record(&inst);
    let whole = inspect(&bytes).messages.len();
    // A flipped byte in the middle of the first chunk (its compressed records: the header
    // is ~50 bytes of a ~1 MiB record) fails decompression or its CRC.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let first = &summary.chunk_indexes[0];
    let mut bad = bytes.clone();
    let mid = (first.chunk_start_offset + first.chunk_length / 2) as usize;
    bad[mid] ^= 0xff;
    let i = inspect(&bad);
    assert!(i.error.is_some(), "a corrupt chunk is reported");
    assert!(i.messages.len() < whole);
    // A truncated file keeps its metadata, attachment and the chunks before the cut.
    let cut = &bytes[..bytes.len() * 2 / 3];
    let i = inspect(cut);
    assert!(i.error.is_some() && !i.complete);
    assert!(i.metadata.contains_key("dyad.run") && i.attachments.contains_key("instance.yaml"));
    assert!(
        !i.messages.is_empty() && i.messages.len() < whole,
        "{} of {whole}",
        i.messages.len()
    );
    // Garbage and empty input.
    assert!(inspect(b"").error.is_some());
    assert!(inspect(b"\x89MCAP0\r\n garbage").error.is_some());
    for n in (0..bytes.len()).step_by(bytes.len() / 37 + 1) {
        let _ = inspect(&bytes[..n]);
    }
}

#[test]
fn a_trace_whose_messages_come_from_another_instance_diverges_at_the_first_field() {
    // Messages of one instance under the metadata and attachment of another: what replay of
    // "a file from another scenario" meets. The first difference names topic and field.
    let inst = instance();
    let mut v = std::collections::BTreeMap::new();
    v.insert("duration".to_string(), dyad_dsl::Value::Num(3.0));
    v.insert("partners.human.stiffness".to_string(), dyad_dsl::Value::Num(400.0));
    let other = dyad_dsl::load_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/conflict/es2-c2.yaml"),
    )
    .unwrap()
    .scenario
    .instantiate_with(inst.seed, &v);
    let (_, a) = record(&inst);
    let (_, b) = record(&other);
    let d =
        dyad_engine::record::read::first_difference(&inspect(&a).messages, &inspect(&b).messages).expect("they differ");
    assert_eq!(d.topic, "/signals");
    assert!(d.field.starts_with("values["), "{d:?}");
    assert!(d.log_time > 0);
}

#[test]
fn recording_the_same_instance_twice_gives_the_same_bytes() {
    let inst = instance();
    assert_eq!(record(&inst).1, record(&inst).1);
}

/// An articulated robot's recording has `/robot/joint_states` at every tick: Foxglove's
/// field names (docs/traces.md §3) satisfied through the schema written for it, the URDF's
/// joint names, and position, velocity and effort equal to the trace's `robot.joints.*`
/// columns bit for bit; a cartesian recording has no such channel.
#[test]
fn an_arm_records_its_joint_states() {
    let inst = shortened("es2-c2-ur5", 1.0);
    let (run, bytes) = record(&inst);
    let i = inspect(&bytes);
    assert!(i.complete && i.error.is_none(), "{:?}", i.error);
    assert_eq!(i.topics["/robot/joint_states"].1, run.trace.len() as u64);
    let names = ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6"];
    let mut seen = 0;
    for m in i.messages.iter().filter(|m| m.topic == "/robot/joint_states") {
        assert_eq!(m.schema, "foxglove.JointStates");
        let msg: serde_json::Value = m.json().unwrap();
        let k = (m.log_time / 1_000_000) as usize;
        let joints = msg["joints"].as_array().unwrap();
        assert_eq!(joints.len(), 6);
        for (j, (joint, name)) in joints.iter().zip(names).enumerate() {
            assert_eq!(joint["name"], name);
            for (field, signal) in [("position", "q"), ("velocity", "qd"), ("effort", "tau")] {
                let col = run.trace.column(&format!("robot.joints.{signal}.j{}", j + 1)).unwrap();
                assert_eq!(
                    joint[field].as_f64().unwrap().to_bits(),
                    col[k].to_bits(),
                    "{field} j{} tick {k}",
                    j + 1
                );
            }
        }
        seen += 1;
    }
    assert_eq!(seen, run.trace.len());
    let (_, cartesian) = record(&instance());
    assert!(!inspect(&cartesian).topics.contains_key("/robot/joint_states"));
}

mod fuzz {
    //! Every reader of recordings and caches on damaged input: a finding or an error, never
    //! a panic, a hang or an allocation the input did not earn.
    use super::*;
    use proptest::prelude::*;
    use std::sync::OnceLock;

    /// A 1 s recording of es2-c2, made once.
    fn trace() -> &'static [u8] {
        static T: OnceLock<Vec<u8>> = OnceLock::new();
        T.get_or_init(|| {
            let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/conflict/es2-c2.yaml");
            let s = dyad_dsl::load_file(&p).unwrap().scenario;
            let mut v = std::collections::BTreeMap::new();
            v.insert("duration".to_string(), dyad_dsl::Value::Num(1.0));
            record(&s.instantiate_with(s.seed, &v)).1
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
        #[test]
        fn every_change_to_a_recording_is_reported_as_damage(
            cut in any::<usize>(),
            flips in proptest::collection::vec((any::<usize>(), any::<u8>()), 0..6),
            junk in proptest::collection::vec(any::<u8>(), 0..64),
            at in any::<usize>(),
        ) {
            let good = trace();
            let mut b = good.to_vec();
            for (i, x) in &flips {
                let i = i % b.len();
                b[i] ^= x.max(&1);
            }
            let i = at % (b.len() + 1);
            b.splice(i..i, junk.iter().copied());
            b.truncate(cut % (b.len() + 1) + 8);
            let seen = inspect(&b);
            let _ = dyad_engine::record::read::headers(&b);
            let _ = signal_columns(&b);
            let _ = dyad_engine::record::compare::first_record_difference(&b, good, true, true);
            // Every byte is under a CRC, a checked count or the checked footer: a changed
            // file is never whole.
            if b.as_slice() != good {
                prop_assert!(seen.error.is_some() && !seen.complete, "a changed recording passed as whole");
            }
        }

        #[test]
        fn cover_cache_text_is_decoded_or_refused(text in "[\\[\\]{}\":, 0-9a-z.eE+-]{0,200}") {
            // Random text, and a valid entry with a piece of it spliced in.
            let _ = dyad_engine::planning::cache::decode(&text, "k");
            let good = dyad_engine::planning::cache::encode("k", &[]);
            let mid = good.len() / 2;
            let spliced = format!("{}{}{}", &good[..mid], text, &good[mid..]);
            if let Some(balls) = dyad_engine::planning::cache::decode(&spliced, "k") {
                prop_assert!(balls.iter().all(|b| b.r.is_finite() && b.r > 0.0 && b.c.iter().all(|x| x.is_finite())));
            }
        }
    }
}

/// A transform of `/tf` as (translation, rotation).
fn iso(t: &serde_json::Value) -> nalgebra::Isometry3<f64> {
    let v = |o: &serde_json::Value, k: &str| o[k].as_f64().unwrap();
    let (p, r) = (&t["translation"], &t["rotation"]);
    nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(v(p, "x"), v(p, "y"), v(p, "z")),
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            v(r, "w"),
            v(r, "x"),
            v(r, "y"),
            v(r, "z"),
        )),
    )
}

#[test]
fn an_arm_s_link_transforms_compose_to_where_the_physics_and_robot_fk_put_the_flange() {
    let inst = shortened("es2-c2-ur5", 2.0);
    let (run, bytes) = record(&inst);
    let i = inspect(&bytes);
    let chain = dyad_engine::robots::urdf::Chain::builtin("ur5").unwrap().unwrap();
    let base = dyad_dsl::model::values(&inst.robot.base);
    let mut checked = 0;
    for m in i.messages.iter().filter(|m| m.topic == "/tf") {
        let msg: serde_json::Value = m.json().unwrap();
        let tfs = msg["transforms"].as_array().unwrap();
        // Walk world → … → the end-effector link through parent/child frame ids.
        let mut frame = "world".to_string();
        let mut pose = nalgebra::Isometry3::identity();
        while let Some(t) = tfs.iter().find(|t| {
            t["parent_frame_id"] == frame.as_str()
                && t["child_frame_id"] != "object"
                && t["child_frame_id"] != "robot_ee"
                && t["child_frame_id"] != "human_hand"
        }) {
            pose *= iso(t);
            frame = t["child_frame_id"].as_str().unwrap().to_string();
        }
        assert_eq!(
            frame, chain.ee_link,
            "the chain of frames ends at the end-effector link"
        );
        let k = (m.log_time / inst.dt_ns()) as usize;
        // The physics: rapier's flange body, recorded as robot.ee.pose.
        let ee = run.trace.vector("robot.ee.pose", k).unwrap();
        let at = pose.translation.vector;
        for a in 0..3 {
            assert!(
                (at[a] - ee[a]).abs() < 1e-6,
                "tick {k} axis {a}: /tf {} vs physics {}",
                at[a],
                ee[a]
            );
        }
        // `dyad robot fk` for the recorded joint positions, placed at the base.
        let q: Vec<f64> = (1..=6)
            .map(|j| run.trace.value(&format!("robot.joints.q.j{j}"), k).unwrap())
            .collect();
        let fk = chain.fk(&q).unwrap();
        for a in 0..3 {
            assert!(
                (at[a] - (fk.translation.vector[a] + base[a])).abs() < 1e-12,
                "tick {k} axis {a}"
            );
        }
        checked += 1;
    }
    assert_eq!(checked, i.topics["/tf"].1 as usize);
    assert!(checked >= 100);
    // The links are drawn in their own frames.
    let scene = i.messages.iter().find(|m| m.topic == "/scene").unwrap();
    let msg: serde_json::Value = scene.json().unwrap();
    let links: Vec<&serde_json::Value> = msg["entities"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["id"].as_str().unwrap().starts_with("robot/"))
        .collect();
    assert!(links.len() >= 5, "{}", links.len());
    assert!(
        links
            .iter()
            .all(|e| e["frame_locked"] == true && e["frame_id"] != "world")
    );
    // Both satisfy Foxglove's published schemas.
    let all: serde_json::Value =
        serde_json::from_str(include_str!("../../schemas/foxglove-schemas-2.1.0.json")).unwrap();
    for topic in ["/scene", "/tf"] {
        let m = i.messages.iter().find(|m| m.topic == topic).unwrap();
        let v = jsonschema::validator_for(&all[&m.schema]).unwrap();
        let msg: serde_json::Value = m.json().unwrap();
        let errors: Vec<String> = v.iter_errors(&msg).map(|e| e.to_string()).collect();
        assert!(errors.is_empty(), "{topic}: {errors:?}");
    }
}

#[test]
fn verdicts_and_events_are_stamped_at_their_own_simulation_time() {
    use dyad_engine::record::VerdictRecord;
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/conflict/es2-c3.yaml");
    let s = dyad_dsl::load_file(&p).unwrap().scenario;
    let inst = s.nominal();
    let layout = Layout::for_instance(&inst);
    let mut rec = Recorder::new(std::io::Cursor::new(Vec::new()), &inst, &layout, &build()).unwrap();
    let r = Sim::new(&inst, res())
        .unwrap()
        .run_with(&mut |k, row| rec.tick(k, row).unwrap());
    let end = (r.trace.len() as u64 - 1) * inst.dt_ns();
    let verdicts = [
        VerdictRecord {
            name: "a".into(),
            kind: "property".into(),
            holds: false,
            robustness: -1.0,
            at_s: 3.25,
            window_cut: false,
            body: vec![],
        },
        VerdictRecord {
            name: "b".into(),
            kind: "property".into(),
            holds: true,
            robustness: 2.0,
            at_s: 0.0,
            window_cut: false,
            body: vec![],
        },
    ];
    let summary = RunSummary {
        outcome: "violated".into(),
        fault: false,
        ticks: r.trace.len() as u64,
        failed: vec!["a".into()],
        first_failure_ns: Some(3_250_000_000),
    };
    let bytes = rec.finish(&summary, &verdicts, end).unwrap().into_inner();
    let i = inspect(&bytes);
    let times: Vec<(String, u64)> = i
        .messages
        .iter()
        .filter(|m| m.topic == "/verdicts")
        .map(|m| {
            let v: serde_json::Value = m.json().unwrap();
            (v["property"].as_str().unwrap().to_string(), m.log_time)
        })
        .collect();
    // In time order: the holding property's tightest margin at 0 s, the violation at 3.25 s.
    assert_eq!(times, vec![("b".to_string(), 0), ("a".to_string(), 3_250_000_000)]);
    let logs: Vec<(String, u64)> = i
        .messages
        .iter()
        .filter(|m| m.topic == "/log")
        .map(|m| {
            let v: serde_json::Value = m.json().unwrap();
            (v["message"].as_str().unwrap().to_string(), m.log_time)
        })
        .collect();
    // Every role switch is logged on the tick the role column changes, and nowhere else.
    let role = r.trace.column("robot.role").unwrap();
    let switches: Vec<u64> = (1..role.len())
        .filter(|&k| role[k] != role[k - 1])
        .map(|k| k as u64 * inst.dt_ns())
        .collect();
    let logged: Vec<u64> = logs
        .iter()
        .filter(|(m, _)| m.starts_with("role: "))
        .map(|(_, t)| *t)
        .collect();
    assert!(!switches.is_empty());
    assert_eq!(logged, switches);
    // The intent change, where human.intent_changed is 1.
    let changed = r.trace.column("human.intent_changed").unwrap();
    let at: Vec<u64> = (0..changed.len())
        .filter(|&k| changed[k] == 1.0)
        .map(|k| k as u64 * inst.dt_ns())
        .collect();
    let logged: Vec<u64> = logs
        .iter()
        .filter(|(m, _)| m.starts_with("intent changed"))
        .map(|(_, t)| *t)
        .collect();
    assert_eq!(logged, at);
    assert!(
        logs.iter()
            .any(|(m, t)| m.starts_with("property `a` violated") && *t == 3_250_000_000)
    );
    assert!(logs.iter().any(|(m, t)| m.starts_with("run ended") && *t == end));
}

#[test]
fn the_mobile_manipulator_s_tree_composes_to_each_hand_s_forward_kinematics() {
    use dyad_engine::robots::{dual, urdf::Chain};
    let inst = shortened("es2-c2-mobile", 1.0);
    let (run, bytes) = record(&inst);
    let i = inspect(&bytes);
    let text = dyad_engine::robots::urdf::BUILTIN
        .iter()
        .find(|(n, _)| *n == dual::MODEL)
        .unwrap()
        .1;
    let names = dual::joint_names();
    let base = dyad_dsl::model::values(&inst.robot.base);
    let mut checked = 0;
    for m in i.messages.iter().filter(|m| m.topic == "/tf") {
        let msg: serde_json::Value = m.json().unwrap();
        let tfs = msg["transforms"].as_array().unwrap();
        let k = (m.log_time / inst.dt_ns()) as usize;
        let mut hands = Vec::new();
        for hand in dual::HANDS {
            // From the hand back to the world through each frame's one parent.
            let mut frame = hand.to_string();
            let mut pose = nalgebra::Isometry3::identity();
            while frame != "world" {
                let ups: Vec<&serde_json::Value> =
                    tfs.iter().filter(|t| t["child_frame_id"] == frame.as_str()).collect();
                assert_eq!(ups.len(), 1, "{frame} has one parent");
                pose = iso(ups[0]) * pose;
                frame = ups[0]["parent_frame_id"].as_str().unwrap().to_string();
            }
            // The hand's own chain's forward kinematics at the recorded joint positions.
            let chain = Chain::from_urdf(text, Some(hand)).unwrap();
            let q: Vec<f64> = chain
                .movable()
                .map(|j| {
                    let idx = names.iter().position(|n| *n == j.name).unwrap() + 1;
                    run.trace.value(&format!("robot.joints.q.j{idx}"), k).unwrap()
                })
                .collect();
            let fk = chain.fk(&q).unwrap();
            for a in 0..3 {
                let (got, want) = (pose.translation.vector[a], fk.translation.vector[a] + base[a]);
                assert!(
                    (got - want).abs() < 1e-12,
                    "{hand} tick {k} axis {a}: /tf {got}, fk {want}"
                );
            }
            hands.push(pose.translation.vector);
        }
        // The physics: the grasp bar the two hands hold is the robot's grasp, between them.
        let ee = run.trace.vector("robot.ee.pose", k).unwrap();
        let mid = (hands[0] + hands[1]) / 2.0;
        for a in 0..3 {
            assert!(
                (mid[a] - ee[a]).abs() < 0.01,
                "tick {k} axis {a}: hands' midpoint {} vs grasp {}",
                mid[a],
                ee[a]
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 51);
    // Both arms' and the chassis' links are drawn.
    let scene = i.messages.iter().find(|m| m.topic == "/scene").unwrap();
    let msg: serde_json::Value = scene.json().unwrap();
    let links: Vec<&str> = msg["entities"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|e| e["id"].as_str().and_then(|id| id.strip_prefix("robot/")))
        .collect();
    assert!(
        links.iter().any(|l| l.starts_with("left")) && links.iter().any(|l| l.starts_with("right")),
        "{links:?}"
    );
}

#[test]
fn a_user_urdf_s_collision_meshes_are_drawn_once_with_their_files_bytes() {
    use base64::Engine;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let inst = shortened("es2-c2-elbow6-mesh", 0.5);
    let (_, bytes) = record(&inst);
    let i = inspect(&bytes);
    let meshes: Vec<_> = i.messages.iter().filter(|m| m.topic == "/robot/meshes").collect();
    assert_eq!(meshes.len(), 1, "once");
    assert_eq!(meshes[0].log_time, 0);
    let msg: serde_json::Value = meshes[0].json().unwrap();
    let all: serde_json::Value =
        serde_json::from_str(include_str!("../../schemas/foxglove-schemas-2.1.0.json")).unwrap();
    let schema = jsonschema::validator_for(&all["foxglove.SceneUpdate"]).unwrap();
    let errors: Vec<String> = schema.iter_errors(&msg).map(|e| e.to_string()).collect();
    assert!(errors.is_empty(), "{errors:?}");
    // The URDF's collision meshes (its text, read here), each drawn in its link's frame,
    // offset by its collision origin, with the file's bytes from the disk.
    let dir = root.join("scenarios/robots/elbow6_description");
    let urdf = std::fs::read_to_string(dir.join("urdf/elbow6.urdf")).unwrap();
    let tf: serde_json::Value = i.messages.iter().find(|m| m.topic == "/tf").unwrap().json().unwrap();
    let mut drawn = 0;
    for link in urdf.split("<link name=\"").skip(1) {
        let name = &link[..link.find('"').unwrap()];
        let Some(c) = link.split("<collision>").nth(1) else {
            continue;
        };
        let Some(f) = c.split("filename=\"package://elbow6_description/").nth(1) else {
            continue;
        };
        let file = &f[..f.find('"').unwrap()];
        let z: f64 = c
            .split("xyz=\"0 0 ")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let e = msg["entities"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["frame_id"] == name)
            .unwrap_or_else(|| panic!("no mesh entity for {name}"));
        assert_eq!(e["frame_locked"], true);
        let m = &e["models"][0];
        let data = base64::engine::general_purpose::STANDARD
            .decode(m["data"].as_str().unwrap())
            .unwrap();
        assert!(data == std::fs::read(dir.join(file)).unwrap(), "{file}");
        let ext = if file.ends_with(".obj") {
            "model/obj"
        } else {
            "model/stl"
        };
        assert_eq!(m["media_type"], ext);
        assert_eq!(m["pose"]["position"]["z"].as_f64().unwrap(), z);
        assert_eq!(m["scale"], serde_json::json!({"x": 1.0, "y": 1.0, "z": 1.0}));
        // Its frame is on /tf.
        assert!(
            tf["transforms"]
                .as_array()
                .unwrap()
                .iter()
                .any(|t| t["child_frame_id"] == name),
            "{name}"
        );
        drawn += 1;
    }
    assert_eq!(drawn, 5);
}
