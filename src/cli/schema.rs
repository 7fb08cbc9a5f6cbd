//! `dyad schema [--reference]`: the JSON Schema of the scenario format, or the parameter
//! reference (`docs/scenario-reference.md`) as Markdown.

use super::Outcome;
use crate::cli::out::out;

/// Arguments of `dyad schema`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print the parameter reference (every block's keys, units, defaults and their sources,
    /// ranges) as Markdown instead of the JSON Schema.
    #[arg(long)]
    pub reference: bool,
}

/// Runs `dyad schema`.
pub fn run(args: Args) -> anyhow::Result<Outcome> {
    if args.reference {
        out!("{}", dyad_dsl::reference::markdown());
    } else {
        out!("{}", dyad_dsl::schema::json_schema_text());
    }
    Ok(Outcome::Holds)
}
