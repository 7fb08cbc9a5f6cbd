//! Diagnostics: every problem found in a scenario, with where it is and how to fix it.
//!
//! A [`Diagnostic`] names the kind of problem, the span it was found at, what was found, what
//! was expected and a one-line hint. Loading collects every problem of a validation pass and
//! returns them together as an [`Error`] (the source map included, so it can render itself).
//! Rendering uses `codespan-reporting` for source snippets; `--json` callers use
//! [`Error::to_json`].

use crate::source::{SourceMap, Span};
use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label};
use codespan_reporting::files::{Error as FilesError, Files};
use codespan_reporting::term::{self, termcolor};
use std::fmt;
use std::ops::Range;

/// What kind of problem a diagnostic reports. Scripts may match on [`ErrorKind::code`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A file could not be read.
    Io,
    /// The file is not UTF-8 text.
    NotText,
    /// The YAML itself is malformed (syntax, tabs, duplicate keys, alias bombs, nesting).
    Yaml,
    /// The file holds no scenario.
    Empty,
    /// A key that the format does not define.
    UnknownKey,
    /// A required key is missing.
    MissingKey,
    /// A value of the wrong shape (a list where a number belongs, …).
    WrongType,
    /// A quantity of the wrong physical dimension (a force where a length belongs).
    WrongDimension,
    /// A unit the grammar does not know.
    UnknownUnit,
    /// NaN or an infinity.
    NotFinite,
    /// A value outside the field's allowed range.
    OutOfRange,
    /// Text that does not parse (quantities, distributions, formulas).
    Syntax,
    /// A signal name that no part of the scenario publishes.
    UnknownSignal,
    /// A reference to a target, body or grasp that is not defined.
    UndefinedName,
    /// An unknown model, controller kind, role or other enumerated word.
    UnknownVariant,
    /// Two things with the same name.
    Duplicate,
    /// A distribution whose parameters make no sense (low > high, σ ≤ 0, …).
    BadDistribution,
    /// A time interval `[a, b]` with a > b, negative or infinite bounds.
    BadInterval,
    /// A human with no intent timeline.
    EmptyTimeline,
    /// An `include:` that is missing, cyclic or leaves the scenario's folder.
    Include,
    /// A resource limit (file size, ticks, list lengths).
    Limit,
    /// A robot's URDF that is not XML, names no such link, or changed since it was hashed.
    BadUrdf,
    /// Things placed where the run cannot start: the object inside an obstacle, a grasp the
    /// robot cannot reach, a goal inside an obstacle.
    Placement,
    /// A combination this build does not simulate (a method on a plant it does not move).
    Unsupported,
    /// A learned model file (the conflict resolver's classifier) that is not usable.
    BadModel,
    /// A bug in Dyad rather than in the scenario.
    Internal,
}

impl ErrorKind {
    /// Stable short code, e.g. `unknown-key`.
    pub fn code(self) -> &'static str {
        match self {
            ErrorKind::Io => "io",
            ErrorKind::NotText => "not-text",
            ErrorKind::Yaml => "yaml",
            ErrorKind::Empty => "empty",
            ErrorKind::UnknownKey => "unknown-key",
            ErrorKind::MissingKey => "missing-key",
            ErrorKind::WrongType => "wrong-type",
            ErrorKind::WrongDimension => "wrong-dimension",
            ErrorKind::UnknownUnit => "unknown-unit",
            ErrorKind::NotFinite => "not-finite",
            ErrorKind::OutOfRange => "out-of-range",
            ErrorKind::Syntax => "syntax",
            ErrorKind::UnknownSignal => "unknown-signal",
            ErrorKind::UndefinedName => "undefined-name",
            ErrorKind::UnknownVariant => "unknown-variant",
            ErrorKind::Duplicate => "duplicate",
            ErrorKind::BadDistribution => "bad-distribution",
            ErrorKind::BadInterval => "bad-interval",
            ErrorKind::EmptyTimeline => "empty-timeline",
            ErrorKind::Include => "include",
            ErrorKind::Limit => "limit",
            ErrorKind::BadUrdf => "bad-urdf",
            ErrorKind::Placement => "placement",
            ErrorKind::Unsupported => "unsupported",
            ErrorKind::BadModel => "bad-model",
            ErrorKind::Internal => "internal",
        }
    }
}

