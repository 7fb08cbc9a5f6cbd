//! Replay against forged traces: a recording rewritten record by record with the published
//! mcap writer (valid CRCs, another chunk layout), once faithfully and once with one thing
//! changed each time. The faithful copy replays as identical; every forgery is named.

use dyad_explore::pipeline::{Context, record_in_memory};
use mcap::records::Record;
use std::borrow::Cow;
use std::collections::BTreeMap;

fn context() -> Context {
    Context {
        build: dyad_engine::record::Build {
            version: "test".into(),
            commit: "forged".into(),
        },
        resources: dyad_engine::Resources::new(),
    }
}

/// One change a forger makes while copying a recording.
enum Forge {
    Nothing,
    /// (metadata record, key, new value)
    Metadata(&'static str, &'static str, &'static str),
    /// (topic, metadata key, new value)
    ChannelMetadata(&'static str, &'static str, String),
    /// A second attachment of this name after the first.
    ExtraAttachment(&'static str),
    /// The schema of this name gets other data.
    SchemaData(&'static str),
    /// Every message's publish time one nanosecond later.
    PublishTime,
}

/// The recording `bytes` copied by mcap's own writer, with `forge` applied.
fn rewrite(bytes: &[u8], forge: &Forge) -> Vec<u8> {
    let mut w = mcap::WriteOptions::new()
        .compression(None)
        .chunk_size(Some(1 << 16))
        .create(std::io::Cursor::new(Vec::new()))
        .unwrap();
    let records = mcap::read::ChunkFlattener::new(bytes).unwrap();
    for r in records {
        match r.unwrap() {
            Record::Schema { header, data } => {
                let data: Vec<u8> = match forge {
                    Forge::SchemaData(n) if header.name == *n => b"{\"type\":\"string\"}".to_vec(),
                    _ => data.into_owned(),
                };
                w.add_schema_with_id(header.id, &header.name, &header.encoding, &data)
                    .unwrap();
            }
            Record::Channel(c) => {
                let mut metadata: BTreeMap<String, String> = c.metadata.clone();
                if let Forge::ChannelMetadata(topic, key, value) = forge
                    && c.topic == *topic
                {
                    metadata.insert(key.to_string(), value.clone());
                }
                w.add_channel_with_id(c.id, c.schema_id, &c.topic, &c.message_encoding, &metadata)
                    .unwrap();
            }
            Record::Message { mut header, data } => {
                if let Forge::PublishTime = forge {
                    header.publish_time += 1;
                }
                w.write_to_known_channel(&header, &data).unwrap();
            }
            Record::Attachment { header, data, .. } => {
                let a = mcap::Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name.clone(),
                    media_type: header.media_type.clone(),
                    data: Cow::Borrowed(&data),
                };
                w.attach(&a).unwrap();
                if let Forge::ExtraAttachment(n) = forge
                    && header.name == *n
                {
                    w.attach(&a).unwrap();
                }
            }
            Record::Metadata(mut m) => {
                if let Forge::Metadata(name, key, value) = forge
                    && m.name == *name
                {
                    m.metadata.insert(key.to_string(), value.to_string());
                }
                w.write_metadata(&m).unwrap();
            }
            _ => {}
        }
    }
    w.finish().unwrap();
    w.into_inner().into_inner()
}

#[test]
fn every_forged_record_is_named_and_a_faithful_copy_is_identical() {
    let cx = context();
    let inst = dyad_dsl::load_str("d", dyad_dsl::DEFAULT_SCENARIO)
        .unwrap()
        .scenario
        .nominal();
    let (executed, bytes) = record_in_memory(&inst, 1, &cx).unwrap();
    let outcome = executed.summary.outcome.clone();
    let other = if outcome == "holds" { "violated" } else { "holds" };
    let replay = |forge: Forge| {
        let forged = rewrite(&bytes, &forge);
        assert_ne!(forged, bytes, "the copy is written differently (no compression)");
        // The copy is whole: its CRCs check out, so replay compares rather than refuses.
        assert!(dyad_engine::record::read::inspect(&forged).error.is_none());
        dyad_explore::replay::replay("forged", &forged, &cx).unwrap().difference
    };
    assert_eq!(
        replay(Forge::Nothing),
        None,
        "a faithful copy in another layout is the same recording"
    );
    let columns = dyad_trace::Layout::for_instance(&inst).names().join(";");
    let swapped = columns.replacen("object.pose.x;object.pose.y", "object.pose.y;object.pose.x", 1);
    assert_ne!(swapped, columns);
    for (forge, topic, field) in [
        (
            Forge::Metadata("dyad.result", "outcome", other),
            "metadata `dyad.result`",
            "outcome",
        ),
        (
            Forge::Metadata("dyad.run", "seed", "12345"),
            "metadata `dyad.run`",
            "seed",
        ),
        (
            Forge::ChannelMetadata("/signals", "columns", swapped),
            "channel `/signals`",
            "metadata.columns",
        ),
        (
            Forge::ExtraAttachment("instance.yaml"),
            "attachment `instance.yaml`",
            "record",
        ),
        (Forge::SchemaData("dyad.Verdict"), "schema `dyad.Verdict`", "data"),
    ] {
        let d = replay(forge).unwrap_or_else(|| panic!("{topic} forged, yet identical"));
        assert!(d.record && d.topic == topic && d.field == field, "{d:?}");
    }
    let d = replay(Forge::PublishTime).expect("publish times shifted, yet identical");
    assert!(!d.record && d.field == "publish_time", "{d:?}");
}
