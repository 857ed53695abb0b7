//! `runner bench ...`: benchmarks that print ratios against baselines measured in the same run.

use std::path::{Path, PathBuf};

use clap::Subcommand;
use minidog::bench;
use minidog::robot::Head;

use super::AnyError;

#[derive(Subcommand)]
pub enum BenchCommand {
    /// Every benchmark below, each against its own baseline, and a table of the targets.
    All {
        /// Also run this experiment as the full-grid benchmark (wall time, mj_step calls,
        /// steps per second per core, peak memory), e.g. experiments/full_grid.yaml.
        #[arg(long, value_name = "EXPERIMENT")]
        full_grid: Option<PathBuf>,
        /// Print the measurements as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// A grid with MCAP logging at the default level against none, in alternating rounds.
    Logging {
        /// The grid to run with and without logging.
        #[arg(long, default_value = "experiments/bench_grid.yaml")]
        experiment: PathBuf,
        /// Rounds of each; each side keeps its fastest.
        #[arg(long, default_value_t = 2)]
        rounds: usize,
        /// Print the measurements as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Simulation shared across vocabularies: the first K sampled vocabularies on one (head,
    /// flat) through one transition store, against each alone, in one run (mj_step calls,
    /// wall, the marginal cost of the K-th vocabulary; results compared bitwise).
    Ensemble {
        /// The ensemble experiment whose sampled vocabularies are run.
        #[arg(long, default_value = "experiments/ensemble.yaml")]
        experiment: PathBuf,
        /// Vocabularies (the first K of the file's E…).
        #[arg(long, default_value_t = 6)]
        count: usize,
        /// Head shape (flat ground).
        #[arg(long, default_value = "original")]
        head: Head,
        /// Learning seeds (default 2; the experiment's with --full-learning).
        #[arg(long)]
        seeds: Option<usize>,
        /// Episodes per seed (default 30; the experiment's with --full-learning).
        #[arg(long)]
        episodes: Option<usize>,
        /// Learn as the experiment does (10 seeds x 150 episodes in the ensemble): the
        /// measurement behind the target, about 40 s of 2 cores per vocabulary.
        #[arg(long, conflicts_with_all = ["seeds", "episodes"])]
        full_learning: bool,
        /// Print the measurements as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The grid's 2-thread speedup against a raw 2-thread mj_step loop's, in one run.
    Grid {
        /// The grid to run twice (1 and 2 workers).
        #[arg(long, default_value = "experiments/bench_grid.yaml")]
        experiment: PathBuf,
        /// Print the measurements as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Learning speed and the share of time spent outside mj_step.
    Learn {
        /// The vocabulary that learns.
        #[arg(long, default_value = "V5")]
        vocabulary: String,
        /// Head shape (flat ground).
        #[arg(long, default_value = "original")]
        head: Head,
        /// Learning episodes of the speed measurement.
        #[arg(long, default_value_t = 30)]
        episodes: usize,
        /// Seeds of the cached-versus-uncached learning comparison.
        #[arg(long, default_value_t = 3)]
        cache_seeds: usize,
        /// Episodes per seed of that comparison (evaluations every 5, as configured).
        #[arg(long, default_value_t = 100)]
        cache_episodes: usize,
        /// Print the measurements as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// The prefix-tree search against naive replay of every sequence.
    Search {
        /// A vocabulary, or "all" for each of the six and their totals.
        #[arg(long, default_value = "all")]
        vocabulary: String,
        /// Head shape (flat ground).
        #[arg(long, default_value = "original")]
        head: Head,
        /// Longest sequence searched (primitives per sequence).
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=5))]
        depth: u64,
        /// Print the measurements as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Stepping through our wrapper (checks, servo model) against a raw mj_step loop.
    Step {
        /// Alternating measurement rounds; each side keeps its best.
        #[arg(long, default_value_t = 7)]
        blocks: u32,
        /// Control ticks (5 steps each) per round.
        #[arg(long, default_value_t = 4000)]
        ticks: u64,
        /// Print the measurements as one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
}

pub fn run(command: &BenchCommand) -> Result<(), AnyError> {
    match command {
        BenchCommand::All { full_grid, json } => all(full_grid.as_deref(), *json),
        BenchCommand::Logging {
            experiment,
            rounds,
            json,
        } => logging(experiment, *rounds, *json),
        BenchCommand::Ensemble {
            experiment,
            count,
            head,
            seeds,
            episodes,
            full_learning,
            json,
        } => ensemble(
            experiment,
            *count,
            *head,
            *seeds,
            *episodes,
            *full_learning,
            *json,
        ),
        BenchCommand::Grid { experiment, json } => grid(experiment, *json),
        BenchCommand::Learn {
            vocabulary,
            head,
            episodes,
            cache_seeds,
            cache_episodes,
            json,
        } => learn(
            vocabulary,
            *head,
            *episodes,
            *cache_seeds,
            *cache_episodes,
            *json,
        ),
        BenchCommand::Search {
            vocabulary,
            head,
            depth,
            json,
        } => search(vocabulary, *head, *depth, *json),
        &BenchCommand::Step {
            blocks,
            ticks,
            json,
        } => step(blocks, ticks, json),
    }
}

/// Prints a measurement as one JSON line (`--json`).
fn print_json(value: &impl serde::Serialize) -> Result<(), AnyError> {
    outln!("{}", serde_json::to_string(value)?);
    Ok(())
}

/// `bench all`: every benchmark, then the table of targets.
fn all(full_grid: Option<&Path>, json: bool) -> Result<(), AnyError> {
    let b = bench::all(full_grid)?;
    if json {
        return print_json(&b);
    }
    outln!("bench all: each figure against its own baseline, measured in this run");
    outln!(
        "  {:<10} {:<52} {:>14} {:>16} {:>4}",
        "benchmark",
        "figure",
        "value",
        "target",
        "met"
    );
    for t in &b.targets {
        outln!(
            "  {:<10} {:<52} {:>14.3} {:>16} {:>4}",
            t.benchmark,
            t.figure,
            t.value,
            t.target,
            if t.met { "yes" } else { "NO" }
        );
    }
    if let Some(f) = &b.full_grid {
        outln!(
            "  full grid {}: {} cells, {} jobs, {:.1} s, {} mj_step calls as defined \
             ({:.0}/s per core), {} simulated ({:.0}/s per core), efficiency {:.3} \
             against a bare loop at {:.0} steps/s",
            f.experiment,
            f.cells,
            f.jobs,
            f.wall_s,
            f.mj_steps,
            f.steps_per_s_per_core,
            f.simulated_mj_steps,
            f.simulated_steps_per_s_per_core,
            f.efficiency,
            f.raw_steps_per_s
        );
    }
    Ok(())
}

/// `bench logging`: the grid with and without MCAP logging.
fn logging(experiment: &Path, rounds: usize, json: bool) -> Result<(), AnyError> {
    let b = bench::logging(experiment, rounds)?;
    if json {
        return print_json(&b);
    }
    outln!(
        "bench logging: {} ({} cells), {} alternating rounds, fastest of each",
        b.experiment,
        b.cells,
        b.rounds
    );
    outln!(
        "  logging none {:.1} s, {} {:.1} s: {:+.1}% (target <= +10%), {} bytes of logs; \
         identical results: {}",
        b.none_s,
        b.level,
        b.logged_s,
        100.0 * b.extra,
        b.log_bytes,
        b.identical
    );
    Ok(())
}

/// `bench ensemble`: vocabularies sharing one transition store against each alone; with
/// `full_learning` the experiment's own seeds and episodes.
fn ensemble(
    experiment: &Path,
    count: usize,
    head: Head,
    seeds: Option<usize>,
    episodes: Option<usize>,
    full_learning: bool,
    json: bool,
) -> Result<(), AnyError> {
    let (seeds, episodes) = if full_learning {
        (None, None)
    } else {
        (Some(seeds.unwrap_or(2)), Some(episodes.unwrap_or(30)))
    };
    let b = bench::ensemble(experiment, count, head, seeds, episodes)?;
    if json {
        return print_json(&b);
    }
    print_ensemble(&b);
    Ok(())
}

/// `bench ensemble`'s text: a row per vocabulary, then the whole run and the store.
fn print_ensemble(b: &bench::EnsembleBench) {
    outln!(
        "bench ensemble: {} vocabularies of {} on {} flat ({} seeds x {} episodes, \
         {} jobs)",
        b.count,
        b.experiment,
        b.head,
        b.learning_seeds,
        b.learning_episodes,
        b.jobs
    );
    outln!(
        "  {:<8} {:>12} {:>12} {:>7} {:>9} {:>9} {:>7}",
        "vocab",
        "shared",
        "alone",
        "ratio",
        "shared s",
        "alone s",
        "ratio"
    );
    for c in &b.vocabularies {
        outln!(
            "  {:<8} {:>12} {:>12} {:>7.3} {:>9.2} {:>9.2} {:>7.3}{}",
            c.vocabulary,
            c.shared_steps,
            c.lone_steps,
            c.shared_steps as f64 / c.lone_steps as f64,
            c.shared_wall_s,
            c.lone_wall_s,
            c.shared_wall_s / c.lone_wall_s,
            if c.identical { "" } else { "  RESULTS DIFFER" }
        );
    }
    outln!(
        "  whole run: shared / sum of lone runs {:.3} (mj_step calls), {:.3} (wall); \
         knockdowns {} steps once",
        b.step_ratio,
        b.wall_ratio,
        b.knockdown_steps
    );
    outln!(
        "  marginal cost of vocabulary {} / alone: {:.3} (steps), {:.3} (wall); \
         last tenth {:.3} / {:.3}; target <= {} at K = 50: {}",
        b.count,
        b.marginal_step_ratio,
        b.marginal_wall_ratio,
        b.marginal_step_ratio_last_tenth,
        b.marginal_wall_ratio_last_tenth,
        b.target,
        if b.met { "met" } else { "not met" }
    );
    outln!(
        "  store: {} hits, {} misses, {} records, peak {:.0} MiB; identical \
         results: {}; peak RSS {}",
        b.store.hits,
        b.store.misses,
        b.store.records,
        b.store.peak_bytes as f64 / (1 << 20) as f64,
        b.identical,
        b.peak_rss_bytes.map_or("unknown".into(), |r| format!(
            "{:.0} MiB",
            r as f64 / (1 << 20) as f64
        ))
    );
}

/// `bench grid`: the grid's 2-thread speedup against the raw loop's.
fn grid(experiment: &Path, json: bool) -> Result<(), AnyError> {
    let b = bench::grid(experiment)?;
    if json {
        return print_json(&b);
    }
    outln!("bench grid: {} ({} cells)", b.experiment, b.cells);
    outln!(
        "  raw mj_step loop   1 thread {:.0} steps/s, 2 threads {:.0} steps/s: \
         scaling {:.3}",
        b.raw_1_steps_per_s,
        b.raw_2_steps_per_s,
        b.raw_scaling
    );
    outln!(
        "  grid               --jobs 1 {:.1} s, --jobs 2 {:.1} s: scaling {:.3}",
        b.grid_1_s,
        b.grid_2_s,
        b.grid_scaling
    );
    outln!(
        "  ratio              {:.3} of the raw scaling (target >= 0.95); \
         identical results: {}",
        b.ratio,
        b.identical
    );
    Ok(())
}

/// `bench learn`: learning speed, then cached against uncached learning.
fn learn(
    vocabulary: &str,
    head: Head,
    episodes: usize,
    cache_seeds: usize,
    cache_episodes: usize,
    json: bool,
) -> Result<(), AnyError> {
    let r = bench::learn(
        vocabulary,
        head,
        episodes.max(1),
        cache_seeds.max(1),
        cache_episodes.max(1),
    )?;
    let b = &r.speed;
    if json {
        return print_json(&r);
    }
    outln!(
        "bench learn: {vocabulary} on the {head} head, flat, {} episodes",
        b.episodes
    );
    outln!("  episodes per second     {:.2}", b.episodes_per_s);
    outln!(
        "  share outside mj_step   {:.3} (target <= 0.05)",
        b.share_outside_mj_step
    );
    outln!("  learner share           {:.3}", b.share_learner);
    outln!("  Robot vs raw mj_step    {:.3}", b.robot_step_ratio);
    let c = &r.cache;
    outln!(
        "  transition cache ({} seeds x {} episodes): mj_step calls {:.3}, wall {:.3} \
         of uncached, identical results: {}, {} entries",
        c.seeds,
        c.episodes,
        c.step_ratio,
        c.wall_ratio,
        c.identical,
        c.entries
    );
    Ok(())
}

/// `bench search`: the prefix-tree search against naive replay, one vocabulary or all.
fn search(vocabulary: &str, head: Head, depth: u64, json: bool) -> Result<(), AnyError> {
    let b = if vocabulary == "all" {
        bench::search_all(head, depth as usize)?
    } else {
        bench::search(vocabulary, head, depth as usize)?
    };
    if json {
        return print_json(&b);
    }
    outln!(
        "bench search: tree search vs naive replay, {} head, flat, depth {}",
        b.head,
        b.depth
    );
    outln!(
        "  {:<10} {:>10} {:>10} {:>11} {:>10} {:>12} {:>9}",
        "vocabulary",
        "tree",
        "naive",
        "step ratio",
        "wall ratio",
        "vs pruned",
        "identical"
    );
    let rows = if b.per_vocabulary.is_empty() {
        std::slice::from_ref(&b)
    } else {
        &b.per_vocabulary[..]
    };
    rows.iter().for_each(print_search_row);
    if !b.per_vocabulary.is_empty() {
        print_search_row(&b);
    }
    outln!(
        "  (mj_step calls; target: step ratio <= 0.4 with identical solutions; \
         \"vs pruned\": against a naive replay that also skips extensions of solutions)"
    );
    Ok(())
}

/// One row of `bench search`'s table (a vocabulary, or the totals).
fn print_search_row(r: &bench::SearchBench) {
    outln!(
        "  {:<10} {:>10} {:>10} {:>11.3} {:>10.3} {:>12.3} {:>9}",
        r.vocabulary,
        r.tree_steps,
        r.naive_steps,
        r.step_ratio,
        r.wall_ratio,
        r.pruned_step_ratio,
        r.identical
    );
}

/// `bench step`: our stepping wrapper against a raw mj_step loop.
fn step(blocks: u32, ticks: u64, json: bool) -> Result<(), AnyError> {
    let b = bench::step(blocks.max(1), ticks.max(1))?;
    if json {
        return print_json(&b);
    }
    outln!(
        "bench step: {} rounds of {} steps, best round each",
        b.blocks,
        b.steps_per_block
    );
    outln!("  raw mj_step loop   {:>10.0} steps/s", b.raw_steps_per_s);
    outln!(
        "  our wrapper        {:>10.0} steps/s",
        b.wrapper_steps_per_s
    );
    outln!("  ratio              {:>10.3}   (target >= 0.97)", b.ratio);
    outln!(
        "  snapshot+restore   {:>10.3}   of one step",
        b.snapshot_restore_over_step
    );
    outln!("  same trajectory    {:>10}", b.identical_trajectories);
    Ok(())
}
