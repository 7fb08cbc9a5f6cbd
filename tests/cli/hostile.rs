//! The hostile-input cases of `tests/hostile/` (its README gives the format): each runs the
//! release binary in a fresh folder and must end with its exit code and message, within its
//! time, without a panic.

use super::util::{repo, tmp};
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// One parsed `.case` file.
#[derive(Default)]
struct Case {
    class: String,
    setup: Vec<String>,
    args: Vec<String>,
    code: Option<i32>,
    stderr: Vec<String>,
    closed: bool,
    within: f64,
    stderr_at_most: Option<usize>,
}

fn parse(text: &str) -> Case {
    let mut c = Case {
        within: 10.0,
        ..Case::default()
    };
    for line in text.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let (k, v) = line
            .split_once(": ")
            .unwrap_or_else(|| panic!("not `key: value`: {line}"));
        match k {
            "class" => c.class = v.into(),
            "setup" => c.setup.push(v.into()),
            "args" => c.args = v.split(' ').map(String::from).collect(),
            "code" => c.code = Some(v.parse().unwrap()),
            "stderr" => c.stderr.push(v.into()),
            "stdout" => c.closed = v == "closed",
            "within" => c.within = v.parse().unwrap(),
            "stderr-at-most" => c.stderr_at_most = Some(v.parse().unwrap()),
            _ => panic!("unknown key {k}"),
        }
    }
    assert!(
        !c.class.is_empty() && !c.args.is_empty(),
        "a case needs class: and args:"
    );
    c
}

/// Generated inputs too large to commit.
fn generate(path: &Path, generator: &str, n: usize) {
    let text = match generator {
        // `t,x` rows, x a slow ramp.
        "csv-rows" => {
            let mut s = String::from("t,x\n");
            for i in 0..n {
                s.push_str(&format!("{},{}\n", i as f64 * 0.001, (i % 100) as f64 * 0.01));
            }
            s
        }
        // A valid one-link URDF padded with a comment to n bytes.
        "padded-urdf" => {
            let head = "<robot name=\"r\"><link name=\"a\"/><!-- ";
            let tail = " --></robot>\n";
            format!("{head}{}{tail}", "x".repeat(n.saturating_sub(head.len() + tail.len())))
        }
        // n elements nested inside a one-link robot.
        "nested-urdf" => format!(
            "<robot name=\"r\"><link name=\"a\"/>{}{}</robot>\n",
            "<x>".repeat(n),
            "</x>".repeat(n)
        ),
        // A shipped scenario whose one property is a sum of n terms (one 370 KB line).
        "long-formula" => {
            let base = std::fs::read_to_string(repo().join("scenarios/conflict/es1-c1.yaml")).unwrap();
            let head = &base[..base.find("properties:").unwrap()];
            let sum = vec!["robot.wrench.force.x"; n].join(" + ");
            format!("{head}properties:\n  - {{ name: p, formula: \"always ({sum} <= 40 N)\" }}\n")
        }
        // `a:` then n opening brackets (a 1 MiB file at n ≈ 2^20).
        "flow-brackets" => format!("scenario: x\na: {}\n", "[".repeat(n)),
        // A shipped scenario including l0.yaml, which includes l1.yaml n times, … seven deep.
        "include-fanout" => {
            let dir = path.parent().unwrap();
            for k in 0..7 {
                let inc = if k < 6 {
                    format!("include: [{}]\n", vec![format!("l{}.yaml", k + 1); n].join(", "))
                } else {
                    String::new()
                };
                std::fs::write(dir.join(format!("l{k}.yaml")), format!("{inc}x{k}: 1\n")).unwrap();
            }
            let base = std::fs::read_to_string(repo().join("scenarios/conflict/es1-c1.yaml")).unwrap();
            format!("include: l0.yaml\n{base}")
        }
        _ => panic!("unknown generator {generator}"),
    };
    std::fs::write(path, text).unwrap();
}

