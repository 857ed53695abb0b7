//! `runner upgrade DIR`: a results folder's format-1 cell records (no digest) rewritten with
//! the digests of format 2 (the logic is `minidog::ops::upgrade::upgrade`).

use std::path::PathBuf;

use clap::Args;
use minidog::experiment::results::{FORMAT, FORMAT_WITHOUT_DIGEST};
use minidog::ops::upgrade;

use super::AnyError;

#[derive(Args)]
#[command(after_help = "\
Since format 2, every cell record carries a digest (sha256 of its content) and the sha256 of \
its MCAP log, so that a run recomputes an edited or damaged cell (or a missing or damaged log) \
and `runner report`, `runner merge` and `runner compare` refuse it. Records of format 1 have no \
digest: a run recomputes them, and report and merge refuse them until they are upgraded.

This command adds the digests to the format-1 records of DIR and the sha256 of each log found \
in DIR/logs, rewriting each record atomically; their content is trusted as format 1 trusted it \
(a record edited before the upgrade keeps the edit). The compact files of DIR/compact \
(docs/ensemble-results.md) are sealed the same way: lines of format compact/1 become compact/2, \
each with the sha256 of its content, and compact/manifest.json seals the files. Nothing else \
changes. Records of format 2 \
are left as they are, so running it again changes nothing. A folder that is not a results \
folder (no experiment.json), or that holds a record that does not parse or whose digest does \
not match, is refused and left as it was (exit 2).")]
pub struct UpgradeArgs {
    /// A results folder written by `runner <experiment.yaml>`, e.g. results/full_grid.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
}

pub fn run(args: &UpgradeArgs) -> Result<(), AnyError> {
    let u = upgrade::upgrade(&args.dir)?;
    outln!(
        "{}: {} records upgraded from format {FORMAT_WITHOUT_DIGEST} to {FORMAT} (digests \
         added, {} of them with their log's; content trusted as format {FORMAT_WITHOUT_DIGEST} \
         trusted it), {} already of format {FORMAT}",
        args.dir.display(),
        u.upgraded.len(),
        u.logs,
        u.current
    );
    if u.experiment_sealed {
        outln!("  experiment.json: given its digest (format 1 to 2)");
    }
    let c = upgrade::seal_folder(&args.dir)?;
    if c.already {
        outln!("  compact lines: sealed already (checked)");
    } else if c.files > 0 {
        outln!(
            "  compact lines: {} lines in {} files sealed (compact/1 to compact/2, with \
             compact/manifest.json)",
            c.lines,
            c.files
        );
    }
    if !u.foreign.is_empty() {
        outln!(
            "  left as they were: {} records of another configuration ({} first), which runs \
             of this folder ignore",
            u.foreign.len(),
            u.foreign[0]
        );
    }
    Ok(())
}
