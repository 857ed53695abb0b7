//! `runner`: the command line. Parses arguments, calls the library, prints results.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Args, Parser, Subcommand};
use minidog::bench;
use minidog::cell::{self, CellSettings};
use minidog::experiment::fake::FakeCells;
use minidog::experiment::grid::{self, RunOptions};
use minidog::experiment::merge;
use minidog::experiment::paper::PaperCells;
use minidog::experiment::shard::Shard;
use minidog::experiment::{CellComputer, Experiment, Status};
use minidog::primitives::{Vocabularies, indices};
use minidog::robot::gait::{self, GaitParams};
use minidog::robot::knockdown::{self, KnockdownParams};
use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, Posture, Robot};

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

#[derive(Args)]
struct RunArgs {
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
    /// Start even if the estimated time exceeds two days (such runs are refused otherwise;
    /// `runner check` prints the estimate).
    #[arg(long)]
    allow_long_run: bool,
    /// Run with this seed instead of the file's (initial states and learning seeds derive
    /// from it); the default results folder becomes results/<name>_seed<N>.
    #[arg(long)]
    seed: Option<u64>,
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
    Indices {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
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
}

#[derive(Args)]
struct MergeArgs {
    /// Results folders to combine (all of the same configuration).
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// The combined results folder (created if needed; may be one of the inputs).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

#[derive(Args)]
struct ReportArgs {
    /// A results folder written by `runner <experiment.yaml>`, e.g. results/full_grid.
    results: PathBuf,
    /// Results of the same flat searches under other seeds (`runner
    /// experiments/knockdown_seeds.yaml --seed N`): BDI is ranked again under each.
    #[arg(long, value_name = "DIR", num_args = 1..)]
    seed_runs: Vec<PathBuf>,
}

#[derive(Args)]
struct CheckArgs {
    /// The experiment file (YAML), e.g. experiments/full_grid.yaml.
    experiment: PathBuf,
    /// Worker threads the estimate assumes (default: the file's `jobs`, else 2).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=512))]
    jobs: Option<u64>,
    /// Results folder to look for complete cells (default: results/<experiment name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Count and estimate only shard I of N, and list its cells.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
}

#[derive(Args)]
struct ModelArgs {
    /// Head shape: original, vertical or round.
    #[arg(long, default_value = "original")]
    head: Head,
    /// Ground: flat, up22, down22, left22, right22, up30, down30, left30, right30 (22 = 22.5°).
    #[arg(long, default_value = "flat")]
    ground: Ground,
}

#[derive(Args)]
struct KnockdownArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Number of knockdown trials.
    #[arg(long, default_value_t = 300)]
    trials: u64,
    /// Base seed; trial i uses a seed derived from (seed, i).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct GaitArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Running time, s.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true, value_parser = positive_seconds)]
    seconds: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct SearchArgs {
    /// Vocabulary name (V1..V6 in experiments/vocabularies.yaml).
    #[arg(long)]
    vocabulary: String,
    #[command(flatten)]
    model: ModelArgs,
    /// Longest sequence searched.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=6))]
    depth: u64,
    /// Hold time of each primitive, s.
    #[arg(long, default_value_t = 0.75, value_parser = positive_seconds)]
    hold: f64,
    /// Experiment seed the initial states derive from.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the cell's JSON document.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct LearnArgs {
    /// Vocabulary name (V1..V6).
    #[arg(long)]
    vocabulary: String,
    #[command(flatten)]
    model: ModelArgs,
    /// Independent learning runs.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=1000))]
    seeds: u64,
    /// Training episodes per run.
    #[arg(long, default_value_t = 150, value_parser = clap::value_parser!(u64).range(1..=100000))]
    episodes: u64,
    /// Experiment seed (initial states, start bank and learner streams derive from it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Every benchmark below, each against its own baseline, and a table of the targets.
    All {
        /// Also run this experiment as the full-grid benchmark (wall time, mj_step calls,
        /// steps per second per core, peak memory), e.g. experiments/full_grid.yaml.
        #[arg(long, value_name = "EXPERIMENT")]
        full_grid: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// A grid with MCAP logging at the default level against none, in alternating rounds.
    Logging {
        #[arg(long, default_value = "experiments/bench_grid.yaml")]
        experiment: PathBuf,
        /// Rounds of each; each side keeps its fastest.
        #[arg(long, default_value_t = 2)]
        rounds: usize,
        #[arg(long)]
        json: bool,
    },
    /// The grid's 2-thread speedup against a raw 2-thread mj_step loop's, in one run.
    Grid {
        /// The grid to run twice (1 and 2 workers).
        #[arg(long, default_value = "experiments/bench_grid.yaml")]
        experiment: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Learning speed and the share of time spent outside mj_step.
    Learn {
        #[arg(long, default_value = "V5")]
        vocabulary: String,
        #[arg(long, default_value = "original")]
        head: Head,
        #[arg(long, default_value_t = 30)]
        episodes: usize,
        /// Seeds of the cached-versus-uncached learning comparison.
        #[arg(long, default_value_t = 3)]
        cache_seeds: usize,
        /// Episodes per seed of that comparison (evaluations every 5, as configured).
        #[arg(long, default_value_t = 100)]
        cache_episodes: usize,
        #[arg(long)]
        json: bool,
    },
    /// The prefix-tree search against naive replay of every sequence.
    Search {
        /// A vocabulary, or "all" for each of the six and their totals.
        #[arg(long, default_value = "all")]
        vocabulary: String,
        #[arg(long, default_value = "original")]
        head: Head,
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=5))]
        depth: u64,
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
        #[arg(long)]
        json: bool,
    },
}

fn positive_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "'{text}' is not a positive, finite number of seconds"
        )),
    }
}

