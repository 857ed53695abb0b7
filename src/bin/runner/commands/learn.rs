//! `runner learn`: Q(λ) learning progress of one (vocabulary, head, ground).

use clap::Args;
use minidog::cell::{self, CellSettings, PhaseSteps};
use minidog::experiment::schedule;
use minidog::paper::cost;
use minidog::primitives::Vocabularies;
use minidog::robot::gait::GaitParams;
use minidog::robot::model::MjcfSource;

use super::{AnyError, ModelArgs, SingleCellArgs, Timings, find_vocabulary};

#[derive(Args)]
#[command(
    mut_arg("seed", |a| a.help(
        "Experiment seed (initial states, start bank and learner streams derive from it)"
    )),
    mut_arg("json", |a| a.help(
        "Print the learning result as JSON, with `timings`: mj_step calls per phase, simulated \
         and as defined, and wall seconds"
    )),
    mut_arg("allow_long_run", |a| a.help(
        "Start even if the learning is estimated to take more than two days"
    )),
)]
pub struct LearnArgs {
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
    #[command(flatten)]
    common: SingleCellArgs,
}

pub fn run(args: &LearnArgs) -> Result<(), AnyError> {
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
    if !args.common.allow_long_run {
        let p = cost::phase_steps(&cost::Inputs {
            head: args.model.head,
            flat: args.model.ground.is_flat(),
            primitives: vocabulary.primitives().len() as u64,
            dt: model.model.timestep(),
            settings: &settings,
            sharing: 1,
            logging: false,
            learning: Some(cost::Learning {
                seeds: args.seeds,
                episodes: args.episodes,
                eval_every: LearningParams::default().eval_every,
            }),
        });
        let steps = [p.knockdown, p.run_up, p.learning, p.evaluation];
        let steps = steps.iter().map(|&n| n as f64).sum();
        let advice = format!(
            "Lower --episodes (now {}) or --seeds (now {})",
            args.episodes, args.seeds
        );
        let threads = args.common.jobs.jobs as usize;
        schedule::guard_command("learn", steps, threads, &model, &advice)?;
    }
    let (knockdowns, (result, steps), walls) = args.common.jobs.install(|| {
        let clock = std::time::Instant::now();
        let prepared =
            cell::initial_states_and_bank(&model, &gait, &settings, args.common.seed, true)?;
        let knockdown_s = clock.elapsed().as_secs_f64();
        let bank = prepared.bank.as_ref().expect("asked for a bank");
        let task = cell::learning_task(
            vocabulary,
            &model,
            &gait,
            &settings,
            bank,
            &prepared.states,
            minidog::primitives::Stop::NEVER,
        );
        let params = LearningParams {
            seeds: args.seeds as usize,
            episodes: args.episodes as usize,
            seed: args.common.seed,
            ..LearningParams::default()
        };
        let cache =
            learning::observing_store(&params.state, learning::TransitionStore::DEFAULT_BUDGET);
        let learned = learning::learn_counted(&task, &params, vocabulary.name(), Some(&cache))?;
        let learn_s = clock.elapsed().as_secs_f64() - knockdown_s;
        let knockdowns = (prepared.as_defined, prepared.simulated);
        Ok((knockdowns, learned, [knockdown_s, learn_s]))
    })?;
    let mut timings = Timings {
        jobs: args.common.jobs.jobs,
        simulated: PhaseSteps::knockdowns(knockdowns.1),
        as_defined: PhaseSteps::knockdowns(knockdowns.0),
        wall_s: vec![("initial_states", walls[0]), ("learning", walls[1])],
    };
    timings.as_defined.learning = steps.training_as_defined;
    timings.as_defined.evaluation = steps.evaluation_as_defined;
    timings.simulated.learning = steps.training_simulated;
    timings.simulated.evaluation = steps.evaluation_simulated;
    if args.common.json {
        let mut value = serde_json::to_value(&result)?;
        value["timings"] = timings.json();
        outln!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(());
    }
    outln!(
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
    outln!(
        "  episodes to 100% greedy success, per seed: {}",
        reached.join(", ")
    );
    outln!(
        "  mean (never counts as episodes + 1): {:.1}",
        result.mean_episodes_to_full_success
    );
    outln!("  area under the success curve: {:.3}", result.auc);
    outln!("{}", timings.line());
    Ok(())
}
