//! Where every value of a YAML file is: a map from dotted paths to byte spans.
//!
//! serde_yaml gives typed values but no positions for them, so the loader walks the same text
//! once more with yaml-rust2's event parser, which marks each event. Paths look like
//! `partners.human.intent[1].when`; a key's own span is stored under the path with `#key`
//! appended so that "unknown key" errors point at the key.

use crate::source::{FileId, Span};
use std::collections::BTreeMap;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::{Marker, TScalarStyle};

/// Deepest nesting the index records (serde_yaml refuses deeper files anyway).
const MAX_DEPTH: usize = 64;

/// Path → span of the value there (and `path#key` → span of its key).
#[derive(Clone, Debug, Default)]
pub struct SpanIndex {
    map: BTreeMap<String, Span>,
    /// Span of the whole document (fallback).
    pub root: Span,
    /// Keys that appear twice in one mapping: (path, span of the second occurrence).
    pub duplicates: Vec<(String, Span)>,
    /// The first YAML tag (`!foo`, `!!str`) in the file and where: serde_yaml drops tags it
    /// does not know without a word, so the loader refuses them.
    pub tag: Option<(String, Span)>,
}

impl SpanIndex {
    /// Builds the index of one file's text. A text yaml-rust2 cannot parse gives an index
    /// that only knows the whole file (serde_yaml will already have reported the problem).
    pub fn build(file: FileId, text: &str) -> SpanIndex {
        let offsets = CharOffsets::new(text);
        let mut b = Builder {
            file,
            text,
            offsets,
            stack: Vec::new(),
            index: SpanIndex {
                map: BTreeMap::new(),
                root: Span::new(file, 0, text.len().min(1)),
                duplicates: Vec::new(),
                tag: None,
            },
        };
        let mut parser = Parser::new_from_str(text);
        let _ = parser.load(&mut b, false);
        b.index
    }

    /// Span of the value at `path`, or of the nearest ancestor that has one.
    pub fn get(&self, path: &str) -> Span {
        let mut p = path.to_string();
        loop {
            if let Some(s) = self.map.get(&p) {
                return *s;
            }
            match p.rfind(['.', '[']) {
                Some(i) => p.truncate(i),
                None => return self.root,
            }
        }
    }

    /// Span of the key at `path` (falls back to the value's span).
    pub fn key(&self, path: &str) -> Span {
        self.map
            .get(&format!("{path}#key"))
            .copied()
            .unwrap_or_else(|| self.get(path))
    }

    /// Whether a value is recorded at exactly `path`.
    pub fn contains(&self, path: &str) -> bool {
        self.map.contains_key(path)
    }

    /// Adds every entry of `other` (later files win).
    pub fn overlay(&mut self, other: &SpanIndex) {
        for (k, v) in &other.map {
            self.map.insert(k.clone(), *v);
        }
    }
}

struct CharOffsets {
    ascii: bool,
    bytes: Vec<usize>,
}

impl CharOffsets {
    fn new(text: &str) -> CharOffsets {
        if text.is_ascii() {
            CharOffsets {
                ascii: true,
                bytes: Vec::new(),
            }
        } else {
            let mut bytes: Vec<usize> = text.char_indices().map(|(i, _)| i).collect();
            bytes.push(text.len());
            CharOffsets { ascii: false, bytes }
        }
    }
    fn byte(&self, char_index: usize, len: usize) -> usize {
        if self.ascii {
            char_index.min(len)
        } else {
            self.bytes.get(char_index).copied().unwrap_or(len)
        }
    }
}

enum Frame {
    Map { path: String, key: Option<String> },
    Seq { path: String, index: usize },
}

struct Builder<'a> {
    file: FileId,
    text: &'a str,
    offsets: CharOffsets,
    stack: Vec<Frame>,
    index: SpanIndex,
}

impl Builder<'_> {
    /// The path of the value about to be read, or `None` when a key is expected next.
    fn value_path(&mut self) -> Option<String> {
        match self.stack.last_mut() {
            None => Some(String::new()),
            Some(Frame::Map { path, key }) => key.take().map(|k| join(path, &k)),
            Some(Frame::Seq { path, index }) => {
                let p = format!("{path}[{index}]");
                *index += 1;
                Some(p)
            }
        }
    }

    fn record(&mut self, path: &str, start: usize, len: usize) {
        if self.stack.len() > MAX_DEPTH || path.is_empty() {
            return;
        }
        let s = self.offsets.byte(start, self.text.len());
        let e = self.offsets.byte(start + len.max(1), self.text.len());
        self.index.map.insert(path.to_string(), Span::new(self.file, s, e));
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

impl MarkedEventReceiver for Builder<'_> {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        if let Event::Scalar(_, _, _, Some(t)) | Event::SequenceStart(_, Some(t)) | Event::MappingStart(_, Some(t)) =
            &ev
            && self.index.tag.is_none()
        {
            let s = self.offsets.byte(mark.index(), self.text.len());
            let e = self.offsets.byte(mark.index() + 1, self.text.len());
            self.index.tag = Some((format!("{}{}", t.handle, t.suffix), Span::new(self.file, s, e)));
        }
        match ev {
            Event::Scalar(value, style, _, _) => {
                let len = value.chars().count()
                    + match style {
                        TScalarStyle::SingleQuoted | TScalarStyle::DoubleQuoted => 2,
                        _ => 0,
                    };
                let expecting_key = matches!(self.stack.last(), Some(Frame::Map { key: None, .. }));
                if expecting_key {
                    let parent = match self.stack.last() {
                        Some(Frame::Map { path, .. }) => path.clone(),
                        _ => String::new(),
                    };
                    let key_path = format!("{}#key", join(&parent, &value));
                    if self.index.map.contains_key(&key_path) && self.stack.len() <= MAX_DEPTH {
                        let s = self.offsets.byte(mark.index(), self.text.len());
                        let e = self.offsets.byte(mark.index() + len.max(1), self.text.len());
                        self.index
                            .duplicates
                            .push((join(&parent, &value), Span::new(self.file, s, e)));
                    }
                    self.record(&key_path, mark.index(), len);
                    if let Some(Frame::Map { key, .. }) = self.stack.last_mut() {
                        *key = Some(value);
                    }
                } else if let Some(p) = self.value_path() {
                    self.record(&p, mark.index(), len);
                }
            }
            Event::Alias(_) => {
                if let Some(p) = self.value_path() {
                    self.record(&p, mark.index(), 1);
                }
            }
            Event::MappingStart(..) | Event::SequenceStart(..) => {
                let is_map = matches!(ev, Event::MappingStart(..));
                let path = match self.value_path() {
                    Some(p) => p,
                    // A complex key: give it a throwaway path.
                    None => "<key>".to_string(),
                };
                self.record(&path, mark.index(), 1);
                self.stack.push(if is_map {
                    Frame::Map { path, key: None }
                } else {
                    Frame::Seq { path, index: 0 }
                });
            }
            Event::MappingEnd | Event::SequenceEnd => {
                self.stack.pop();
            }
            _ => {}
        }
    }
}
