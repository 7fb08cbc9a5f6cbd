//! Reading scenario files: size and encoding checks, YAML, `include:`, then validation.
//!
//! serde_yaml (archived upstream; kept behind this module) parses the text into a value tree
//! with its own limits on nesting depth and alias expansion ("billion laughs"), so resource
//! limits hold before anything is allocated for the scenario. `include:`d files are merged
//! under the including file (its keys win, mappings merge key by key, lists are replaced).
//! The merged tree is deserialized into [`crate::raw`] with the failing path recorded, and the
//! path is turned back into a file position through [`SpanIndex`].

use crate::diag::{Diagnostic, Error, ErrorKind};
use crate::model::Scenario;
use crate::raw::RawScenario;
use crate::source::{FileId, SourceMap, Span};
use crate::spans::SpanIndex;
use serde_yaml::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest scenario file (and include) read.
pub const MAX_FILE_BYTES: u64 = 1 << 20;
/// Deepest chain of `include:`s.
pub const MAX_INCLUDE_DEPTH: usize = 8;

/// Most files one scenario may include in all, counting repeats: with the depth bound alone,
/// eight includes per file seven deep made 262,144 reads.
pub const MAX_INCLUDED_FILES: usize = 64;

/// A loaded scenario with the files it was read from.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The validated scenario.
    pub scenario: Scenario,
    /// Every file read.
    pub sources: SourceMap,
    /// The folder of the scenario file (relative paths inside it resolve from here).
    pub dir: Option<PathBuf>,
}

/// Loads and validates a scenario file.
pub fn load_file(path: &Path) -> Result<Loaded, Error> {
    let mut sources = SourceMap::new();
    let name = path.display().to_string();
    let text = match read_text(path) {
        Ok(t) => t,
        Err(d) => {
            sources.add(name, Some(path), String::new());
            return Err(Error::single(sources, d));
        }
    };
    let dir = path.canonicalize().ok().and_then(|p| p.parent().map(Path::to_path_buf));
    let file = sources.add(name, Some(path), text);
    finish(sources, file, dir, &Carried::default())
}

/// A scenario file with its `include:`s merged under it, as the loader merges them, before
/// any validation: what the JSON Schema (`dyad schema`) should accept for a file that
/// includes a fragment.
pub fn merged_value(path: &Path) -> Result<serde_yaml::Value, Error> {
    let mut sources = SourceMap::new();
    let name = path.display().to_string();
    let text = read_text(path).map_err(|d| {
        let mut s = SourceMap::new();
        s.add(name.clone(), Some(path), String::new());
        Error::single(s, d)
    })?;
    let dir = path.canonicalize().ok().and_then(|p| p.parent().map(Path::to_path_buf));
    let file = sources.add(name, Some(path), text);
    let mut spans = SpanIndex::default();
    read_tree(&mut sources, file, dir.as_deref(), &mut spans, &mut Vec::new(), 0)
        .map_err(|diagnostics| Error { sources, diagnostics })
}

/// Loads and validates scenario text that has no file (the embedded default, tests).
/// `include:` is refused: there is no folder to resolve it in.
pub fn load_str(name: &str, text: &str) -> Result<Loaded, Error> {
    load_str_with_urdf(name, text, None)
}

/// [`load_str`], with the robot's URDF text given rather than read from the path the
/// scenario names (replay: a trace carries the URDF it ran as its `robot.urdf` attachment).
pub fn load_str_with_urdf(name: &str, text: &str, urdf: Option<&str>) -> Result<Loaded, Error> {
    load_str_with_files(name, text, urdf, &BTreeMap::new())
}

/// [`load_str_with_urdf`], with the URDF's collision meshes given too (by the `filename` the
/// URDF writes; a trace's `robot.mesh:…` attachments).
pub fn load_str_with_files(
    name: &str,
    text: &str,
    urdf: Option<&str>,
    meshes: &BTreeMap<String, Vec<u8>>,
) -> Result<Loaded, Error> {
    load_carried(
        name,
        text,
        &Carried {
            urdf,
            meshes: urdf.map(|_| meshes),
            classifier: None,
            intent: None,
        },
    )
}

