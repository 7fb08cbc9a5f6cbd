//! Rules that are tests: every Rust file opens with `//!`, every path the architecture map
//! names exists, and the README's first commands are the two the project promises.

use super::util::repo;
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if p.is_dir() {
            // vendor/ is third-party code (a patched crate) with its own conventions.
            if name != "target" && name != "vendor" && !name.starts_with('.') {
                rust_files(&p, out);
            }
        } else if name.ends_with(".rs") {
            out.push(p);
        }
    }
}

#[test]
fn every_rust_file_opens_with_a_module_doc() {
    let mut files = Vec::new();
    rust_files(&repo(), &mut files);
    assert!(files.len() > 10);
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        assert!(
            text.starts_with("//!"),
            "{} does not open with a `//!` doc comment",
            f.display()
        );
    }
}

#[test]
fn every_path_in_the_architecture_map_exists() {
    let text = std::fs::read_to_string(repo().join("ARCHITECTURE.md")).unwrap();
    let mut checked = 0;
    for part in text.split('`').skip(1).step_by(2) {
        let looks_like_path = (part.contains('/') || part.ends_with(".rs") || part.ends_with(".md") || part.ends_with(".pest"))
                && !part.contains(' ')
                && !part.contains('*')
                && !part.starts_with("robot.")
            && !part.starts_with('/') // MCAP topics
                && !part.contains("::");
        if looks_like_path {
            assert!(
                repo().join(part.trim_end_matches('/')).exists(),
                "ARCHITECTURE.md names `{part}`, which does not exist"
            );
            checked += 1;
        }
    }
    assert!(checked > 10, "the map names {checked} paths");
}

#[test]
fn the_readme_starts_with_the_two_commands_and_ci_runs_the_test_one() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let head: String = readme.lines().take(30).collect::<Vec<_>>().join("\n");
    assert!(
        head.lines().any(|l| l.trim() == "cargo run --release -- check"),
        "{head}"
    );
    let test_cmd = head
        .lines()
        .find(|l| l.trim_start().starts_with("cargo test"))
        .expect("a test command");
    let ci = std::fs::read_to_string(repo().join(".ci/run")).unwrap();
    assert!(
        ci.contains(test_cmd.trim()),
        ".ci/run must run `{}` verbatim",
        test_cmd.trim()
    );
}

/// The packages linked into a workspace crate (`cargo tree -e normal,no-proc-macro`: a derive macro's own
/// dependencies run at build time only, and prost-derive's use of anyhow says nothing of the crate's errors).
fn dependency_tree(krate: &str) -> Vec<String> {
    let out = std::process::Command::new(env!("CARGO"))
        .args([
            "tree",
            "-p",
            krate,
            "-e",
            "normal,no-proc-macro",
            "--prefix",
            "none",
            "--offline",
        ])
        .current_dir(repo())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

#[test]
fn the_crate_graph_is_the_pipeline() {
    // Each crate, and what must never be in its tree (ARCHITECTURE.md's invariants).
    let physics = ["rapier3d-f64", "parry3d-f64", "nalgebra"];
    let rules: &[(&str, &[&str])] = &[
        (
            "dyad-dsl",
            &["dyad-trace", "dyad-engine", "dyad-properties", "dyad-explore", "anyhow"],
        ),
        (
            "dyad-trace",
            &["dyad-engine", "dyad-properties", "dyad-explore", "anyhow"],
        ),
        ("dyad-engine", &["dyad-properties", "dyad-explore", "anyhow"]),
        ("dyad-properties", &["dyad-engine", "dyad-explore", "anyhow"]),
        ("dyad-explore", &["anyhow"]),
    ];
    for (krate, never) in rules {
        let tree = dependency_tree(krate);
        assert!(tree.iter().any(|p| p == krate), "{krate}: {tree:?}");
        let mut banned: Vec<&str> = never.to_vec();
        if *krate != "dyad-engine" && *krate != "dyad-explore" {
            banned.extend(physics);
        }
        for b in banned {
            assert!(
                !tree.iter().any(|p| p == b),
                "{krate} must not depend on {b}, but its tree has it"
            );
        }
    }
    // The engine is the one crate with the physics.
    assert!(dependency_tree("dyad-engine").iter().any(|p| p == "rapier3d-f64"));
}

#[test]
fn the_parameter_reference_is_generated_from_the_declarations() {
    // docs/scenario-reference.md is `dyad schema --reference`: regenerate it with
    // `cargo run --release -- schema --reference > docs/scenario-reference.md`.
    let want = dyad_dsl::reference::markdown();
    let have = std::fs::read_to_string(repo().join("docs/scenario-reference.md")).unwrap();
    assert!(
        have == want,
        "docs/scenario-reference.md is stale: run `cargo run --release -- schema --reference > docs/scenario-reference.md`"
    );
    let out = super::util::dyad(&["schema", "--reference"]);
    assert_eq!(out.code, 0);
    assert_eq!(out.stdout, want);
    // Every block of every controller kind is in it, with a parameter and its source.
    for kind in dyad_dsl::controllers::Controller::WORDS {
        assert!(want.contains(&format!("(kind: {kind})")), "{kind}");
    }
    assert!(
        want.contains("| `vote_hop` | whole number | 10 (S3 §3.2.1) | [1, 1000] |"),
        "{want}"
    );
}

/// The modules of a crate's `src/` (`a::b` for `src/a/b.rs` or `src/a/b/mod.rs`, `` for the
/// crate root) and their files.
fn crate_modules(src: &Path) -> std::collections::BTreeMap<String, PathBuf> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    files
        .into_iter()
        .map(|f| {
            let rel = f.strip_prefix(src).unwrap().with_extension("");
            let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
            if matches!(parts.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                parts.pop();
            }
            (parts.join("::"), f)
        })
        .collect()
}

