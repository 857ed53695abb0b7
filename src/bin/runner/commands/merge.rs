//! `runner merge`: combine results folders of one experiment into one.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use minidog::ops::merge;

use super::{AnyError, write_report};

#[derive(Args)]
pub struct MergeArgs {
    /// Results folders to combine (all of the same configuration).
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// The combined results folder (created if needed; may be one of the inputs).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

pub fn run(args: &MergeArgs) -> Result<ExitCode, AnyError> {
    let r = merge::merge(&args.dirs, &args.out)?;
    for (path, why) in &r.ignored {
        eprintln!("warning: ignored {}: {why}", path.display());
    }
    outln!(
        "{}: {} of {} cells ok, {} failed, {} diverged, {} missing ({} records copied from {} \
         folders); results in {}",
        r.experiment,
        r.ok,
        r.total,
        r.failed,
        r.diverged,
        r.missing.len(),
        r.copied,
        args.dirs.len(),
        r.out.display()
    );
    if !r.missing.is_empty() {
        let keys: Vec<String> = r.missing.iter().map(|c| c.key()).collect();
        outln!("\n  missing cells: {}", keys.join(", "));
    }
    write_report(&r.out)?;
    Ok(
        if r.missing.is_empty() && r.failed == 0 && r.diverged == 0 {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}