/// One problem in a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// What kind of problem.
    pub kind: ErrorKind,
    /// Where (absent only for whole-file problems such as an unreadable file).
    pub span: Option<Span>,
    /// What was found, in one sentence.
    pub message: String,
    /// What the format expects there.
    pub expected: Option<String>,
    /// A one-line fix.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic at `span`.
    pub fn new(kind: ErrorKind, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            kind,
            span: Some(span),
            message: message.into(),
            expected: None,
            help: None,
        }
    }

    /// A diagnostic about a whole file.
    pub fn whole_file(kind: ErrorKind, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            kind,
            span: None,
            message: message.into(),
            expected: None,
            help: None,
        }
    }

    /// Adds what was expected.
    pub fn expected(mut self, e: impl Into<String>) -> Diagnostic {
        self.expected = Some(e.into());
        self
    }

    /// Adds a one-line fix.
    pub fn help(mut self, h: impl Into<String>) -> Diagnostic {
        self.help = Some(h.into());
        self
    }

    /// Adds a "did you mean" hint when one of `candidates` is close to `found`.
    pub fn suggest<'a>(self, found: &str, candidates: impl IntoIterator<Item = &'a str>) -> Diagnostic {
        match did_you_mean(found, candidates) {
            Some(s) => self.help(format!("did you mean `{s}`?")),
            None => self,
        }
    }
}

/// Jaro–Winkler similarity (strsim) at or above which a candidate is offered as "did you
/// mean". Our choice, by what it offers: a slip of a letter or two in a key or name scores
/// well above it (`stifness`/`stiffness` 0.978, `reaction_dealy`/`reaction_delay` 0.986,
/// `follwer`/`follower` 0.975), words that merely share letters score well below
/// (`mass`/`max_force` 0.574, `grasp`/`gravity` 0.676). The figures are Python
/// jellyfish's, which the test below checks strsim against.
pub const SUGGEST_THRESHOLD: f64 = 0.8;

/// The candidate most similar to `found`, if it is similar enough.
pub fn did_you_mean<'a>(found: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = found.to_ascii_lowercase();
    candidates
        .into_iter()
        .map(|c| (strsim::jaro_winkler(&lower, &c.to_ascii_lowercase()), c))
        .filter(|(s, _)| *s >= SUGGEST_THRESHOLD)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

/// Every problem found while loading a scenario, with the files they point into.
#[derive(Clone, Debug)]
pub struct Error {
    /// The files read (for rendering).
    pub sources: SourceMap,
    /// The problems, in file order.
    pub diagnostics: Vec<Diagnostic>,
}

impl Error {
    /// An error of one diagnostic.
    pub fn single(sources: SourceMap, d: Diagnostic) -> Error {
        Error {
            sources,
            diagnostics: vec![d],
        }
    }

    /// Renders every diagnostic with source snippets (ANSI colours when `color`).
    pub fn render(&self, color: bool) -> String {
        let mut buf = if color {
            termcolor::Buffer::ansi()
        } else {
            termcolor::Buffer::no_color()
        };
        let config = term::Config::default();
        for d in &self.diagnostics {
            let cs = self.to_codespan(d);
            let view = FilesView(&self.sources, d.span.map(|s| (s.file.0 as usize, s.start as usize)));
            if term::emit(&mut buf, &config, &view, &cs).is_err() {
                // A span outside its file is a bug of ours; still say what was wrong.
                buf_write(&mut buf, &format!("error[{}]: {}\n", d.kind.code(), d.message));
            }
        }
        String::from_utf8_lossy(buf.as_slice()).into_owned()
    }

    fn to_codespan(&self, d: &Diagnostic) -> CsDiagnostic<usize> {
        let mut cs = CsDiagnostic::error().with_code(d.kind.code()).with_message(&d.message);
        match d.span {
            Some(span) => {
                // A span longer than a snippet shows is underlined for its first
                // SNIPPET_BYTES (a 300 KB formula is not reprinted).
                let (start, end) = (span.start as usize, span.end as usize);
                let end = self
                    .sources
                    .files()
                    .get(span.file.0 as usize)
                    .map_or(end, |f| boundary(&f.text, end.min(start + SNIPPET_BYTES)));
                let label = Label::primary(span.file.0 as usize, start..end);
                cs = cs.with_labels(vec![match &d.expected {
                    Some(e) => label.with_message(format!("expected {e}")),
                    None => label,
                }]);
            }
            None => {
                if let Some(f) = self.sources.files().first() {
                    cs = cs.with_notes(vec![format!("in {}", f.name)]);
                }
                if let Some(e) = &d.expected {
                    cs = cs.with_notes(vec![format!("expected {e}")]);
                }
            }
        }
        if let Some(h) = &d.help {
            cs.notes.push(format!("help: {h}"));
        }
        if d.kind == ErrorKind::Internal {
            cs.notes
                .push("this is a bug in dyad, not in the scenario: please report it".into());
        }
        cs
    }

    /// The diagnostics as JSON: `[{code, file, line, column, message, expected, help}]`.
    pub fn to_json(&self) -> serde_json::Value {
        let items: Vec<serde_json::Value> = self
            .diagnostics
            .iter()
            .map(|d| {
                let (file, line, col) = match d.span.and_then(|s| self.sources.get(s.file).map(|f| (s, f))) {
                    Some((s, f)) => {
                        let (l, c) = f.line_col(s.start as usize);
                        (f.name.clone(), l, c)
                    }
                    None => (
                        self.sources.files().first().map(|f| f.name.clone()).unwrap_or_default(),
                        0,
                        0,
                    ),
                };
                serde_json::json!({
                    "code": d.kind.code(),
                    "file": file,
                    "line": line,
                    "column": col,
                    "message": d.message,
                    "expected": d.expected,
                    "help": d.help,
                })
            })
            .collect();
        serde_json::Value::Array(items)
    }

