//! `runner report`: rebuild the report of a results folder without simulating.

use std::path::PathBuf;

use clap::Args;

use super::{AnyError, print_report_written};

#[derive(Args)]
pub struct ReportArgs {
    /// A results folder written by `runner <experiment.yaml>`, e.g. results/full_grid.
    results: PathBuf,
    /// Results of the same flat searches under other seeds (`runner
    /// experiments/knockdown_seeds.yaml --seed N`): BDI is ranked again under each. They are
    /// remembered in the results folder (seed_runs.json), and every later report of it (this
    /// command without --seed-runs, the end of a grid run, `runner merge`) uses them; given
    /// again, they replace the remembered ones.
    #[arg(long, value_name = "DIR", num_args = 1..)]
    seed_runs: Vec<PathBuf>,
}

pub fn run(args: &ReportArgs) -> Result<(), AnyError> {
    let written = minidog::report::write_with_seed_runs(&args.results, &args.seed_runs)?;
    print_report_written(&args.results, &written);
    Ok(())
}
