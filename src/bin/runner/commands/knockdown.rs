//! `runner knockdown`: many knockdown trials, the resting-posture histogram. A trial whose
//! simulation diverges (seen on 30° slopes) is counted in its own row, `Diverged`, and the
//! others go on, as in the grid.

use clap::Args;
use minidog::experiment::schedule;
use minidog::paper::cost::{self, Clock};
use minidog::robot::Posture;
use minidog::robot::gait::GaitParams;
use minidog::robot::knockdown::{self, KnockdownParams};
use minidog::robot::servo::ServoParams;

use super::{AnyError, ModelArgs, SingleCellArgs, Timings, load};
use minidog::cell::PhaseSteps;

/// The histogram's row (and `counts` key) of the trials whose simulation diverged.
const DIVERGED: &str = "Diverged";

#[derive(Args)]
#[command(
    mut_arg("seed", |a| a.help("Base seed; trial i uses a seed derived from (seed, i)")),
    mut_arg("json", |a| a.help("Print one JSON object instead of a table")),
    mut_arg("allow_long_run", |a| a.help(
        "Start even if the trials are estimated to take more than two days"
    )),
)]
pub struct KnockdownArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Number of knockdown trials (a whole number; 1e4 is 10000).
    #[arg(long, default_value_t = 300, value_parser = whole_number)]
    trials: u64,
    #[command(flatten)]
    common: SingleCellArgs,
}

/// A whole number, also written as `1e4`.
fn whole_number(text: &str) -> Result<u64, String> {
    if let Ok(n) = text.parse::<u64>() {
        return Ok(n);
    }
    match text.parse::<f64>() {
        Ok(x) if x >= 0.0 && x.fract() == 0.0 && x < u64::MAX as f64 => Ok(x as u64),
        _ => Err(format!("'{text}' is not a whole number, 0 or more")),
    }
}

pub fn run(args: &KnockdownArgs) -> Result<(), AnyError> {
    let model = load(&args.model)?;
    let params = KnockdownParams::default();
    if !args.common.allow_long_run {
        let servo = ServoParams::default();
        let c = Clock::new(model.model.timestep(), servo.control_period_s);
        let steps = cost::knockdown_steps(args.trials, &params, c);
        let advice = format!("Lower --trials (now {})", args.trials);
        let threads = args.common.jobs.jobs as usize;
        schedule::guard_command("knockdown", steps, threads, &model, &advice)?;
    }
    let clock = std::time::Instant::now();
    let hist = args.common.jobs.install(|| {
        Ok(knockdown::histogram(
            &model,
            ServoParams::default(),
            &GaitParams::builtin(),
            &params,
            args.trials,
            args.common.seed,
        )?)
    })?;
    let timings = Timings {
        jobs: args.common.jobs.jobs,
        simulated: PhaseSteps {
            knockdown: hist.simulated_steps,
            ..PhaseSteps::default()
        },
        as_defined: PhaseSteps {
            knockdown: hist.as_defined_steps,
            ..PhaseSteps::default()
        },
        wall_s: vec![("knockdown", clock.elapsed().as_secs_f64())],
    };
    if args.common.json {
        // A diverged trial is a row of the histogram (the rows sum to `trials`), not an error.
        let counts: serde_json::Map<String, serde_json::Value> = Posture::ALL
            .iter()
            .map(|&p| (p.name().to_owned(), hist.count(p).into()))
            .chain([(DIVERGED.to_owned(), hist.diverged.into())])
            .collect();
        let out = serde_json::json!({
            "head": args.model.head.name(),
            "ground": args.model.ground.name(),
            "trials": args.trials,
            "seed": args.common.seed,
            "counts": counts,
            "diverged": hist.diverged,
            "unsettled": hist.unsettled,
            "timings": timings.json(),
        });
        outln!("{out}");
    } else {
        outln!(
            "knockdown: head {}, ground {}, {} trials, seed {}",
            args.model.head,
            args.model.ground,
            args.trials,
            args.common.seed
        );
        let toppled = hist.toppled().max(1) as f64;
        for p in Posture::ALL {
            let n = hist.count(p);
            let share = if p == Posture::Upright {
                String::new()
            } else {
                format!("  {:5.1}% of toppled", 100.0 * n as f64 / toppled)
            };
            outln!("  {:<8} {:>5}{share}", p.name(), n);
        }
        outln!(
            "  {DIVERGED:<8} {:>5}  (simulation diverged: never came to rest, not classified)",
            hist.diverged
        );
        outln!("{}", timings.line());
        if hist.unsettled > 0 {
            outln!(
                "  ({} trials had not come to rest when classified)",
                hist.unsettled
            );
        }
    }
    Ok(())
}
