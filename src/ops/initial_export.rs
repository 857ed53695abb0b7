//! Exported initial states (`runner initial`, docs/search.md "Exported initial states"): the
//! canonical initial state of every fallen class of one (head, ground), exactly as the grid and
//! `runner search` compute them, with the knockdown trial that made each (its seed and every
//! push), its outcome and the full simulation state, every float as the 16 hex digits of its
//! bits. Another tool can start from these states without re-implementing the seeded knockdown;
//! `runner search --from` starts the search from them instead of knocking the robot down.
//!
//! This module is the format and its conversions only: reading and writing files is the CLI's.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::cell::{self, CellSettings};
use crate::experiment::{Experiment, ModelCache, config_hash};
use crate::mujoco;
use crate::paper::PaperCells;
use crate::robot::gait::GaitParams;
use crate::robot::initial::{InitialState, KnockdownSteps, trials_scanned};
use crate::robot::knockdown::{
    KnockdownOutcome, KnockdownParams, KnockdownPhase, Push, knock_down_observed, trial_seed,
};
use crate::robot::model::RobotModel;
use crate::robot::servo::ServoParams;
use crate::robot::sim::{RobotSnapshot, SnapshotRecord};
use crate::robot::{Ground, Head, MotorTargets, Posture, Robot};

/// The `format` of every export.
pub const FORMAT: &str = "minidog-initial-states";
/// The version of the layout below; a reader refuses any other.
pub const FORMAT_VERSION: u32 = 1;

/// How `sha256` is computed, written into every export so that the file explains itself.
pub const DIGEST_RULE: &str = "sha256 over the 64-bit words, in this order, of state.integration, \
     state.servo_target, state.servo_setpoint, state.ticks, state.recent_speeds (slot by slot, \
     linear then angular), state.recent_next, state.recent_len; each word as 8 bytes \
     little-endian; a hex string is the word of a float (its IEEE-754 bits), an integer is its \
     own word";

/// An `f64` written as the 16 lower-case hex digits of its bits (`f64::to_bits`), e.g. 1.0 is
/// `"3ff0000000000000"`: exact, including −0.0 and the last bit.
#[derive(Debug, Clone, Copy)]
pub struct HexF64(pub f64);

impl PartialEq for HexF64 {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_bits() == other.0.to_bits()
    }
}

impl fmt::Display for HexF64 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:016x}", self.0.to_bits())
    }
}

impl std::str::FromStr for HexF64 {
    type Err = String;
    fn from_str(s: &str) -> Result<HexF64, String> {
        if s.len() != 16 || !s.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(format!(
                "'{s}' is not the 16 hex digits of a float's bits (e.g. \"3ff0000000000000\" = 1.0)"
            ));
        }
        let bits = u64::from_str_radix(s, 16).map_err(|e| format!("'{s}': {e}"))?;
        Ok(HexF64(f64::from_bits(bits)))
    }
}

impl Serialize for HexF64 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for HexF64 {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<HexF64, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

fn hex<const N: usize>(values: [f64; N]) -> [HexF64; N] {
    values.map(HexF64)
}

fn unhex<const N: usize>(values: [HexF64; N]) -> [f64; N] {
    values.map(|h| h.0)
}

/// One whole export: a (head, ground)'s canonical initial states and how they were made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialExport {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`FORMAT_VERSION`].
    pub format_version: u32,
    /// MuJoCo that simulated the states (`mj_versionString`).
    pub mujoco_version: String,
    pub head: Head,
    pub ground: Ground,
    /// The experiment seed (`runner search --seed`, an experiment file's `seed`).
    pub seed: u64,
    /// The base seed of this (head, ground)'s knockdown trials, `cell::initial_seed(seed, head,
    /// ground)`; trial i pushes with `trial_seed(initial_seed, i)`.
    pub initial_seed: u64,
    /// Most trials scanned for a class (`CellSettings::initial_trials`).
    pub initial_trials: u64,
    /// Trials the scan looked at: up to the one that completed the set of fallen classes, or
    /// all `initial_trials` if a class was never reached.
    pub trials_scanned: u64,
    /// mj_step calls of the scanned trials, each simulated alone from the start (as defined,
    /// as `runner search` counts its initial states; docs/performance.md).
    pub knockdown_steps: StepCounts,
    pub parameters: Parameters,
    pub model: ModelInfo,
    /// The experiment file the settings came from, if one did (`runner initial --experiment`).
    pub experiment: Option<ExperimentInfo>,
    /// The segments of `state.integration`, in MuJoCo's order (`mjtState` bits, ascending).
    pub integration_layout: Vec<Segment>,
    /// How every class's `sha256` is computed ([`DIGEST_RULE`]).
    pub digest_rule: String,
    /// Per reached fallen class, its canonical initial state.
    pub classes: BTreeMap<Posture, ClassExport>,
    /// The fallen classes no trial within `trials_scanned` came to rest in: unreachable for this
    /// head on this ground, as the search reports them.
    pub unreached: Vec<Posture>,
}

