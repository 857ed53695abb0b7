//! `runner`: the command line. Parses arguments, calls the library, prints results.

use std::process::ExitCode;
use std::sync::Arc;

use clap::{Args, Parser, Subcommand};
use minidog::bench;
use minidog::cell::{self, CellSettings};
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
    /// An experiment file (YAML) to run: the grid runner arrives with the [Runner] issue.
    experiment: Option<std::path::PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Knock the running robot over many times and print the resting-posture histogram.
    Knockdown(KnockdownArgs),
    /// Run the gait and report distance, speed and whether the robot fell.
    Gait(GaitArgs),
    /// Full search for stand-up sequences in one (vocabulary, head, ground) cell.
    Search(SearchArgs),
    /// Print Co and Flx of every vocabulary and primitive.
    Indices {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Benchmarks that print ratios measured in one run.
    #[command(subcommand)]
    Bench(BenchCommand),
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

#[derive(Subcommand)]
enum BenchCommand {
    /// The prefix-tree search against naive replay of every sequence.
    Search {
        #[arg(long, default_value = "V5")]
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

fn run_search(args: &SearchArgs) -> Result<(), AnyError> {
    let vocabularies = Vocabularies::builtin();
    let vocabulary = vocabularies.get(&args.vocabulary).ok_or_else(|| {
        let valid: Vec<&str> = vocabularies.all().iter().map(|v| v.name()).collect();
        format!(
            "unknown vocabulary '{}'; valid vocabularies: {}",
            args.vocabulary,
            valid.join(", ")
        )
    })?;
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
        BenchCommand::Search {
            vocabulary,
            head,
            depth,
            json,
        } => {
            let b = bench::search(vocabulary, *head, *depth as usize)?;
            if *json {
                println!("{}", serde_json::to_string(&b)?);
            } else {
                println!(
                    "bench search: {} on the {} head, flat, depth {}",
                    b.vocabulary, b.head, b.depth
                );
                println!(
                    "  mj_step calls  tree {}  naive {}  ratio {:.3} (target <= 0.4)",
                    b.tree_steps, b.naive_steps, b.step_ratio
                );
                println!("  wall time ratio {:.3}", b.wall_ratio);
                println!("  identical solutions {}", b.identical);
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
    let result = match (&cli.command, &cli.experiment) {
        (Some(Command::Knockdown(args)), _) => run_knockdown(args),
        (Some(Command::Gait(args)), _) => run_gait(args),
        (Some(Command::Bench(b)), _) => run_bench(b),
        (Some(Command::Search(args)), _) => run_search(args),
        (Some(Command::Indices { json }), _) => run_indices(*json),
        (None, Some(path)) => Err(format!(
            "{}: running experiment files is not implemented yet (it arrives with the [Runner] issue); \
             use the subcommands (runner --help)",
            path.display()
        )
        .into()),
        (None, None) => Err("no command given; see `runner --help`".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