type AnyError = Box<dyn std::error::Error>;

fn load(model: &ModelArgs) -> Result<Arc<RobotModel>, AnyError> {
    Ok(Arc::new(RobotModel::load(
        &MjcfSource::builtin(),
        model.head,
        model.ground,
        PhysicsOverrides::default(),
    )?))
}

fn run_knockdown(args: &KnockdownArgs) -> Result<(), AnyError> {
    let model = load(&args.model)?;
    let hist = knockdown::histogram(
        &model,
        ServoParams::default(),
        &GaitParams::builtin(),
        &KnockdownParams::default(),
        args.trials,
        args.seed,
    )?;
    if args.json {
        let counts: serde_json::Map<String, serde_json::Value> = Posture::ALL
            .iter()
            .map(|&p| (p.name().to_owned(), hist.count(p).into()))
            .collect();
        let out = serde_json::json!({
            "head": args.model.head.name(),
            "ground": args.model.ground.name(),
            "trials": args.trials,
            "seed": args.seed,
            "counts": counts,
            "unsettled": hist.unsettled,
        });
        println!("{out}");
    } else {
        println!(
            "knockdown: head {}, ground {}, {} trials, seed {}",
            args.model.head, args.model.ground, args.trials, args.seed
        );
        let toppled = hist.toppled().max(1) as f64;
        for p in Posture::ALL {
            let n = hist.count(p);
            let share = if p == Posture::Upright {
                String::new()
            } else {
                format!("  {:5.1}% of toppled", 100.0 * n as f64 / toppled)
            };
            println!("  {:<8} {:>5}{share}", p.name(), n);
        }
        if hist.unsettled > 0 {
            println!(
                "  ({} trials had not come to rest when classified)",
                hist.unsettled
            );
        }
    }
    Ok(())
}