/// The files a trace carries for its instance, used instead of the disk: the robot's URDF
/// (`robot.urdf`) with its collision meshes (`robot.mesh:…`), the conflict resolver's
/// classifier model (`controller.model`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Carried<'a> {
    /// The URDF's text.
    pub urdf: Option<&'a str>,
    /// With `urdf`, its meshes by the `filename` the URDF writes.
    pub meshes: Option<&'a BTreeMap<String, Vec<u8>>>,
    /// The classifier model's bytes (or a teleoperation task's primitives).
    pub classifier: Option<&'a [u8]>,
    /// A teleoperation task's intent networks.
    pub intent: Option<&'a [u8]>,
}

/// [`load_str`] with the files the instance names taken from `carried` (replay).
pub fn load_carried(name: &str, text: &str, carried: &Carried) -> Result<Loaded, Error> {
    let mut sources = SourceMap::new();
    if text.len() as u64 > MAX_FILE_BYTES {
        sources.add(name, None, String::new());
        return Err(Error::single(sources, too_large(Some(text.len() as u64))));
    }
    let file = sources.add(name, None, text.to_string());
    finish(sources, file, None, carried)
}

fn too_large(n: Option<u64>) -> Diagnostic {
    let n = n.map(|n| format!("{n} bytes")).unwrap_or_else(|| "larger".into());
    Diagnostic::whole_file(
        ErrorKind::Limit,
        format!("the file is {n}, more than the limit of {MAX_FILE_BYTES} bytes"),
    )
    .help("a scenario file is a few kilobytes; split generated content into a family with distributions")
}

fn read_text(path: &Path) -> Result<String, Diagnostic> {
    use crate::files::Why;
    crate::files::read_text(path, MAX_FILE_BYTES, "a scenario file").map_err(|e| match e.why {
        Why::NotRegular("a folder") => Diagnostic::whole_file(
            ErrorKind::Io,
            format!("{} is a folder, not a scenario file", path.display()),
        )
        .help("name a .yaml file, e.g. scenarios/conflict/es1-c1.yaml"),
        Why::TooLarge { size, .. } => too_large(size),
        Why::NotText { offset } => Diagnostic::whole_file(
            ErrorKind::NotText,
            format!("the file is not UTF-8 text (invalid byte at offset {offset})"),
        )
        .help("scenario files are YAML text"),
        Why::NotRegular(_) => Diagnostic::whole_file(ErrorKind::Io, e.to_string())
            .help("a scenario and its includes are regular files; copy what a pipe or device gives into one"),
        Why::Io(_) => Diagnostic::whole_file(ErrorKind::Io, e.to_string()).help("check the path"),
    })
}

fn finish(mut sources: SourceMap, file: FileId, dir: Option<PathBuf>, carried: &Carried) -> Result<Loaded, Error> {
    let mut spans = SpanIndex::default();
    let mut chain = Vec::new();
    let value = match read_tree(&mut sources, file, dir.as_deref(), &mut spans, &mut chain, 0) {
        Ok(v) => v,
        Err(d) => {
            return Err(Error {
                sources,
                diagnostics: d,
            });
        }
    };
    let raw: RawScenario = match serde_path_to_error::deserialize(value) {
        Ok(r) => r,
        Err(e) => {
            let d = structure_error(&e, &spans);
            return Err(Error::single(sources, d));
        }
    };
    let files = crate::files::Files {
        dir: dir.as_deref(),
        urdf: carried.urdf,
        meshes: carried.meshes,
        classifier: carried.classifier,
        intent: carried.intent,
    };
    match crate::validate::validate(&raw, &spans, &sources, &files) {
        Ok(scenario) => Ok(Loaded { scenario, sources, dir }),
        Err(diagnostics) => Err(Error { sources, diagnostics }),
    }
}

