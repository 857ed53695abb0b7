//! `runner`: the command line. Parses arguments, hands each subcommand to its module under
//! `commands/` (one file per subcommand, as cargo's `src/bin/cargo/commands/`), and maps the
//! outcome to an exit code: the subcommand's own (0, 1, 130), or 2 for an error.

mod commands;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use commands::AnyError;
use commands::bench::BenchCommand;
use commands::check::CheckArgs;
use commands::compare::CompareArgs;
use commands::gait::GaitArgs;
use commands::indices::IndicesArgs;
use commands::knockdown::KnockdownArgs;
use commands::learn::LearnArgs;
use commands::merge::MergeArgs;
use commands::report::ReportArgs;
use commands::run::RunArgs;
use commands::search::SearchArgs;

#[derive(Parser)]
#[command(
    name = "runner",
    version,
    about = "MiniDog6M experiment runner: 'Standing up with motor primitives' in MuJoCo"
)]
#[command(args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// An experiment file (YAML) to run, e.g. experiments/full_grid.yaml.
    experiment: Option<PathBuf>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Knock the running robot over many times and print the resting-posture histogram.
    Knockdown(KnockdownArgs),
    /// Run the gait and report distance, speed and whether the robot fell.
    Gait(GaitArgs),
    /// Full search for stand-up sequences in one (vocabulary, head, ground) cell.
    Search(SearchArgs),
    /// Q(λ) learning of stand-up sequences: learning progress of one (vocabulary, head).
    Learn(LearnArgs),
    /// Print Co and Flx of every vocabulary and primitive.
    Indices(IndicesArgs),
    /// Benchmarks that print ratios measured in one run.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Validate an experiment file and its models; print cells, simulations and an estimated
    /// time. Runs nothing.
    Check(CheckArgs),
    /// Rebuild table2.md/json, report.md and plots/ from a results folder, without simulating.
    Report(ReportArgs),
    /// Combine results folders of one experiment (e.g. shards run into separate folders) into
    /// one, with the summaries a single run would write; lists missing cells.
    Merge(MergeArgs),
    /// Compare the cell results (and table2.json/md) of two results folders, e.g. runs on two
    /// machines; prints every differing value. Exit 0 identical, 1 different, 2 unreadable.
    Compare(CompareArgs),
    /// The ensemble of vocabularies sampled from the pre-registered grammar (docs/ensemble.md).
    #[command(subcommand)]
    Ensemble(commands::ensemble::EnsembleCommand),
}

/// Sends `log` records (MuJoCo's warnings among them) to stderr.
struct StderrLogger;

impl log::Log for StderrLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::max_level()
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            eprintln!(
                "{}: [{}] {}",
                record.level().as_str().to_lowercase(),
                record.target(),
                record.args()
            );
        }
    }
    fn flush(&self) {}
}

fn main() -> ExitCode {
    let _ = log::set_logger(&StderrLogger);
    log::set_max_level(if std::env::var_os("RUNNER_DEBUG").is_some() {
        log::LevelFilter::Debug
    } else {
        log::LevelFilter::Warn
    });
    let cli = Cli::parse();
    let done = |r: Result<(), AnyError>| r.map(|()| ExitCode::SUCCESS);
    let result = match (&cli.command, &cli.experiment) {
        (Some(Command::Knockdown(args)), _) => done(commands::knockdown::run(args)),
        (Some(Command::Gait(args)), _) => done(commands::gait::run(args)),
        (Some(Command::Bench(b)), _) => done(commands::bench::run(b)),
        (Some(Command::Search(args)), _) => done(commands::search::run(args)),
        (Some(Command::Indices(args)), _) => done(commands::indices::run(args)),
        (Some(Command::Learn(args)), _) => done(commands::learn::run(args)),
        (Some(Command::Check(args)), _) => commands::check::run(args),
        (Some(Command::Report(args)), _) => done(commands::report::run(args)),
        (Some(Command::Merge(args)), _) => commands::merge::run(args),
        (Some(Command::Compare(args)), _) => commands::compare::run(args),
        (Some(Command::Ensemble(e)), _) => commands::ensemble::run(e),
        (None, Some(path)) => commands::run::run(path, &cli.run),
        (None, None) => Err("no command given; see `runner --help`".into()),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
