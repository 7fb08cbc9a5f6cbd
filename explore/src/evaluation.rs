//! What running one instance gave the explorer: how it ended and each property's margin.

use dyad_dsl::Instance;
use dyad_properties::Outcome;

/// One property's margin in one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Margin {
    /// Whether it holds.
    pub holds: bool,
    /// Robustness (the formula's unit).
    pub robustness: f64,
    /// Time of the first violation or tightest margin (s).
    pub at_s: f64,
}

/// What running one instance gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// How it ended: `holds`, `violated` or `discarded` when simulated to the end and
    /// checked; `fault` when the simulation failed; `invalid` when the instance could not be
    /// set up or checked (e.g. the object starts inside an obstacle for these values).
    pub outcome: Outcome,
    /// What happened, for a fault or an invalid instance.
    pub detail: Option<String>,
    /// Each property's margin, in file order (empty unless checked).
    pub margins: Vec<Margin>,
    /// Wall time of the run itself (s): simulation and monitoring.
    pub run_s: f64,
}

impl Evaluation {
    /// A run simulated to the end and checked.
    pub fn checked(outcome: Outcome, margins: Vec<Margin>, run_s: f64) -> Evaluation {
        Evaluation {
            outcome,
            detail: None,
            margins,
            run_s,
        }
    }

    /// A run that ended `outcome` (`fault` or `invalid`) for the reason `what`.
    pub fn failed(outcome: Outcome, what: String, run_s: f64) -> Evaluation {
        Evaluation {
            outcome,
            detail: Some(what),
            margins: vec![],
            run_s,
        }
    }

    /// Whether its margins say something about the properties: checked, assumptions held.
    pub fn counts(&self) -> bool {
        matches!(self.outcome, Outcome::Holds | Outcome::Violated)
    }

    /// Whether property `p` is violated in a run that counts (assumptions held).
    pub fn violates(&self, p: usize) -> bool {
        self.outcome == Outcome::Violated && self.margins.get(p).is_some_and(|m| !m.holds)
    }

    /// Whether the run failed in the simulation itself.
    pub fn is_fault(&self) -> bool {
        self.outcome == Outcome::Fault
    }
}

/// "Run this instance and tell me its verdicts."
pub type Runner<'a> = dyn Fn(&Instance) -> Evaluation + Sync + 'a;