/// Parses one file into a value tree and merges its includes under it.
fn read_tree(
    sources: &mut SourceMap,
    file: FileId,
    dir: Option<&Path>,
    spans: &mut SpanIndex,
    chain: &mut Vec<PathBuf>,
    depth: usize,
) -> Result<Value, Vec<Diagnostic>> {
    let text = sources.get(file).map(|f| f.text.clone()).unwrap_or_default();
    let whole = Span::new(file, 0, text.len().min(1));
    if text.trim().is_empty()
        || text
            .lines()
            .all(|l| l.trim().is_empty() || l.trim_start().starts_with('#'))
    {
        return Err(vec![
            Diagnostic::new(ErrorKind::Empty, whole, "the file holds no scenario")
                .help("start from an example: `dyad explain` with no file prints the embedded default scenario"),
        ]);
    }
    if let Some(at) = crate::nesting::too_deep(&text) {
        return Err(vec![
            Diagnostic::new(
                ErrorKind::Limit,
                Span::new(file, at, at + 1),
                format!(
                    "the YAML nests more than {} brackets deep here",
                    crate::nesting::MAX_FLOW_DEPTH
                ),
            )
            .help("a scenario needs only a few levels; write nested data as indented blocks"),
        ]);
    }
    let mut value: Value = serde_yaml::from_str(&text).map_err(|e| vec![yaml_error(&e, file, &text)])?;
    let Value::Mapping(map) = &mut value else {
        return Err(vec![
            Diagnostic::new(ErrorKind::WrongType, whole, "the file is not a mapping of keys")
                .expected("`scenario: NAME` and the other top-level keys"),
        ]);
    };
    let own = SpanIndex::build(file, &text);
    if let Some((tag, span)) = &own.tag {
        return Err(vec![
            Diagnostic::new(
                ErrorKind::Yaml,
                *span,
                format!("the YAML tag `{tag}` is not part of the scenario format"),
            )
            .help("write the value without a tag: Dyad reads plain YAML values and units"),
        ]);
    }
    let include = map.remove("include");
    let mut base = Value::Mapping(Default::default());
    let mut merged_spans = SpanIndex::default();
    if let Some(inc) = include {
        let list: Vec<(String, Span)> = match inc {
            Value::String(s) => vec![(s, own.get("include"))],
            Value::Sequence(v) => v
                .into_iter()
                .enumerate()
                .filter_map(|(i, x)| x.as_str().map(|s| (s.to_string(), own.get(&format!("include[{i}]")))))
                .collect(),
            _ => {
                return Err(vec![Diagnostic::new(
                    ErrorKind::WrongType,
                    own.get("include"),
                    "`include` must be a path or a list of paths",
                )]);
            }
        };
        for (p, span) in list {
            let Some(dir) = dir else {
                return Err(vec![
                    Diagnostic::new(ErrorKind::Include, span, "`include:` needs a scenario file on disk")
                        .help("save the scenario to a file first"),
                ]);
            };
            if depth >= MAX_INCLUDE_DEPTH {
                return Err(vec![Diagnostic::new(
                    ErrorKind::Include,
                    span,
                    format!("includes nest deeper than {MAX_INCLUDE_DEPTH} files"),
                )]);
            }
            let target = dir.join(&p);
            let canon = target.canonicalize().map_err(|e| {
                vec![
                    Diagnostic::new(ErrorKind::Include, span, format!("cannot include `{p}`: {e}"))
                        .help("paths are relative to the including file"),
                ]
            })?;
            if !canon.starts_with(dir) {
                return Err(vec![
                    Diagnostic::new(ErrorKind::Include, span, format!("`{p}` leaves the scenario's folder"))
                        .expected(format!("a file below {}", dir.display()))
                        .help("copy the shared file next to the scenario or into a subfolder"),
                ]);
            }
            if chain.contains(&canon) {
                return Err(vec![Diagnostic::new(
                    ErrorKind::Include,
                    span,
                    format!("`{p}` includes itself (a cycle)"),
                )]);
            }
            // The depth bound alone allows 8 includes per file 8 deep: millions of reads.
            if sources.files().len() > MAX_INCLUDED_FILES {
                return Err(vec![
                    Diagnostic::new(
                        ErrorKind::Limit,
                        span,
                        format!("the scenario includes more than {MAX_INCLUDED_FILES} files in all"),
                    )
                    .help("a scenario shares a few common files; merge fragments that are always included together"),
                ]);
            }
            let text = read_text(&canon).map_err(|d| vec![Diagnostic { span: Some(span), ..d }])?;
            let inc_file = sources.add(p.clone(), Some(&canon), text);
            chain.push(canon.clone());
            let inc_dir = canon.parent().map(Path::to_path_buf);
            let inc_value = read_tree(
                sources,
                inc_file,
                inc_dir.as_deref(),
                &mut merged_spans,
                chain,
                depth + 1,
            )?;
            chain.pop();
            merge(&mut base, inc_value);
        }
    }
    merge(&mut base, value);
    merged_spans.overlay(&own);
    if depth == 0 {
        merged_spans.root = own.root;
    }
    spans.overlay(&merged_spans);
    if depth == 0 {
        spans.root = own.root;
    }
    Ok(base)
}

