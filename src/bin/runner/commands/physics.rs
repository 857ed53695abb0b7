//! `runner physics ...`: the physics multiverse (docs/physics.md). `generate` writes its
//! variants' experiment files from the pre-registered design; each variant then runs through
//! the ordinary runner; `report` analyses their results beside the baseline's.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use minidog::ops::physics_variants;

use super::AnyError;

#[derive(Subcommand)]
pub enum PhysicsCommand {
    /// Write one experiment file per variant of a design (experiments/physics_design.yaml):
    /// the base experiment with its name, its relative paths and the variant's parameters
    /// changed, nothing else (each file is loaded back and compared with the base).
    ///
    /// The same design writes the same bytes. Files already as generated are left alone; a
    /// folder holding other YAML files is refused. Exit status: 0 done (or, with --check, every
    /// file as generated), 1 with --check a file that differs or is missing, 2 bad input.
    Generate(GenerateArgs),
    /// Write DIR/physics.json and DIR/physics.md from the variants' results folders under DIR
    /// (each a subfolder with its experiment.json) and the baseline's: Table 2 per variant, its
    /// validity, ρ with the baseline and the paper, Kendall's W per column and the
    /// pre-registered headline (docs/physics.md). Simulates only each variant's 30 s gait
    /// check. Exit status: 0 written (or, with --check, identical), 1 with --check a file
    /// that differs, 2 unreadable results.
    Report(ReportArgs),
}

#[derive(Args)]
pub struct ReportArgs {
    /// The multiverse's results, e.g. results/physics.
    dir: PathBuf,
    /// The baseline's results folder.
    #[arg(long, default_value = "results/full_grid")]
    baseline: PathBuf,
    /// Write nothing; check that the report files are what the results give.
    #[arg(long)]
    check: bool,
}

#[derive(Args)]
pub struct GenerateArgs {
    /// The design, e.g. experiments/physics_design.yaml.
    design: PathBuf,
    /// Where the variants go (default: a folder `physics` beside the design).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write nothing; check that every file is what the design generates.
    #[arg(long)]
    check: bool,
}

pub fn run(command: &PhysicsCommand) -> Result<ExitCode, AnyError> {
    match command {
        PhysicsCommand::Generate(args) => generate(args),
        PhysicsCommand::Report(args) => report(args),
    }
}

fn report(args: &ReportArgs) -> Result<ExitCode, AnyError> {
    match minidog::report::physics::write(&args.dir, &args.baseline, args.check) {
        Ok(files) => {
            let verb = if args.check { "checked" } else { "wrote" };
            for f in files {
                outln!("{verb} {}", args.dir.join(f).display());
            }
            Ok(ExitCode::SUCCESS)
        }
        Err(e) if args.check && e.to_string().contains("differs from the report") => {
            eprintln!("error: {e}");
            Ok(ExitCode::from(1))
        }
        Err(e) => Err(e.into()),
    }
}

fn generate(args: &GenerateArgs) -> Result<ExitCode, AnyError> {
    let out = args.out.clone().unwrap_or_else(|| {
        args.design
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join("physics")
    });
    match physics_variants::generate(&args.design, &out, args.check) {
        Ok(files) => {
            let changed = files.iter().filter(|f| f.changed).count();
            for f in &files {
                let mark = if f.changed { "wrote" } else { "as generated" };
                outln!("{mark} {}", f.path.display());
            }
            outln!(
                "{} variants in {}: {changed} written, {} already as generated",
                files.len(),
                out.display(),
                files.len() - changed
            );
            Ok(ExitCode::SUCCESS)
        }
        Err(e) if args.check && e.contains("is not what") => {
            eprintln!("error: {e}");
            Ok(ExitCode::from(1))
        }
        Err(e) => Err(e.into()),
    }
}
