//! `runner indices`: Co and Flx of every vocabulary and primitive.

use clap::Args;
use minidog::primitives::{Vocabularies, indices};

use super::AnyError;

#[derive(Args)]
pub struct IndicesArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &IndicesArgs) -> Result<(), AnyError> {
    let table = indices::table(&Vocabularies::builtin());
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&table)?);
    } else {
        out!("{table}");
    }
    Ok(())
}
