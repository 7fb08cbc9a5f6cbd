//! How deep a YAML text's flow collections (`[…]`, `{…}`) nest, measured in one linear pass
//! before any YAML parser sees the text. The parsers refuse deep files, but only after
//! their scanner has done work that grows with the square of the depth (10,000 brackets took
//! 0.5 s and 50,000 took 4 s in the release build; a 1 MiB file of them would take many
//! minutes), so the depth is bounded here first.
//!
//! The pass follows YAML's own rule for where a flow collection may begin: inside one, every
//! bracket outside a quoted scalar is structural (plain scalars there may not hold flow
//! indicators); outside, a bracket opens a collection only where a value begins (after
//! `: `, `- `, `? ` or an indentation). Comments and quoted scalars are skipped. Block
//! nesting needs indentation, which the file-size limit already bounds.

/// Deepest flow nesting a scenario file may have; a scenario needs three or four.
pub const MAX_FLOW_DEPTH: usize = 64;

/// The byte offset of the bracket that first nests deeper than [`MAX_FLOW_DEPTH`], if any.
pub fn too_deep(text: &str) -> Option<usize> {
    let b = text.as_bytes();
    let mut depth = 0usize;
    // Whether a value may begin here (a bracket or quote would open one).
    let mut value_start = true;
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        match c {
            b'\n' => {
                value_start = true;
                i += 1;
            }
            b' ' | b'\t' | b'\r' => i += 1,
            b'#' if i == 0 || matches!(b[i - 1], b' ' | b'\t' | b'\n' | b'\r') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' | b'\'' if value_start => {
                i += 1;
                while i < b.len() {
                    if c == b'"' && b[i] == b'\\' {
                        i += 2;
                        continue;
                    }
                    if b[i] == c {
                        // `''` is an escaped quote inside a single-quoted scalar.
                        if c == b'\'' && b.get(i + 1) == Some(&b'\'') {
                            i += 2;
                            continue;
                        }
                        break;
                    }
                    i += 1;
                }
                i += 1;
                value_start = false;
            }
            b'[' | b'{' if value_start || depth > 0 => {
                depth += 1;
                if depth > MAX_FLOW_DEPTH {
                    return Some(i);
                }
                value_start = true;
                i += 1;
            }
            b']' | b'}' if depth > 0 => {
                depth -= 1;
                value_start = false;
                i += 1;
            }
            b',' if depth > 0 => {
                value_start = true;
                i += 1;
            }
            b':' | b'-' | b'?' if b.get(i + 1).is_none_or(|n| matches!(n, b' ' | b'\t' | b'\n' | b'\r')) => {
                value_start = true;
                i += 1;
            }
            b':' if depth > 0 => {
                value_start = true;
                i += 1;
            }
            _ => {
                value_start = false;
                i += 1;
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_nests_a_few_levels() {
        let t = "a: { b: [1, [2, {c: 3}]] }\nd:\n  - [x, y]\n";
        assert_eq!(too_deep(t), None);
    }

    #[test]
    fn the_bracket_past_the_limit_is_found() {
        let t = format!("a: {}", "[".repeat(MAX_FLOW_DEPTH + 5));
        assert_eq!(too_deep(&t), Some(3 + MAX_FLOW_DEPTH));
        let ok = format!("a: {}{}", "[".repeat(MAX_FLOW_DEPTH), "]".repeat(MAX_FLOW_DEPTH));
        assert_eq!(too_deep(&ok), None);
        let braces = format!("a: {}", "{a: ".repeat(MAX_FLOW_DEPTH + 1));
        assert!(too_deep(&braces).is_some());
    }

    #[test]
    fn brackets_in_scalars_and_comments_do_not_count() {
        let many = "[".repeat(200);
        for t in [
            format!("formula: always{many}\n"),
            format!("a: \"{many}\"\n"),
            format!("a: '{many}'' {many}'\n"),
            format!("# {many}\na: 1\n"),
            format!("a: [\"{many}\", '{many}']\n"),
            format!("a: x # {many}\n"),
        ] {
            assert_eq!(too_deep(&t), None, "{t}");
        }
    }

    #[test]
    fn a_mebibyte_of_brackets_is_answered_at_the_first_too_deep() {
        let t = format!("a: {}", "[".repeat(1 << 20));
        assert_eq!(too_deep(&t), Some(3 + MAX_FLOW_DEPTH));
        let balanced = "[1], ".repeat(200_000);
        assert_eq!(too_deep(&format!("a: [{balanced}]")), None);
    }
}
