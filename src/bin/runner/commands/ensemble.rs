//! `runner ensemble ...`: the ensemble of vocabularies sampled from the pre-registered grammar
//! (docs/ensemble.md). `sample` writes a vocabularies file; `pilot` decides the learning seeds
//! from the full grid; the ensemble itself runs through the ordinary runner
//! (experiments/ensemble.yaml).

use std::path::PathBuf;

use clap::{Args, Subcommand};
use minidog::experiment::store::atomic_write;
use minidog::primitives::grammar;
use minidog::report::{GridResults, pilot};

use super::AnyError;

#[derive(Subcommand)]
pub enum EnsembleCommand {
    /// Sample K distinct vocabularies from the grammar and write them as a vocabularies YAML.
    ///
    /// The vocabularies are named E0001, E0002, … and written in the format of
    /// experiments/vocabularies.yaml, each with its Co and Flx in a comment (docs/ensemble.md).
    /// The same K, seed and grammar version give the same file, and the first K of a seed are
    /// the same for any larger K.
    Sample(SampleArgs),
    /// The seeds pilot (docs/ensemble.md, §3): whether 5 learning seeds rank V1–V6 as 10 do,
    /// per head, from a full-grid results folder (no simulation).
    Pilot(PilotArgs),
}

#[derive(Args)]
pub struct PilotArgs {
    /// A results folder with V1–V6's flat cells learned with 10 seeds.
    #[arg(default_value = "results/full_grid")]
    results: PathBuf,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
pub struct SampleArgs {
    /// How many vocabularies to sample, 1 to 100000 (named E0001, E0002, ...).
    #[arg(long, value_name = "K")]
    count: usize,
    /// The sampler's seed (docs/ensemble.md pre-registers the ensemble's).
    #[arg(long, value_name = "S")]
    seed: u64,
    /// Write the file here instead of to stdout (atomically: a temporary file, then a rename).
    /// An existing file is refused unless --force.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Replace the --out file if it exists.
    #[arg(long, requires = "out")]
    force: bool,
    /// Put the paper's V1–V6 (the built-in vocabularies) first, under their own names.
    #[arg(long)]
    include_paper: bool,
}

pub fn run(command: &EnsembleCommand) -> Result<(), AnyError> {
    match command {
        EnsembleCommand::Sample(args) => sample(args),
        EnsembleCommand::Pilot(args) => pilot(args),
    }
}

fn pilot(args: &PilotArgs) -> Result<(), AnyError> {
    let results = GridResults::load(&args.results)?;
    let outcome =
        pilot::seeds_pilot(&results).map_err(|e| format!("{}: {e}", args.results.display()))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&outcome)?);
        return Ok(());
    }
    println!(
        "seeds pilot on {} (rule: docs/ensemble.md §3; 5 seeds if rho >= {} for every head)",
        args.results.display(),
        pilot::THRESHOLD
    );
    let list = |r: &[f64]| {
        r.iter()
            .map(|x| format!("{x}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for h in &outcome.heads {
        let rho = h.rho.map_or("undefined".to_owned(), |r| format!("{r:.3}"));
        println!(
            "  {:<8} ranks of {} over seeds 0-4: {}; over 0-9: {}; rho {rho}",
            h.head.to_string(),
            pilot::VOCABULARIES.join(" "),
            list(&h.ranks_5),
            list(&h.ranks_10)
        );
    }
    println!("learning seeds for the ensemble: {}", outcome.seeds);
    Ok(())
}

fn sample(args: &SampleArgs) -> Result<(), AnyError> {
    if let Some(out) = &args.out
        && !args.force
        && std::fs::symlink_metadata(out).is_ok()
    {
        return Err(format!(
            "{} exists; pass --force to replace it, or choose another --out",
            out.display()
        )
        .into());
    }
    let yaml = grammar::sample_yaml(args.count, args.seed, args.include_paper)?;
    match &args.out {
        None => print!("{yaml}"),
        Some(out) => {
            atomic_write(out, yaml.as_bytes())?;
            let paper = if args.include_paper {
                " after V1-V6"
            } else {
                ""
            };
            println!(
                "ensemble: {} vocabularies{paper} from seed {} ({}) written to {}",
                args.count,
                args.seed,
                grammar::GRAMMAR_VERSION,
                out.display()
            );
        }
    }
    Ok(())
}
