//! Reading recordings: what a file holds, where a damaged one breaks, and the first
//! difference between two recordings.
//!
//! Every read validates chunk CRCs. A truncated or corrupt file is read as far as it is
//! readable and the rest reported as an error with its byte position — never a panic.

use mcap::read::{LinearReader, Options};
use mcap::records::Record;
use std::collections::BTreeMap;

/// One message, as compared on replay.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// Topic.
    pub topic: String,
    /// Schema name.
    pub schema: String,
    /// The channel's message encoding (`protobuf`, or `json` in `dyad-trace/1` traces).
    pub encoding: String,
    /// Sequence number in its channel.
    pub sequence: u32,
    /// Log time (ns).
    pub log_time: u64,
    /// Publish time (ns).
    pub publish_time: u64,
    /// Payload bytes.
    pub data: Vec<u8>,
}

/// Largest trace read (`inspect`, `replay`, `monitor --mcap`): an hour at 1 kHz, the longest
/// run a scenario may ask for, records about 2.1 GB.
pub const MAX_TRACE_BYTES: u64 = 4 << 30;

/// What a recording holds.
#[derive(Clone, Debug, Default)]
pub struct Inspection {
    /// Messages per topic, with the topic's schema name.
    pub topics: BTreeMap<String, (String, u64)>,
    /// Per topic with messages: its message encoding, its schema's encoding and the schema's
    /// bytes, as the file holds them (what a live view serves).
    pub encodings: BTreeMap<String, (String, String, Vec<u8>)>,
    /// All messages read, in file order.
    pub messages: Vec<Message>,
    /// First and last log time (ns).
    pub time_range: Option<(u64, u64)>,
    /// Metadata records by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Attachments by name.
    pub attachments: BTreeMap<String, Vec<u8>>,
    /// Whether the file ends with a readable summary and footer.
    pub complete: bool,
    /// Where and why reading stopped early.
    pub error: Option<String>,
    /// Statistics from the summary section: message count per channel topic.
    pub summary_counts: Option<BTreeMap<String, u64>>,
}

/// Reads only the metadata, attachments and summary statistics (no message is decoded):
/// what replay needs before it knows whether it must compare message by message.
pub fn headers(bytes: &[u8]) -> Inspection {
    let mut out = Inspection::default();
    if bytes.len() < 8 || &bytes[..8] != mcap::MAGIC {
        out.error = Some("not an MCAP file (the first 8 bytes are not the MCAP magic)".into());
        return out;
    }
    scan_records(bytes, &mut out);
    if let Ok(Some(summary)) = mcap::Summary::read(bytes) {
        out.complete = out.error.is_none();
        out.summary_counts = summary_counts(&summary);
    }
    out
}

fn summary_counts(summary: &mcap::Summary) -> Option<BTreeMap<String, u64>> {
    let stats = summary.stats.as_ref()?;
    let mut counts = BTreeMap::new();
    for (id, n) in &stats.channel_message_counts {
        if let Some(ch) = summary.channels.get(id) {
            counts.insert(ch.topic.clone(), *n);
        }
    }
    Some(counts)
}

fn scan_records(bytes: &[u8], out: &mut Inspection) {
    match LinearReader::new_with_options(bytes, Options::IgnoreEndMagic.into()) {
        Ok(reader) => {
            for r in reader {
                match r {
                    Ok(Record::Metadata(m)) => {
                        out.metadata.insert(m.name.clone(), m.metadata.clone());
                    }
                    Ok(Record::Attachment { header, data, .. }) => {
                        out.attachments.insert(header.name.clone(), data.into_owned());
                    }
                    Ok(_) => {}
                    Err(e) => {
                        out.error = Some(format!("record scan stopped: {e}"));
                        break;
                    }
                }
            }
        }
        Err(e) => out.error = Some(format!("cannot start reading: {e}")),
    }
}

