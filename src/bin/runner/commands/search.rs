//! `runner search`: the full search for stand-up sequences in one cell.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use minidog::cell::{self, CellSettings, PhaseSteps, Prepared};
use minidog::experiment::schedule;
use minidog::ops::initial_export::InitialExport;
use minidog::paper::cost;
use minidog::primitives::{TransitionStore, Vocabularies};
use minidog::robot::gait::GaitParams;
use minidog::robot::initial::KnockdownSteps;
use minidog::robot::model::{MjcfSource, RobotModel};

use super::{AnyError, ModelArgs, SingleCellArgs, Timings, find_vocabulary, positive_seconds};

#[derive(Args)]
#[command(
    mut_arg("seed", |a| a.help("Experiment seed the initial states derive from")),
    mut_arg("json", |a| a.help(
        "Print the cell's JSON document, with `timings`: mj_step calls per phase, simulated and \
         as defined, and wall seconds"
    )),
    mut_arg("allow_long_run", |a| a.help(
        "Start even if the search is estimated to take more than two days"
    )),
)]
pub struct SearchArgs {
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
    #[command(flatten)]
    common: SingleCellArgs,
    /// Start from the initial states exported in this file (`runner initial --json --out
    /// FILE`) instead of knocking the robot down: each state's sha256 is checked, and its head,
    /// ground, model, servo and gait must be this search's. The result is the search's from
    /// the seed the file was made with.
    #[arg(
        long,
        value_name = "FILE",
        conflicts_with = "seed",
        display_order = SingleCellArgs::AFTER_SEED
    )]
    from: Option<PathBuf>,
    /// Skip the half-timestep replays of the solutions.
    #[arg(long, display_order = SingleCellArgs::AFTER_JOBS)]
    no_sensitivity: bool,
}

pub fn run(args: &SearchArgs) -> Result<(), AnyError> {
    let vocabularies = Vocabularies::builtin();
    let vocabulary = find_vocabulary(&vocabularies, &args.vocabulary)?;
    let settings = CellSettings {
        depth: args.depth as usize,
        hold_s: args.hold,
        sensitivity: !args.no_sensitivity,
        ..CellSettings::default()
    };
    let gait = GaitParams::builtin();
    let (model, half) = cell::load_models(
        &MjcfSource::builtin(),
        args.model.head,
        args.model.ground,
        settings.sensitivity,
    )?;
    if !args.common.allow_long_run {
        let inputs = |flat| cost::Inputs {
            head: args.model.head,
            flat,
            primitives: vocabulary.primitives().len() as u64,
            dt: model.model.timestep(),
            settings: &settings,
            sharing: 1,
            logging: false,
            learning: None,
        };
        // The search and its replays as on flat ground; the knockdown's trials on this one.
        let mut steps = cost::phase_steps(&inputs(true));
        let trials = cost::phase_steps(&inputs(args.model.ground.is_flat()));
        (steps.knockdown, steps.run_up) = match args.from {
            Some(_) => (0, 0),
            None => (trials.knockdown, trials.run_up),
        };
        let advice = format!(
            "Lower --depth (now {}) or --hold (now {})",
            args.depth,
            schedule::value_text(args.hold)
        );
        let threads = args.common.jobs.jobs as usize;
        schedule::guard_command("search", steps.total() as f64, threads, &model, &advice)?;
    }
    let activity = super::Activity::start(args.common.json);
    let (prepared, (doc, searched), walls) = args.common.jobs.install(|| {
        let clock = std::time::Instant::now();
        if args.from.is_none() {
            activity.phase("knockdown trials (initial states)");
        }
        let prepared = match &args.from {
            Some(path) => from_export(path, &model, &gait, &settings)?,
            None => {
                cell::initial_states_and_bank(&model, &gait, &settings, args.common.seed, false)?
            }
        };
        let knockdown_s = clock.elapsed().as_secs_f64();
        let searched = cell::search_cell(
            vocabulary,
            &model,
            half.as_ref(),
            &prepared.states,
            &cell::Simulation {
                gait: &gait,
                settings: &settings,
                store: &TransitionStore::default(),
                stop: minidog::primitives::Stop::NEVER,
            },
            |phase| activity.phase(phase),
        )?;
        let search_s = clock.elapsed().as_secs_f64() - knockdown_s;
        Ok((prepared, searched, [knockdown_s, search_s]))
    })?;
    drop(activity);
    let mut timings = Timings {
        jobs: args.common.jobs.jobs,
        simulated: searched,
        as_defined: doc.steps,
        wall_s: vec![("initial_states", walls[0]), ("search", walls[1])],
    };
    timings
        .as_defined
        .add(&PhaseSteps::knockdowns(prepared.as_defined));
    timings
        .simulated
        .add(&PhaseSteps::knockdowns(prepared.simulated));
    if args.common.json {
        let mut value = serde_json::to_value(&doc)?;
        value["steps"] = serde_json::to_value(timings.as_defined)?;
        value["timings"] = timings.json();
        outln!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    outln!(
        "search: vocabulary {}, head {}, ground {}, depth {}, hold {} s",
        doc.vocabulary,
        doc.head,
        doc.ground,
        args.depth,
        args.hold
    );
    outln!("  Flx {:.3}  Co {:.3}  BDI {:.2}", doc.flx, doc.co, doc.bdi);
    for (posture, p) in &doc.initial_positions {
        if !p.reachable {
            outln!("  {posture:<6} not reachable by this head on this ground (no initial state)");
            continue;
        }
        let dt = p
            .dt_stable
            .map(|t| format!(", {}/{} keep it at half dt", t.succeeded, t.tried))
            .unwrap_or_default();
        outln!(
            "  {posture:<6} {} solutions of {} sequences tried{dt}",
            p.solutions.len(),
            p.tried
        );
        for s in &p.solutions {
            outln!("           {}", s.join(" → "));
        }
    }
    if let Some(share) = doc.dt_stable_share {
        outln!("  dt_stable_share {share:.3}");
    }
    outln!("{}", timings.line());
    Ok(())
}

/// The initial states of an export (`--from`), checked against this search's model, servo and
/// gait, as [`cell::initial_states_and_bank`] would give them: the knockdown's steps as defined
/// are the export's, none simulated. Errors name the file (and the class, for a state).
fn from_export(
    path: &Path,
    model: &Arc<RobotModel>,
    gait: &GaitParams,
    settings: &CellSettings,
) -> Result<Prepared, super::SendError> {
    let named = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let text =
        minidog::files::read_text(path, minidog::files::TEXT_LIMIT).map_err(|e| named(&e))?;
    let export = InitialExport::from_json(&text).map_err(|e| named(&e))?;
    export
        .check_for(model, &settings.servo, gait)
        .map_err(|e| named(&e))?;
    let states = export.initial_states(model).map_err(|e| named(&e))?;
    Ok(Prepared {
        states,
        bank: None,
        as_defined: export.knockdown_steps(),
        simulated: KnockdownSteps::default(),
    })
}
