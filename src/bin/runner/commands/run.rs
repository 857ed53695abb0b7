//! `runner <experiment.yaml>`: run an experiment's grid into its results folder.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::Duration;

use clap::Args;
use minidog::experiment::plan::shard::{Shard, Stage};
use minidog::experiment::schedule::{self, Problem, RunOptions, RunReport};
use minidog::experiment::{Experiment, Status};

use super::{AnyError, cell_computer, default_out, write_report};

#[derive(Args)]
pub struct RunArgs {
    /// Worker threads (default: the file's `jobs`, else 2).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=512))]
    jobs: Option<u64>,
    /// Results folder (default: results/<experiment name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Discard earlier results in the results folder and compute every cell.
    #[arg(long)]
    fresh: bool,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
    /// Run only shard I of N (e.g. 2/8): disjoint parts of the grid, balanced by estimated cost
    /// (docs/cluster.md). Default: from SLURM_ARRAY_TASK_ID/COUNT, else from
    /// JOB_COMPLETION_INDEX with RUNNER_SHARD_COUNT, else the whole grid.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Run one stage of a two-stage run (docs/cluster.md, "Two stages"): 1, the cells with no
    /// prerequisite (flat cells); 2, the cells with one (slope cells), whose prerequisites stage 1
    /// must have stored in the results folder. With --shard (or a cluster job's variables) the
    /// stage's cells are partitioned by shared work (a (head, ground)'s knockdowns) instead of
    /// whole groups. Default: both at once, as one run.
    #[arg(long, value_name = "1|2", value_parser = parse_stage)]
    stage: Option<Stage>,
    /// Start even if the estimated time exceeds two days (such runs are refused otherwise;
    /// `runner check` prints the estimate).
    #[arg(long)]
    allow_long_run: bool,
    /// Run with this seed instead of the file's (initial states and learning seeds derive
    /// from it); the default results folder becomes results/<name>_seed<N>.
    #[arg(long)]
    seed: Option<u64>,
    /// Skip replaying every flat solution at half the timestep (the sensitivity check; the
    /// paper grid keeps it). Same as `search: { sensitivity: false }` in the file.
    #[arg(long)]
    no_sensitivity: bool,
    /// Memory for remembered decision steps shared across cells, in MiB (default 1536).
    /// Results never depend on it; less memory simulates more (docs/performance.md).
    #[arg(long, value_name = "MIB", value_parser = clap::value_parser!(u64).range(1..=1_048_576))]
    share_memory: Option<u64>,
    /// Compute the vocabularies in blocks of N, in file order: every cell of a block before any
    /// of the next, so a run stopped early holds the most complete vocabularies (an ensemble
    /// grows by whole blocks of 10, docs/ensemble.md). Results never depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000))]
    in_blocks: Option<u64>,
    /// After the first Ctrl-C or SIGTERM, seconds the running cells get to stop (a cell stops
    /// before its next primitive; a shared knockdown or a log write runs to its end) before the
    /// runner exits anyway (130 or 143; they are recomputed on resume).
    /// The default stays under Slurm's default KillWait of 30 s (docs/cluster.md).
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_GRACE_S,
          value_parser = clap::value_parser!(u64).range(1..=86_400))]
    grace_s: u64,
    /// Test hook: hand out ready cells in an order drawn from this seed (results must not
    /// change).
    #[arg(long, hide = true, value_name = "SEED")]
    shuffle_priorities: Option<u64>,
}

/// `--stage`: 1 or 2.
pub fn parse_stage(text: &str) -> Result<Stage, String> {
    text.trim()
        .parse::<u8>()
        .ok()
        .and_then(Stage::from_number)
        .ok_or_else(|| {
            "valid: 1 (the cells with no prerequisite: flat cells) or 2 (the cells with one: \
             slope cells, after stage 1)"
                .to_owned()
        })
}

/// The command that resumes this run: the same, without --fresh.
fn resume_command(path: &Path, args: &RunArgs, shard: Shard) -> String {
    let mut cmd = format!("runner {}", path.display());
    if !shard.is_whole() {
        cmd += &format!(" --shard {shard}");
    }
    if let Some(stage) = args.stage {
        cmd += &format!(" --stage {stage}");
    }
    if let Some(j) = args.jobs {
        cmd += &format!(" --jobs {j}");
    }
    if let Some(out) = &args.out {
        cmd += &format!(" --out {}", out.display());
    }
    if args.allow_long_run {
        cmd += " --allow-long-run";
    }
    if args.no_sensitivity {
        cmd += " --no-sensitivity";
    }
    if let Some(mib) = args.share_memory {
        cmd += &format!(" --share-memory {mib}");
    }
    if let Some(n) = args.in_blocks {
        cmd += &format!(" --in-blocks {n}");
    }
    if let Some(seed) = args.seed {
        cmd += &format!(" --seed {seed}");
    }
    if args.grace_s != DEFAULT_GRACE_S {
        cmd += &format!(" --grace-s {}", args.grace_s);
    }
    cmd
}