/// mj_step calls of knockdown trials ([`KnockdownSteps`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepCounts {
    /// Settling and the gait up to each trial's first push.
    pub run_up: u64,
    /// From the first push until the trial came to rest.
    pub trials: u64,
}

/// The parameters the states were made with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameters {
    pub knockdown: KnockdownParams,
    pub gait: GaitParams,
    pub servo: ServoParams,
}

/// The compiled model the states belong to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelInfo {
    /// sha256 of the compiled model as MuJoCo's binary MJB (`mj_saveModel`): MJCF, head,
    /// ground and physics overrides (timestep, friction, ...) all in one fingerprint.
    pub mjb_sha256: String,
    /// Physics timestep, s.
    pub timestep: HexF64,
    #[serde(default)]
    pub timestep_decimal: f64,
    /// Physics steps per control tick (the control period is `parameters.servo`).
    pub steps_per_tick: usize,
    pub nq: usize,
    pub nv: usize,
    pub nu: usize,
    pub na: usize,
    pub nbody: usize,
    /// `mj_stateSize(m, mjSTATE_INTEGRATION)`: the length of `state.integration`.
    pub state_size: usize,
}

/// Where the settings came from when an experiment file supplied them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentInfo {
    /// The file as given on the command line.
    pub file: String,
    pub name: String,
    /// The experiment's config hash (as in its results folder's `experiment.json`).
    pub config_hash: String,
}

/// One segment of the integration state: `size` values from `offset`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    pub name: String,
    pub offset: usize,
    pub size: usize,
}

/// One class's canonical initial state and the trial that made it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassExport {
    /// Index of the knockdown trial (the lowest that came to rest in this class).
    pub trial: u64,
    /// Its seed, `trial_seed(initial_seed, trial)`: the ChaCha8 stream its pushes were drawn from.
    pub trial_seed: u64,
    /// Every push applied, in order (the outcome keeps only the last).
    pub pushes: Vec<PushExport>,
    pub outcome: OutcomeExport,
    pub state: StateExport,
    /// [`RobotSnapshot::digest`] of the state ([`DIGEST_RULE`]).
    pub sha256: String,
}

/// One push as applied to the head's centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PushExport {
    /// Gait time at which the push began, s (the gait starts after 0.5 s of settling).
    pub at_s: HexF64,
    #[serde(default)]
    pub at_s_decimal: f64,
    pub magnitude_n: HexF64,
    #[serde(default)]
    pub magnitude_n_decimal: f64,
    /// In the robot's heading frame: 0° forward, 90° to the left.
    pub azimuth_deg: HexF64,
    #[serde(default)]
    pub azimuth_deg_decimal: f64,
    /// Above the ground plane (negative: downwards).
    pub elevation_deg: HexF64,
    #[serde(default)]
    pub elevation_deg_decimal: f64,
    /// The force in world coordinates, N, applied for `push_duration_s`.
    pub force: [HexF64; 3],
    #[serde(default)]
    pub force_decimal: [f64; 3],
}

impl PushExport {
    fn new(p: &Push) -> PushExport {
        PushExport {
            at_s: HexF64(p.at_s),
            at_s_decimal: p.at_s,
            magnitude_n: HexF64(p.magnitude_n),
            magnitude_n_decimal: p.magnitude_n,
            azimuth_deg: HexF64(p.azimuth_deg),
            azimuth_deg_decimal: p.azimuth_deg,
            elevation_deg: HexF64(p.elevation_deg),
            elevation_deg_decimal: p.elevation_deg,
            force: hex(p.force),
            force_decimal: p.force,
        }
    }

