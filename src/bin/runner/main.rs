//! `runner`: the command line. Parses arguments, hands each subcommand to its module under
//! `commands/` (one file per subcommand, as cargo's `src/bin/cargo/commands/`), and maps the
//! outcome to an exit code: the subcommand's own (0, 1, 130), or 2 for an error.
//!
//! The first word is a subcommand, or else an experiment file: a word that is neither a
//! subcommand nor a path that exists or ends in `.yaml`/`.yml` is an unknown subcommand, reported
//! by clap with its "similar subcommand" tip ([`unknown_subcommand`]). Without arguments the
//! runner prints its help to stdout and exits 0.

/// `println!` for everything the runner writes to stdout, through [`write_stdout`].
macro_rules! outln {
    () => {
        $crate::write_stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `print!` for the runner's stdout, through [`write_stdout`].
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!($($arg)*))
    };
}

mod commands;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{CommandFactory, Parser, Subcommand};

use commands::AnyError;
use commands::bench::BenchCommand;
use commands::check::CheckArgs;
use commands::compare::CompareArgs;
use commands::gait::GaitArgs;
use commands::indices::IndicesArgs;
use commands::initial::InitialArgs;
use commands::knockdown::KnockdownArgs;
use commands::learn::LearnArgs;
use commands::merge::MergeArgs;
use commands::render::RenderArgs;
use commands::replay::ReplayArgs;
use commands::report::ReportArgs;
use commands::run::RunArgs;
use commands::search::SearchArgs;
use commands::upgrade::UpgradeArgs;

#[derive(Parser)]
#[command(
    name = "runner",
    version,
    about = "MiniDog6M experiment runner: 'Standing up with motor primitives' in MuJoCo",
    after_help = "The first word is a subcommand, or else an experiment file (a path that \
                  exists or ends in .yaml/.yml).\nWithout arguments, prints this help."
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
    /// Export the canonical initial state of every fallen class of one (head, ground) as JSON,
    /// every float as its exact bits, with the knockdown trial and pushes that made it.
    Initial(InitialArgs),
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
    /// Add the digests of format 2 to a results folder's format-1 cell records (trusting their
    /// content as format 1 did); idempotent.
    Upgrade(UpgradeArgs),
    /// Re-simulate the sequences of a cell's MCAP log from its attached model and logged start
    /// states and check every frame bit for bit. Exit 0 identical, 1 different, 2 unreadable.
    Replay(ReplayArgs),
    /// Film a logged sequence, or a stand-up of a results folder's cell, with MuJoCo's renderer
    /// headless (EGL/Mesa): a GIF, or an MP4 through ffmpeg.
    Render(RenderArgs),
    /// The ensemble of vocabularies sampled from the pre-registered grammar (docs/ensemble.md).
    #[command(subcommand)]
    Ensemble(commands::ensemble::EnsembleCommand),
    /// The physics multiverse (docs/physics.md): generate its variants' experiment files,
    /// report on their results.
    #[command(subcommand)]
    Physics(commands::physics::PhysicsCommand),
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
                minidog::text::for_terminal(&record.args().to_string())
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
    let args: Vec<OsString> = std::env::args_os().collect();
    if args.len() == 1 {
        out!("{}", Cli::command().render_help());
        return ExitCode::SUCCESS;
    }
    if let Some(err) = unknown_subcommand(&args) {
        err.exit();
    }
    let cli = Cli::parse_from(args);
    let done = |r: Result<(), AnyError>| r.map(|()| ExitCode::SUCCESS);
    let result = match (&cli.command, &cli.experiment) {
        (Some(Command::Knockdown(args)), _) => done(commands::knockdown::run(args)),
        (Some(Command::Initial(args)), _) => done(commands::initial::run(args)),
        (Some(Command::Gait(args)), _) => done(commands::gait::run(args)),
        (Some(Command::Bench(b)), _) => done(commands::bench::run(b)),
        (Some(Command::Search(args)), _) => done(commands::search::run(args)),
        (Some(Command::Indices(args)), _) => done(commands::indices::run(args)),
        (Some(Command::Learn(args)), _) => done(commands::learn::run(args)),
        (Some(Command::Check(args)), _) => commands::check::run(args),
        (Some(Command::Report(args)), _) => done(commands::report::run(args)),
        (Some(Command::Merge(args)), _) => commands::merge::run(args),
        (Some(Command::Compare(args)), _) => commands::compare::run(args),
        (Some(Command::Upgrade(args)), _) => done(commands::upgrade::run(args)),
        (Some(Command::Replay(args)), _) => commands::replay::run(args),
        (Some(Command::Render(args)), _) => done(commands::render::run(args)),
        (Some(Command::Ensemble(e)), _) => commands::ensemble::run(e),
        (Some(Command::Physics(p)), _) => commands::physics::run(p),
        (None, Some(path)) => commands::run::run(path, &cli.run),
        (None, None) => Err("no command or experiment file given; see `runner --help`".into()),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", minidog::text::for_terminal(&e.to_string()));
            ExitCode::from(2)
        }
    }
}

