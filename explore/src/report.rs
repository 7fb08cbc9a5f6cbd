//! The JSON result of `dyad check` (`--json`, `summary.json`, the input of `dyad merge`).
//!
//! Robustness values that are not finite (a property with nothing to measure gives +∞)
//! are written as `null`. Field names are an interface: scripts read them.

use dyad_properties::Outcome;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Largest `dyad check --json` result `dyad merge` reads (a result is kilobytes per
/// scenario).
pub const MAX_RESULT_BYTES: u64 = 64 << 20;

/// The result of one `dyad check` (or of merging several).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// The dyad version that produced it.
    pub dyad_version: String,
    /// `holds`, `violated`, `fault` or `invalid` (the worst over the scenarios).
    pub outcome: Outcome,
    /// One entry per scenario file.
    pub scenarios: Vec<ScenarioResult>,
}

/// One scenario family's exploration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenarioResult {
    /// The scenario id.
    pub scenario: String,
    /// The file (or `<embedded default>`).
    pub file: String,
    /// `holds`, `violated`, `fault` or `invalid`.
    pub outcome: Outcome,
    /// The method that ran (`sweep`, `random`, `search`; `nominal` for a single instance).
    pub method: String,
    /// The explorer's seed.
    pub seed: u64,
    /// The exploration budget (simulations).
    pub budget: usize,
    /// The shards whose work this is (`1/1` for a whole run).
    pub shards: Vec<String>,
    /// Worker threads.
    pub jobs: usize,
    /// How the nominal instance came out.
    pub nominal: String,
    /// Runs explored (nominal and shrinking not included).
    pub runs: usize,
    /// Runs discarded because an assumption broke.
    pub discarded: usize,
    /// Runs whose instance could not be set up.
    pub invalid: usize,
    /// Runs whose simulation failed.
    pub faults: usize,
    /// Per property.
    pub properties: Vec<PropertyResult>,
    /// Runs per value of each discrete parameter.
    pub coverage: Vec<Coverage>,
    /// Runs per tenth of each continuous parameter's range.
    #[serde(default)]
    pub spread: Vec<Spread>,
    /// The counterexamples found (shrunk).
    pub counterexamples: Vec<Counterexample>,
    /// Wall time of the exploration (s).
    pub wall_s: f64,
    /// Sum of the runs' own times (s): simulation and monitoring.
    pub run_s: f64,
    /// Explored runs per second of wall time.
    pub runs_per_s: f64,
    /// Share of the wall time × jobs not spent inside runs (the harness).
    pub harness_overhead: f64,
}

/// One property over the explored runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PropertyResult {
    /// The property's name.
    pub name: String,
    /// Runs that counted for it.
    pub runs: usize,
    /// Runs that violated it.
    pub violations: usize,
    /// The smallest robustness seen (null: none finite).
    pub min_robustness: Option<f64>,
    /// Its time (s).
    pub min_at_s: f64,
    /// The run where it was seen (0: the nominal run).
    pub min_run: usize,
    /// The parameter values of that run.
    pub min_values: BTreeMap<String, String>,
    /// The first explored run that violated it (null: none).
    pub first_violation_run: Option<usize>,
    /// The scale dividing its robustness in the search objective.
    pub scale: f64,
    /// `--method estimate`: the probability that a run of the family violates it, with its
    /// interval (absent for the other methods).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimate: Option<crate::estimate::Estimate>,
}

/// Runs per value of a discrete parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coverage {
    /// The parameter's YAML path.
    pub parameter: String,
    /// Value → runs.
    pub values: BTreeMap<String, usize>,
}

/// Runs per tenth of a continuous parameter's range, in its quantile coordinate: tenths of
/// the distribution's probability mass (of `uniform(lo, hi)`, tenths of the interval).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// The parameter's YAML path.
    pub parameter: String,
    /// The tenths, lowest first.
    pub bins: Vec<Bin>,
}

/// One tenth of a continuous parameter's range and the runs that drew a value in it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bin {
    /// Lower end (SI).
    pub from: f64,
    /// Upper end (SI).
    pub to: f64,
    /// Runs.
    pub runs: usize,
}

