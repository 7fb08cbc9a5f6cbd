//! The `dyad` command line: parse arguments, dispatch to a subcommand, map the outcome to an
//! exit code in one place (DESIGN.md "Results and exit codes").

use clap::Parser;
use dyad::cli::{Cli, Outcome};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match dyad::cli::run(cli) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e:#}");
            Outcome::Invalid
        }
    };
    ExitCode::from(outcome.code())
}