/// Deep merge: mappings merge key by key (`over` wins), anything else is replaced.
fn merge(base: &mut Value, over: Value) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) if slot.is_mapping() && v.is_mapping() => merge(slot, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, o) => *b = o,
    }
}

fn yaml_error(e: &serde_yaml::Error, file: FileId, text: &str) -> Diagnostic {
    let msg = e.to_string();
    let mut span = match e.location() {
        Some(loc) => Span::new(file, loc.index(), loc.index() + 1),
        None => Span::new(file, 0, text.len().min(1)),
    };
    // serde_yaml gives no position for these two; find it ourselves.
    if msg.contains("duplicate entry") {
        if let Some((_, s)) = SpanIndex::build(file, text).duplicates.first() {
            span = *s;
        }
    } else if msg.contains("more than one document")
        && let Some(i) = text.match_indices("\n---").next().map(|(i, _)| i + 1)
    {
        span = Span::new(file, i, i + 3);
    }
    let head = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    let mut d = Diagnostic::new(ErrorKind::Yaml, span, format!("malformed YAML: {head}"));
    let at = text.as_bytes().get(span.start as usize).copied();
    let line_has_tab = text[..(span.start as usize).min(text.len())]
        .rsplit('\n')
        .next()
        .is_some_and(|l| l.contains('\t'));
    if at == Some(b'\t')
        || (line_has_tab && head.contains("cannot start any token"))
        || (text.contains('\t') && head.contains("tab"))
    {
        d = d.help("YAML does not allow tabs for indentation: indent with spaces");
    } else if head.contains("recursion limit") {
        d = d.help("the file nests too deeply; a scenario needs only a few levels");
    } else if head.contains("repetition limit") {
        d = d.help("aliases expand to too much data; write the values out or use fewer aliases");
    } else if head.contains("duplicate") {
        d = d.help("each key may appear once per mapping");
    } else if head.contains("more than one document") {
        d = d.help("a scenario file holds one YAML document; remove the extra `---`");
    }
    d
}