    fn push(&self) -> Push {
        Push {
            at_s: self.at_s.0,
            magnitude_n: self.magnitude_n.0,
            azimuth_deg: self.azimuth_deg.0,
            elevation_deg: self.elevation_deg.0,
            force: unhex(self.force),
        }
    }
}

/// Where the trial came to rest ([`KnockdownOutcome`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutcomeExport {
    pub posture: Posture,
    /// The ground normal in the torso frame, from which the posture was classified.
    pub normal_in_torso: [HexF64; 3],
    #[serde(default)]
    pub normal_in_torso_decimal: [f64; 3],
    /// The robot came to rest within `max_settle_s`.
    pub settled: bool,
    /// The targets the motors hold at rest, rad, in motor order (front left, front right, hind
    /// left, hind right, bend, twist); a stand-up sequence starts from them.
    pub held_targets: [HexF64; 6],
    #[serde(default)]
    pub held_targets_decimal: [f64; 6],
    /// Pushes applied (the length of `pushes`).
    pub pushes: u32,
    /// Control ticks before the first push (step accounting only).
    pub run_up_ticks: u64,
}

/// The full state ([`SnapshotRecord`]): restores bitwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateExport {
    /// `mj_getState(m, d, state, mjSTATE_INTEGRATION)`, laid out as `integration_layout` says.
    pub integration: Vec<HexF64>,
    #[serde(default)]
    pub integration_decimal: Vec<f64>,
    /// Commanded servo targets, rad, in motor order.
    pub servo_target: [HexF64; 6],
    #[serde(default)]
    pub servo_target_decimal: [f64; 6],
    /// The slew-limited setpoints moving towards them, rad.
    pub servo_setpoint: [HexF64; 6],
    #[serde(default)]
    pub servo_setpoint_decimal: [f64; 6],
    /// Control ticks since the robot was created.
    pub ticks: u64,
    /// The stand judgement's motion history, a ring of root speeds (linear m/s, angular rad/s)
    /// per control tick, in slot order.
    pub recent_speeds: Vec<[HexF64; 2]>,
    #[serde(default)]
    pub recent_speeds_decimal: Vec<[f64; 2]>,
    /// The ring slot written next.
    pub recent_next: usize,
    /// Ticks the ring holds.
    pub recent_len: usize,
}

impl StateExport {
    pub fn new(r: &SnapshotRecord) -> StateExport {
        StateExport {
            integration: r.integration.iter().copied().map(HexF64).collect(),
            integration_decimal: r.integration.clone(),
            servo_target: hex(r.servo_target),
            servo_target_decimal: r.servo_target,
            servo_setpoint: hex(r.servo_setpoint),
            servo_setpoint_decimal: r.servo_setpoint,
            ticks: r.ticks,
            recent_speeds: r.recent_speeds.iter().map(|&s| hex(s)).collect(),
            recent_speeds_decimal: r.recent_speeds.clone(),
            recent_next: r.recent_next,
            recent_len: r.recent_len,
        }
    }

    /// The record the hex strings describe (the decimals are not read).
    pub fn record(&self) -> SnapshotRecord {
        SnapshotRecord {
            integration: self.integration.iter().map(|h| h.0).collect(),
            servo_target: unhex(self.servo_target),
            servo_setpoint: unhex(self.servo_setpoint),
            ticks: self.ticks,
            recent_speeds: self.recent_speeds.iter().map(|&s| unhex(s)).collect(),
            recent_next: self.recent_next,
            recent_len: self.recent_len,
        }
    }
}

/// What went wrong making, reading or using an export.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    Simulation(#[from] mujoco::Error),
    /// Not an export of this format and version, or not valid JSON of its shape.
    #[error("{0}")]
    Format(String),
    /// The export does not fit the model or settings it is used with.
    #[error("{0}")]
    Mismatch(String),
    /// One class's entry is damaged or inconsistent.
    #[error("class {class}: {message}")]
    Class { class: Posture, message: String },
}