/// The longest module named by a path `a::b::c` (after `crate::` or resolved `super::`).
fn module_of(path: &[&str], modules: &std::collections::BTreeMap<String, PathBuf>) -> Option<String> {
    (1..=path.len())
        .rev()
        .map(|k| path[..k].join("::"))
        .find(|m| modules.contains_key(m))
}

#[test]
fn no_module_imports_a_module_that_imports_it_back() {
    // File-level import loops (a uses b, b uses a, directly or through others) make a crate
    // one tangle: each crate's modules must form layers.
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    for krate in ["dsl", "trace", "engine", "properties", "explore", "."] {
        let src = repo().join(krate).join("src");
        let modules = crate_modules(&src);
        let mut edges: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> = Default::default();
        for (m, file) in &modules {
            let text = std::fs::read_to_string(file).unwrap();
            // Code only: tests inside the file and comments do not count.
            let code: String = text
                .split("#[cfg(test)]")
                .next()
                .unwrap()
                .lines()
                .map(|l| l.split("//").next().unwrap())
                .collect::<Vec<_>>()
                .join("\n");
            let here: Vec<&str> = if m.is_empty() { vec![] } else { m.split("::").collect() };
            let parent: Vec<&str> = here[..here.len().saturating_sub(1)].to_vec();
            for (prefix, base) in [("crate::", Vec::new()), ("super::", parent)] {
                for (at, _) in code.match_indices(prefix) {
                    if at > 0 && code[..at].ends_with(|c: char| ident(c) || c == ':') {
                        continue;
                    }
                    let rest = &code[at + prefix.len()..];
                    let end = rest.find(|c: char| !(ident(c) || c == ':')).unwrap_or(rest.len());
                    let mut path: Vec<&str> = base.clone();
                    path.extend(rest[..end].split("::").filter(|s| !s.is_empty()));
                    if let Some(target) = module_of(&path, &modules)
                        && target != *m
                        && !target.starts_with(&format!("{m}::"))
                        && !m.is_empty()
                    {
                        edges.entry(m.clone()).or_default().insert(target);
                    }
                }
            }
        }
        // A cycle exists if some module reaches itself.
        for start in modules.keys() {
            let mut seen = std::collections::BTreeSet::new();
            let mut stack: Vec<(String, Vec<String>)> = vec![(start.clone(), vec![start.clone()])];
            while let Some((at, trail)) = stack.pop() {
                for next in edges.get(&at).into_iter().flatten() {
                    assert!(
                        next != start,
                        "{krate}: modules import each other in a loop: {} -> {start}",
                        trail.join(" -> ")
                    );
                    if seen.insert(next.clone()) {
                        let mut t = trail.clone();
                        t.push(next.clone());
                        stack.push((next.clone(), t));
                    }
                }
            }
        }
    }
}

