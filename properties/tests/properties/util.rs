//! Building small traces and parsing formulas over their columns.

use dyad_dsl::formula::{Formula, parse_formula};
use dyad_properties::csv::CsvVocabulary;
use dyad_trace::{Layout, Trace};

/// A trace of named columns at period `dt`.
pub fn trace(dt: f64, cols: &[(&str, &[f64])]) -> Trace {
    let names: Vec<String> = cols.iter().map(|(n, _)| n.to_string()).collect();
    Trace::from_columns(
        Layout::from_names(names),
        dt,
        cols.iter().map(|(_, v)| v.to_vec()).collect(),
    )
}

/// A formula over the columns `names`.
pub fn formula(text: &str, names: &[&str]) -> Formula {
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    parse_formula(text, &CsvVocabulary(&names)).unwrap_or_else(|e| panic!("{text}: {e:?}"))
}

/// ρ at every sample.
pub fn rho(text: &str, t: &Trace) -> Vec<f64> {
    let names: Vec<&str> = t.layout.names().iter().map(String::as_str).collect();
    dyad_properties::stl::robustness(&formula(text, &names), t).unwrap()
}
