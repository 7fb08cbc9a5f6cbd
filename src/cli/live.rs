//! `--live`: a recorded run served over Foxglove's WebSocket protocol by the Foxglove SDK's
//! server (the `foxglove` crate), paced at simulated time × `--speed`, so a user watches the
//! person and the robot in Foxglove's 3-D panel as the run unfolds (Foxglove: Open
//! connection → Foxglove WebSocket → `ws://127.0.0.1:PORT`).
//!
//! What is served is the trace's own messages, byte for byte and stamped with their log
//! times: the channels, schemas and encodings of the file (docs/traces.md), so a live view
//! and the recorded file show the same thing. The simulation runs faster than real time, so
//! the run is recorded first and then played out; the events known only once the run is
//! checked (verdicts, robustness, log lines) arrive at their own times like the rest.
//! Playback starts when a client subscribes (nothing is lost to a viewer who connects a
//! moment late), and the server stops once the run is played out and every client has left.
//! Local address only unless `--live-host` says otherwise.

use crate::cli::out::errln;
use foxglove::websocket::{Capability, ChannelView, Client, ServerListener};
use foxglove::{ChannelBuilder, Context, PartialMetadata, Schema, WebSocketServer};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The live-view options of `dyad run` and `dyad replay`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// Serve the run over Foxglove's WebSocket protocol (open it in Foxglove: Open
    /// connection → Foxglove WebSocket), starting when a client subscribes.
    #[arg(long)]
    pub live: bool,
    /// The port to serve on (0: any free port; the address is printed on stderr).
    #[arg(long, default_value_t = 8765, requires = "live")]
    pub port: u16,
    /// The address to bind (default: this machine only).
    #[arg(long, default_value = "127.0.0.1", requires = "live")]
    pub live_host: String,
    /// Simulated seconds per wall-clock second (1: real time).
    #[arg(long, default_value_t = 1.0, requires = "live", value_parser = parse_speed)]
    pub speed: f64,
}

fn parse_speed(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v <= 1e6 => Ok(v),
        _ => Err(format!(
            "`{s}` is not a speed factor: write a number above 0, e.g. 1 (real time) or 0.25"
        )),
    }
}

/// Counts the clients and notes the first subscription.
#[derive(Default)]
struct Watch {
    subscribed: AtomicBool,
    clients: AtomicUsize,
}

impl ServerListener for Watch {
    fn on_subscribe(&self, _client: Client, _channel: ChannelView) {
        self.subscribed.store(true, Ordering::SeqCst);
    }
    fn on_client_connect(&self) {
        self.clients.fetch_add(1, Ordering::SeqCst);
    }
    fn on_client_disconnect(&self) {
        self.clients.fetch_sub(1, Ordering::SeqCst);
    }
}

/// How long playback waits, once a client has subscribed, for its other subscriptions (a
/// client subscribes channel by channel right after the advertisement).
const SETTLE: Duration = Duration::from_millis(200);

/// Serves the recorded run `bytes` (an MCAP trace Dyad wrote) as `a` says; returns when it
/// has been played out and every client has left. `name` is what the server calls itself.
pub fn serve(bytes: &[u8], name: &str, a: &Args) -> Result<(), String> {
    let rec = dyad_engine::record::read::inspect(bytes);
    if let Some(e) = &rec.error {
        return Err(format!("the trace is damaged: {e}"));
    }
    let ctx = Context::new();
    let mut channels = BTreeMap::new();
    for (topic, (schema, _)) in &rec.topics {
        let (encoding, schema_encoding, data) = rec.encodings.get(topic).cloned().unwrap_or_default();
        let ch = ChannelBuilder::new(topic.as_str())
            .context(&ctx)
            .message_encoding(&encoding)
            .schema(Schema::new(schema.as_str(), schema_encoding, data))
            .build_raw()
            .map_err(|e| format!("channel {topic}: {e}"))?;
        channels.insert(topic.clone(), ch);
    }
    let watch = Arc::new(Watch::default());
    let server = WebSocketServer::new()
        .context(&ctx)
        .name(name)
        .bind(a.live_host.as_str(), a.port)
        .capabilities([Capability::Time])
        .message_backlog_size(1 << 20)
        .listener(watch.clone())
        .start_blocking()
        .map_err(|e| format!("cannot serve on {}:{}: {e}", a.live_host, a.port))?;
    errln!(
        "live ws://{}:{} (Foxglove: Open connection → Foxglove WebSocket); waiting for a client",
        a.live_host,
        server.port()
    );
    while !watch.subscribed.load(Ordering::SeqCst) {
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(SETTLE);
    // In time order (stable: a tick's messages keep the file's order).
    let mut order: Vec<&dyad_engine::record::read::Message> = rec.messages.iter().collect();
    order.sort_by_key(|m| m.log_time);
    let t0 = order.first().map_or(0, |m| m.log_time);
    let start = Instant::now();
    let mut clock = None;
    for m in order {
        let due = Duration::from_secs_f64((m.log_time - t0) as f64 * 1e-9 / a.speed);
        if let Some(wait) = due.checked_sub(start.elapsed()) {
            std::thread::sleep(wait);
        }
        // Foxglove's clock follows the run's, once per 20 ms of simulated time.
        if clock.is_none_or(|c: u64| m.log_time >= c + 20_000_000) {
            server.broadcast_time(m.log_time);
            clock = Some(m.log_time);
        }
        if let Some(ch) = channels.get(&m.topic) {
            ch.log_with_meta(&m.data, PartialMetadata::with_log_time(m.log_time));
        }
    }
    errln!(
        "live: played out {:.3} s of simulated time in {:.3} s; serving until the viewer disconnects",
        order_span(&rec),
        start.elapsed().as_secs_f64()
    );
    while watch.clients.load(Ordering::SeqCst) > 0 {
        std::thread::sleep(Duration::from_millis(20));
    }
    server.stop().wait_blocking();
    Ok(())
}

/// The trace's span of log times (s).
fn order_span(rec: &dyad_engine::record::read::Inspection) -> f64 {
    rec.time_range.map_or(0.0, |(a, b)| (b - a) as f64 * 1e-9)
}
