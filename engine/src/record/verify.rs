//! What `dyad inspect` and `dyad replay` check before they believe a recording: the CRCs the
//! file carries and the summary's own counts.
//!
//! Reading messages validates each chunk's CRC, but a reader stops quietly at bytes that
//! parse as records of no kind (a zeroed last chunk reads as nothing, and its `/verdicts` and
//! `/log` vanish with no error). So the data section's CRC (the `DataEnd` record), the
//! summary's CRC (the footer) and the per-channel message counts of the summary's statistics
//! are all checked against the bytes and against what was read. A CRC of 0 means "not
//! computed" in MCAP; Dyad always writes both, so a 0 is reported as missing.

use std::collections::BTreeMap;

/// Bytes of the footer record with its opcode and length, then the closing magic.
const FOOTER_BYTES: usize = 1 + 8 + 8 + 8 + 4;
const MAGIC_BYTES: usize = 8;
/// Bytes of a `DataEnd` record (opcode, length, CRC).
const DATA_END_BYTES: usize = 1 + 8 + 4;

fn u64_at(b: &[u8], i: usize) -> u64 {
    u64::from_le_bytes(b[i..i + 8].try_into().expect("eight bytes"))
}

fn u32_at(b: &[u8], i: usize) -> u32 {
    u32::from_le_bytes(b[i..i + 4].try_into().expect("four bytes"))
}

/// Checks the data section's CRC and the summary's CRC of a whole recording (one that ends
/// with its footer and magic); the problem, with its byte position, if either does not hold.
pub fn crcs(bytes: &[u8]) -> Result<(), String> {
    let n = bytes.len();
    if n < MAGIC_BYTES * 2 + FOOTER_BYTES + DATA_END_BYTES || bytes[n - MAGIC_BYTES..] != *mcap::MAGIC {
        return Err("the file does not end with an MCAP footer and magic".into());
    }
    let footer = n - MAGIC_BYTES - FOOTER_BYTES;
    if bytes[footer] != mcap::records::op::FOOTER {
        return Err(format!("no footer record at byte {footer}"));
    }
    let summary_start = u64_at(bytes, footer + 9) as usize;
    let summary_crc = u32_at(bytes, footer + 25);
    // The data section ends where the summary starts (or at the footer, with no summary).
    let data_end_at = if summary_start == 0 { footer } else { summary_start };
    if summary_start > footer || data_end_at < MAGIC_BYTES + DATA_END_BYTES {
        return Err(format!(
            "the footer's summary offset {summary_start} lies outside the file"
        ));
    }
    if summary_start != 0 {
        if summary_crc == 0 {
            return Err("the footer carries no summary CRC".into());
        }
        // From the summary's start through the footer's field before the CRC.
        let got = crc32fast::hash(&bytes[summary_start..footer + 25]);
        if got != summary_crc {
            return Err(format!(
                "the summary (bytes {summary_start}–{footer}) does not match its CRC: the footer says {summary_crc:08x}, the bytes give {got:08x}"
            ));
        }
    }
    let data_end = data_end_at - DATA_END_BYTES;
    if bytes[data_end] != mcap::records::op::DATA_END || u64_at(bytes, data_end + 1) != 4 {
        return Err(format!("no data-end record before byte {data_end_at}"));
    }
    let want = u32_at(bytes, data_end + 9);
    if want == 0 {
        return Err("the data-end record carries no CRC".into());
    }
    let got = crc32fast::hash(&bytes[..data_end]);
    if got != want {
        return Err(format!(
            "the data section (bytes 0–{data_end}) does not match its CRC: the data-end record says {want:08x}, the bytes give {got:08x}"
        ));
    }
    Ok(())
}

/// Compares the messages read per topic with the summary's statistics.
pub fn counts(read: &BTreeMap<String, (String, u64)>, summary: &BTreeMap<String, u64>) -> Result<(), String> {
    for (topic, want) in summary {
        let got = read.get(topic).map_or(0, |t| t.1);
        if got != *want {
            return Err(format!(
                "the summary counts {want} messages on {topic} but {got} are readable"
            ));
        }
    }
    if let Some(topic) = read.keys().find(|t| !summary.contains_key(*t)) {
        return Err(format!("messages on {topic}, a topic the summary does not count"));
    }
    Ok(())
}