fn run_gait(args: &GaitArgs) -> Result<(), AnyError> {
    let model = load(&args.model)?;
    let mut robot = Robot::new(model, ServoParams::default())?;
    let report = gait::run_gait(&mut robot, &GaitParams::builtin(), args.seconds)?;
    if args.json {
        let out = serde_json::json!({
            "head": args.model.head.name(),
            "ground": args.model.ground.name(),
            "seconds": args.seconds,
            "distance_m": report.distance_m,
            "speed_mps": report.speed_mps,
            "body_lengths_per_s": report.body_lengths_per_s,
            "fell": report.fell,
            "fell_at_s": report.fell_at_s,
        });
        println!("{out}");
    } else {
        println!(
            "gait: head {}, ground {}, {} s",
            args.model.head, args.model.ground, args.seconds
        );
        println!("  distance  {:.3} m", report.distance_m);
        println!(
            "  speed     {:.3} m/s = {:.2} body lengths/s",
            report.speed_mps, report.body_lengths_per_s
        );
        match report.fell_at_s {
            Some(t) => println!("  fell      yes, at {t:.2} s"),
            None => println!("  fell      no"),
        }
    }
    Ok(())
}

/// A built-in vocabulary by name, or an error listing the valid ones.
fn find_vocabulary<'a>(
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

fn run_search(args: &SearchArgs) -> Result<(), AnyError> {
    let vocabularies = Vocabularies::builtin();
    let vocabulary = find_vocabulary(&vocabularies, &args.vocabulary)?;
    let settings = CellSettings {
        depth: args.depth as usize,
        hold_s: args.hold,
        ..CellSettings::default()
    };
    let gait = GaitParams::builtin();
    let (model, half) = cell::load_models(
        &MjcfSource::builtin(),
        args.model.head,
        args.model.ground,
        settings.sensitivity,
    )?;
    let initial = cell::initial_states(&model, &gait, &settings, args.seed)?;
    let quiet = args.json;
    let doc = cell::search_cell(
        vocabulary,
        &model,
        half.as_ref(),
        &initial,
        &gait,
        &settings,
        |phase| {
            if !quiet {
                eprintln!("  {phase} ...");
            }
        },
    )?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "search: vocabulary {}, head {}, ground {}, depth {}, hold {} s",
        doc.vocabulary, doc.head, doc.ground, args.depth, args.hold
    );
    println!("  Flx {:.3}  Co {:.3}  BDI {:.2}", doc.flx, doc.co, doc.bdi);
    for (posture, p) in &doc.initial_positions {
        if !p.reachable {
            println!("  {posture:<6} not reachable by this head on this ground (no initial state)");
            continue;
        }
        let dt = p
            .dt_stable
            .map(|t| format!(", {}/{} keep it at half dt", t.succeeded, t.tried))
            .unwrap_or_default();
        println!(
            "  {posture:<6} {} solutions of {} sequences tried{dt}",
            p.solutions.len(),
            p.tried
        );
        for s in &p.solutions {
            println!("           {}", s.join(" → "));
        }
    }
    if let Some(share) = doc.dt_stable_share {
        println!("  dt_stable_share {share:.3}");
    }
    Ok(())
}

fn run_learn(args: &LearnArgs) -> Result<(), AnyError> {
    use minidog::learning::{self, LearningParams};
    let vocabularies = Vocabularies::builtin();
    let vocabulary = find_vocabulary(&vocabularies, &args.vocabulary)?;
    let settings = CellSettings::default();
    let gait = GaitParams::builtin();
    let (model, _) = cell::load_models(
        &MjcfSource::builtin(),
        args.model.head,
        args.model.ground,
        false,
    )?;
    let (initial, bank) = cell::initial_states_and_bank(&model, &gait, &settings, args.seed, true)?;
    let bank = bank.expect("asked for a bank");
    let task = cell::learning_task(vocabulary, &model, &gait, &settings, &bank, &initial);
    let params = LearningParams {
        seeds: args.seeds as usize,
        episodes: args.episodes as usize,
        seed: args.seed,
        ..LearningParams::default()
    };
    let result = learning::learn(&task, &params, vocabulary.name())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&result)?);
        return Ok(());
    }
    println!(
        "learn: vocabulary {}, head {}, ground {}, {} seeds × {} episodes",
        vocabulary.name(),
        args.model.head,
        args.model.ground,
        args.seeds,
        args.episodes
    );
    let reached: Vec<String> = result
        .episodes_to_full_success
        .iter()
        .map(|e| e.map_or("never".into(), |n| n.to_string()))
        .collect();
    println!(
        "  episodes to 100% greedy success, per seed: {}",
        reached.join(", ")
    );
    println!(
        "  mean (never counts as episodes + 1): {:.1}",
        result.mean_episodes_to_full_success
    );
    println!("  area under the success curve: {:.3}", result.auc);
    Ok(())
}

