//! The subcommands, one module each (its clap arguments and its `run`), and what several of
//! them share: the error type, model loading, the cell computer, the results folder, the report.

pub mod bench;
pub mod check;
pub mod compare;
pub mod ensemble;
pub mod gait;
pub mod indices;
pub mod initial;
pub mod knockdown;
pub mod learn;
pub mod merge;
pub mod physics;
pub mod render;
pub mod replay;
pub mod report;
pub mod run;
pub mod search;
pub mod upgrade;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use minidog::cell::PhaseSteps;
use minidog::experiment::schedule::fake::FakeCells;
use minidog::experiment::{CellComputer, Experiment};
use minidog::paper::PaperCells;
use minidog::primitives::Vocabularies;
use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::{Ground, Head};

/// Any error a subcommand reports; `main` prints it and exits 2.
pub type AnyError = Box<dyn std::error::Error>;

#[derive(Args)]
pub struct ModelArgs {
    /// Head shape: original, vertical or round.
    #[arg(long, default_value = "original")]
    pub head: Head,
    /// Ground: flat, up22, down22, left22, right22, up30, down30, left30, right30 (22 = 22.5°).
    #[arg(long, default_value = "flat")]
    pub ground: Ground,
}

pub fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "'{text}' is not a positive, finite number of seconds"
        )),
    }
}

pub fn load(model: &ModelArgs) -> Result<Arc<RobotModel>, AnyError> {
    Ok(Arc::new(RobotModel::load(
        &MjcfSource::builtin(),
        model.head,
        model.ground,
        PhysicsOverrides::default(),
    )?))
}

/// A built-in vocabulary by name, or an error listing the valid ones.
pub fn find_vocabulary<'a>(
    vocabularies: &'a Vocabularies,
    name: &str,
) -> Result<&'a minidog::primitives::Vocabulary, AnyError> {
    vocabularies.get(name).ok_or_else(|| {
        let valid: Vec<&str> = vocabularies.all().iter().map(|v| v.name()).collect();
        format!(
            "unknown vocabulary '{name}'; valid vocabularies: {}",
            valid.join(", ")
        )
        .into()
    })
}

/// The seam between the runner and the analyses: which computer fills the cells.
/// `RUNNER_FAKE_CELLS` (test-only) selects the fake computer with the given spec.
/// `share_mib`: the transition store's budget in MiB (default: the store's own, 1536).
pub fn cell_computer(
    exp: &Experiment,
    share_mib: Option<u64>,
) -> Result<Box<dyn CellComputer>, AnyError> {
    if let Some(spec) = std::env::var_os("RUNNER_FAKE_CELLS") {
        return Ok(Box::new(FakeCells::from_spec(&spec.to_string_lossy())?));
    }
    let mut cells = PaperCells::new(exp)?;
    if let Some(mib) = share_mib {
        cells = cells.with_store_budget(mib as usize * (1 << 20));
    }
    Ok(Box::new(cells))
}

pub fn default_out(exp: &Experiment, out: &Option<PathBuf>) -> PathBuf {
    out.clone()
        .unwrap_or_else(|| Path::new("results").join(&exp.name))
}

pub fn print_report_written(dir: &Path, written: &minidog::report::Written) {
    outln!(
        "report: {} ({} files)",
        dir.join("report.md").display(),
        written.files.len()
    );
    if let Some(why) = &written.plots_skipped {
        outln!("report: plots skipped: {why}");
    }
}

/// Writes the report of a results folder of the paper's cells (the last step of a grid run
/// and of `runner merge`); other cell computers (the test fake) have no report.
pub fn write_report(dir: &Path) -> Result<(), AnyError> {
    if let Some(written) = minidog::report::write_if_paper_cells(dir)? {
        print_report_written(dir, &written);
    }
    Ok(())
}

/// `--jobs N` of the single-cell commands (search, learn, knockdown): threads for their
/// parallel parts (knockdown trials, search subtrees, learning seeds). Results do not depend
/// on it.
#[derive(Args)]
pub struct JobsArg {
    /// Worker threads for the parallel parts; results are the same for any number.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..=512))]
    pub jobs: u64,
}

