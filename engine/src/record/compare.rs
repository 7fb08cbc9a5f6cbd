//! Replay compares everything it re-creates, not only the messages: a recording's header,
//! schemas, channels (with their metadata, such as `/signals`' column names that `dyad
//! monitor --mcap` reads), attachments, metadata records (`dyad.run`, `dyad.result`) and the
//! summary's statistics. A `dyad.result` rewritten to `holds`, a swapped column mapping or a
//! forged seed once passed as "identical" because only messages were compared.
//!
//! Records that only say where other records are (message, chunk, attachment and metadata
//! indexes, summary offsets, the footer, the data end) are left out: another build may
//! compress differently and place things elsewhere, and their CRCs are `dyad inspect`'s
//! (`super::verify`). Across builds, the build's own identity (`dyad.run`'s version and
//! commit) is left out too; replay warns about it instead. Across layouts (a `dyad-trace/1`
//! JSON recording replayed by a protobuf build), the encoding is what changed: schemas'
//! encodings and bytes, channels' message encodings and `dyad.run`'s `layout` are left out,
//! the messages having been compared by value. The header's library string names
//! the tool that wrote the file, not the run, and is never compared.

use super::read::Difference;
use mcap::records::Record;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;

/// A record reduced to what is compared: a label naming it and its fields as text.
type Reduced = (String, BTreeMap<String, String>);

fn digest(data: &[u8]) -> String {
    let h: String = Sha256::digest(data)
        .iter()
        .take(8)
        .map(|b| format!("{b:02x}"))
        .collect();
    format!("{} bytes, SHA-256 {h}…", data.len())
}

/// The compared records of a recording, in file order (chunks flattened), or why it
/// cannot be read.
fn reduced(bytes: &[u8], same_build: bool, same_layout: bool) -> Result<Vec<Reduced>, String> {
    use mcap::read::Options;
    let reader =
        mcap::read::ChunkFlattener::new_with_options(bytes, Options::IgnoreEndMagic | Options::ValidateChunkCrcs)
            .map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for r in reader {
        let r = r.map_err(|e| e.to_string())?;
        let f = |pairs: Vec<(&str, String)>| pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        out.push(match r {
            // The library string names the writing tool, not the run.
            Record::Header(h) => ("the header".to_string(), f(vec![("profile", h.profile)])),
            Record::Schema { header, .. } if !same_layout => (
                format!("schema `{}`", header.name),
                f(vec![("id", header.id.to_string())]),
            ),
            Record::Schema { header, data } => (
                format!("schema `{}`", header.name),
                f(vec![
                    ("id", header.id.to_string()),
                    ("encoding", header.encoding),
                    ("data", digest(&data)),
                ]),
            ),
            Record::Channel(c) => {
                let mut fields: BTreeMap<String, String> = c
                    .metadata
                    .iter()
                    .map(|(k, v)| (format!("metadata.{k}"), v.clone()))
                    .collect();
                fields.insert("id".into(), c.id.to_string());
                fields.insert("schema_id".into(), c.schema_id.to_string());
                if same_layout {
                    fields.insert("message_encoding".into(), c.message_encoding);
                }
                (format!("channel `{}`", c.topic), fields)
            }
            Record::Attachment { header, data, crc } => (
                format!("attachment `{}`", header.name),
                f(vec![
                    ("log_time", header.log_time.to_string()),
                    ("create_time", header.create_time.to_string()),
                    ("media_type", header.media_type),
                    ("data", digest(&data)),
                    ("crc", format!("{crc:08x}")),
                ]),
            ),
            Record::Metadata(m) => {
                let mut fields = m.metadata.clone();
                if !same_build && m.name == "dyad.run" {
                    fields.remove("dyad_version");
                    fields.remove("git_commit");
                }
                if !same_layout && m.name == "dyad.run" {
                    fields.remove("layout");
                }
                (format!("metadata `{}`", m.name), fields)
            }
            Record::Statistics(s) => {
                let mut fields: BTreeMap<String, String> = s
                    .channel_message_counts
                    .iter()
                    .map(|(id, n)| (format!("channel_message_counts.{id}"), n.to_string()))
                    .collect();
                for (k, v) in [
                    ("message_count", s.message_count.to_string()),
                    ("schema_count", s.schema_count.to_string()),
                    ("channel_count", s.channel_count.to_string()),
                    ("attachment_count", s.attachment_count.to_string()),
                    ("metadata_count", s.metadata_count.to_string()),
                    ("message_start_time", s.message_start_time.to_string()),
                    ("message_end_time", s.message_end_time.to_string()),
                ] {
                    fields.insert(k.into(), v);
                }
                ("the statistics".to_string(), fields)
            }
            Record::Unknown { opcode, data } => (
                format!("a record of opcode {opcode:#04x}"),
                f(vec![("data", digest(&data))]),
            ),
            // Messages are compared one by one elsewhere; the rest says where things are.
            Record::Message { .. }
            | Record::Footer(_)
            | Record::Chunk { .. }
            | Record::MessageIndex(_)
            | Record::ChunkIndex(_)
            | Record::AttachmentIndex(_)
            | Record::MetadataIndex(_)
            | Record::SummaryOffset(_)
            | Record::DataEnd(_) => continue,
        });
    }
    Ok(out)
}

/// The first record other than a message in which a recording and its re-recording differ
/// (`same_build`: whether one build wrote both; `same_layout`: whether both have one trace
/// layout). `Err` when either cannot be read.
pub fn first_record_difference(
    recorded: &[u8],
    replayed: &[u8],
    same_build: bool,
    same_layout: bool,
) -> Result<Option<Difference>, String> {
    let (a, b) = (
        reduced(recorded, same_build, same_layout)?,
        reduced(replayed, same_build, same_layout)?,
    );
    let d = |index: usize, topic: String, field: String, x: String, y: String| Difference {
        index,
        topic,
        log_time: 0,
        field,
        recorded: x,
        replayed: y,
        record: true,
    };
    for (i, ((la, fa), (lb, fb))) in a.iter().zip(&b).enumerate() {
        if la != lb {
            return Ok(Some(d(i, la.clone(), "record".into(), la.clone(), lb.clone())));
        }
        let keys: std::collections::BTreeSet<&String> = fa.keys().chain(fb.keys()).collect();
        if let Some(k) = keys.into_iter().find(|k| fa.get(*k) != fb.get(*k)) {
            let show = |m: &BTreeMap<String, String>| m.get(k).cloned().unwrap_or_else(|| "(missing)".into());
            return Ok(Some(d(i, la.clone(), k.clone(), show(fa), show(fb))));
        }
    }
    if a.len() != b.len() {
        let i = a.len().min(b.len());
        let label = a.get(i).or(b.get(i)).map(|r| r.0.clone()).unwrap_or_default();
        return Ok(Some(d(
            i,
            label,
            "records".into(),
            a.len().to_string(),
            b.len().to_string(),
        )));
    }
    Ok(None)
}
