//! The framing every learned-model file shares: one header line `MAGIC <version> <sha256>\n`,
//! then the body whose SHA-256 (lowercase hex) the header states, then a newline. A reader
//! refuses a file with another magic word, another version, or a body whose digest differs
//! (a damaged or edited file), before it parses anything.

/// The file's bytes for `body`.
pub fn frame(magic: &str, version: u32, body: &[u8]) -> Vec<u8> {
    let sha = dyad_dsl::files::sha256_hex(body);
    let mut out = format!("{magic} {version} {sha}\n").into_bytes();
    out.extend_from_slice(body);
    out.push(b'\n');
    out
}

/// The checked body of a framed file; `what` names the kind of file and `make` the command
/// that writes one, for the messages.
pub fn unframe<'a>(bytes: &'a [u8], magic: &str, version: u32, what: &str, make: &str) -> Result<&'a [u8], String> {
    let Some(nl) = bytes.iter().position(|&b| b == b'\n') else {
        return Err(format!("file has no header line (is it a {what}? `{make}` writes one)"));
    };
    let header = std::str::from_utf8(&bytes[..nl]).unwrap_or("");
    let words: Vec<&str> = header.split(' ').collect();
    if words.len() != 3 || words[0] != magic {
        return Err(format!(
            "file does not start with `{magic} <version> <sha256>` (is it a {what}?)"
        ));
    }
    if words[1] != version.to_string() {
        return Err(format!(
            "file has format version {}; this build reads version {version} (make it again with `{make}`)",
            words[1]
        ));
    }
    let mut body = &bytes[nl + 1..];
    if body.last() == Some(&b'\n') {
        body = &body[..body.len() - 1];
    }
    let sha = dyad_dsl::files::sha256_hex(body);
    if !words[2].eq_ignore_ascii_case(&sha) {
        return Err(format!(
            "file's body has SHA-256 {sha}, not the {} its header states: the file is damaged",
            words[2]
        ));
    }
    Ok(body)
}