/// Writes to stdout; when the reader has gone (`runner indices | head -3`) the process ends
/// quietly with 141, as a program killed by SIGPIPE does in a shell. Rust ignores SIGPIPE, so
/// `println!` would panic on the broken pipe instead. Any other write error (a full disk under
/// `> file`) is an error: exit 2, saying so. Records and logs are written atomically, so
/// ending here loses nothing that was stored.
fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(141);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(2);
    }
}

/// Whether a first word that names no subcommand is an experiment file: it exists as a file
/// or ends in `.yaml`/`.yml` (a missing one then says it cannot be read).
fn is_experiment_path(word: &Path) -> bool {
    word.is_file()
        || word
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"))
}

/// clap's "unrecognized subcommand" error (with its "a similar subcommand exists" tip) when the
/// first argument is neither an option, a subcommand nor an experiment file
/// ([`is_experiment_path`]); `None` to parse `args` as usual.
///
/// [`Cli`]'s optional `experiment` positional would otherwise take any unknown word, so clap
/// never suggests a subcommand. The word is parsed again by a command with the same
/// subcommands and no positional, whose error carries clap's own suggestion; it gets the
/// runner's usage and a tip on experiment files.
fn unknown_subcommand(args: &[OsString]) -> Option<clap::Error> {
    let word = args.get(1)?;
    let name = word.to_str();
    if name.is_some_and(|n| n.starts_with('-')) || is_experiment_path(Path::new(word)) {
        return None;
    }
    let mut cli = Cli::command();
    cli.build();
    if name.is_some_and(|n| cli.find_subcommand(n).is_some()) {
        return None;
    }
    let mut commands = clap::Command::new("runner")
        .styles(cli.get_styles().clone())
        .subcommand_required(true)
        .subcommands(
            cli.get_subcommands()
                .filter(|s| s.get_name() != "help")
                .cloned(),
        );
    let mut err = match commands.try_get_matches_from_mut([&args[0], word]) {
        Err(e) if e.kind() == ErrorKind::InvalidSubcommand => e,
        _ => return None,
    };
    // clap lists every similar name, the most similar last ("serch": 'bench', 'search'): keep
    // that one, as cargo does.
    if let Some(ContextValue::Strings(similar)) = err.get(ContextKind::SuggestedSubcommand)
        && let Some(best) = similar.last().cloned()
    {
        err.insert(
            ContextKind::SuggestedSubcommand,
            ContextValue::Strings(vec![best]),
        );
    }
    err.insert(
        ContextKind::Suggested,
        ContextValue::StyledStrs(vec![
            "an experiment file must exist or end in .yaml or .yml".into(),
        ]),
    );
    err.insert(
        ContextKind::Usage,
        ContextValue::StyledStr(cli.render_usage()),
    );
    Some(err)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every argument of every (sub)command, except clap's own --help and --version, has help.
    #[test]
    fn every_argument_has_help() {
        fn walk(cmd: &clap::Command, path: &str, missing: &mut Vec<String>) {
            for arg in cmd.get_arguments() {
                let id = arg.get_id().as_str();
                if matches!(id, "help" | "version") || arg.is_hide_set() {
                    continue;
                }
                let help = arg.get_help().map(|h| h.to_string()).unwrap_or_default();
                if help.trim().is_empty() {
                    missing.push(format!("{path} {id}"));
                }
            }
            for sub in cmd.get_subcommands() {
                let about = sub.get_about().map(|h| h.to_string()).unwrap_or_default();
                if about.trim().is_empty() {
                    missing.push(format!("{path} {} (the subcommand)", sub.get_name()));
                }
                walk(sub, &format!("{path} {}", sub.get_name()), missing);
            }
        }
        let mut missing = Vec::new();
        walk(&Cli::command(), "runner", &mut missing);
        assert!(missing.is_empty(), "no help text: {missing:#?}");
    }

    #[test]
    fn unknown_words_are_subcommand_typos_unless_they_look_like_experiments() {
        let args = |a: &[&str]| -> Vec<OsString> {
            std::iter::once("runner")
                .chain(a.iter().copied())
                .map(Into::into)
                .collect()
        };
        let err = unknown_subcommand(&args(&["knockdwn"])).expect("a typo");
        assert_eq!(err.kind(), ErrorKind::InvalidSubcommand);
        let text = err.to_string();
        assert!(
            text.contains("'knockdwn'") && text.contains("'knockdown'"),
            "{text}"
        );
        let text = unknown_subcommand(&args(&["serch", "--vocabulary", "V1"]))
            .expect("a typo")
            .to_string();
        assert!(
            text.contains("a similar subcommand exists: 'search'")
                && !text.contains("'bench'")
                && !text.contains("-- --vocabulary"),
            "{text}"
        );
        for ok in [
            &["knockdown"][..],
            &["help"],
            &["--help"],
            &["nope.yaml"],
            &["x.YML"],
            &["Cargo.toml"],
            &["--jobs", "2", "exp.yaml"],
        ] {
            assert!(unknown_subcommand(&args(ok)).is_none(), "{ok:?}");
        }
    }
}