/// The segments of a model's integration state, in `mjtState` order, or an error if the state
/// holds parts whose sizes this crate cannot name (the robot has no equality constraints, mocap
/// bodies, user data, history buffers or plugins: their sizes are checked to be 0 through
/// `mj_stateSize`).
pub fn integration_layout(model: &RobotModel) -> Result<Vec<Segment>, ExportError> {
    let m = &model.model;
    let (nq, nv, nu, na, nbody) = (m.nq(), m.nv(), m.nu(), m.na(), m.nbody());
    let sizes = [
        ("time", 1),
        ("qpos", nq),
        ("qvel", nv),
        ("act", na),
        ("history", 0),
        ("warmstart", nv),
        ("ctrl", nu),
        ("qfrc_applied", nv),
        ("xfrc_applied", 6 * nbody),
        ("eq_active", 0),
        ("mocap_pos", 0),
        ("mocap_quat", 0),
        ("userdata", 0),
        ("plugin", 0),
    ];
    let known: usize = sizes.iter().map(|(_, n)| n).sum();
    if known != m.state_size() {
        return Err(ExportError::Mismatch(format!(
            "the integration state has {} values, {known} of them named (time, qpos, qvel, act, \
             warmstart, ctrl, qfrc_applied, xfrc_applied); the model has history, equality, \
             mocap, user data or plugin state this crate cannot size",
            m.state_size()
        )));
    }
    let mut offset = 0;
    Ok(sizes
        .iter()
        .map(|&(name, size)| {
            let s = Segment {
                name: name.into(),
                offset,
                size,
            };
            offset += size;
            s
        })
        .collect())
}

