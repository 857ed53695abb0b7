//! `runner ensemble ...`: the ensemble of vocabularies sampled from the pre-registered grammar
//! (docs/ensemble.md). `sample` writes a vocabularies file; `pilot` decides the learning seeds
//! from the full grid; the ensemble itself runs through the ordinary runner
//! (experiments/ensemble.yaml); `compact` writes its committed form and `verify` re-simulates a
//! sample of it (docs/ensemble-results.md).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Subcommand};
use minidog::experiment::Experiment;
use minidog::experiment::results::atomic_write;
use minidog::experiment::results::compact;
use minidog::ops::{ensemble_compact, ensemble_verify as verify};
use minidog::primitives::grammar;
use minidog::report::{GridResults, pilot};

use super::{AnyError, JobsArg, cell_computer};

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
    /// Write DIR/compact/<vocabulary>.jsonl, the committed form of a results folder: one line
    /// per cell (docs/ensemble-results.md).
    ///
    /// Written: every vocabulary not named E<digits> whose cells are all present and final (ok
    /// or diverged), and the sampled vocabularies (E0001, …) of the longest prefix of whole
    /// blocks of 10, in file order, whose cells all are. A cell's line comes from its full
    /// record in cells/ if it has one, else from the existing compact line. Atomic; running it
    /// twice changes nothing. Simulates nothing.
    Compact(CompactArgs),
    /// Re-simulate a sample of DIR's compact cells and compare them byte for byte: N
    /// (vocabulary, head) pairs drawn from --key, each its flat cell and one slope cell.
    ///
    /// Prints each cell compared with its seconds and "identical" or the first differing JSON
    /// path with both values. Writes nothing. Exit status: 0 identical, 1 any difference, 2 bad
    /// input (a missing folder, no compact files, an experiment file that is not the folder's).
    Verify(VerifyArgs),
    /// The ensemble report (docs/ensemble.md §4, pre-registered): per vocabulary its values,
    /// the null distribution of Table 2 agreement, the paper's design rules with bootstrap
    /// intervals and verdicts, the regression; writes DIR/ensemble.json, DIR/ensemble.md and
    /// DIR/plots/ensemble_*. Reads the compact files (else full records); simulates nothing.
    Report(EnsembleReportArgs),
}

#[derive(Args)]
pub struct EnsembleReportArgs {
    /// A results folder of an ensemble, e.g. results/ensemble.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// Write nothing; exit 1 unless DIR's ensemble.json and ensemble.md are what the cells
    /// give, byte for byte (CI).
    #[arg(long)]
    check: bool,
}

#[derive(Args)]
pub struct CompactArgs {
    /// A results folder (experiment.json and cells/, or compact/ from an earlier compact).
    #[arg(value_name = "DIR")]
    dir: PathBuf,
}

#[derive(Args)]
pub struct VerifyArgs {
    /// A results folder with compact files, e.g. results/ensemble.
    #[arg(value_name = "DIR")]
    dir: PathBuf,
    /// How many (vocabulary, head) pairs to re-simulate; a pair is drawn from the sampled
    /// vocabularies with a compact file (if none, from every vocabulary with one).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000))]
    sample: u64,
    /// Picks the sample: the SHA-256 of TEXT seeds a ChaCha8 generator (CI passes the commit,
    /// `git rev-parse HEAD`). Default: `git rev-parse HEAD` run here.
    #[arg(long, value_name = "TEXT")]
    key: Option<String>,
    /// The folder's experiment file; its configuration must be the one DIR/experiment.json
    /// records. Default: experiments/<the experiment's name>.yaml.
    #[arg(long, value_name = "FILE")]
    experiment: Option<PathBuf>,
    #[command(flatten)]
    jobs: JobsArg,
}

