//! Dyad: scenario-based testing of physical human-robot interaction.
//!
//! This crate is the `dyad` command line and a thin facade over the member crates; it owns
//! no logic of its own (ARCHITECTURE.md). [`dsl`] reads and validates scenario files.
//!
//! ```
//! let loaded = dyad::dsl::load_str("default.yaml", dyad::dsl::DEFAULT_SCENARIO).unwrap();
//! assert_eq!(loaded.scenario.id, "default-es2-apf");
//! ```

pub use dyad_dsl as dsl;
pub use dyad_properties as properties;

pub mod cli;

pub use dyad_explore as explore;
use dyad_explore::report::ScenarioResult;
pub use dyad_explore::{Config as CheckConfig, Method, Shard};
use std::path::Path;

/// Why [`check_file`] failed: a message naming the violated properties and the
/// counterexample files (its `Debug` is the message, so `.unwrap()` shows it), and the
/// result when the family could be explored.
pub struct CheckFailure {
    /// What failed and where the counterexamples are.
    pub message: String,
    /// The exploration's result, when there was one.
    pub result: Option<Box<ScenarioResult>>,
}

impl std::fmt::Debug for CheckFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::fmt::Display for CheckFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CheckFailure {}

/// Checks a scenario family as `dyad check FILE` does (budget 100, method auto, seed 0,
/// every core), writing counterexamples under `target/dyad-counterexamples`: for a user's
/// own `cargo test`.
///
/// ```no_run
/// #[test]
/// fn handover_family_is_safe() {
///     dyad::check_file("scenarios/handover.yaml").unwrap();
/// }
/// ```
pub fn check_file(path: impl AsRef<Path>) -> Result<ScenarioResult, CheckFailure> {
    let cfg = CheckConfig {
        jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
        ..CheckConfig::default()
    };
    check_file_with(path, &cfg, Path::new("target/dyad-counterexamples"))
}

/// [`check_file`] with an explicit configuration and counterexample folder.
pub fn check_file_with(path: impl AsRef<Path>, cfg: &CheckConfig, out: &Path) -> Result<ScenarioResult, CheckFailure> {
    let path = path.as_ref();
    let fail = |message: String, result: Option<ScenarioResult>| CheckFailure {
        message,
        result: result.map(Box::new),
    };
    let loaded = dsl::load_file(path).map_err(|e| fail(e.render(false), None))?;
    if let Some((name, _, message)) = dyad_properties::verdict::horizon_problem(&loaded.scenario.nominal()) {
        return Err(fail(format!("{}: `{name}`: {message}", path.display()), None));
    }
    let label = path.display().to_string();
    let r = dyad_explore::check::check_family(&loaded.scenario, &label, cfg, out, &cli::context(), &mut |_| {})
        .map_err(|e| fail(format!("{label}: {e}"), None))?;
    if r.outcome == dyad_properties::Outcome::Holds {
        return Ok(r);
    }
    let mut m = format!("{label}: {} ({} runs, method {})", r.outcome, r.runs, r.method);
    for c in &r.counterexamples {
        m.push_str(&format!(
            "\n  {} ({}): {}",
            c.property,
            c.kind,
            c.instance.as_deref().unwrap_or("no file written")
        ));
        if let Some(t) = &c.trace {
            m.push_str(&format!(", trace {t}"));
        }
    }
    Err(fail(m, Some(r)))
}