/// The repository's text files that may cite documents (the vendored crate's own notes
/// included, its sources not).
fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if p.is_dir() {
            if name != "target" && !name.starts_with('.') || name == ".ci" {
                text_files(&p, out);
            }
        } else if ["rs", "md", "py", "sh", "yaml", "toml", "urdf", "pest"]
            .iter()
            .any(|x| name.ends_with(&format!(".{x}")))
            || name == "run"
        {
            out.push(p);
        }
    }
}

/// The section numbers of a Markdown file's headings (`## 8. …` gives 8, `### 8.2 …` 8.2).
fn sections(doc: &str) -> std::collections::BTreeSet<String> {
    doc.lines()
        .filter(|l| l.starts_with('#'))
        .filter_map(|l| {
            let n: String = l
                .trim_start_matches('#')
                .trim_start()
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let n = n.trim_end_matches('.').to_string();
            (!n.is_empty()).then_some(n)
        })
        .collect()
}

/// The section numbers cited at the start of `rest` (what follows a document's name):
/// `§8.2`, `§2, §8.6`, `§1.1 and §1.5`, `§8.1–8.4` (both ends).
fn cited_sections(rest: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut s = rest.trim_start_matches('`');
    loop {
        let t = s.trim_start_matches([' ', ',', '(']);
        let t = t.strip_prefix("and ").unwrap_or(t).trim_start();
        let Some(after) = t.strip_prefix('§') else { break };
        let after = after.trim_start();
        let num = |x: &str| -> String {
            x.chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect::<String>()
                .trim_end_matches('.')
                .to_string()
        };
        let first = num(after);
        if first.is_empty() {
            break;
        }
        let mut tail = &after[first.len()..];
        out.push(first);
        if let Some(range) = tail.strip_prefix('–') {
            let second = num(range);
            tail = &range[second.len()..];
            out.push(second);
        }
        s = tail;
    }
    out
}

