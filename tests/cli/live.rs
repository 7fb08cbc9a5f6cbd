//! `dyad run --live` and `dyad replay --live`: a WebSocket client written here from the
//! Foxglove WebSocket protocol's published specification (the ws-protocol repository: the
//! `foxglove.sdk.v1` subprotocol, `advertise` and `subscribe` text messages, binary message
//! data = opcode 0x01, subscription id u32 LE, log time u64 LE, payload) subscribes to `/tf`
//! and `/scene` and checks what it receives against the recorded trace.

use super::util::{dyad, repo, tmp};
use serde_json::{Value, json};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use tungstenite::Message;
use tungstenite::client::IntoClientRequest;

/// Starts `dyad ARGS…` and waits for the `live ws://HOST:PORT` line on its stderr. The child
/// is returned for the caller to wait on; a failing test ends the process, and with it the
/// child's pipes.
#[allow(clippy::zombie_processes)]
fn serve(args: &[&str]) -> (std::process::Child, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dyad"))
        .args(args)
        .current_dir(repo())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    loop {
        line.clear();
        if err.read_line(&mut line).unwrap() == 0 {
            let status = child.wait().unwrap();
            panic!("dyad ended ({status}) before serving");
        }
        if let Some(rest) = line.strip_prefix("live ") {
            let url = rest.split_whitespace().next().unwrap().to_string();
            // Keep draining stderr so the server never blocks on a full pipe.
            std::thread::spawn(move || for _ in err.lines() {});
            return (child, url);
        }
    }
}

/// A message as a client receives it: topic, log time (ns), payload.
type Received = (String, u64, Vec<u8>);

/// Connects to `url`, subscribes to `topics`, and collects messages until `want` arrived;
/// returns them and the advertised (topic, schema name) pairs.
fn watch(url: &str, topics: &[&str], want: usize) -> (Vec<Received>, Vec<(String, String)>) {
    let mut req = url.into_client_request().unwrap();
    req.headers_mut()
        .insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
    let (mut ws, resp) = tungstenite::connect(req).unwrap();
    assert_eq!(
        resp.headers()["sec-websocket-protocol"],
        "foxglove.sdk.v1",
        "the server speaks the protocol's subprotocol"
    );
    let mut channels: Vec<(u64, String, String)> = Vec::new();
    let mut subscribed: Vec<(u32, String)> = Vec::new();
    let mut got = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    while got.len() < want {
        assert!(
            Instant::now() < deadline,
            "only {} of {want} messages in 60 s",
            got.len()
        );
        match ws.read().unwrap() {
            Message::Text(t) => {
                let v: Value = serde_json::from_str(t.as_str()).unwrap();
                if v["op"] == "advertise" {
                    for c in v["channels"].as_array().unwrap() {
                        channels.push((
                            c["id"].as_u64().unwrap(),
                            c["topic"].as_str().unwrap().to_string(),
                            // Name, message encoding and schema encoding, as advertised.
                            format!(
                                "{} {} {}",
                                c["schemaName"].as_str().unwrap(),
                                c["encoding"].as_str().unwrap(),
                                c["schemaEncoding"].as_str().unwrap()
                            ),
                        ));
                    }
                    let mut subs = Vec::new();
                    for (id, t, _) in &channels {
                        if topics.contains(&t.as_str()) && !subscribed.iter().any(|(_, s)| s == t) {
                            let sid = subscribed.len() as u32 + 1;
                            subscribed.push((sid, t.clone()));
                            subs.push(json!({ "id": sid, "channelId": id }));
                        }
                    }
                    if !subs.is_empty() {
                        let m = json!({ "op": "subscribe", "subscriptions": subs }).to_string();
                        ws.send(Message::text(m)).unwrap();
                    }
                }
            }
            Message::Binary(b) if b.first() == Some(&1) => {
                let sid = u32::from_le_bytes(b[1..5].try_into().unwrap());
                let log_time = u64::from_le_bytes(b[5..13].try_into().unwrap());
                let topic = subscribed.iter().find(|(s, _)| *s == sid).unwrap().1.clone();
                got.push((topic, log_time, b[13..].to_vec()));
            }
            _ => {}
        }
    }
    ws.close(None).unwrap();
    // Read until the server acknowledges the close.
    while ws.read().is_ok() {}
    let schemas = channels.into_iter().map(|(_, t, s)| (t, s)).collect();
    (got, schemas)
}

