//! The HTML report of a check (`DIR/index.html` beside the counterexample folders): one page
//! a person opens from a CI artefact — the outcome per scenario and property, the least
//! robustness, each counterexample with its figure, its parameter values (nominal, as first
//! found, shrunk), the commands that reproduce it, and how the exploration covered the
//! family's parameters.
//!
//! Self-contained by construction: the style sheet is inline, there is no script, and the
//! figures are embedded as `data:` images (an `<img>`'s SVG cannot run script, so a figure
//! file changed on disk cannot make the page do anything). Links to a counterexample's files
//! are relative to the page, so the folder can be moved or downloaded whole. Every text
//! comes from the result and is escaped by maud.

use crate::files::component;
use crate::report::{CheckResult, Counterexample, CounterexampleKind, ScenarioResult, Unchecked, short};
use base64::Engine;
use maud::{DOCTYPE, Markup, PreEscaped, html};
use std::collections::BTreeSet;

/// The page's style: plain, printable, readable without colour (each badge also says its word).
const STYLE: &str = "
body { font-family: system-ui, sans-serif; margin: 2em; color: #222; max-width: 1250px; }
h1 { padding: 0.4em 0.6em; color: white; border-radius: 4px; }
h1.holds { background: #1e8449; } h1.violated { background: #c0392b; }
h1.fault { background: #d35400; } h1.invalid { background: #7f8c8d; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.badge { padding: 0.1em 0.5em; border-radius: 3px; color: white; font-weight: 600; }
.badge.holds { background: #1e8449; } .badge.violated { background: #c0392b; }
.badge.fault { background: #d35400; } .badge.invalid { background: #7f8c8d; }
td.changed { background: #fdebd0; }
code, pre { background: #f6f6f6; padding: 0.1em 0.3em; }
pre { padding: 0.6em; overflow-x: auto; }
.cx { border-left: 4px solid #c0392b; padding-left: 1em; margin: 1.5em 0; }
.cx.fault { border-color: #d35400; } .cx.invalid { border-color: #7f8c8d; }
img.figure { max-width: 100%; border: 1px solid #ddd; }
.bars { display: flex; align-items: flex-end; gap: 2px; height: 40px; }
.bars div { background: #2e86c1; width: 14px; }
";

/// The page. `command` is the check's command line; `figure(c)` the bytes of a
/// counterexample's SVG figure, if it has one.
pub fn page(
    r: &CheckResult,
    unchecked: &[Unchecked],
    command: &str,
    figure: &dyn Fn(&Counterexample) -> Option<Vec<u8>>,
) -> String {
    let outcome = r.outcome.word();
    let markup = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { "dyad check: " (outcome) }
                style { (PreEscaped(STYLE)) }
            }
            body {
                h1 class=(outcome) id="outcome" { "dyad check: " (outcome) }
                p {
                    "Dyad " (r.dyad_version) ", " (r.scenarios.len()) " scenario file(s) checked"
                    @if !unchecked.is_empty() { ", " (unchecked.len()) " could not be checked" }
                    ". Command: " code { (command) }
                }
                (summary(r))
                @if !unchecked.is_empty() {
                    h2 { "Files that could not be checked" }
                    table {
                        tr { th { "file" } th { "where" } th { "what" } }
                        @for u in unchecked {
                            tr { td { (u.file) } td { code { (u.at) } } td { (u.message) } }
                        }
                    }
                }
                @for s in &r.scenarios { (scenario(s, figure)) }
            }
        }
    };
    markup.into_string()
}

fn badge(word: &str) -> Markup {
    html! { span class={"badge " (word)} { (word) } }
}

fn summary(r: &CheckResult) -> Markup {
    html! {
        table {
            tr {
                th { "scenario" } th { "file" } th { "outcome" } th { "runs" }
                th { "faults" } th { "counterexamples" }
            }
            @for s in &r.scenarios {
                tr {
                    td { a href={"#" (component(&s.scenario))} { (s.scenario) } }
                    td { (s.file) }
                    td { (badge(s.outcome.word())) }
                    td.num { (s.runs) }
                    td.num { (s.faults) }
                    td.num { (s.counterexamples.len()) }
                }
            }
        }
    }
}

fn robustness(x: Option<f64>) -> String {
    x.map_or_else(|| "–".into(), |v| format!("{v:.4}"))
}

fn scenario(s: &ScenarioResult, figure: &dyn Fn(&Counterexample) -> Option<Vec<u8>>) -> Markup {
    html! {
        h2 id=(component(&s.scenario)) { "Scenario " code { (s.scenario) } " " (badge(s.outcome.word())) }
        p {
            "File " code { (s.file) } "; method " (s.method) ", seed " (s.seed) ", budget "
            (s.budget) ", shard " (s.shards.join("+")) ", " (s.jobs) " job(s). Nominal instance: "
            (s.nominal) "."
        }
        p {
            (s.runs) " runs in " (format!("{:.2}", s.wall_s)) " s (" (format!("{:.1}", s.runs_per_s))
            " runs/s): " (s.discarded) " discarded by assumptions, " (s.invalid) " invalid, "
            (s.faults) " simulation faults."
        }
        table {
            tr {
                th { "property" } th { "verdict" } th { "runs" } th { "violated" }
                th { "min robustness" } th { "at (s)" } th { "in run" } th { "first violation" }
                th { "P(violated)" }
            }
            @for p in &s.properties {
                tr {
                    td { code { (p.name) } }
                    td { (badge(if p.violations > 0 { "violated" } else { "holds" })) }
                    td.num { (p.runs) }
                    td.num { (p.violations) }
                    td.num { (robustness(p.min_robustness)) }
                    td.num { (format!("{:.3}", p.min_at_s)) }
                    td.num { (p.min_run) }
                    td { (p.first_violation_run.map_or_else(|| "–".into(), |r| format!("run {r}"))) }
                    td { (p.estimate.as_ref().map_or_else(|| "–".into(), |e| e.to_string())) }
                }
            }
        }
        @if !s.coverage.is_empty() || !s.spread.is_empty() {
            h3 { "Coverage of the family's parameters" }
            table {
                tr { th { "parameter" } th { "runs per value" } }
                @for c in &s.coverage {
                    tr {
                        td { code { (c.parameter) } }
                        td { @for (v, n) in &c.values { code { (v) } ": " (n) "; " } }
                    }
                }
                @for c in &s.spread {
                    @let top = c.bins.iter().map(|b| b.runs).max().unwrap_or(0).max(1);
                    tr {
                        td { code { (c.parameter) } }
                        td {
                            div.bars title="runs per tenth of the range" {
                                @for b in &c.bins {
                                    div style={"height: " (2 + 38 * b.runs / top) "px"}
                                        title={(b.runs) " runs in " (b.from) " … " (b.to)} {}
                                }
                            }
                            "runs per tenth of " (short(c.bins.first().map_or(0.0, |b| b.from))) " … "
                            (short(c.bins.last().map_or(0.0, |b| b.to))) ": "
                            (c.bins.iter().map(|b| b.runs.to_string()).collect::<Vec<_>>().join(" "))
                        }
                    }
                }
            }
        }
        @for c in &s.counterexamples { (counterexample(s, c, figure)) }
    }
}

fn counterexample(
    s: &ScenarioResult,
    c: &Counterexample,
    figure: &dyn Fn(&Counterexample) -> Option<Vec<u8>>,
) -> Markup {
    let word = match c.kind {
        CounterexampleKind::Violation => "violated",
        CounterexampleKind::Fault => "fault",
        CounterexampleKind::Invalid => "invalid",
    };
    let what = match (&c.detail, c.robustness) {
        (Some(d), _) => d.clone(),
        (None, Some(x)) => format!("robustness {x:.4} at {:.3} s", c.at_s),
        (None, None) => "violated".into(),
    };
    let keys: BTreeSet<&String> = c
        .nominal_values
        .keys()
        .chain(c.found_values.keys())
        .chain(c.values.keys())
        .collect();
    let here = |name: &str| format!("{}/{}/{name}", component(&s.scenario), component(&c.property));
    let img = figure(c).map(|b| base64::engine::general_purpose::STANDARD.encode(b));
    html! {
        div class={"cx " (c.kind.word())} {
            h3 { "Counterexample: " code { (c.property) } " " (badge(word)) }
            p {
                (what) ". Found at explored run " (c.found_at_run) ", shrunk in " (c.shrink_runs)
                " simulations"
                @if !c.dropped_switches.is_empty() {
                    "; intent switches " (format!("{:?}", c.dropped_switches)) " dropped"
                }
                "."
            }
            @if !keys.is_empty() {
                table {
                    tr { th { "parameter" } th { "nominal" } th { "as found" } th { "shrunk" } }
                    @for k in &keys {
                        @let nominal = c.nominal_values.get(*k);
                        @let shrunk = c.values.get(*k);
                        tr {
                            td { code { (k) } }
                            td.num { (nominal.map_or("–", String::as_str)) }
                            td.num { (c.found_values.get(*k).map_or("–", String::as_str)) }
                            td.num class=[(shrunk != nominal).then_some("changed")] {
                                (shrunk.map_or("–", String::as_str))
                            }
                        }
                    }
                }
            }
            @if let Some(trace) = &c.trace {
                p { "Reproduce:" }
                pre {
                    "dyad replay " (trace) "\n"
                    @if let Some(i) = &c.instance { "dyad run " (i) "\n" }
                    "dyad plot " (trace)
                    @if let Some(f) = &c.found_trace { " --compare " (f) }
                }
            } @else if let Some(i) = &c.instance {
                p { "Reproduce:" }
                pre { "dyad validate " (i) }
            }
            p {
                "Files: "
                a href=(here("instance.yaml")) { "instance.yaml" }
                @if c.trace.is_some() { ", " a href=(here("trace.mcap")) { "trace.mcap" } " (opens in Foxglove)" }
                @if c.found_trace.is_some() {
                    ", " a href=(here("found.yaml")) { "found.yaml" } ", " a href=(here("found.mcap")) { "found.mcap" }
                }
                ", " a href=(here("summary.json")) { "summary.json" } "."
            }
            @if let Some(b64) = img {
                img.figure src={"data:image/svg+xml;base64," (b64)}
                    alt={"figure of " (c.property) ": the compared value with its bound, the robustness and the violation time"};
            }
        }
    }
}
