//! `runner initial`: the canonical initial states of one (head, ground), exported as JSON with
//! every float's exact bits (docs/search.md, "Exported initial states"). The states are those
//! `runner search` (and, with `--experiment`, that experiment's grid) starts from.

use std::path::PathBuf;

use clap::Args;
use minidog::cell::{self, CellSettings};
use minidog::experiment::Experiment;
use minidog::ops::initial_export::{self, InitialExport};
use minidog::robot::gait::GaitParams;
use minidog::robot::model::MjcfSource;

use super::{AnyError, JobsArg, ModelArgs};

/// The seed of the single-run subcommands (`runner search`, `learn`) when none is given.
const DEFAULT_SEED: u64 = 1;

#[derive(Args)]
pub struct InitialArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Experiment seed the initial states derive from [default: the experiment file's seed with
    /// --experiment, else 1, as `runner search`].
    #[arg(long)]
    seed: Option<u64>,
    /// Take the model (MJCF, physics overrides), gait, servo and knockdown parameters and the
    /// seed from this experiment file, as its grid does (the head and ground must be in its
    /// grid). Without it: the built-in model and the defaults of `runner search`.
    #[arg(long, value_name = "FILE.yaml")]
    experiment: Option<PathBuf>,
    #[command(flatten)]
    jobs: JobsArg,
    /// Print the export as JSON, the only format (to --out instead when given). Without it a
    /// short table is printed: class, trial, pushes, sha256 prefix.
    #[arg(long)]
    json: bool,
    /// Write the JSON export to this file (stdout then gets the table); `runner search --from`
    /// reads it.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn run(args: &InitialArgs) -> Result<(), AnyError> {
    let (head, ground) = (args.model.head, args.model.ground);
    let activity = super::Activity::start(args.json && args.out.is_none());
    activity.phase("knockdown trials (initial states)");
    let export = match &args.experiment {
        Some(path) => {
            let exp = Experiment::load(path)?;
            args.jobs.install(|| {
                Ok(initial_export::export_for_experiment(
                    &exp, head, ground, args.seed,
                )?)
            })?
        }
        None => {
            // Exactly what `runner search` builds: the built-in model, gait and default settings.
            let (model, _) = cell::load_models(&MjcfSource::builtin(), head, ground, false)?;
            let gait = GaitParams::builtin();
            let settings = CellSettings::default();
            let seed = args.seed.unwrap_or(DEFAULT_SEED);
            args.jobs
                .install(|| Ok(initial_export::export(&model, &gait, &settings, seed)?))?
        }
    };
    drop(activity);
    let json = export.to_json();
    if let Some(out) = &args.out {
        // Atomically, as every output: a kill never leaves half an export under its name.
        minidog::experiment::results::atomic_write(out, format!("{json}\n").as_bytes())?;
    } else if args.json {
        outln!("{json}");
        return Ok(());
    }
    print_table(&export);
    if let Some(out) = &args.out {
        outln!("  wrote {} ({} bytes)", out.display(), json.len() + 1);
    }
    Ok(())
}

fn print_table(export: &InitialExport) {
    outln!(
        "initial states: head {}, ground {}, seed {} ({} of at most {} trials scanned)",
        export.head,
        export.ground,
        export.seed,
        export.trials_scanned,
        export.initial_trials
    );
    outln!("  {:<6} {:>5} {:>7}  sha256", "class", "trial", "pushes");
    for (class, c) in &export.classes {
        outln!(
            "  {:<6} {:>5} {:>7}  {}…",
            class.name(),
            c.trial,
            c.pushes.len(),
            &c.sha256[..16]
        );
    }
    for class in &export.unreached {
        outln!("  {:<6} not reached (no initial state)", class.name());
    }
}