/// Turns a deserialization error into a diagnostic at the failing key or value.
fn structure_error(e: &serde_path_to_error::Error<serde_yaml::Error>, spans: &SpanIndex) -> Diagnostic {
    let mut path = e.path().to_string();
    if path == "." {
        path.clear();
    }
    let msg = e.inner().to_string();
    let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    let join = |p: &str, k: &str| {
        if p.is_empty() {
            k.to_string()
        } else {
            format!("{p}.{k}")
        }
    };
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        let found = rest.split('`').next().unwrap_or("");
        let expected = expected_list(&msg);
        let key_path = if path.ends_with(found) {
            path.clone()
        } else {
            join(&path, found)
        };
        let parent = key_path.rsplit_once('.').map(|(p, _)| p).unwrap_or("");
        let where_ = if parent.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in `{parent}`")
        };
        let d = Diagnostic::new(
            ErrorKind::UnknownKey,
            spans.key(&key_path),
            format!("unknown key `{found}` {where_}"),
        );
        let d = if expected.is_empty() {
            d
        } else {
            d.expected(format!("one of {}", expected.join(", ")))
        };
        if found.ends_with(')') {
            // `{ a: uniform(1, 2) }`: the comma ended the flow mapping's entry.
            return d.help("inside `{ … }` a comma separates entries: quote the value, e.g. `\"uniform(10, 30)\"`, or use block style");
        }
        return d.suggest(found, expected.iter().map(String::as_str));
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let field = rest.split('`').next().unwrap_or("");
        let where_ = if path.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in `{path}`")
        };
        return Diagnostic::new(
            ErrorKind::MissingKey,
            spans.get(&path),
            format!("`{field}` is missing {where_}"),
        )
        .help(format!("add `{field}:`{}", missing_hint(field)));
    }
    if let Some(rest) = msg.strip_prefix("unknown variant `") {
        let found = rest.split('`').next().unwrap_or("");
        let expected = expected_list(&msg);
        let kind_path = join(&path, "kind");
        let span = if spans.contains(&kind_path) {
            spans.get(&kind_path)
        } else {
            spans.get(&path)
        };
        return Diagnostic::new(
            ErrorKind::UnknownVariant,
            span,
            format!("unknown controller kind `{found}`"),
        )
        .expected(format!("one of {}", expected.join(", ")))
        .suggest(found, expected.iter().map(String::as_str));
    }
    let friendly = msg
        .replace(
            "data did not match any variant of untagged enum Scalar",
            "expected a number or a quantity such as `40 N` or `uniform(1 s, 2 s)`",
        )
        .replace(
            "data did not match any variant of untagged enum RawGrasp",
            "expected a point [x, y, z] or a grasp name",
        )
        .replace(
            "data did not match any variant of untagged enum RawRobotModel",
            "expected a robot model name or { urdf: PATH, ee_link: NAME }",
        )
        .replace(
            "internally tagged enum RawController",
            "a controller mapping with `kind:`",
        );
    let friendly = replace_struct_names(&friendly);
    let where_ = if path.is_empty() {
        String::new()
    } else {
        format!("`{path}`: ")
    };
    Diagnostic::new(ErrorKind::WrongType, spans.get(&path), format!("{where_}{friendly}"))
}

fn missing_hint(field: &str) -> &'static str {
    match field {
        "scenario" => " with the scenario's id",
        "duration" => " such as `20 s`",
        "mass" => " such as `2.5 kg`",
        "at" => " with a position [x, y, z] in m",
        "intent" => " with a timeline such as `- { at: 0 s, goal: B }`",
        "kind" => " with one of passive, apf, conflict-resolver, sng, thmm, plan-init, homotopy, mcdm",
        _ => "",
    }
}

fn replace_struct_names(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find("struct Raw") {
        out.push_str(&rest[..i]);
        let after = &rest[i + "struct Raw".len()..];
        let end = after.find(|c: char| !c.is_ascii_alphanumeric()).unwrap_or(after.len());
        out.push_str("a mapping");
        rest = &after[end..];
    }
    out.push_str(rest);
    out.replace("unit value", "nothing").replace("a sequence", "a list")
}

fn expected_list(msg: &str) -> Vec<String> {
    let Some((_, tail)) = msg.split_once("expected ") else {
        return Vec::new();
    };
    tail.split('`').skip(1).step_by(2).map(|s| s.to_string()).collect()
}

/// Whether a file is an include fragment (its name starts with `_`): it is checked through
/// the files that include it, not on its own.
pub fn is_fragment(p: &Path) -> bool {
    p.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.starts_with('_'))
}

/// Every scenario file (`*.yaml`, `*.yml`) below `dir`, sorted, fragments left out. A
/// symbolic link to a folder is not followed (`ln -s . a` would list every file again per
/// level, and two such links never end); a link to a file is listed like the file.
pub fn scenario_files(dir: &Path) -> Vec<PathBuf> {
    fn walk(d: &Path, out: &mut Vec<PathBuf>) {
        let Ok(rd) = std::fs::read_dir(d) else { return };
        for e in rd.flatten() {
            let p = e.path();
            let linked = e.file_type().is_ok_and(|t| t.is_symlink());
            if p.is_dir() {
                if !linked {
                    walk(&p, out);
                }
            } else if p.extension().is_some_and(|x| x == "yaml" || x == "yml") && !is_fragment(&p) {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, &mut v);
    v.sort();
    v
}