/// `--grace-s` unless given.
const DEFAULT_GRACE_S: u64 = 20;

/// The shard to run: `--shard`, else the cluster job's environment, else the whole grid.
fn select_shard(flag: Option<Shard>) -> Result<Shard, AnyError> {
    if let Some(s) = flag {
        return Ok(s);
    }
    Ok(Shard::from_env(|k| std::env::var(k).ok())?.unwrap_or_else(Shard::whole))
}

pub fn run(path: &Path, args: &RunArgs) -> Result<ExitCode, AnyError> {
    let shard = select_shard(args.shard)?;
    let (exp, out) = load_experiment(path, args)?;
    let computer = cell_computer(&exp, args.share_memory)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let stopped_by = stop_on_signals(
        cancel.clone(),
        Duration::from_secs(args.grace_s),
        resume_command(path, args, shard),
    )?;
    let opts = RunOptions {
        jobs: args.jobs.map_or(exp.jobs, |j| j as usize),
        out,
        fresh: args.fresh,
        quiet: args.quiet,
        cancel,
        shard,
        stage: args.stage,
        allow_long_run: args.allow_long_run,
        shuffle: args.shuffle_priorities,
        blocks: args.in_blocks.map(|n| n as usize),
    };
    let report = schedule::run(&exp, computer.as_ref(), &opts)?;
    print_summary(&exp.name, &report);
    print_problems(&report.problems);
    print_errors(&report, path, args);
    let report_failed = !write_report_unless_partial(&report);
    if report.interrupted {
        eprintln!(
            "interrupted: {} of {} cells not done; resume with: {}",
            report.missing,
            report.total,
            resume_command(path, args, report.shard)
        );
        return Ok(ExitCode::from(exit_code_for(
            stopped_by.load(Ordering::SeqCst),
        )));
    }
    Ok(
        if report.problems.is_empty()
            && report.missing == 0
            && report.summary_error.is_none()
            && !report_failed
        {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

/// The experiment with `--seed` and `--no-sensitivity` applied, and its results folder
/// (`--out`, else the default, which a seed changes).
fn load_experiment(path: &Path, args: &RunArgs) -> Result<(Experiment, PathBuf), AnyError> {
    let mut exp = Experiment::load(path)?;
    let mut out = default_out(&exp, &args.out);
    if let Some(seed) = args.seed {
        exp.seed = seed;
        if args.out.is_none() {
            out = Path::new("results").join(format!("{}_seed{seed}", exp.name));
        }
    }
    if args.no_sensitivity {
        exp.search.sensitivity = false;
    }
    Ok((exp, out))
}

/// The one summary line of a run (scripts read it): counts, the simulated work, the folder.
fn print_summary(experiment: &str, report: &RunReport) {
    let diverged = report
        .problems
        .iter()
        .filter(|p| p.status == Status::Diverged)
        .count();
    let name = run_name(experiment, report);
    let work = work_clause(report);
    // Cells known only by their compact line (docs/ensemble-results.md) are kept too.
    let compact = if report.from_compact > 0 {
        format!(" ({} of them as compact lines)", report.from_compact)
    } else {
        String::new()
    };
    let resimulate = resimulate_hint(report);
    outln!(
        "{}: {} of {} cells ok, {} failed, {} diverged, {} not done ({} kept from earlier \
         runs{compact}, {} computed now{work}); results in {}{resimulate}",
        name,
        report.ok,
        report.total,
        report.failed(),
        diverged,
        report.missing,
        report.reused,
        report.computed,
        report.out.display()
    );
}

/// "name, shard 2/8, stage 1": the experiment and the part of the grid that ran.
fn run_name(experiment: &str, report: &RunReport) -> String {
    let mut name = experiment.to_owned();
    if !report.shard.is_whole() {
        name += &format!(", shard {}", report.shard);
    }
    if let Some(stage) = report.stage {
        name += &format!(", stage {stage}");
    }
    name
}

/// The simulated work of this run, for the summary line (empty when nothing was computed).
fn work_clause(report: &RunReport) -> String {
    if report.computed == 0 {
        return String::new();
    }
    let a = report.accounting;
    let busy = a
        .busy_share
        .map(|b| format!(", workers busy {:.0}% of the time", 100.0 * b))
        .unwrap_or_default();
    format!(
        " in {:.1} s on {} workers, {:.2} M mj_step calls simulated, efficiency {:.2} \
         against a bare mj_step loop on {} threads at {:.0} steps/s{busy}",
        a.wall_s,
        a.jobs,
        a.simulated_steps as f64 / 1e6,
        a.efficiency,
        a.jobs,
        a.raw_steps_per_s
    )
}

/// Every cell kept, nothing simulated (a fresh clone's committed results, say): how to
/// simulate them after all. Not when a cell failed: then not every cell was kept.
fn resimulate_hint(report: &RunReport) -> &'static str {
    let failed = report.problems.iter().any(|p| p.status == Status::Failed);
    if report.computed == 0 && report.reused > 0 && report.missing == 0 && !failed {
        "; nothing was simulated, every cell was kept: to re-simulate, add --fresh (replaces \
         these results) or --out DIR (a new folder)"
    } else {
        ""
    }
}

/// The table of failed and diverged cells, one row each, if there are any.
fn print_problems(problems: &[Problem]) {
    if problems.is_empty() {
        return;
    }
    let w = problems
        .iter()
        .map(|p| p.cell.key().len())
        .max()
        .unwrap_or(4)
        .max(4);
    outln!("\n  {:<w$}  {:<8}  reason, file", "cell", "status");
    for p in problems {
        // One row per cell: a multi-line reason (MuJoCo's) is joined.
        let reason: Vec<&str> = p
            .reason
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        outln!(
            "  {:<w$}  {:<8}  {}, {}",
            p.cell.key(),
            p.status.name(),
            reason.join("; "),
            p.file.display()
        );
    }
}

/// A store failure (with how to resume) and a summary that could not be written, on stderr.
fn print_errors(report: &RunReport, path: &Path, args: &RunArgs) {
    if let Some(e) = &report.store_failure {
        eprintln!(
            "error: {e}\nno new cells were started after that; make room (or fix the folder) and \
             resume with: {}",
            resume_command(path, args, report.shard)
        );
    }
    if let Some(e) = &report.summary_error {
        eprintln!("error: the summaries could not be written: {e}");
    }
}

/// Writes the report of a whole, uninterrupted run; false if that failed (said on stderr).
/// A shard leaves the report to `runner merge` (the array's dependent job): shards that
/// finish at different times would otherwise race to write it. Stage 1 leaves the grid's
/// slope cells to stage 2, which writes the report.
fn write_report_unless_partial(report: &RunReport) -> bool {
    if !report.interrupted
        && report.shard.is_whole()
        && report.stage != Some(Stage::One)
        && let Err(e) = write_report(&report.out)
    {
        eprintln!("error: report: {e}");
        return false;
    }
    true
}

/// The first SIGINT (Ctrl-C) or SIGTERM (what Slurm and Kubernetes send at a time limit or on
/// preemption, before SIGKILL) sets `cancel`: no new cells start, running ones are abandoned
/// before their next primitive ([`minidog::primitives::Stop`]), summaries are written. If that takes longer than `grace`, or a
/// second signal of either kind comes, the runner exits at once: every stored record is
/// complete (records are renamed into place), so the resume loses only the running cells.
/// Returns the number of the first signal (0 while none came), which decides the exit code.
fn stop_on_signals(
    cancel: Arc<AtomicBool>,
    grace: Duration,
    resume: String,
) -> Result<Arc<AtomicI32>, AnyError> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let first = Arc::new(AtomicI32::new(0));
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    let seen = first.clone();
    std::thread::spawn(move || {
        for signal in signals.forever() {
            let name = signal_name(signal);
            if cancel.swap(true, Ordering::SeqCst) {
                eprintln!(
                    "\nsecond {name}: exiting now (unfinished cells are not counted); resume \
                     with: {resume}"
                );
                std::process::exit(exit_code_for(signal).into());
            }
            seen.store(signal, Ordering::SeqCst);
            eprintln!(
                "\n{name}: no new cells start; the running ones stop before their next \
                 primitive, within {} s (another Ctrl-C or SIGTERM exits at once)",
                grace.as_secs()
            );
            let resume = resume.clone();
            std::thread::spawn(move || {
                std::thread::sleep(grace);
                eprintln!(
                    "{name}: the running cells did not stop within {} s (--grace-s); exiting \
                     now, they are recomputed on resume; resume with: {resume}",
                    grace.as_secs()
                );
                std::process::exit(exit_code_for(signal).into());
            });
        }
    });
    Ok(first)
}

fn signal_name(signal: i32) -> &'static str {
    if signal == signal_hook::consts::SIGTERM {
        "SIGTERM"
    } else {
        "interrupt"
    }
}

/// 128 + the signal's number, as shells report a process a signal ended: 130 for SIGINT, 143
/// for SIGTERM.
fn exit_code_for(signal: i32) -> u8 {
    if signal == signal_hook::consts::SIGTERM {
        143
    } else {
        130
    }
}