/// A number short enough for a table: four significant digits (`0.1`, not
/// `0.10000000000000002`; `260.0` for 259.96).
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.digits$}")
}

/// A shrunk counterexample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Counterexample {
    /// The violated property, or `simulation-fault` / `invalid-instance`.
    pub property: String,
    /// `violation`, `fault` or `invalid`.
    pub kind: CounterexampleKind,
    /// The explored run that found it.
    pub found_at_run: usize,
    /// The parameter values of the family's nominal instance (the same keys).
    #[serde(default)]
    pub nominal_values: BTreeMap<String, String>,
    /// The parameter values as found.
    pub found_values: BTreeMap<String, String>,
    /// The parameter values after shrinking.
    pub values: BTreeMap<String, String>,
    /// Intent switches shrinking removed (indices in the file's `intent:` list).
    pub dropped_switches: Vec<usize>,
    /// The property's robustness in the shrunk instance (null for faults).
    pub robustness: Option<f64>,
    /// Its time (s).
    pub at_s: f64,
    /// What happened, for faults and invalid instances.
    pub detail: Option<String>,
    /// Simulations shrinking spent.
    pub shrink_runs: usize,
    /// SHA-256 of the shrunk instance's YAML.
    pub instance_sha256: String,
    /// `DIR/<scenario>/<property>/instance.yaml`, when written.
    pub instance: Option<String>,
    /// `DIR/<scenario>/<property>/trace.mcap`, when recorded.
    pub trace: Option<String>,
    /// `DIR/<scenario>/<property>/found.mcap`: the instance as first found, before
    /// shrinking, when it differs from the shrunk one and was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub found_trace: Option<String>,
}

/// What a counterexample shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CounterexampleKind {
    /// A property is violated.
    Violation,
    /// The simulation failed.
    Fault,
    /// An instance of the family cannot be set up.
    Invalid,
}

impl CounterexampleKind {
    /// The word the results use.
    pub fn word(self) -> &'static str {
        match self {
            CounterexampleKind::Violation => "violation",
            CounterexampleKind::Fault => "fault",
            CounterexampleKind::Invalid => "invalid",
        }
    }

    /// The outcome a family with this counterexample has.
    pub fn outcome(self) -> Outcome {
        match self {
            CounterexampleKind::Violation => Outcome::Violated,
            CounterexampleKind::Fault => Outcome::Fault,
            CounterexampleKind::Invalid => Outcome::Invalid,
        }
    }
}

impl std::fmt::Display for CounterexampleKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.word())
    }
}

/// A finite number, or nothing.
pub fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Why results cannot be merged.
#[derive(Clone, Debug, PartialEq)]
pub struct MergeError(pub String);

impl std::fmt::Display for MergeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MergeError {}