#[test]
fn a_replayed_trace_is_served_live_message_for_message() {
    let d = tmp("live-replay");
    let t = d.join("es2-c2.mcap");
    assert_eq!(
        dyad(&["run", "scenarios/conflict/es2-c2.yaml", "--record", t.to_str().unwrap()]).code,
        1
    );
    let bytes = std::fs::read(&t).unwrap();
    let rec = dyad_engine::record::read::inspect(&bytes);
    let want: Vec<Received> = rec
        .messages
        .iter()
        .filter(|m| m.topic == "/tf" || m.topic == "/scene")
        .map(|m| (m.topic.clone(), m.log_time, m.data.clone()))
        .collect();
    assert_eq!(want.len(), 2 * 751);
    // 15 s of simulated time at 30× real time: half a second of playback.
    let (mut child, url) = serve(&["replay", t.to_str().unwrap(), "--live", "--port", "0", "--speed", "30"]);
    assert!(url.starts_with("ws://127.0.0.1:"), "{url}");
    let started = Instant::now();
    let (got, schemas) = watch(&url, &["/tf", "/scene"], want.len());
    let span = started.elapsed();
    // Every topic of the trace is advertised with its schema.
    for (topic, (schema, _)) in &rec.topics {
        assert!(
            schemas.contains(&(topic.clone(), format!("{schema} protobuf protobuf"))),
            "{topic} ({schema}) not advertised"
        );
    }
    // The same messages, in time order, byte for byte, stamped with their log times.
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!((&g.0, g.1), (&w.0, w.1), "message {i}");
        assert!(g.2 == w.2, "message {i} ({} at {} ns): payload differs", g.0, g.1);
    }
    // Paced: 15 s at 30× cannot arrive in less than 0.5 s.
    assert!(span >= Duration::from_millis(450), "played out in {span:?}");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(0), "the replay is identical and the server stopped");
}

#[test]
fn a_run_is_served_live_and_bad_live_options_are_refused() {
    let (mut child, url) = serve(&[
        "run",
        "scenarios/conflict/es2-c2.yaml",
        "--live",
        "--port",
        "0",
        "--speed",
        "1000",
    ]);
    // The run's own scene: 751 frames of /tf, the first one at t = 0.
    let (got, _) = watch(&url, &["/tf"], 751);
    assert_eq!(got[0].1, 0);
    assert_eq!(got[750].1, 15_000_000_000);
    let v: Value = dyad_engine::record::proto::to_json("foxglove.FrameTransforms", "protobuf", &got[0].2).unwrap();
    assert!(
        v["transforms"]
            .as_array()
            .unwrap()
            .iter()
            .any(|t| t["child_frame_id"] == "object")
    );
    assert_eq!(child.wait().unwrap().code(), Some(1), "es2-c2's verdict: violated");
    for bad in [["--speed", "0"], ["--speed", "nan"]] {
        let r = dyad(&["run", "scenarios/conflict/es2-c2.yaml", "--live", bad[0], bad[1]]);
        assert_eq!(r.code, 2, "{bad:?}: {}", r.stderr);
        assert!(r.stderr.contains("not a speed factor"), "{}", r.stderr);
    }
    // `dyad check --live` serves its counterexample once it is written: the planted family's
    // 12 s shrunk run.
    let d = tmp("live-check");
    let out = d.join("cx");
    let (mut child, url) = serve(&[
        "check",
        "scenarios/explore/planted-apf-gain.yaml",
        "--budget",
        "8",
        "--out",
        out.to_str().unwrap(),
        "--live",
        "--port",
        "0",
        "--speed",
        "1000",
    ]);
    let (got, _) = watch(&url, &["/tf"], 601);
    assert_eq!(got[600].1, 12_000_000_000);
    assert_eq!(child.wait().unwrap().code(), Some(1));
    let r = dyad(&["run", "scenarios/maze/sng.yaml", "--live", "--port", "0"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("--live serves one run"), "{}", r.stderr);
}
