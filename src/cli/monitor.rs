//! `dyad monitor --formula F --csv FILE [--trace]`: robustness of a formula on recorded data.

use super::Outcome;
use super::print::number;
use crate::cli::out::{errln, outln};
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
    #[arg(long, conflicts_with = "mcap", required_unless_present = "mcap")]
    pub csv: Option<PathBuf>,
    /// A dyad MCAP trace: the formula reads the recorded run's signals (as in the scenario).
    #[arg(long)]
    pub mcap: Option<PathBuf>,
    /// Print the robustness at every sample (`t,robustness`) before the final line.
    #[arg(long)]
    pub trace: bool,
}

/// Runs `dyad monitor`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    if let Some(m) = &args.mcap {
        return run_mcap(&args, m);
    }
    let Some(csv) = &args.csv else {
        errln!("error: give --csv FILE or --mcap TRACE");
        return Ok(Outcome::Invalid);
    };
    let text = match dyad_dsl::files::read_text(csv, dyad_properties::csv::MAX_CSV_BYTES, "a CSV file") {
        Ok(t) => t,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let cols = match CsvColumns::parse(&text) {
        Ok(c) => c,
        Err(e) => {
            errln!("error: {}: {e}", csv.display());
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
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    if args.trace {
        let t = dyad_properties::stl::Columns::column(&cols, "t").unwrap_or(&[]);
        for (k, r) in rho.iter().enumerate() {
            outln!("{},{}", t.get(k).copied().unwrap_or(k as f64), number(*r));
        }
    }
    outln!("{}", number(rho[0]));
    Ok(Outcome::Holds)
}

/// `dyad monitor --mcap`: the formula over a recorded run, with the scenario's vocabulary.
fn run_mcap(args: &Args, path: &std::path::Path) -> anyhow::Result<Outcome> {
    let bytes = match super::inspect::read(path) {
        Ok(b) => b,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    let rec = dyad_engine::record::read::inspect(&bytes);
    if let Some(e) = &rec.error {
        errln!(
            "warning: {} is damaged ({e}); monitoring what is readable",
            path.display()
        );
    }
    let (names, columns, period) = match dyad_engine::record::read::signal_columns(&bytes) {
        Ok(c) => c,
        Err(e) => {
            errln!("error: {}: {e}", path.display());
            return Ok(Outcome::Invalid);
        }
    };
    // The recorded instance gives the vocabulary (signal kinds and units, targets).
    let inst = dyad_explore::pipeline::attached_instance(&rec)
        .and_then(Result::ok)
        .map(|l| l.scenario);
    let Some(inst) = inst else {
        errln!("error: {} has no loadable instance.yaml attachment", path.display());
        return Ok(Outcome::Invalid);
    };
    let targets = inst.target_names();
    let tn: Vec<&str> = targets.iter().map(String::as_str).collect();
    let vocab = dyad_dsl::formula::ScenarioVocabulary::for_controller(inst.robot.controller.kind(), &tn, &[])
        .with_joints(inst.robot.model.joint_motions())
        .with_body(inst.robot.model.has_body())
        .with_base(inst.robot.model.drives());
    let f = match dyad_dsl::formula::parse_formula(&args.formula, &vocab) {
        Ok(f) => f,
        Err(e) => {
            let mut sources = dyad_dsl::source::SourceMap::new();
            let file = sources.add("--formula", None, args.formula.clone());
            let mut d = dyad_dsl::Diagnostic::new(
                e.kind,
                dyad_dsl::source::Span::new(file, e.range.start, e.range.end),
                e.message,
            );
            d.expected = e.expected;
            d.help = e.help;
            super::report_load_error(&dyad_dsl::Error::single(sources, d));
            return Ok(Outcome::Invalid);
        }
    };
    let trace = dyad_trace::Trace::from_columns(dyad_trace::Layout::from_names(names), period, columns);
    let rho = match robustness(&f, &trace) {
        Ok(r) => r,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    if args.trace {
        for (k, r) in rho.iter().enumerate() {
            outln!("{},{}", k as f64 * period, number(*r));
        }
    }
    outln!("{}", number(rho[0]));
    Ok(Outcome::Holds)
}