/// sha256 of the model compiled as MJB, hex.
pub fn model_sha256(model: &RobotModel) -> String {
    let mut h = Sha256::new();
    h.update(model.model.to_mjb());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// The export of `model`'s canonical initial states for `experiment_seed`, computed exactly as
/// the grid and `runner search` compute them ([`cell::initial_states_and_bank`]): the states are
/// those a search of this (head, ground) starts from with these settings and seed. Trials run on
/// the current rayon pool; the export does not depend on it. Each canonical trial is run once
/// more from the start and observed, to list its pushes; its end state must be the canonical
/// one bit for bit.
pub fn export(
    model: &Arc<RobotModel>,
    gait: &GaitParams,
    settings: &CellSettings,
    experiment_seed: u64,
) -> Result<InitialExport, ExportError> {
    let prepared = cell::initial_states_and_bank(model, gait, settings, experiment_seed, false)?;
    export_prepared(model, gait, settings, experiment_seed, &prepared)
}

/// [`export`] of states already computed by [`cell::initial_states_and_bank`] with these
/// arguments (its start bank, if any, is not exported; the knockdown steps are those of
/// `prepared`).
pub fn export_prepared(
    model: &Arc<RobotModel>,
    gait: &GaitParams,
    settings: &CellSettings,
    experiment_seed: u64,
    prepared: &cell::Prepared,
) -> Result<InitialExport, ExportError> {
    let seed = cell::initial_seed(experiment_seed, model.head, model.ground);
    let mut classes = BTreeMap::new();
    for (&posture, state) in &prepared.states {
        let trial_seed = trial_seed(seed, state.trial);
        let pushes =
            observed_pushes(model, gait, settings, trial_seed, state).map_err(|message| {
                ExportError::Class {
                    class: posture,
                    message,
                }
            })?;
        let o = &state.outcome;
        classes.insert(
            posture,
            ClassExport {
                trial: state.trial,
                trial_seed,
                pushes: pushes.iter().map(PushExport::new).collect(),
                outcome: OutcomeExport {
                    posture: o.posture,
                    normal_in_torso: hex(o.normal_in_torso),
                    normal_in_torso_decimal: o.normal_in_torso,
                    settled: o.settled,
                    held_targets: hex(o.held_targets),
                    held_targets_decimal: o.held_targets,
                    pushes: o.pushes,
                    run_up_ticks: o.run_up_ticks,
                },
                state: StateExport::new(&state.state.record()),
                sha256: state.state.digest(),
            },
        );
    }
    let robot = Robot::new(model.clone(), settings.servo)?;
    let m = &model.model;
    Ok(InitialExport {
        format: FORMAT.into(),
        format_version: FORMAT_VERSION,
        mujoco_version: mujoco::version_string(),
        head: model.head,
        ground: model.ground,
        seed: experiment_seed,
        initial_seed: seed,
        initial_trials: settings.initial_trials,
        trials_scanned: trials_scanned(&prepared.states, settings.initial_trials),
        knockdown_steps: StepCounts {
            run_up: prepared.as_defined.run_up,
            trials: prepared.as_defined.trials,
        },
        parameters: Parameters {
            knockdown: settings.knockdown,
            gait: *gait,
            servo: settings.servo,
        },
        model: ModelInfo {
            mjb_sha256: model_sha256(model),
            timestep: HexF64(m.timestep()),
            timestep_decimal: m.timestep(),
            steps_per_tick: robot.steps_per_tick(),
            nq: m.nq(),
            nv: m.nv(),
            nu: m.nu(),
            na: m.na(),
            nbody: m.nbody(),
            state_size: m.state_size(),
        },
        experiment: None,
        integration_layout: integration_layout(model)?,
        digest_rule: DIGEST_RULE.into(),
        unreached: Posture::FALLEN
            .into_iter()
            .filter(|p| !prepared.states.contains_key(p))
            .collect(),
        classes,
    })
}

/// [`export`] with an experiment file's settings, as its grid computes the states: the model
/// from its MJCF with its physics overrides (the grid's [`ModelCache`]; the (head, ground) must
/// be in its grid), its gait, its servo and knockdown parameters (the paper cells' settings)
/// and its seed, unless `seed` replaces it. The export names the file and its config hash.
pub fn export_for_experiment(
    exp: &Experiment,
    head: Head,
    ground: Ground,
    seed: Option<u64>,
) -> Result<InitialExport, ExportError> {
    let cells = PaperCells::new(exp).map_err(ExportError::Mismatch)?;
    let models = ModelCache::for_experiment(exp);
    let model = models
        .get(head, ground)
        .map_err(|e| ExportError::Mismatch(format!("{}: {e}", exp.file.display())))?;
    let mut out = export(
        &model,
        &exp.gait,
        cells.settings(),
        seed.unwrap_or(exp.seed),
    )?;
    out.experiment = Some(ExperimentInfo {
        file: exp.file.display().to_string(),
        name: exp.name.clone(),
        config_hash: config_hash(exp, &models, &cells),
    });
    Ok(out)
}

/// Runs the trial of `state` once more from the start, observed, and returns every push it
/// applied; an error if the re-run does not end bitwise in `state`, or its pushes do not match
/// the seeded draws and the outcome's last push.
fn observed_pushes(
    model: &Arc<RobotModel>,
    gait: &GaitParams,
    settings: &CellSettings,
    trial_seed: u64,
    state: &InitialState,
) -> Result<Vec<Push>, String> {
    let params = &settings.knockdown;
    let mut robot = Robot::new(model.clone(), settings.servo).map_err(|e| e.to_string())?;
    // (gait time at the push's first tick, world force) per push, in order. The gait's time
    // zero is the end of the spawn ticks; a push's time is read before its first tick, which
    // is the end of the tick observed before it.
    let mut seen: Vec<(f64, [f64; 3])> = Vec::new();
    let mut gait_start = robot.time();
    let mut before = robot.time();
    let mut pushing: Option<[f64; 3]> = None;
    let outcome = knock_down_observed(&mut robot, gait, params, trial_seed, |r, tick| {
        let now = match tick.phase {
            KnockdownPhase::Pushed { force } => Some(force),
            KnockdownPhase::Spawn => {
                gait_start = r.time();
                None
            }
            _ => None,
        };
        if let Some(force) = now
            && pushing != now
        {
            seen.push((before - gait_start, force));
        }
        pushing = now;
        before = r.time();
    })
    .map_err(|e| format!("re-running trial with seed {trial_seed}: {e}"))?;
    let end = robot.snapshot().digest();
    let canonical = state.state.digest();
    if end != canonical {
        return Err(format!(
            "trial with seed {trial_seed} re-run from the start ends in state {end}, the \
             canonical state is {canonical}"
        ));
    }
    // The direction and magnitude come from the trial's draws (`KnockdownParams::draw`, one per
    // attempt; an attempt whose robot falls before the push applies none): each push is the next
    // draw whose magnitude and elevation it shows.
    let mut rng = ChaCha8Rng::seed_from_u64(trial_seed);
    let normal = model.ground.normal();
    let mut pushes = Vec::with_capacity(seen.len());
    let most_draws = 64 * (params.max_pushes as usize + 1);
    let mut draws = 0;
    for (at_s, force) in seen {
        let f = nalgebra::Vector3::from(force);
        let push = loop {
            if draws == most_draws {
                return Err(format!(
                    "no draw of seed {trial_seed} matches the push at {at_s} s (world force \
                     ({}, {}, {}) N)",
                    force[0], force[1], force[2]
                ));
            }
            draws += 1;
            let plan = params.draw(&mut rng);
            let magnitude_fits =
                (f.norm() - plan.magnitude_n).abs() <= 1e-9 * plan.magnitude_n.max(1.0);
            let elevation = (f.dot(&normal) / f.norm()).clamp(-1.0, 1.0).asin();
            if magnitude_fits && (elevation - plan.elevation_deg.to_radians()).abs() <= 1e-6 {
                break Push {
                    at_s,
                    magnitude_n: plan.magnitude_n,
                    azimuth_deg: plan.azimuth_deg,
                    elevation_deg: plan.elevation_deg,
                    force,
                };
            }
        };
        pushes.push(push);
    }
    let same = |a: &Push, b: &Push| PushExport::new(a) == PushExport::new(b);
    let last_fits = match (pushes.last(), &outcome.push) {
        (Some(a), Some(b)) => same(a, b),
        (None, None) => true,
        _ => false,
    };
    if pushes.len() != outcome.pushes as usize || !last_fits {
        return Err(format!(
            "trial with seed {trial_seed}: observed {} pushes, the last {}; the outcome has {} \
             pushes, the last {}",
            pushes.len(),
            describe(pushes.last()),
            outcome.pushes,
            describe(outcome.push.as_ref())
        ));
    }
    Ok(pushes)
}

/// A push in words, or "none".
fn describe(push: Option<&Push>) -> String {
    push.map_or_else(|| "none".to_owned(), Push::to_string)
}

impl InitialExport {
    /// The export as pretty JSON (the one format).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("an export serialises")
    }

    /// Parses an export, checking its format and version first (so a file of another version
    /// says so rather than failing on a field).
    pub fn from_json(text: &str) -> Result<InitialExport, ExportError> {
        #[derive(Deserialize)]
        struct Header {
            format: Option<String>,
            format_version: Option<u32>,
        }
        let header: Header = serde_json::from_str(text).map_err(|e| {
            ExportError::Format(format!("not JSON of an initial-state export: {e}"))
        })?;
        if header.format.as_deref() != Some(FORMAT) || header.format_version != Some(FORMAT_VERSION)
        {
            return Err(ExportError::Format(format!(
                "format {:?} version {}; this runner reads \"{FORMAT}\" version {FORMAT_VERSION} \
                 (made by `runner initial --json`)",
                header.format.unwrap_or_default(),
                header
                    .format_version
                    .map_or_else(|| "none".to_owned(), |v| v.to_string())
            )));
        }
        let export: InitialExport =
            serde_json::from_str(text).map_err(|e| ExportError::Format(e.to_string()))?;
        export.check_classes()?;
        Ok(export)
    }

    /// Every fallen class is either exported or listed as unreached, never both nor neither,
    /// and only a scan of every trial can leave a class unreached: an export with classes
    /// removed (an emptied `classes` would read as "not reachable" for every class) is refused.
    fn check_classes(&self) -> Result<(), ExportError> {
        let bad = |what: String| Err(ExportError::Format(what));
        if let Some(c) = self.classes.keys().find(|c| !Posture::FALLEN.contains(c)) {
            return bad(format!("classes holds {c}, which is not a fallen class"));
        }
        for class in Posture::FALLEN {
            let exported = self.classes.contains_key(&class);
            let unreached = self.unreached.contains(&class);
            if exported && unreached {
                return bad(format!(
                    "{class} is both exported (classes) and listed as unreached"
                ));
            }
            if !exported && !unreached {
                return bad(format!(
                    "{class} is neither exported (classes) nor listed as unreached: the file \
                     lacks states it should carry (edited or cut?); export it again with \
                     `runner initial --json`"
                ));
            }
        }
        if !self.unreached.is_empty() && self.trials_scanned != self.initial_trials {
            return bad(format!(
                "{} listed as unreached after {} of {} trials: only a scan of every trial can \
                 leave a class unreached",
                self.unreached
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                self.trials_scanned,
                self.initial_trials
            ));
        }
        Ok(())
    }

    /// Refuses an export whose states do not belong to a search of `model` with this servo
    /// and gait: another MuJoCo, head, ground or compiled model (MJCF, physics overrides), or
    /// other servo or gait parameters (the search executes and judges with them). The knockdown
    /// parameters and seed that made the states may differ: they only chose the states.
    pub fn check_for(
        &self,
        model: &RobotModel,
        servo: &ServoParams,
        gait: &GaitParams,
    ) -> Result<(), ExportError> {
        let mismatch = |what: String| Err(ExportError::Mismatch(what));
        let version = mujoco::version_string();
        if self.mujoco_version != version {
            return mismatch(format!(
                "the states were simulated with MuJoCo {}, this runner uses {version}",
                self.mujoco_version
            ));
        }
        if self.head != model.head || self.ground.name() != model.ground.name() {
            return mismatch(format!(
                "the states are of head {}, ground {}; this search is of head {}, ground {} \
                 (pass --head {} --ground {})",
                self.head, self.ground, model.head, model.ground, self.head, self.ground
            ));
        }
        let digest = model_sha256(model);
        if self.model.mjb_sha256 != digest {
            return mismatch(format!(
                "the states belong to another compiled model (MJB sha256 {}, this search's is \
                 {digest}): another MJCF or physics overrides",
                self.model.mjb_sha256
            ));
        }
        if self.parameters.servo != *servo {
            // The fields that differ, as the files write them (not Rust's debug form).
            let (theirs, ours) = (
                serde_json::to_value(self.parameters.servo).expect("servo serialises"),
                serde_json::to_value(servo).expect("servo serialises"),
            );
            let differ: Vec<String> = ours
                .as_object()
                .into_iter()
                .flatten()
                .filter(|(k, v)| theirs.get(k.as_str()) != Some(*v))
                .map(|(k, v)| {
                    let t = theirs
                        .get(k.as_str())
                        .map_or("none".into(), |t| t.to_string());
                    format!("servo.{k} {t} there, {v} here")
                })
                .collect();
            return mismatch(format!(
                "the states were made with other servo parameters: {}",
                differ.join(", ")
            ));
        }
        if self.parameters.gait != *gait {
            return mismatch(
                "the states were made with another gait than this search's (parameters.gait)"
                    .into(),
            );
        }
        Ok(())
    }

    /// The canonical initial states as a search takes them: every record restored for `model`
    /// ([`RobotSnapshot::from_record`], which checks sizes) and its digest checked against the
    /// exported `sha256`. An error names the class.
    pub fn initial_states(
        &self,
        model: &RobotModel,
    ) -> Result<BTreeMap<Posture, InitialState>, ExportError> {
        let mut states = BTreeMap::new();
        for (&class, c) in &self.classes {
            let fail = |message: String| ExportError::Class { class, message };
            let state = RobotSnapshot::from_record(model, &c.state.record()).map_err(fail)?;
            let digest = state.digest();
            if digest != c.sha256 {
                return Err(fail(format!(
                    "the state's sha256 is {digest}, the export says {}: the file was changed \
                     or damaged",
                    c.sha256
                )));
            }
            let o = &c.outcome;
            if o.posture != class || o.pushes as usize != c.pushes.len() {
                return Err(fail(format!(
                    "the outcome (posture {}, {} pushes) does not fit the class and its {} pushes",
                    o.posture,
                    o.pushes,
                    c.pushes.len()
                )));
            }
            let outcome = KnockdownOutcome {
                posture: o.posture,
                normal_in_torso: unhex(o.normal_in_torso),
                push: c.pushes.last().map(PushExport::push),
                pushes: o.pushes,
                held_targets: unhex::<6>(o.held_targets) as MotorTargets,
                settled: o.settled,
                run_up_ticks: o.run_up_ticks,
            };
            states.insert(
                class,
                InitialState {
                    trial: c.trial,
                    outcome,
                    state,
                },
            );
        }
        Ok(states)
    }

    /// The knockdown's mj_step calls as defined ([`InitialExport::knockdown_steps`]).
    pub fn knockdown_steps(&self) -> KnockdownSteps {
        KnockdownSteps {
            run_up: self.knockdown_steps.run_up,
            trials: self.knockdown_steps.trials,
        }
    }
}