/// The flags the single-cell commands (knockdown, learn, search) share. `--help` shows them
/// after a command's own flags; a command shows one of its own between two of them with
/// `display_order` [`SingleCellArgs::AFTER_SEED`] or [`SingleCellArgs::AFTER_JOBS`]. Each
/// command words the help of `--seed`, `--json` and `--allow-long-run` for itself, with
/// `mut_arg` in its `#[command]`.
#[derive(Args)]
pub struct SingleCellArgs {
    /// The seed the command's random draws derive from.
    #[arg(long, default_value_t = 1, display_order = SingleCellArgs::SEED)]
    pub seed: u64,
    #[command(flatten, next_display_order = SingleCellArgs::JOBS)]
    pub jobs: JobsArg,
    /// Print JSON instead of text.
    #[arg(long, display_order = SingleCellArgs::JSON)]
    pub json: bool,
    /// Start even if the command is estimated to take more than two days.
    #[arg(long, display_order = SingleCellArgs::ALLOW_LONG_RUN)]
    pub allow_long_run: bool,
}

impl SingleCellArgs {
    // Display orders in `--help`: after a command's own flags, which clap numbers from 0 in
    // the order they are declared.
    const SEED: usize = 100;
    /// The `display_order` of a command's flag shown right after `--seed`.
    pub const AFTER_SEED: usize = 101;
    const JOBS: usize = 102;
    /// The `display_order` of a command's flag shown right after `--jobs`.
    pub const AFTER_JOBS: usize = 103;
    const JSON: usize = 104;
    const ALLOW_LONG_RUN: usize = 105;
}

/// An error that may cross the threads of a [`JobsArg`] pool.
pub type SendError = Box<dyn std::error::Error + Send + Sync>;

impl JobsArg {
    /// Runs `f` on a pool of this many threads.
    pub fn install<T: Send>(
        &self,
        f: impl FnOnce() -> Result<T, SendError> + Send,
    ) -> Result<T, AnyError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.jobs as usize)
            .build()?;
        pool.install(f).map_err(|e| e as AnyError)
    }
}

/// What a single-cell command cost: mj_step calls per phase, simulated and as defined, and wall
/// seconds per phase; the `timings` of its `--json` and the last line of its text.
pub struct Timings {
    pub jobs: u64,
    pub simulated: PhaseSteps,
    pub as_defined: PhaseSteps,
    pub wall_s: Vec<(&'static str, f64)>,
}

impl Timings {
    pub fn json(&self) -> serde_json::Value {
        let wall: serde_json::Map<String, serde_json::Value> = self
            .wall_s
            .iter()
            .map(|(phase, s)| ((*phase).to_owned(), (*s).into()))
            .collect();
        serde_json::json!({
            "jobs": self.jobs,
            "simulated": self.simulated,
            "as_defined": self.as_defined,
            "wall_s": wall,
        })
    }

    pub fn line(&self) -> String {
        format!(
            "  {:.2} M mj_step calls simulated ({:.2} M as defined) in {:.1} s on {} threads",
            self.simulated.total() as f64 / 1e6,
            self.as_defined.total() as f64 / 1e6,
            self.wall_s.iter().map(|(_, s)| s).sum::<f64>(),
            self.jobs
        )
    }
}

/// What a single-cell command is doing, on stderr: on a terminal a spinner with the phase and
/// its elapsed time (work of tens of seconds shows that it moves); otherwise one line per phase;
/// nothing when `quiet`.
pub struct Activity {
    quiet: bool,
    spinner: Option<indicatif::ProgressBar>,
}

impl Activity {
    pub fn start(quiet: bool) -> Activity {
        use std::io::IsTerminal;
        let spinner = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = indicatif::ProgressBar::new_spinner();
            bar.set_style(
                indicatif::ProgressStyle::with_template("  {spinner} {msg} ({elapsed})")
                    .expect("a valid template"),
            );
            bar.enable_steady_tick(std::time::Duration::from_millis(120));
            bar
        });
        Activity { quiet, spinner }
    }

    /// A new phase: the spinner's message, or a line.
    pub fn phase(&self, phase: &str) {
        match &self.spinner {
            Some(bar) => {
                bar.reset_elapsed();
                bar.set_message(format!("{phase} ..."));
            }
            None if !self.quiet => eprintln!("  {phase} ..."),
            None => {}
        }
    }
}

impl Drop for Activity {
    fn drop(&mut self) {
        if let Some(bar) = &self.spinner {
            bar.finish_and_clear();
        }
    }
}