/// Joins the results of shards of the same checks: sums the counts, keeps the smallest
/// robustness, concatenates the counterexamples. Results of the same scenario must agree on
/// method, seed and budget, and no shard may appear twice.
pub fn merge(results: &[CheckResult]) -> Result<CheckResult, MergeError> {
    let mut out: Vec<ScenarioResult> = Vec::new();
    for r in results {
        for s in &r.scenarios {
            let Some(m) = out.iter_mut().find(|m| m.scenario == s.scenario && m.file == s.file) else {
                out.push(s.clone());
                continue;
            };
            if m.method != s.method || m.seed != s.seed || m.budget != s.budget {
                return Err(MergeError(format!(
                    "scenario `{}`: cannot merge a {} run (seed {}, budget {}) with a {} run (seed {}, budget {}); shards must share --method, --seed and --budget",
                    s.scenario, m.method, m.seed, m.budget, s.method, s.seed, s.budget
                )));
            }
            if let Some(dup) = s.shards.iter().find(|x| m.shards.contains(x)) {
                return Err(MergeError(format!(
                    "scenario `{}`: shard {dup} appears twice",
                    s.scenario
                )));
            }
            m.shards.extend(s.shards.iter().cloned());
            m.runs += s.runs;
            m.discarded += s.discarded;
            m.invalid += s.invalid;
            m.faults += s.faults;
            m.wall_s = m.wall_s.max(s.wall_s);
            m.run_s += s.run_s;
            m.outcome = m.outcome.max(s.outcome);
            for p in &s.properties {
                match m.properties.iter_mut().find(|q| q.name == p.name) {
                    None => m.properties.push(p.clone()),
                    Some(q) => {
                        q.runs += p.runs;
                        q.violations += p.violations;
                        let better = match (p.min_robustness, q.min_robustness) {
                            (Some(a), Some(b)) => a < b,
                            (Some(_), None) => true,
                            _ => false,
                        };
                        if better {
                            q.min_robustness = p.min_robustness;
                            q.min_at_s = p.min_at_s;
                            q.min_run = p.min_run;
                            q.min_values = p.min_values.clone();
                        }
                        q.first_violation_run = match (q.first_violation_run, p.first_violation_run) {
                            (Some(a), Some(b)) => Some(a.min(b)),
                            (a, b) => a.or(b),
                        };
                        // An estimate is of the shards' runs together, so recomputed.
                        match (&q.estimate, &p.estimate) {
                            (Some(a), Some(b)) if a.confidence != b.confidence => {
                                return Err(MergeError(format!(
                                    "scenario `{}`: cannot merge estimates at {} and {} confidence; shards must share --confidence",
                                    s.scenario, a.confidence, b.confidence
                                )));
                            }
                            (Some(a), _) | (None, Some(a)) => {
                                q.estimate = crate::estimate::monte_carlo(q.violations, q.runs, a.confidence);
                            }
                            (None, None) => {}
                        }
                    }
                }
            }
            for c in &s.coverage {
                match m.coverage.iter_mut().find(|d| d.parameter == c.parameter) {
                    None => m.coverage.push(c.clone()),
                    Some(d) => {
                        for (v, n) in &c.values {
                            *d.values.entry(v.clone()).or_insert(0) += n;
                        }
                    }
                }
            }
            for c in &s.spread {
                match m.spread.iter_mut().find(|d| d.parameter == c.parameter) {
                    None => m.spread.push(c.clone()),
                    Some(d) => {
                        for (b, n) in d.bins.iter_mut().zip(&c.bins) {
                            b.runs += n.runs;
                        }
                    }
                }
            }
            m.counterexamples.extend(s.counterexamples.iter().cloned());
        }
    }
    for m in &mut out {
        m.shards.sort();
        m.runs_per_s = if m.wall_s > 0.0 { m.runs as f64 / m.wall_s } else { 0.0 };
    }
    let outcome = out.iter().map(|s| s.outcome).max().unwrap_or(Outcome::Holds);
    Ok(CheckResult {
        dyad_version: results.first().map(|r| r.dyad_version.clone()).unwrap_or_default(),
        outcome,
        scenarios: out,
    })
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// A scenario file that could not be checked at all, for JUnit: its location (`file:line:col`)
/// and the first problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Unchecked {
    /// `file:line:col` of the first problem (or the file).
    pub at: String,
    /// The file as given.
    pub file: String,
    /// What is wrong, one line.
    pub message: String,
}

/// A JUnit time: seconds with three decimals (junit-10.xsd's `SUREFIRE_TIME`).
fn seconds(s: f64) -> String {
    format!("{:.3}", if s.is_finite() { s.max(0.0) } else { 0.0 })
}

