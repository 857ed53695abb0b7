//! `runner gait`: run the gait; distance, speed, whether the robot fell.

use clap::Args;
use minidog::experiment::schedule;
use minidog::paper::cost::{self, Clock};
use minidog::robot::Robot;
use minidog::robot::gait::{self, GaitParams};
use minidog::robot::servo::ServoParams;

use super::{AnyError, ModelArgs, load, positive_seconds};

#[derive(Args)]
pub struct GaitArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Running time, s.
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true, value_parser = positive_seconds)]
    seconds: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Start even if the run is estimated to take more than two days.
    #[arg(long)]
    allow_long_run: bool,
}

pub fn run(args: &GaitArgs) -> Result<(), AnyError> {
    let model = load(&args.model)?;
    let servo = ServoParams::default();
    if !args.allow_long_run {
        let c = Clock::new(model.model.timestep(), servo.control_period_s);
        let advice = format!(
            "Lower --seconds (now {})",
            schedule::value_text(args.seconds)
        );
        let steps = cost::gait_steps(args.seconds, c);
        schedule::guard_command("gait", steps, 1, &model, &advice)?;
    }
    let mut robot = Robot::new(model, servo)?;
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
        outln!("{out}");
    } else {
        outln!(
            "gait: head {}, ground {}, {} s",
            args.model.head,
            args.model.ground,
            args.seconds
        );
        outln!("  distance  {:.3} m", report.distance_m);
        outln!(
            "  speed     {:.3} m/s = {:.2} body lengths/s",
            report.speed_mps,
            report.body_lengths_per_s
        );
        match report.fell_at_s {
            Some(t) => outln!("  fell      yes, at {t:.2} s"),
            None => outln!("  fell      no"),
        }
    }
    Ok(())
}
