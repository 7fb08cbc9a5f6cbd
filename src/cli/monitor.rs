//! `dyad monitor --formula F --csv FILE [--trace]`: robustness of a formula on recorded data.

use super::Outcome;
use dyad_properties::csv::{CsvColumns, CsvVocabulary};
use dyad_properties::stl::robustness;
use std::path::PathBuf;

/// Arguments of `dyad monitor`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The formula; signal names refer to the CSV header.
    #[arg(long)]
    pub formula: String,
    /// CSV file: first column `t` (seconds, uniform step), then one column per signal.
    #[arg(long)]
    pub csv: PathBuf,
    /// Print the robustness at every sample (`t,robustness`) before the final line.
    #[arg(long)]
    pub trace: bool,
}

/// A robustness value as the last line prints it.
pub(crate) fn number(v: f64) -> String {
    if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v}")
    }
}

/// Runs `dyad monitor`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let text = match std::fs::read_to_string(&args.csv) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", args.csv.display());
            return Ok(Outcome::Invalid);
        }
    };
    let cols = match CsvColumns::parse(&text) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {}: {e}", args.csv.display());
            return Ok(Outcome::Invalid);
        }
    };
    let vocab = CsvVocabulary(&cols.names()[1..]);
    let f = match dyad_dsl::formula::parse_formula(&args.formula, &vocab) {
        Ok(f) => f,
        Err(e) => {
            let mut sources = dyad_dsl::source::SourceMap::new();
            let file = sources.add("--formula", None, args.formula.clone());
            let span = dyad_dsl::source::Span::new(file, e.range.start, e.range.end);
            let mut d = dyad_dsl::Diagnostic::new(e.kind, span, e.message);
            d.expected = e.expected;
            d.help = e
                .help
                .or_else(|| Some(format!("the CSV's signals: {}", cols.names()[1..].join(", "))));
            super::report_load_error(&dyad_dsl::Error::single(sources, d));
            return Ok(Outcome::Invalid);
        }
    };
    let rho = match robustness(&f, &cols) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    if args.trace {
        let t = dyad_properties::stl::Columns::column(&cols, "t").unwrap_or(&[]);
        for (k, r) in rho.iter().enumerate() {
            println!("{},{}", t.get(k).copied().unwrap_or(k as f64), number(*r));
        }
    }
    println!("{}", number(rho[0]));
    Ok(Outcome::Ok)
}