/// Reads everything readable from a recording's bytes.
pub fn inspect(bytes: &[u8]) -> Inspection {
    let mut out = Inspection::default();
    if bytes.len() < 8 || &bytes[..8] != mcap::MAGIC {
        out.error = Some("not an MCAP file (the first 8 bytes are not the MCAP magic)".into());
        return out;
    }
    // Metadata and attachments sit before the first message: a linear scan finds them even
    // in a truncated file.
    scan_records(bytes, &mut out);
    let opts = Options::IgnoreEndMagic | Options::ValidateChunkCrcs;
    match mcap::MessageStream::new_with_options(bytes, opts) {
        Ok(stream) => {
            for m in stream {
                match m {
                    Ok(m) => {
                        let schema = m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default();
                        if !out.encodings.contains_key(&m.channel.topic) {
                            let (se, sd) = m
                                .channel
                                .schema
                                .as_ref()
                                .map(|s| (s.encoding.clone(), s.data.to_vec()))
                                .unwrap_or_default();
                            out.encodings
                                .insert(m.channel.topic.clone(), (m.channel.message_encoding.clone(), se, sd));
                        }
                        let e = out.topics.entry(m.channel.topic.clone()).or_insert((schema.clone(), 0));
                        e.1 += 1;
                        out.time_range = Some(match out.time_range {
                            None => (m.log_time, m.log_time),
                            Some((a, b)) => (a.min(m.log_time), b.max(m.log_time)),
                        });
                        out.messages.push(Message {
                            topic: m.channel.topic.clone(),
                            schema,
                            encoding: m.channel.message_encoding.clone(),
                            sequence: m.sequence,
                            log_time: m.log_time,
                            publish_time: m.publish_time,
                            data: m.data.into_owned(),
                        });
                    }
                    Err(e) => {
                        out.error = Some(format!("messages readable up to #{}; then: {e}", out.messages.len()));
                        break;
                    }
                }
            }
        }
        Err(e) => out.error = Some(format!("cannot read messages: {e}")),
    }
    if let Ok(Some(summary)) = mcap::Summary::read(bytes) {
        out.summary_counts = summary_counts(&summary);
        // Readable is not whole: the CRCs the file carries and the summary's own counts
        // must agree with the bytes and with what was read (`super::verify`).
        if out.error.is_none() {
            let counted = match &out.summary_counts {
                Some(c) => super::verify::counts(&out.topics, c),
                None => Err("the summary has no statistics".into()),
            };
            out.error = super::verify::crcs(bytes).and(counted).err();
        }
        out.complete = out.error.is_none();
    } else if out.error.is_none() {
        out.error = Some("the file has no readable summary or footer (truncated?)".into());
    }
    out
}

impl Message {
    /// The payload as JSON, whichever encoding the file uses (`super::proto::to_json`).
    pub fn json(&self) -> Result<serde_json::Value, String> {
        super::proto::to_json(&self.schema, &self.encoding, &self.data)
    }
}

/// The first difference between two message sequences.
#[derive(Clone, Debug, PartialEq)]
pub struct Difference {
    /// Index of the message in file order.
    pub index: usize,
    /// Topic (of the recorded message).
    pub topic: String,
    /// Log time of the recorded message (ns).
    pub log_time: u64,
    /// What differs: `topic`, `sequence`, `log_time`, `count`, or a field path in the payload
    /// (`values.object.pose.x`).
    pub field: String,
    /// The recorded value.
    pub recorded: String,
    /// The re-simulated value.
    pub replayed: String,
    /// Whether the difference is in a record other than a message (`index` then counts
    /// those records and `topic` names the record: "metadata `dyad.result`").
    pub record: bool,
}

/// Compares two recordings message by message (topic, sequence, log and publish time, payload bytes);
/// at the first difference decodes both payloads and names the field.
pub fn first_difference(recorded: &[Message], replayed: &[Message]) -> Option<Difference> {
    for (i, (a, b)) in recorded.iter().zip(replayed).enumerate() {
        let d = |field: &str, x: String, y: String| Difference {
            index: i,
            topic: a.topic.clone(),
            log_time: a.log_time,
            field: field.into(),
            recorded: x,
            replayed: y,
            record: false,
        };
        if a.topic != b.topic {
            return Some(d("topic", a.topic.clone(), b.topic.clone()));
        }
        if a.sequence != b.sequence {
            return Some(d("sequence", a.sequence.to_string(), b.sequence.to_string()));
        }
        if a.log_time != b.log_time {
            return Some(d("log_time", a.log_time.to_string(), b.log_time.to_string()));
        }
        if a.publish_time != b.publish_time {
            return Some(d(
                "publish_time",
                a.publish_time.to_string(),
                b.publish_time.to_string(),
            ));
        }
        if a.data != b.data || a.encoding != b.encoding {
            let pa = super::proto::to_json(&a.schema, &a.encoding, &a.data);
            let pb = super::proto::to_json(&b.schema, &b.encoding, &b.data);
            let bytes = |m: &Message| format!("{} bytes of {}", m.data.len(), m.encoding);
            match (pa, pb) {
                (Ok(x), Ok(y)) => match field_difference(&x, &y, String::new()) {
                    Some((path, vx, vy)) => return Some(d(&path, vx, vy)),
                    // Two encodings of the same values: a `dyad-trace/1` (JSON) recording
                    // replayed by a protobuf build agrees message by message.
                    None if a.encoding != b.encoding => {}
                    None => return Some(d("payload bytes", bytes(a), bytes(b))),
                },
                _ => return Some(d("payload (not decodable)", bytes(a), bytes(b))),
            }
        }
    }
    if recorded.len() != replayed.len() {
        let i = recorded.len().min(replayed.len());
        let at = recorded.get(i).or(replayed.get(i));
        return Some(Difference {
            index: i,
            topic: at.map(|m| m.topic.clone()).unwrap_or_default(),
            log_time: at.map(|m| m.log_time).unwrap_or(0),
            field: "count".into(),
            recorded: recorded.len().to_string(),
            replayed: replayed.len().to_string(),
            record: false,
        });
    }
    None
}

