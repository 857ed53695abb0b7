//! `runner physics ...`: the physics multiverse (docs/physics.md). `generate` writes its
//! variants' experiment files from the pre-registered design; each variant then runs through
//! the ordinary runner.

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
