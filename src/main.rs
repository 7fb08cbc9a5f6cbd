//! The `dyad` command line: parse arguments, dispatch to a subcommand, map the outcome to an
//! exit code in one place ([`Outcome::exit_code`]).

use clap::Parser;
use dyad::cli::{Cli, Outcome};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match dyad::cli::run(cli) {
        Ok(o) => o,
        Err(e) => {
            dyad::cli::out::stderr(format_args!("error: {e:#}\n"));
            Outcome::Invalid
        }
    };
    ExitCode::from(outcome.exit_code())
}