#[derive(Args)]
pub struct PilotArgs {
    /// A results folder with V1–V6's flat cells learned with 10 seeds.
    #[arg(default_value = "results/full_grid")]
    results: PathBuf,
    /// Print the pilot's outcome as one JSON object instead of text.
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

pub fn run(command: &EnsembleCommand) -> Result<ExitCode, AnyError> {
    let done = |r: Result<(), AnyError>| r.map(|()| ExitCode::SUCCESS);
    match command {
        EnsembleCommand::Sample(args) => done(sample(args)),
        EnsembleCommand::Pilot(args) => done(pilot(args)),
        EnsembleCommand::Compact(args) => done(compact_folder(args)),
        EnsembleCommand::Verify(args) => verify(args),
        EnsembleCommand::Report(args) => ensemble_report(args),
    }
}

fn ensemble_report(args: &EnsembleReportArgs) -> Result<ExitCode, AnyError> {
    match minidog::report::ensemble::write(&args.dir, args.check) {
        Ok(written) => {
            let verb = if args.check { "checked" } else { "wrote" };
            for f in &written.files {
                outln!("{verb} {}", args.dir.join(f).display());
            }
            if let Some(why) = written.plots_skipped {
                outln!("plots skipped: {why}");
            }
            Ok(ExitCode::SUCCESS)
        }
        // A damaged compact file is bad input (2) in either mode; a difference is 1.
        Err(e) if args.check && !matches!(e, minidog::report::ReportError::Compact(_)) => {
            eprintln!("error: {e}");
            Ok(ExitCode::from(1))
        }
        Err(e) => Err(e.into()),
    }
}

/// `V1 V2 … E0001–E0010`: names, consecutive sampled ones as ranges.
fn name_list(names: &[&str]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut run: Vec<&str> = Vec::new();
    let flush = |run: &mut Vec<&str>, parts: &mut Vec<String>| {
        match run.len() {
            0 => {}
            1 | 2 => parts.extend(run.iter().map(|s| (*s).to_owned())),
            _ => parts.push(format!("{}–{}", run[0], run[run.len() - 1])),
        }
        run.clear();
    };
    for n in names {
        if compact::is_sampled_name(n) {
            run.push(n);
        } else {
            flush(&mut run, &mut parts);
            parts.push((*n).to_owned());
        }
    }
    flush(&mut run, &mut parts);
    parts.join(" ")
}

fn compact_folder(args: &CompactArgs) -> Result<(), AnyError> {
    let c = ensemble_compact::compact_folder(&args.dir)?;
    let names: Vec<&str> = c.files.iter().map(|f| f.vocabulary.as_str()).collect();
    let written = c.files.iter().filter(|f| f.written).count();
    outln!(
        "compact: {}: {} vocabularies ({}{}K = {} sampled), {} cells, {} bytes; {} files \
         written, {} unchanged",
        compact::compact_dir(&args.dir).display(),
        c.files.len(),
        name_list(&names),
        if names.is_empty() { "" } else { "; " },
        c.sampled,
        c.cells(),
        c.bytes(),
        written,
        c.files.len() - written
    );
    for f in c.files.iter().filter(|f| f.written) {
        outln!(
            "  wrote {} ({} cells, {} bytes; {} lines from full records, {} from the compact \
             file)",
            f.path.display(),
            f.cells,
            f.bytes,
            f.cells - f.from_compact,
            f.from_compact
        );
    }
    for f in c.files.iter().filter(|f| !f.replaced.is_empty()) {
        outln!(
            "  warning: {}: the full records of {} give other lines than the file held \
             (rewritten from the records): {}",
            f.path.display(),
            f.replaced.len(),
            f.replaced.join(", ")
        );
    }
    for (v, why) in &c.left_out {
        outln!("  not written: {v}: {why}");
    }
    for (path, why) in &c.kept {
        outln!("  kept: {}: {why}", path.display());
    }
    for (path, why) in &c.removed {
        outln!("  removed: {}: {why}", path.display());
    }
    Ok(())
}

/// `git rev-parse HEAD` here, for the default --key.
fn git_head() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    let head = String::from_utf8(out.stdout).ok()?.trim().to_owned();
    (out.status.success() && !head.is_empty()).then_some(head)
}