fn run_indices(json: bool) -> Result<(), AnyError> {
    let table = indices::table(&Vocabularies::builtin());
    if json {
        println!("{}", serde_json::to_string_pretty(&table)?);
    } else {
        print!("{table}");
    }
    Ok(())
}

fn run_bench(command: &BenchCommand) -> Result<(), AnyError> {
    match command {
        BenchCommand::All { full_grid, json } => {
            let b = bench::all(full_grid.as_deref())?;
            if *json {
                println!("{}", serde_json::to_string(&b)?);
            } else {
                println!("bench all: each figure against its own baseline, measured in this run");
                println!(
                    "  {:<10} {:<52} {:>14} {:>16} {:>4}",
                    "benchmark", "figure", "value", "target", "met"
                );
                for t in &b.targets {
                    println!(
                        "  {:<10} {:<52} {:>14.3} {:>16} {:>4}",
                        t.benchmark,
                        t.figure,
                        t.value,
                        t.target,
                        if t.met { "yes" } else { "NO" }
                    );
                }
                if let Some(f) = &b.full_grid {
                    println!(
                        "  full grid {}: {} cells, {} jobs, {:.1} s, {} mj_step calls as defined \
                         ({:.0}/s per core), {} simulated ({:.0}/s per core)",
                        f.experiment,
                        f.cells,
                        f.jobs,
                        f.wall_s,
                        f.mj_steps,
                        f.steps_per_s_per_core,
                        f.simulated_mj_steps,
                        f.simulated_steps_per_s_per_core
                    );
                }
            }
        }
        BenchCommand::Logging {
            experiment,
            rounds,
            json,
        } => {
            let b = bench::logging(experiment, *rounds)?;
            if *json {
                println!("{}", serde_json::to_string(&b)?);
            } else {
                println!(
                    "bench logging: {} ({} cells), {} alternating rounds, fastest of each",
                    b.experiment, b.cells, b.rounds
                );
                println!(
                    "  logging none {:.1} s, {} {:.1} s: {:+.1}% (target <= +10%), {} bytes of logs; \
                     identical results: {}",
                    b.none_s,
                    b.level,
                    b.logged_s,
                    100.0 * b.extra,
                    b.log_bytes,
                    b.identical
                );
            }
        }
        BenchCommand::Grid { experiment, json } => {
            let b = bench::grid(experiment)?;
            if *json {
                println!("{}", serde_json::to_string(&b)?);
            } else {
                println!("bench grid: {} ({} cells)", b.experiment, b.cells);
                println!(
                    "  raw mj_step loop   1 thread {:.0} steps/s, 2 threads {:.0} steps/s: \
                     scaling {:.3}",
                    b.raw_1_steps_per_s, b.raw_2_steps_per_s, b.raw_scaling
                );
                println!(
                    "  grid               --jobs 1 {:.1} s, --jobs 2 {:.1} s: scaling {:.3}",
                    b.grid_1_s, b.grid_2_s, b.grid_scaling
                );
                println!(
                    "  ratio              {:.3} of the raw scaling (target >= 0.95); \
                     identical results: {}",
                    b.ratio, b.identical
                );
            }
        }
        BenchCommand::Learn {
            vocabulary,
            head,
            episodes,
            cache_seeds,
            cache_episodes,
            json,
        } => {
            let r = bench::learn(
                vocabulary,
                *head,
                (*episodes).max(1),
                (*cache_seeds).max(1),
                (*cache_episodes).max(1),
            )?;
            let b = &r.speed;
            if *json {
                println!("{}", serde_json::to_string(&r)?);
            } else {
                println!(
                    "bench learn: {vocabulary} on the {head} head, flat, {} episodes",
                    b.episodes
                );
                println!("  episodes per second     {:.2}", b.episodes_per_s);
                println!(
                    "  share outside mj_step   {:.3} (target <= 0.05)",
                    b.share_outside_mj_step
                );
                println!("  learner share           {:.3}", b.share_learner);
                println!("  Robot vs raw mj_step    {:.3}", b.robot_step_ratio);
                let c = &r.cache;
                println!(
                    "  transition cache ({} seeds x {} episodes): mj_step calls {:.3}, wall {:.3} \
                     of uncached, identical results: {}, {} entries",
                    c.seeds, c.episodes, c.step_ratio, c.wall_ratio, c.identical, c.entries
                );
            }
        }
        BenchCommand::Search {
            vocabulary,
            head,
            depth,
            json,
        } => {
            let b = if vocabulary == "all" {
                bench::search_all(*head, *depth as usize)?
            } else {
                bench::search(vocabulary, *head, *depth as usize)?
            };
            if *json {
                println!("{}", serde_json::to_string(&b)?);
            } else {
                println!(
                    "bench search: tree search vs naive replay, {} head, flat, depth {}",
                    b.head, b.depth
                );
                println!(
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
                let row = |r: &bench::SearchBench| {
                    println!(
                        "  {:<10} {:>10} {:>10} {:>11.3} {:>10.3} {:>12.3} {:>9}",
                        r.vocabulary,
                        r.tree_steps,
                        r.naive_steps,
                        r.step_ratio,
                        r.wall_ratio,
                        r.pruned_step_ratio,
                        r.identical
                    )
                };
                rows.iter().for_each(row);
                if !b.per_vocabulary.is_empty() {
                    row(&b);
                }
                println!(
                    "  (mj_step calls; target: step ratio <= 0.4 with identical solutions; \
                     \"vs pruned\": against a naive replay that also skips extensions of solutions)"
                );
            }
        }
        &BenchCommand::Step {
            blocks,
            ticks,
            json,
        } => {
            let b = bench::step(blocks.max(1), ticks.max(1))?;
            if json {
                println!("{}", serde_json::to_string(&b)?);
            } else {
                println!(
                    "bench step: {} rounds of {} steps, best round each",
                    b.blocks, b.steps_per_block
                );
                println!("  raw mj_step loop   {:>10.0} steps/s", b.raw_steps_per_s);
                println!(
                    "  our wrapper        {:>10.0} steps/s",
                    b.wrapper_steps_per_s
                );
                println!("  ratio              {:>10.3}   (target >= 0.97)", b.ratio);
                println!(
                    "  snapshot+restore   {:>10.3}   of one step",
                    b.snapshot_restore_over_step
                );
                println!("  same trajectory    {:>10}", b.identical_trajectories);
            }
        }
    }
    Ok(())
}

/// The seam between the runner and the analyses: which computer fills the cells.
/// `RUNNER_FAKE_CELLS` (test-only) selects the fake computer with the given spec.
fn cell_computer(exp: &Experiment) -> Result<Box<dyn CellComputer>, AnyError> {
    if let Some(spec) = std::env::var_os("RUNNER_FAKE_CELLS") {
        return Ok(Box::new(FakeCells::from_spec(&spec.to_string_lossy())?));
    }
    Ok(Box::new(PaperCells::new(exp)?))
}

fn default_out(exp: &Experiment, out: &Option<PathBuf>) -> PathBuf {
    out.clone()
        .unwrap_or_else(|| Path::new("results").join(&exp.name))
}

fn run_check(args: &CheckArgs) -> Result<ExitCode, AnyError> {
    let exp = Experiment::load(&args.experiment)?;
    let computer = cell_computer(&exp)?;
    let jobs = args.jobs.map_or(exp.jobs, |j| j as usize);
    let out = default_out(&exp, &args.out);
    let shard = args.shard.unwrap_or_else(Shard::whole);
    let r = grid::check(&exp, computer.as_ref(), jobs, &out, shard)?;
    let g = &exp.grid;
    println!("{}: valid", args.experiment.display());
    println!(
        "  experiment   {}, seed {}, config hash {}",
        exp.name,
        exp.seed,
        &r.config_hash[..12]
    );
    println!(
        "  cells        {} = {} vocabularies x {} heads x {} grounds",
        r.cells,
        g.vocabularies.len(),
        g.heads.len(),
        g.grounds.len()
    );
    if !shard.is_whole() {
        let keys: Vec<String> = r.selected.iter().map(|c| c.key()).collect();
        println!(
            "  shard        {shard}: {} cells: {}",
            keys.len(),
            if keys.is_empty() {
                "none (fewer groups than shards)".to_owned()
            } else {
                keys.join(", ")
            }
        );
    }
    println!("  models       {} compiled", r.models);
    if r.sim_seconds > 0.0 {
        println!(
            "  simulations  {} ({:.0} s simulated, as estimated by the cell computer)",
            r.simulations, r.sim_seconds
        );
        println!(
            "  time         about {} with {} jobs (simulation runs {:.0}x real time per thread here)",
            grid::human_duration(r.wall_seconds),
            r.jobs,
            r.speed
        );
    } else {
        println!("  simulations  not estimated by this build's cell computer");
    }
    println!(
        "  results      {} ({} of {} cells complete for this configuration)",
        out.display(),
        r.done,
        r.cells
    );
    Ok(ExitCode::SUCCESS)
}

/// The command that resumes this run: the same, without --fresh.
fn resume_command(path: &Path, args: &RunArgs, shard: Shard) -> String {
    let mut cmd = format!("runner {}", path.display());
    if !shard.is_whole() {
        cmd += &format!(" --shard {shard}");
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
    cmd
}

/// The shard to run: `--shard`, else the cluster job's environment, else the whole grid.
fn select_shard(flag: Option<Shard>) -> Result<Shard, AnyError> {
    if let Some(s) = flag {
        return Ok(s);
    }
    Ok(Shard::from_env(|k| std::env::var(k).ok())?.unwrap_or_else(Shard::whole))
}

fn run_experiment(path: &Path, args: &RunArgs) -> Result<ExitCode, AnyError> {
    let shard = select_shard(args.shard)?;
    let mut exp = Experiment::load(path)?;
    let mut out = default_out(&exp, &args.out);
    if let Some(seed) = args.seed {
        exp.seed = seed;
        if args.out.is_none() {
            out = Path::new("results").join(format!("{}_seed{seed}", exp.name));
        }
    }
    let computer = cell_computer(&exp)?;
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = cancel.clone();
        ctrlc::set_handler(move || {
            if cancel.swap(true, Ordering::SeqCst) {
                eprintln!("\nsecond interrupt: exiting now (unfinished cells are not counted)");
                std::process::exit(130);
            }
            eprintln!(
                "\ninterrupt: no new cells start; finishing or abandoning the running ones \
                 (Ctrl-C again exits at once)"
            );
        })?;
    }
    let opts = RunOptions {
        jobs: args.jobs.map_or(exp.jobs, |j| j as usize),
        out,
        fresh: args.fresh,
        quiet: args.quiet,
        cancel,
        shard,
        allow_long_run: args.allow_long_run,
    };
    let (jobs, simulated_before, clock) = (
        opts.jobs,
        minidog::mujoco::steps_simulated(),
        std::time::Instant::now(),
    );
    let report = grid::run(&exp, computer.as_ref(), &opts)?;
    let (wall_s, simulated) = (
        clock.elapsed().as_secs_f64(),
        minidog::mujoco::steps_simulated() - simulated_before,
    );
    let diverged = report
        .problems
        .iter()
        .filter(|p| p.status == Status::Diverged)
        .count();
    let name = if report.shard.is_whole() {
        exp.name.clone()
    } else {
        format!("{}, shard {}", exp.name, report.shard)
    };
    // The simulated work of this run, on the same line (scripts read one summary line).
    let work = if report.computed > 0 {
        format!(
            " in {wall_s:.1} s, {:.2} M mj_step calls simulated, {:.0} per second per worker",
            simulated as f64 / 1e6,
            simulated as f64 / wall_s / jobs.max(1) as f64
        )
    } else {
        String::new()
    };
    println!(
        "{}: {} of {} cells ok, {} failed, {} diverged, {} not done ({} kept from earlier runs, \
         {} computed now{work}); results in {}",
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
    if !report.problems.is_empty() {
        let w = report
            .problems
            .iter()
            .map(|p| p.cell.key().len())
            .max()
            .unwrap_or(4)
            .max(4);
        println!("\n  {:<w$}  {:<8}  reason, file", "cell", "status");
        for p in &report.problems {
            // One row per cell: a multi-line reason (MuJoCo's) is joined.
            let reason: Vec<&str> = p
                .reason
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            println!(
                "  {:<w$}  {:<8}  {}, {}",
                p.cell.key(),
                p.status.name(),
                reason.join("; "),
                p.file.display()
            );
        }
    }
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
    // A shard leaves the report to `runner merge` (the array's dependent job): shards that
    // finish at different times would otherwise race to write it.
    let mut report_failed = false;
    if !report.interrupted
        && report.shard.is_whole()
        && let Err(e) = write_report(&report.out)
    {
        eprintln!("error: report: {e}");
        report_failed = true;
    }
    if report.interrupted {
        eprintln!(
            "interrupted: {} of {} cells not done; resume with: {}",
            report.missing,
            report.total,
            resume_command(path, args, report.shard)
        );
        return Ok(ExitCode::from(130));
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

fn print_report_written(dir: &Path, written: &minidog::report::Written) {
    println!(
        "report: {} ({} files)",
        dir.join("report.md").display(),
        written.files.len()
    );
    if let Some(why) = &written.plots_skipped {
        println!("report: plots skipped: {why}");
    }
}

fn run_report(args: &ReportArgs) -> Result<(), AnyError> {
    let written = minidog::report::write_with_seed_runs(&args.results, &args.seed_runs)?;
    print_report_written(&args.results, &written);
    Ok(())
}

fn run_merge(args: &MergeArgs) -> Result<ExitCode, AnyError> {
    let r = merge::merge(&args.dirs, &args.out)?;
    for (path, why) in &r.ignored {
        eprintln!("warning: ignored {}: {why}", path.display());
    }
    println!(
        "{}: {} of {} cells ok, {} failed, {} diverged, {} missing ({} records copied from {} \
         folders); results in {}",
        r.experiment,
        r.ok,
        r.total,
        r.failed,
        r.diverged,
        r.missing.len(),
        r.copied,
        args.dirs.len(),
        r.out.display()
    );
    if !r.missing.is_empty() {
        let keys: Vec<String> = r.missing.iter().map(|c| c.key()).collect();
        println!("\n  missing cells: {}", keys.join(", "));
    }
    write_report(&r.out)?;
    Ok(
        if r.missing.is_empty() && r.failed == 0 && r.diverged == 0 {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        },
    )
}

/// Writes the report of a results folder of the paper's cells (the last step of a grid run
/// and of `runner merge`); other cell computers (the test fake) have no report.
fn write_report(dir: &Path) -> Result<(), AnyError> {
    let meta: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("experiment.json"))?)?;
    if !meta["computer"]
        .as_str()
        .is_some_and(|c| c.starts_with("paper-cells"))
    {
        return Ok(());
    }
    let written = minidog::report::write(dir)?;
    print_report_written(dir, &written);
    Ok(())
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
        (Some(Command::Knockdown(args)), _) => done(run_knockdown(args)),
        (Some(Command::Gait(args)), _) => done(run_gait(args)),
        (Some(Command::Bench(b)), _) => done(run_bench(b)),
        (Some(Command::Search(args)), _) => done(run_search(args)),
        (Some(Command::Indices { json }), _) => done(run_indices(*json)),
        (Some(Command::Learn(args)), _) => done(run_learn(args)),
        (Some(Command::Check(args)), _) => run_check(args),
        (Some(Command::Report(args)), _) => done(run_report(args)),
        (Some(Command::Merge(args)), _) => run_merge(args),
        (None, Some(path)) => run_experiment(path, &cli.run),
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