fn field_difference(a: &serde_json::Value, b: &serde_json::Value, path: String) -> Option<(String, String, String)> {
    use serde_json::Value::*;
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match (a, b) {
        (Object(x), Object(y)) => {
            for (k, va) in x {
                match y.get(k) {
                    Some(vb) => {
                        if let Some(r) = field_difference(va, vb, join(k)) {
                            return Some(r);
                        }
                    }
                    None => return Some((join(k), va.to_string(), "(missing)".into())),
                }
            }
            y.keys()
                .find(|k| !x.contains_key(*k))
                .map(|k| (join(k), "(missing)".into(), y[k].to_string()))
        }
        (Array(x), Array(y)) => {
            for (i, (va, vb)) in x.iter().zip(y).enumerate() {
                if let Some(r) = field_difference(va, vb, format!("{path}[{i}]")) {
                    return Some(r);
                }
            }
            (x.len() != y.len()).then(|| (format!("{path}.length"), x.len().to_string(), y.len().to_string()))
        }
        // One number, whichever encoding wrote it (JSON may write 1 where protobuf has 1.0);
        // `dyad-trace/1` wrote every non-finite number as null.
        (Number(x), Number(y)) if x.as_f64() == y.as_f64() => None,
        (Null, String(s)) | (String(s), Null) if matches!(s.as_str(), "inf" | "-inf" | "nan") => None,
        _ => (a != b).then(|| {
            (
                if path.is_empty() { "payload".into() } else { path },
                a.to_string(),
                b.to_string(),
            )
        }),
    }
}

/// Column names, columns, sample period (s).
pub type SignalColumns = (Vec<String>, Vec<Vec<f64>>, f64);

/// Why a trace's `/signals` cannot be read back as columns.
#[derive(Clone, Debug, PartialEq)]
pub enum SignalsError {
    /// The file's messages cannot be read (the MCAP reader's message).
    Unreadable(String),
    /// The `/signals` channel has no `columns` metadata.
    NoColumns,
    /// A `/signals` message cannot be decoded (the decoder's message).
    Undecodable(String),
    /// A message with another number of values than the channel has columns.
    Width {
        /// Values in the message.
        values: usize,
        /// Columns of the channel.
        columns: usize,
    },
    /// Fewer than two messages: no sample period.
    TooShort,
}

impl std::fmt::Display for SignalsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SignalsError::Unreadable(e) => write!(f, "cannot read messages: {e}"),
            SignalsError::NoColumns => f.write_str("the /signals channel names no columns"),
            SignalsError::Undecodable(e) => write!(f, "a /signals message cannot be decoded: {e}"),
            SignalsError::Width { values, columns } => {
                write!(f, "a /signals message has {values} values for {columns} columns")
            }
            SignalsError::TooShort => f.write_str("the recording has fewer than two /signals messages"),
        }
    }
}

impl std::error::Error for SignalsError {}

/// The run's columns rebuilt from `/signals` (for `dyad monitor --mcap`): names from the
/// channel's `columns` metadata, columns, and the sample period from the log times.
pub fn signal_columns(bytes: &[u8]) -> Result<SignalColumns, SignalsError> {
    let stream = mcap::MessageStream::new_with_options(bytes, Options::IgnoreEndMagic | Options::ValidateChunkCrcs)
        .map_err(|e| SignalsError::Unreadable(e.to_string()))?;
    let mut names: Vec<String> = Vec::new();
    let mut cols: Vec<Vec<f64>> = Vec::new();
    let mut times = Vec::new();
    for m in stream {
        let Ok(m) = m else { break };
        if m.channel.topic != "/signals" {
            continue;
        }
        if names.is_empty() {
            names = m
                .channel
                .metadata
                .get("columns")
                .map(|c| c.split(';').map(String::from).collect())
                .unwrap_or_default();
            if names.is_empty() {
                return Err(SignalsError::NoColumns);
            }
            cols = vec![Vec::new(); names.len()];
        }
        let (_, values) =
            super::proto::signals(&m.channel.message_encoding, &m.data).map_err(SignalsError::Undecodable)?;
        if values.len() != names.len() {
            return Err(SignalsError::Width {
                values: values.len(),
                columns: names.len(),
            });
        }
        for (c, x) in cols.iter_mut().zip(values) {
            c.push(x);
        }
        times.push(m.log_time);
    }
    if times.len() < 2 {
        return Err(SignalsError::TooShort);
    }
    let period = (times[1] - times[0]) as f64 * 1e-9;
    Ok((names, cols, period))
}