fn verify(args: &VerifyArgs) -> Result<ExitCode, AnyError> {
    if !args.dir.is_dir() {
        return Err(format!("{}: no such folder (a results folder)", args.dir.display()).into());
    }
    let (record, _, _) = compact::folder_grid(&args.dir)?;
    let file = args
        .experiment
        .clone()
        .unwrap_or_else(|| Path::new("experiments").join(format!("{}.yaml", record.experiment)));
    let key = match &args.key {
        Some(k) => k.clone(),
        None => git_head().ok_or(
            "no --key given and `git rev-parse HEAD` gives no commit here; pass --key TEXT",
        )?,
    };
    let exp = Experiment::load(&file)?;
    let computer = cell_computer(&exp, None)?;
    let plan = verify::prepare(
        &args.dir,
        &exp,
        computer.as_ref(),
        args.sample as usize,
        &key,
    )?;
    let cells = plan.chosen.len() + plan.chosen.iter().filter(|c| c.slope.is_some()).count();
    outln!(
        "verify: {} (experiment {}, config hash {}): {} of {} (vocabulary, head) pairs of {}, \
         key {key}: {cells} cells",
        args.dir.display(),
        file.display(),
        &plan.record.config_hash[..plan.record.config_hash.len().min(12)],
        plan.chosen.len(),
        plan.candidates,
        if plan.sampled_only {
            "the sampled vocabularies"
        } else {
            "the vocabularies with a compact file (none is sampled)"
        },
    );
    let keys: Vec<String> = plan
        .chosen
        .iter()
        .flat_map(|c| std::iter::once(c.flat.key()).chain(c.slope.iter().map(|s| s.0.key())))
        .collect();
    outln!("  cells: {}", keys.join(", "));
    if let Some(d) = plan.hash_difference() {
        outln!(
            "  config hash differs for the same configuration: committed {}, here {}; every \
             line would differ, nothing simulated",
            d.committed,
            d.fresh
        );
        return Ok(ExitCode::from(1));
    }
    let t0 = std::time::Instant::now();
    let checked = args.jobs.install(|| {
        let mut print = |c: &verify::Checked| {
            match &c.difference {
                None => outln!("  {}: identical ({:.1} s)", c.cell, c.seconds),
                Some(d) => outln!(
                    "  {}: differs at {}: committed {}, fresh {} ({:.1} s)",
                    c.cell,
                    d.path,
                    d.committed,
                    d.fresh,
                    c.seconds
                ),
            }
            let _ = std::io::stdout().flush();
        };
        Ok(plan.run(&exp, computer.as_ref(), &mut print))
    })?;
    let differ = checked.iter().filter(|c| c.difference.is_some()).count();
    outln!(
        "verify: {} cells identical, {differ} differ ({:.1} s on {} threads)",
        checked.len() - differ,
        t0.elapsed().as_secs_f64(),
        args.jobs.jobs
    );
    Ok(if differ == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn pilot(args: &PilotArgs) -> Result<(), AnyError> {
    let results = GridResults::load(&args.results)?;
    let outcome =
        pilot::seeds_pilot(&results).map_err(|e| format!("{}: {e}", args.results.display()))?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&outcome)?);
        return Ok(());
    }
    outln!(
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
        outln!(
            "  {:<8} ranks of {} over seeds 0-4: {}; over 0-9: {}; rho {rho}",
            h.head.to_string(),
            pilot::VOCABULARIES.join(" "),
            list(&h.ranks_5),
            list(&h.ranks_10)
        );
    }
    outln!("learning seeds for the ensemble: {}", outcome.seeds);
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
        None => out!("{yaml}"),
        Some(out) => {
            atomic_write(out, yaml.as_bytes())?;
            let paper = if args.include_paper {
                " after V1-V6"
            } else {
                ""
            };
            outln!(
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