/// Every document under `docs/` that the repository cites exists, and so does every section cited with it
/// (`docs/algorithms.md §8.2`); inside a document a bare `§N` is its own section, except a
/// seed paper's (`S3 §2.3`). Nothing cites documents that live outside the repository.
#[test]
fn every_cited_document_section_exists() {
    let root = repo();
    let mut files = Vec::new();
    text_files(&root, &mut files);
    let mut checked = 0;
    for f in &files {
        // Test fixtures of broken input (not UTF-8) cite nothing.
        let Ok(text) = std::fs::read_to_string(f) else { continue };
        let rel = f.strip_prefix(&root).unwrap().display().to_string();
        // Spelled in pieces, so that this file does not cite them itself.
        for outside in [
            concat!("ALGORITHMS", ".md"),
            concat!("DESIGN", ".md"),
            concat!("STYLE", ".md"),
            concat!("notes/", "physics.md"),
            concat!("notes/", "mcap.md"),
            concat!("notes/", "stl.md"),
            concat!("notes/", "dsl.md"),
            concat!("../", "shared"),
        ] {
            assert!(
                !text.contains(outside),
                "{rel} cites {outside}, which is not in the repository"
            );
        }
        let mut cites: Vec<(String, Vec<String>)> = Vec::new();
        for (i, _) in text.match_indices("docs/") {
            let stem: String = text[i + 5..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
                .collect();
            if stem.is_empty() || !text[i + 5 + stem.len()..].starts_with(".md") {
                continue;
            }
            let name = format!("{stem}.md");
            cites.push((name.clone(), cited_sections(&text[i + 5 + name.len()..])));
        }
        if let Some(own) = rel.strip_prefix("docs/") {
            // Bare references inside a document are to itself.
            for (i, _) in text.match_indices('§') {
                let before = &text[..i];
                let seed = before.len() >= 3 && {
                    let b = before.as_bytes();
                    b[b.len() - 1] == b' ' && b[b.len() - 3] == b'S' && b[b.len() - 2].is_ascii_digit()
                };
                let cited_doc = before.rfind("docs/").is_some_and(|d| {
                    let between = &before[d..];
                    between.len() < 40 && !between.contains(')') && !between.contains('\n')
                });
                if !seed && !cited_doc {
                    cites.push((own.to_string(), cited_sections(&text[i..])));
                }
            }
        }
        for (name, secs) in cites {
            let path = root.join("docs").join(&name);
            assert!(path.exists(), "{rel} cites docs/{name}, which does not exist");
            let have = sections(&std::fs::read_to_string(&path).unwrap());
            for s in secs {
                assert!(
                    have.contains(&s),
                    "{rel} cites docs/{name} §{s}, which has no such section"
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "only {checked} cited sections found");
}

/// Each package's enabled features, as `cargo tree ARGS -e features…` resolves them.
fn resolved_features(args: &[&str]) -> std::collections::BTreeMap<String, std::collections::BTreeSet<String>> {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["tree", "--prefix", "none", "--offline", "--format", "{p} {f}"])
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut map: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> = Default::default();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        // Package lines are `NAME vVERSION [(path)] [(proc-macro)] [(*)] [FEATURES]`;
        // feature lines (`NAME feature "F"`) are skipped.
        if words.len() < 2 || !words[1].starts_with('v') {
            continue;
        }
        let features = words[2..]
            .iter()
            .rev()
            .find(|w| !w.starts_with('(') && !w.ends_with(')'));
        let entry = map.entry(format!("{} {}", words[0], words[1])).or_default();
        if let Some(f) = features {
            entry.extend(f.split(',').map(str::to_string));
        }
    }
    map
}

/// The README's two commands share one build: every dependency of the binary that
/// `cargo run --release` compiles has the same features in `cargo test --release
/// --workspace`, whose dev-dependencies would otherwise switch features on and rebuild the
/// tree (the feature-unification entries in Cargo.toml keep them equal).
#[test]
fn the_run_and_the_tests_share_one_build() {
    let run = resolved_features(&["-p", "dyad", "-e", "features,normal,build"]);
    let tests = resolved_features(&["--workspace", "-e", "features"]);
    assert!(run.len() > 100, "{} packages", run.len());
    let differ: Vec<String> = run
        .iter()
        .filter_map(|(p, f)| {
            let t = tests.get(p)?;
            (t != f).then(|| format!("{p}: tests add {:?}", t.difference(f).collect::<Vec<_>>()))
        })
        .collect();
    assert!(
        differ.is_empty(),
        "features differ between the run and the tests:\n{}",
        differ.join("\n")
    );
}

/// The product's Rust sources: every crate's `src/`, not tests, benches or build scripts.
fn product_sources() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in [
        "src",
        "dsl/src",
        "engine/src",
        "explore/src",
        "properties/src",
        "trace/src",
    ] {
        rust_files(&repo().join(dir), &mut files);
    }
    files
}

#[test]
fn every_file_is_read_through_the_bounded_reader() {
    // The product's code (not its tests, benches or build script) opens files in one place,
    // dyad_dsl::files::read_bounded, which refuses FIFOs, devices and folders and stops at a
    // limit; a second way in would be a hole (`/dev/zero` as a URDF read 5 GB once).
    let files = product_sources();
    let reader = repo().join("dsl/src/files.rs");
    let ways_in = [
        "fs::read(",
        "fs::read_to_string",
        "File::open",
        "read_to_end",
        "read_to_string(",
        "OpenOptions",
    ];
    let mut found = Vec::new();
    for f in files.iter().filter(|f| **f != reader) {
        let text = std::fs::read_to_string(f).unwrap();
        for (i, line) in text.lines().enumerate() {
            if !line.trim_start().starts_with("//") && ways_in.iter().any(|w| line.contains(w)) {
                found.push(format!("{}:{}: {}", f.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(files.len() > 50);
    assert!(
        found.is_empty(),
        "files read around the bounded reader:\n{}",
        found.join("\n")
    );
}

#[test]
fn every_urdf_is_parsed_by_the_checked_parser() {
    // urdf-rs recurses per element and trusts every number: only dyad_dsl::urdf_file calls
    // it, after bounding the XML's depth, and checks what it returns.
    let files = product_sources();
    let parser = repo().join("dsl/src/urdf_file.rs");
    let found: Vec<String> = files
        .iter()
        .filter(|f| **f != parser)
        .filter(|f| std::fs::read_to_string(f).unwrap().contains("urdf_rs::read_"))
        .map(|f| f.display().to_string())
        .collect();
    assert!(
        found.is_empty(),
        "URDF parsed around dyad_dsl::urdf_file::parse: {found:?}"
    );
}