fn prepare(dir: &Path, setup: &[String]) {
    for s in setup {
        let (verb, rest) = s.split_once(' ').unwrap();
        let (name, arg) = rest.split_once(' ').unwrap_or((rest, ""));
        let path = dir.join(name);
        match verb {
            "fifo" => assert!(Command::new("mkfifo").arg(&path).status().unwrap().success()),
            "link" => std::os::unix::fs::symlink(arg, &path).unwrap(),
            "copy" => {
                std::fs::copy(repo().join(arg), &path).unwrap();
            }
            "write" => std::fs::write(&path, arg.replace("\\n", "\n")).unwrap(),
            "append" => {
                let mut f = std::fs::OpenOptions::new().append(true).open(&path).unwrap();
                writeln!(f, "{}", arg.replace("\\n", "\n")).unwrap();
            }
            "replace" => {
                let (from, to) = arg.split_once(" => ").unwrap();
                let text = std::fs::read_to_string(&path).unwrap();
                assert!(text.contains(from), "{name} does not contain {from}");
                std::fs::write(&path, text.replace(from, to)).unwrap();
            }
            "gen" => {
                let (generator, n) = arg.split_once(' ').unwrap();
                generate(&path, generator, n.parse().unwrap());
            }
            _ => panic!("unknown setup {verb}"),
        }
    }
}

/// Runs one case; the problems found, if any.
fn run(name: &str, c: &Case) -> Vec<String> {
    let dir = tmp(&format!("hostile-{name}"));
    prepare(&dir, &c.setup);
    let d = dir.display().to_string();
    let args: Vec<String> = c.args.iter().map(|a| a.replace("{tmp}", &d)).collect();
    let err_path = dir.join(".stderr");
    let mut child = Command::new(env!("CARGO_BIN_EXE_dyad"))
        .args(&args)
        .current_dir(repo())
        .stdin(Stdio::null())
        .stdout(if c.closed { Stdio::piped() } else { Stdio::null() })
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    // The reader goes away before the command writes a line.
    drop(child.stdout.take());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if start.elapsed() > Duration::from_secs_f64(c.within) {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
    let mut problems = Vec::new();
    let Some(status) = status else {
        return vec![format!("still running after {} s (killed)", c.within)];
    };
    let code = status.code();
    if stderr.contains("panicked") || stderr.contains("overflow") || code.is_none() {
        problems.push(format!("crashed ({status})"));
    }
    if c.closed {
        let want = c.code.unwrap_or(141);
        if code != Some(want) && code != Some(0) && code != Some(141) {
            problems.push(format!("exit {code:?} with its reader gone, not {want} or 141"));
        }
        if c.code.is_none() && !stderr.is_empty() {
            problems.push("wrote to standard error with its reader gone".into());
        }
    } else if code != c.code {
        problems.push(format!("exit {code:?}, expected {:?}", c.code));
    }
    if let Some(n) = c.stderr_at_most
        && stderr.len() > n
    {
        problems.push(format!("{} bytes on standard error, more than {n}", stderr.len()));
    }
    for want in &c.stderr {
        if !stderr.contains(want.as_str()) {
            problems.push(format!("standard error lacks {want:?}"));
        }
    }
    if !problems.is_empty() {
        problems.push(format!("`dyad {}` printed:\n{stderr}", args.join(" ")));
    }
    problems
}

#[test]
fn every_hostile_case_is_refused_as_its_file_says() {
    let mut names: Vec<_> = std::fs::read_dir(repo().join("tests/hostile"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "case"))
        .collect();
    names.sort();
    assert!(names.len() >= 20, "{} cases", names.len());
    let mut failed = Vec::new();
    for p in &names {
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        let case = parse(&std::fs::read_to_string(p).unwrap());
        let problems = run(&name, &case);
        if !problems.is_empty() {
            failed.push(format!("{name} ({}): {}", case.class, problems.join("; ")));
        }
    }
    assert!(
        failed.is_empty(),
        "{} of {} cases failed:\n{}",
        failed.len(),
        names.len(),
        failed.join("\n\n")
    );
}
