//! `dyad schema`: the JSON Schema of the scenario format.

use super::Outcome;

/// Arguments of `dyad schema`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `dyad schema`.
pub fn run(_: Args) -> anyhow::Result<Outcome> {
    print!("{}", dyad_dsl::schema::json_schema_text());
    Ok(Outcome::Holds)
}
