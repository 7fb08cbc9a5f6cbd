//! `dyad merge RESULTS… [--json] [--out DIR]`: join the `--json` results of `dyad check --shard
//! K/N` runs, and optionally write the merged report page `DIR/index.html`.

use super::Outcome;
use super::check::print_table;
use crate::cli::out::{errln, outln};
use dyad_explore::report::{CheckResult, merge};
use std::path::PathBuf;

/// Arguments of `dyad merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Result files written by `dyad check --json` (one per shard).
    #[arg(required = true)]
    pub results: Vec<PathBuf>,
    /// Print the merged result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the merged result's report page as DIR/index.html (DIR: the shards' shared
    /// `dyad check --out` folder, whose counterexample figures it embeds).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Runs `dyad merge`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    let mut all = Vec::new();
    for path in &args.results {
        let text = match dyad_dsl::files::read_text(path, dyad_explore::report::MAX_RESULT_BYTES, "a check result") {
            Ok(t) => t,
            Err(e) => {
                errln!("error: {e}");
                return Ok(Outcome::Invalid);
            }
        };
        match serde_json::from_str::<CheckResult>(&text) {
            Ok(r) => all.push(r),
            Err(e) => {
                errln!(
                    "error: {}:{}:{}: not a `dyad check --json` result: {e}",
                    path.display(),
                    e.line(),
                    e.column()
                );
                return Ok(Outcome::Invalid);
            }
        }
    }
    let merged = match merge(&all) {
        Ok(m) => m,
        Err(e) => {
            errln!("error: {e}");
            return Ok(Outcome::Invalid);
        }
    };
    if let Some(dir) = &args.out {
        super::check::write_html(dir, &merged, &[])?;
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&merged)?);
    } else {
        for s in &merged.scenarios {
            print_table(s);
        }
    }
    Ok(merged.outcome)
}
