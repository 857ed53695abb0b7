//! `runner compare A B`: whether two results folders hold the same results, and where not
//! (the logic is `minidog::ops::compare`).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use minidog::ops::compare;

use super::AnyError;

#[derive(Args)]
#[command(after_help = "\
Compared: every cells/<key>.json of either folder (a cell only one side has is a difference; \
otherwise the records' status, reason and result, as serde_json writes them, so numbers compare \
bit for bit), and table2.json and table2.md if A has them (byte for byte; B must have them \
too). Not compared: experiment.json, config hashes, summaries, logs, plots, report.md.

Each difference is printed as `<cell>: <path>: A <value>, B <value>`, values as JSON (cut at \
200 characters; \"(absent)\" for a key or element one side lacks). A path names a value inside \
the cell record: object keys joined by '.', array indices in brackets, e.g. \
result.initial_positions.Left.solutions[3][1]; keys other than letters, digits, '_' and '-' are \
quoted, result[\"a.b\"]. At most 20 differences are printed per cell and 200 in all; the rest \
are counted. For table2.md the first differing line is printed.

Exit status: 0 identical, 1 any difference, 2 a folder or file that cannot be read (not a \
results folder, bad JSON).")]
pub struct CompareArgs {
    /// The reference results folder, e.g. results/full_grid.
    #[arg(value_name = "A")]
    a: PathBuf,
    /// The results folder compared against A, e.g. one copied from another machine.
    #[arg(value_name = "B")]
    b: PathBuf,
    /// Print one JSON object instead of text: {cells_compared, identical, mismatches: [{cell,
    /// path, a, b}], cells_only_in_a, cells_only_in_b, files: {name: {state, differences}}},
    /// every difference included and no value cut.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &CompareArgs) -> Result<ExitCode, AnyError> {
    let c = compare::compare_folders(&args.a, &args.b)?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&c.to_json())?);
    } else {
        outln!("{}", c.text());
    }
    Ok(if c.identical() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