/// The result as JUnit XML (valid against Jenkins xunit's `junit-10.xsd`, which CI checks):
/// a test suite per family, a test case per property, plus one per simulation fault or
/// invalid instance found, and a suite with one errored case per file that could not be
/// checked (`unchecked`), so CI shows it rather than zero tests.
///
/// A violated property is a `<failure type="violation">`; a simulation fault or an
/// instance that cannot be set up is an `<error>` (the run failed, not the property), and a
/// run that faulted is not counted against the other properties. Every case has a `time`:
/// each property is judged on every run of the family, so the family's wall time is shared
/// evenly among its cases. The body text says what the message says and how to reproduce it.
pub fn junit(r: &CheckResult, unchecked: &[Unchecked]) -> String {
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let (mut tests, mut failures, mut errors) = (0, 0, 0);
    let mut suites = String::new();
    for sc in &r.scenarios {
        let extra: Vec<_> = sc
            .counterexamples
            .iter()
            .filter(|c| c.kind != CounterexampleKind::Violation)
            .collect();
        let violated = sc
            .counterexamples
            .iter()
            .filter(|c| c.kind == CounterexampleKind::Violation)
            .count();
        let cases = sc.properties.len() + extra.len();
        let share = if cases == 0 { 0.0 } else { sc.wall_s / cases as f64 };
        tests += cases;
        failures += violated;
        errors += extra.len();
        suites.push_str(&format!(
            "  <testsuite name=\"{}\" tests=\"{cases}\" failures=\"{violated}\" errors=\"{}\" skipped=\"0\" time=\"{}\" file=\"{}\">\n",
            xml(&sc.scenario),
            extra.len(),
            seconds(sc.wall_s),
            xml(&sc.file)
        ));
        for p in &sc.properties {
            suites.push_str(&format!(
                "    <testcase classname=\"{}\" name=\"{}\" time=\"{}\">\n",
                xml(&sc.scenario),
                xml(&p.name),
                seconds(share)
            ));
            if let Some(c) = sc
                .counterexamples
                .iter()
                .find(|c| c.property == p.name && c.kind == CounterexampleKind::Violation)
            {
                let found = if c.found_at_run == 0 {
                    "by the nominal instance".to_string()
                } else {
                    format!(
                        "in {} of {} explored runs (first at run {})",
                        p.violations, p.runs, c.found_at_run
                    )
                };
                let msg = format!(
                    "violated {found}; robustness {}",
                    c.robustness.map_or("-".into(), |v| format!("{v:.4}"))
                );
                let body = format!(
                    "{msg}\nshrunk counterexample: {}\ntrace: {}\nreproduce: dyad run {}\nreplay: dyad replay {}",
                    c.instance.as_deref().unwrap_or("(not written)"),
                    c.trace.as_deref().unwrap_or("(not written)"),
                    c.instance.as_deref().unwrap_or("INSTANCE"),
                    c.trace.as_deref().unwrap_or("TRACE")
                );
                suites.push_str(&format!(
                    "      <failure type=\"violation\" message=\"{}\">{}</failure>\n",
                    xml(&msg),
                    xml(&body)
                ));
            }
            if let Some(e) = &p.estimate {
                suites.push_str(&format!(
                    "      <system-out>P({} violated) = {}</system-out>\n",
                    xml(&p.name),
                    xml(&e.to_string())
                ));
            }
            suites.push_str("    </testcase>\n");
        }
        for c in extra {
            let msg = c.detail.as_deref().unwrap_or(c.kind.word());
            let body = format!(
                "{msg}\ninstance: {}\nreproduce: dyad run {}",
                c.instance.as_deref().unwrap_or("(not written)"),
                c.instance.as_deref().unwrap_or("INSTANCE")
            );
            suites.push_str(&format!(
                "    <testcase classname=\"{}\" name=\"{}\" time=\"0.000\">\n      <error type=\"{}\" message=\"{}\">{}</error>\n    </testcase>\n",
                xml(&sc.scenario),
                xml(&c.property),
                c.kind.word(),
                xml(msg),
                xml(&body)
            ));
        }
        suites.push_str("  </testsuite>\n");
    }
    if !unchecked.is_empty() {
        tests += unchecked.len();
        errors += unchecked.len();
        suites.push_str(&format!(
            "  <testsuite name=\"invalid scenario files\" tests=\"{n}\" failures=\"0\" errors=\"{n}\" skipped=\"0\" time=\"0.000\">\n",
            n = unchecked.len()
        ));
        for u in unchecked {
            suites.push_str(&format!(
                "    <testcase classname=\"dyad check\" name=\"{}\" time=\"0.000\">\n      <error type=\"invalid\" message=\"{}: {}\">{}</error>\n    </testcase>\n",
                xml(&u.file),
                xml(&u.at),
                xml(&u.message),
                xml(&format!("{}: {}\ncheck it: dyad validate {}", u.at, u.message, u.file))
            ));
        }
        suites.push_str("  </testsuite>\n");
    }
    s.push_str(&format!(
        "<testsuites name=\"dyad check\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\">\n"
    ));
    s.push_str(&suites);
    s.push_str("</testsuites>\n");
    s
}