    /// `file:line:col` of each diagnostic (for tests and one-line summaries).
    pub fn locations(&self) -> Vec<String> {
        self.diagnostics
            .iter()
            .map(|d| match d.span {
                Some(s) => self.sources.location(s),
                None => self.sources.files().first().map(|f| f.name.clone()).unwrap_or_default(),
            })
            .collect()
    }

    /// Whether any diagnostic is of `kind`.
    pub fn has(&self, kind: ErrorKind) -> bool {
        self.diagnostics.iter().any(|d| d.kind == kind)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(false))
    }
}

impl std::error::Error for Error {}

fn buf_write(buf: &mut termcolor::Buffer, s: &str) {
    use std::io::Write;
    let _ = buf.write_all(s.as_bytes());
}

/// Adapter from our [`SourceMap`] to codespan's `Files`.
/// Longest part of a source line a diagnostic shows; a longer line is cut to a window
/// around the problem, so a hostile one-line file (a 1 MiB flow sequence, a formula of 16k
/// terms) gives an error of a few lines, not the whole file again.
const SNIPPET_BYTES: usize = 160;

/// The largest char boundary of `text` at or below `i`.
fn boundary(text: &str, i: usize) -> usize {
    let mut i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The files as codespan sees them, with long lines cut: the line holding the focus (the
/// diagnostic's start) to a window around it, any other to its first [`SNIPPET_BYTES`].
/// Columns stay those of the whole line.
struct FilesView<'a>(&'a SourceMap, Option<(usize, usize)>);

impl FilesView<'_> {
    fn whole_line(&self, id: usize, line_index: usize) -> Result<Range<usize>, FilesError> {
        let f = self.0.files().get(id).ok_or(FilesError::FileMissing)?;
        let starts = f.line_starts();
        let start = *starts.get(line_index).ok_or(FilesError::LineTooLarge {
            given: line_index,
            max: starts.len() - 1,
        })?;
        let end = starts.get(line_index + 1).copied().unwrap_or(f.text.len());
        Ok(start..end)
    }
}

impl<'a> Files<'a> for FilesView<'a> {
    type FileId = usize;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<&'a str, FilesError> {
        self.0
            .files()
            .get(id)
            .map(|f| f.name.as_str())
            .ok_or(FilesError::FileMissing)
    }

    fn source(&'a self, id: usize) -> Result<&'a str, FilesError> {
        self.0
            .files()
            .get(id)
            .map(|f| f.text.as_str())
            .ok_or(FilesError::FileMissing)
    }

    fn line_index(&'a self, id: usize, byte_index: usize) -> Result<usize, FilesError> {
        let f = self.0.files().get(id).ok_or(FilesError::FileMissing)?;
        Ok(match f.line_starts().binary_search(&byte_index) {
            Ok(i) => i,
            Err(i) => i - 1,
        })
    }

    fn line_range(&'a self, id: usize, line_index: usize) -> Result<Range<usize>, FilesError> {
        let whole = self.whole_line(id, line_index)?;
        if whole.len() <= 2 * SNIPPET_BYTES {
            return Ok(whole);
        }
        let text = &self.0.files()[id].text;
        let (from, to) = match self.1 {
            Some((file, at)) if file == id && whole.contains(&at) => {
                let from = at.saturating_sub(SNIPPET_BYTES / 2).max(whole.start);
                (from, (at + 2 * SNIPPET_BYTES).min(whole.end))
            }
            _ => (whole.start, whole.start + SNIPPET_BYTES),
        };
        Ok(boundary(text, from)..boundary(text, to))
    }

    fn column_number(&'a self, id: usize, line_index: usize, byte_index: usize) -> Result<usize, FilesError> {
        let whole = self.whole_line(id, line_index)?;
        let text = &self.0.files()[id].text;
        let to = boundary(text, byte_index.clamp(whole.start, whole.end));
        Ok(text[whole.start..to].chars().count() + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_suggestion_threshold_separates_slips_from_strangers() {
        // Jaro–Winkler similarities computed by Python's jellyfish 1.3.0, an independent
        // implementation.
        for (a, b, jellyfish) in [
            ("stifness", "stiffness", 0.9778),
            ("reaction_dealy", "reaction_delay", 0.9857),
            ("follwer", "follower", 0.975),
            ("mass", "max_force", 0.5741),
            ("grasp", "gravity", 0.6762),
        ] {
            let s = strsim::jaro_winkler(a, b);
            assert!((s - jellyfish).abs() < 1e-4, "{a}/{b}: {s}");
        }
        assert_eq!(did_you_mean("stifness", ["stiffness", "damping"]), Some("stiffness"));
        assert_eq!(did_you_mean("mass", ["max_force", "grasp"]), None);
    }
}
