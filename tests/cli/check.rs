//! `dyad check` and `dyad merge` end to end, on real simulations.

use super::util::{Run, dyad, repo, tmp};
use serde_json::Value;

/// The planted family with a wider unsafe band (ξ up to 280 N/m: about 8 % of it breaks
/// bounded force), so small budgets find it.
fn wide_planted(dir: &std::path::Path) -> String {
    let text = std::fs::read_to_string(repo().join("scenarios/explore/planted-apf-gain.yaml"))
        .unwrap()
        .replace("uniform(50 N/m, 265 N/m)", "uniform(50 N/m, 280 N/m)");
    let p = dir.join("planted.yaml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn json(s: &str) -> Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("{e}: {s}"))
}

/// `dyad check FILE --method M --budget B --seed S --shrink-budget 2 --json --out OUT EXTRA…`.
fn check_json(file: &str, method: &str, budget: &str, seed: &str, out: &std::path::Path, extra: &[&str]) -> Run {
    let out = out.to_str().unwrap();
    let mut a = vec![
        "check",
        file,
        "--method",
        method,
        "--budget",
        budget,
        "--seed",
        seed,
        "--shrink-budget",
        "2",
        "--json",
        "--out",
        out,
    ];
    a.extend_from_slice(extra);
    dyad(&a)
}

#[test]
fn a_counterexample_is_found_shrunk_saved_reproduced_and_replayed() {
    let d = tmp("check-cex");
    let file = wide_planted(&d);
    let out = d.join("cx");
    let junit = d.join("junit.xml");
    let r = dyad(&[
        "check",
        &file,
        "--method",
        "random",
        "--budget",
        "48",
        "--seed",
        "1",
        "--jobs",
        "2",
        "--json",
        "--out",
        out.to_str().unwrap(),
        "--junit",
        junit.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let j = json(&r.stdout);
    assert_eq!(j["outcome"], "violated");
    let s = &j["scenarios"][0];
    assert_eq!(s["method"], "random");
    assert_eq!(s["runs"], 48);
    let c = &s["counterexamples"][0];
    assert_eq!(c["property"], "bounded-force");
    let rho = c["robustness"].as_f64().unwrap();
    assert!(rho < 0.0);
    // Shrinking put the human back at nominal; only the gain stays off it.
    assert_eq!(c["values"]["partners.human.stiffness"], "275");
    assert_eq!(c["values"]["partners.human.reaction_delay"], "0.2");
    let inst = c["instance"].as_str().unwrap();
    let trace = c["trace"].as_str().unwrap();
    assert!(inst.ends_with("planted-apf-gain/bounded-force/instance.yaml"), "{inst}");
    let summary = json(&std::fs::read_to_string(out.join("planted-apf-gain/bounded-force/summary.json")).unwrap());
    assert_eq!(summary["robustness"], c["robustness"]);
    // The instance file is a concrete scenario that `dyad run` reproduces exactly.
    let run = dyad(&["run", inst, "--json"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    let rj = json(&run.stdout);
    let bf = rj["properties"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "bounded-force")
        .unwrap();
    assert_eq!(bf["holds"], false);
    assert_eq!(bf["robustness"].as_f64().unwrap(), rho);
    assert_eq!(rj["instance_sha256"], c["instance_sha256"]);
    // The trace replays bit for bit and its verdicts say the same.
    let rep = dyad(&["replay", trace]);
    assert_eq!(rep.code, 0, "{}{}", rep.stdout, rep.stderr);
    assert!(rep.stdout.contains("identical"));
    let x = std::fs::read_to_string(&junit).unwrap();
    assert!(x.contains("<testcase classname=\"planted-apf-gain\" name=\"bounded-force\" time=\""));
    assert!(x.contains("<failure type=\"violation\" message=\"violated in "), "{x}");
    assert!(x.contains(&format!("reproduce: dyad run {inst}")), "{x}");
    assert!(x.contains("errors=\"0\""), "{x}");
    let free = x.find("name=\"collision-free\"").unwrap();
    let end = free + x[free..].find("</testcase>").unwrap();
    assert!(!x[free..end].contains("<failure"), "{}", &x[free..end]);
    // The instance as first found, before shrinking, is kept beside the shrunk one: it
    // violates the property too, with the parameter values the result reports as found.
    let found = out.join("planted-apf-gain/bounded-force/found.yaml");
    let found_text = std::fs::read_to_string(&found).unwrap();
    let gain = c["found_values"]["partners.robot.controller.gain"].as_str().unwrap();
    assert_ne!(gain, c["values"]["partners.robot.controller.gain"].as_str().unwrap());
    assert!(found_text.contains(gain), "{found_text}");
    let fr = json(&dyad(&["run", found.to_str().unwrap(), "--json"]).stdout);
    let holds = |r: &Value| {
        r["properties"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == "bounded-force")
            .unwrap()["holds"]
            .clone()
    };
    assert_eq!(holds(&fr), false);
    assert_eq!(
        c["found_trace"].as_str().unwrap(),
        out.join("planted-apf-gain/bounded-force/found.mcap").to_str().unwrap()
    );
    // The figure draws the shrunk run against the found one, and the report page embeds it.
    let svg = std::fs::read(out.join("planted-apf-gain/bounded-force/plot.svg")).unwrap();
    let svg_text = String::from_utf8_lossy(&svg);
    for label in [
        "shrunk: compared value",
        "found: compared value",
        "bound 40",
        "shrunk: violated at",
    ] {
        assert!(svg_text.contains(label), "the figure has no `{label}`");
    }
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    use base64::Engine;
    let b64 = base64::engine::general_purpose::STANDARD.encode(&svg);
    assert!(page.contains(&format!("src=\"data:image/svg+xml;base64,{b64}\"")));
    assert!(page.contains("<h1 class=\"violated\" id=\"outcome\">dyad check: violated</h1>"));
    assert!(page.contains(&format!("dyad replay {trace}")), "{page}");
    for (k, v) in c["nominal_values"].as_object().unwrap() {
        assert!(
            page.contains(k.as_str()) && page.contains(&format!(">{}<", v.as_str().unwrap())),
            "{k} = {v}"
        );
    }
    // Self-contained: nothing but itself and data: images (no http, no stylesheet or script).
    for bad in ["http://", "https://", "<script", "<link", "src=\"/", "url("] {
        assert!(!page.contains(bad), "the page holds `{bad}`");
    }
    // Coverage: every run drew each continuous parameter once, in tenths of its range
    // (the gain's widened uniform(50, 280) N/m: 23 N/m each).
    for sp in s["spread"].as_array().unwrap() {
        let bins = sp["bins"].as_array().unwrap();
        assert_eq!(bins.len(), 10);
        let total: u64 = bins.iter().map(|b| b["runs"].as_u64().unwrap()).sum();
        assert_eq!(total, 48, "{sp}");
        if sp["parameter"] == "partners.robot.controller.gain" {
            for (k, b) in bins.iter().enumerate() {
                let lo = 50.0 + 23.0 * k as f64;
                assert!((b["from"].as_f64().unwrap() - lo).abs() < 1e-9, "{b}");
                assert!((b["to"].as_f64().unwrap() - (lo + 23.0)).abs() < 1e-9, "{b}");
            }
        }
    }
}

#[test]
fn a_family_that_holds_gets_a_green_report_page() {
    let d = tmp("check-html-holds");
    let out = d.join("cx");
    let r = dyad(&["check", "--budget", "4", "--out", out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("<h1 class=\"holds\" id=\"outcome\">dyad check: holds</h1>"));
    assert!(!page.contains("Counterexample:"));
    assert!(
        page.contains("runs per tenth of"),
        "no coverage of the default family's parameters"
    );
}

#[test]
fn junit_shows_a_file_that_cannot_be_checked_as_an_error_case() {
    // An empty <testsuites> once stood for an invalid scenario: CI showed 0 tests, no
    // failure. Now it is an errored case naming the file and line.
    let d = tmp("check-junit-invalid");
    let bad = d.join("bad.yaml");
    let text = std::fs::read_to_string(super::util::repo().join("scenarios/conflict/es1-c1.yaml")).unwrap();
    let line = 1 + text.lines().position(|l| l.starts_with("duration: 15 s")).unwrap();
    std::fs::write(&bad, text.replace("duration: 15 s", "duration: 15 kg")).unwrap();
    let junit = d.join("junit.xml");
    let out = d.join("cx");
    let r = dyad(&[
        "check",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--junit",
        junit.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    let x = std::fs::read_to_string(&junit).unwrap();
    let at = format!("{}:{line}:", bad.display());
    assert!(x.contains("tests=\"1\" failures=\"0\" errors=\"1\""), "{x}");
    assert!(x.contains(&format!("<error type=\"invalid\" message=\"{at}")), "{x}");
}

#[test]
fn the_default_family_is_checked_with_no_file() {
    let d = tmp("check-default");
    let r = dyad(&["check", "--budget", "8", "--jobs", "1", "--out", d.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("scenario  default-es2-apf (<embedded default>)"));
    assert!(r.stdout.contains("method    search"));
    assert!(r.stdout.contains("explored  8 runs"));
    assert!(r.stdout.contains("outcome   holds"));
    // Not a terminal: progress comes as plain lines.
    assert!(r.stderr.contains("check default-es2-apf: 8/8 runs"), "{}", r.stderr);
}

#[test]
fn shards_merge_into_the_unsharded_result() {
    let d = tmp("check-shards");
    let file = wide_planted(&d);
    let out = d.join("cx");
    let go = |extra: &[&str]| check_json(&file, "random", "24", "5", &out, extra);
    let whole = json(&go(&["--jobs", "2"]).stdout);
    let mut paths = Vec::new();
    for k in ["1/2", "2/2"] {
        let r = go(&["--shard", k, "--jobs", "1"]);
        let p = d.join(format!("shard-{}.json", &k[..1]));
        std::fs::write(&p, &r.stdout).unwrap();
        paths.push(p.display().to_string());
    }
    let m = dyad(&["merge", &paths[0], &paths[1], "--json", "--out", out.to_str().unwrap()]);
    let mj = json(&m.stdout);
    let (w, s) = (&whole["scenarios"][0], &mj["scenarios"][0]);
    assert_eq!(s["runs"], 24);
    assert_eq!(s["shards"], serde_json::json!(["1/2", "2/2"]));
    for i in 0..2 {
        assert_eq!(s["properties"][i]["violations"], w["properties"][i]["violations"]);
        assert_eq!(
            s["properties"][i]["min_robustness"],
            w["properties"][i]["min_robustness"]
        );
    }
    assert_eq!(
        s["spread"], w["spread"],
        "the shards' coverage adds up to the whole run's"
    );
    assert_eq!(m.code, if w["outcome"] == "violated" { 1 } else { 0 });
    // The same shard twice is refused.
    let twice = dyad(&["merge", &paths[0], &paths[0]]);
    assert_eq!(twice.code, 2);
    assert!(twice.stderr.contains("appears twice"), "{}", twice.stderr);
}

#[test]
fn bad_arguments_and_unsuitable_methods_exit_2_with_the_fix() {
    let d = tmp("check-bad");
    let o = d.to_str().unwrap();
    let r = dyad(&["check", "--shard", "3/2", "--out", o]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("K/N with 1 <= K <= N"), "{}", r.stderr);
    let r = dyad(&["check", "--method", "annealing", "--out", o]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("use auto, sweep, random, search, cma or estimate"),
        "{}",
        r.stderr
    );
    let r = dyad(&["check", "--method", "estimate", "--confidence", "1.5", "--out", o]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("is not a confidence: give a number between 0 and 1"),
        "{}",
        r.stderr
    );
    let r = dyad(&["check", "--method", "sweep", "--out", o]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("nothing to sweep"), "{}", r.stderr);
    let r = dyad(&["check", "no/such/file.yaml", "--out", o]);
    assert_eq!(r.code, 2);
    let junk = d.join("junk.json");
    std::fs::write(&junk, "{\"outcome\": 3}").unwrap();
    let r = dyad(&["merge", junk.to_str().unwrap()]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("not a `dyad check --json` result"), "{}", r.stderr);
}

#[test]
fn shipped_families_report_their_nominal_violations_as_counterexamples() {
    let d = tmp("check-shipped");
    let r = dyad(&[
        "check",
        "scenarios",
        "--budget",
        "3",
        "--shrink-budget",
        "2",
        "--jobs",
        "2",
        "--json",
        "--out",
        d.to_str().unwrap(),
    ]);
    let j = json(&r.stdout);
    let scenarios = j["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), super::util::shipped().len());
    for s in scenarios {
        let file = s["file"].as_str().unwrap();
        let text = std::fs::read_to_string(repo().join(file)).unwrap();
        let expect = text.lines().find_map(|l| l.strip_prefix("# expect: ")).unwrap();
        for item in expect.split_whitespace().skip(1) {
            let prop = item.strip_suffix("=violated").unwrap();
            let c = s["counterexamples"]
                .as_array()
                .unwrap()
                .iter()
                .find(|c| c["property"] == prop)
                .unwrap_or_else(|| panic!("{file}: no counterexample for {prop}"));
            assert_eq!(
                c["found_at_run"], 0,
                "{file}: {prop} is violated by the nominal instance"
            );
            assert!(std::path::Path::new(c["trace"].as_str().unwrap()).exists());
        }
        if expect.starts_with("outcome=violated") {
            assert_eq!(s["outcome"], "violated", "{file}");
        }
    }
    // A figure beside every recorded counterexample, each embedded in the report page.
    let page = std::fs::read_to_string(d.join("index.html")).unwrap();
    let mut figures = 0;
    for c in scenarios.iter().flat_map(|s| s["counterexamples"].as_array().unwrap()) {
        if let Some(trace) = c["trace"].as_str() {
            let plot = std::path::Path::new(trace).with_file_name("plot.svg");
            assert!(plot.is_file(), "no figure beside {trace}");
            figures += 1;
        }
    }
    assert!(figures > 0);
    assert_eq!(page.matches("src=\"data:image/svg+xml;base64,").count(), figures);
}

#[test]
fn the_cargo_test_facade_names_the_counterexample_files() {
    let d = tmp("check-facade");
    let file = wide_planted(&d);
    let cfg = dyad::CheckConfig {
        budget: 48,
        method: dyad::Method::Random,
        seed: 1,
        jobs: 2,
        ..dyad::CheckConfig::default()
    };
    let e = dyad::check_file_with(&file, &cfg, &d.join("cx")).unwrap_err();
    let cex = d.join("cx/planted-apf-gain/bounded-force/instance.yaml");
    assert!(
        e.message
            .contains(&format!("bounded-force (violation): {}", cex.display())),
        "{e:?}"
    );
    assert!(cex.exists());
    let small = dyad::CheckConfig {
        budget: 4,
        ..dyad::CheckConfig::default()
    };
    let r = dyad::check_file_with(repo().join("scenarios/conflict/es1-c1.yaml"), &small, &d.join("cx")).unwrap();
    assert_eq!(r.runs, 4);
}

#[test]
fn the_model_check_takes_the_files_timers_and_reports_completion() {
    let d = tmp("check-model");
    let text = dyad::dsl::DEFAULT_SCENARIO.replace(
        "    controller: { kind: apf, target: B }",
        "    sensor_rate: 20 Hz\n    controller: { kind: conflict-resolver, fade: 0.1 s }",
    );
    let f = d.join("resolver.yaml");
    std::fs::write(&f, text).unwrap();
    let r = dyad(&["check", f.to_str().unwrap(), "--model", "--json"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let j = json(&r.stdout);
    let m = &j[0];
    // 0.1 s and 2 s at 20 Hz.
    assert_eq!(
        (m["fade_ticks"].as_u64(), m["rearm_ticks"].as_u64()),
        (Some(2), Some(40))
    );
    assert_eq!(m["complete"], true);
    assert!(m["properties"].as_array().unwrap().iter().all(|p| p["holds"] == true));
    // A depth limit shorter than the re-arm leaves a witness unreachable: reported, exit 1.
    let r = dyad(&["check", f.to_str().unwrap(), "--model", "--model-depth", "10"]);
    assert_eq!(r.code, 1, "{}", r.stdout);
    assert!(r.stdout.contains("NOT complete"), "{}", r.stdout);
    assert!(r.stdout.contains("re-armed after a CP"), "{}", r.stdout);
    assert!(r.stdout.contains("NOT REACHABLE"), "{}", r.stdout);
}

/// `--method estimate` on a family whose violation probability is exactly 1 %
/// (`scenarios/explore/planted-known-share.yaml`: the object's start x, uniform on
/// 0.20–0.40 m, above 0.398 m): every run of the budget counts, the nominal does not, the
/// interval holds 1 %, a property that never fails gets the rule of three, shards merge into
/// the same estimate, and JUnit carries it. The other methods give no estimate.
#[test]
fn estimate_brackets_a_known_probability_and_merges_across_shards() {
    let d = tmp("check-estimate");
    let out = d.join("cx");
    let junit = d.join("junit.xml");
    let go = |extra: &[&str]| {
        check_json(
            "scenarios/explore/planted-known-share.yaml",
            "estimate",
            "2000",
            "3",
            &out,
            extra,
        )
    };
    let r = go(&["--junit", junit.to_str().unwrap()]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let whole = json(&r.stdout);
    let s = &whole["scenarios"][0];
    assert_eq!(s["method"], "estimate");
    let (hit, never) = (&s["properties"][0]["estimate"], &s["properties"][1]["estimate"]);
    assert_eq!(hit["runs"], 2000);
    assert_eq!(hit["violations"], s["properties"][0]["violations"]);
    let (lo, hi) = (hit["lower"].as_f64().unwrap(), hit["upper"].as_f64().unwrap());
    assert!(lo < 0.01 && 0.01 < hi && hi - lo < 0.015, "[{lo}, {hi}]");
    assert_eq!(never["violations"], 0);
    let three = never["rule_of_three"].as_f64().unwrap();
    assert!((three - 0.05f64.ln().abs() / 2000.0).abs() < 1e-15, "{three}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.contains("<system-out>P(start-in-bounds violated) = "), "{xml}");
    let mut paths = Vec::new();
    for k in ["1/2", "2/2"] {
        let r = go(&["--shard", k]);
        let p = d.join(format!("shard-{}.json", &k[..1]));
        std::fs::write(&p, &r.stdout).unwrap();
        paths.push(p.display().to_string());
    }
    let m = json(&dyad(&["merge", &paths[0], &paths[1], "--json"]).stdout);
    for i in 0..2 {
        assert_eq!(
            m["scenarios"][0]["properties"][i]["estimate"],
            s["properties"][i]["estimate"]
        );
    }
    let random = json(
        &dyad(&[
            "check",
            "scenarios/explore/planted-known-share.yaml",
            "--method",
            "random",
            "--budget",
            "20",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ])
        .stdout,
    );
    assert!(random["scenarios"][0]["properties"][0].get("estimate").is_none());
}

/// `--sampler importance` on the same family: its estimate is an importance-sampling one
/// whose interval holds the known 1 %, it cannot be sharded, and it belongs to `--method
/// estimate` only.
#[test]
fn importance_sampling_estimates_the_known_probability_and_refuses_shards() {
    let d = tmp("check-importance");
    let out = d.join("cx");
    let o = out.to_str().unwrap();
    let f = "scenarios/explore/planted-known-share.yaml";
    let args = [
        "check",
        f,
        "--method",
        "estimate",
        "--sampler",
        "importance",
        "--budget",
        "600",
        "--seed",
        "4",
    ];
    let r = dyad(&[&args[..], &["--shrink-budget", "2", "--json", "--out", o]].concat());
    assert_eq!(r.code, 1, "{}", r.stderr);
    let e = &json(&r.stdout)["scenarios"][0]["properties"][0]["estimate"];
    assert_eq!(e["method"], "importance-sampling");
    let (lo, hi) = (e["lower"].as_f64().unwrap(), e["upper"].as_f64().unwrap());
    assert!(lo < 0.01 && 0.01 < hi, "[{lo}, {hi}]");
    let r = dyad(&[&args[..], &["--shard", "1/2", "--out", o]].concat());
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("cannot be split into shards"), "{}", r.stderr);
    let r = dyad(&["check", f, "--sampler", "importance", "--out", o]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("add --method estimate"), "{}", r.stderr);
}

#[test]
fn cma_runs_its_budget_the_same_with_one_job_or_two() {
    let d = tmp("check-cma");
    let file = super::util::repo().join("scenarios/explore/planted-known-share.yaml");
    let file = file.to_str().unwrap();
    let one = check_json(file, "cma", "40", "3", &d.join("a"), &["--jobs", "1"]);
    let two = check_json(file, "cma", "40", "3", &d.join("b"), &["--jobs", "2"]);
    assert!(one.code == 0 || one.code == 1, "{}", one.stderr);
    let a: serde_json::Value = serde_json::from_str(&one.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_str(&two.stdout).unwrap();
    let (a, b) = (&a["scenarios"][0], &b["scenarios"][0]);
    assert_eq!(a["method"], "cma");
    assert_eq!(a["runs"], 40);
    assert_eq!(a["properties"], b["properties"], "the same runs whatever the jobs");
}
