//! What a cell computes, as the runner sees it: the [`CellComputer`] trait the paper's cells
//! (and the tests' fake) implement, the [`CellContext`] a running cell may use (seed, shared
//! models, prerequisite record, progress phase, cancellation, MCAP log), the [`ModelCache`] and
//! the [`config_hash`].

use std::cell::{RefCell, RefMut};
use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

use serde::Serialize;
use sha2::{Digest, Sha256};

use super::config::{Experiment, LogLevel};
use super::log::{self, CellLog, LogError};
use super::plan::{CellEstimate, CellId};
use super::progress;
use super::results::{CellRecord, Status, SummaryFile, log_path};
use crate::mujoco;
use crate::primitives::Stop;
use crate::robot::model::{MjcfSource, ModelError, PhysicsOverrides};
use crate::robot::{Ground, Head, RobotModel};

/// What a cell computed: its JSON document and how it ended, and optionally what it cost in
/// this run (mj_step calls, wall time), which depends on scheduling and so is stored beside the
/// record (`timings/<cell>.json`), never in it.
#[derive(Debug, Clone)]
pub struct CellOutput {
    /// How the cell ended: ok, or diverged (the simulation became unstable, so the result is
    /// unusable; deterministic, so kept). A computation that could not be done is an error
    /// ([`CellError::Failed`]), not an output.
    pub status: Status,
    /// Why it did not end ok.
    pub reason: Option<String>,
    pub result: serde_json::Value,
    pub timings: Option<serde_json::Value>,
}

/// Outputs are equal when their status, reason and result are: timings differ run to run.
impl PartialEq for CellOutput {
    fn eq(&self, other: &Self) -> bool {
        self.status == other.status && self.reason == other.reason && self.result == other.result
    }
}

impl CellOutput {
    pub fn ok(result: impl Serialize) -> Result<CellOutput, CellError> {
        Ok(CellOutput {
            status: Status::Ok,
            reason: None,
            result: to_json(result)?,
            timings: None,
        })
    }

    /// The same output with the run's timings for it.
    pub fn with_timings(self, timings: serde_json::Value) -> CellOutput {
        CellOutput {
            timings: Some(timings),
            ..self
        }
    }

    /// A diverged cell with whatever partial result it has.
    pub fn diverged(
        reason: impl Into<String>,
        result: impl Serialize,
    ) -> Result<CellOutput, CellError> {
        Ok(CellOutput {
            status: Status::Diverged,
            reason: Some(reason.into()),
            result: to_json(result)?,
            timings: None,
        })
    }
}

fn to_json(result: impl Serialize) -> Result<serde_json::Value, CellError> {
    serde_json::to_value(result)
        .map_err(|e| CellError::failed(format!("the cell result does not serialise: {e}")))
}

/// Why `compute` returned no output. `?` converts MuJoCo and model errors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CellError {
    /// Ctrl-C: the cell stopped early; nothing is stored and it runs again on resume.
    #[error("cancelled")]
    Cancelled,
    #[error("{0}")]
    Failed(String),
    #[error("{0}")]
    Diverged(String),
}

impl CellError {
    pub fn failed(reason: impl fmt::Display) -> CellError {
        CellError::Failed(reason.to_string())
    }
}

impl From<mujoco::Error> for CellError {
    fn from(e: mujoco::Error) -> CellError {
        match e {
            mujoco::Error::Diverged { .. } => CellError::Diverged(e.to_string()),
            // The cell's stop flag, met inside a phase ([`crate::primitives::Stop`]).
            mujoco::Error::Stopped => CellError::Cancelled,
            other => CellError::Failed(other.to_string()),
        }
    }
}

impl From<ModelError> for CellError {
    fn from(e: ModelError) -> CellError {
        match e {
            ModelError::Mujoco(m) => m.into(),
            other => CellError::Failed(other.to_string()),
        }
    }
}

impl From<LogError> for CellError {
    fn from(e: LogError) -> CellError {
        CellError::Failed(format!("MCAP log: {e}"))
    }
}

/// Which log level a piece of simulation belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogKind {
    /// Worth watching: logged at `solutions` and `all`.
    Solution,
    /// Everything else: logged at `all` only.
    Exploration,
}

/// Computes cells. Called from worker threads, so it must be `Sync`; each call owns the
/// simulation data it creates (models are shared through [`CellContext::model`]).
pub trait CellComputer: Sync {
    fn compute(&self, cell: &CellId, ctx: &mut CellContext<'_>) -> Result<CellOutput, CellError>;

    /// Identifies the computation's code: part of the config hash, so changing it (e.g. a
    /// version string) makes old results count as another configuration's.
    fn fingerprint(&self) -> String {
        String::new()
    }

    /// The cell whose stored record this cell needs (via [`CellContext::prerequisite`]) and
    /// runs after. Default: slope cells need their (vocabulary, head)'s flat cell, whose
    /// solutions robustness replays.
    fn prerequisite(&self, cell: &CellId) -> Option<CellId> {
        (!cell.ground.is_flat()).then(|| cell.flat())
    }

    fn estimate(&self, _cell: &CellId, _experiment: &Experiment) -> CellEstimate {
        CellEstimate::default()
    }

    /// Cells with the same key share work that the first of them to run computes and the others
    /// wait for (the paper's cells: a (head, ground)'s initial states). While such a first
    /// cell runs, the scheduler starts any other ready cell before another of its key. Results
    /// never depend on it. Default: none.
    fn shared_work(&self, _cell: &CellId) -> Option<String> {
        None
    }

    /// Computes ahead what `cell` will share with others of its [`Self::shared_work`] key and
    /// does not need its prerequisite for (the paper's cells: its (head, ground)'s initial
    /// states). The scheduler calls it on a worker that would otherwise be idle while `cell`
    /// waits for its prerequisite. Must not change results; errors are left for the cell.
    fn prepare(&self, _cell: &CellId, _experiment: &Experiment, _models: &ModelCache) {}

    /// What the computer shared across cells during the run, for `timings/run.json` (the
    /// paper's cells: the transition store's counts). Default: nothing.
    fn sharing(&self) -> Option<serde_json::Value> {
        None
    }

    /// The computer's own summary files of the records (grid order; `None`: not done), written
    /// beside `summary.json` (the paper's: the learning CSVs). Default: none.
    fn summaries(&self, _cells: &[CellId], _records: &[Option<CellRecord>]) -> Vec<SummaryFile> {
        Vec::new()
    }
}

/// The robot models of the grid, compiled once per (head, ground) on first use and shared.
pub struct ModelCache {
    source: MjcfSource,
    /// Physics overrides per head (the experiment's `physics:`); default for heads not listed.
    physics: Vec<(Head, PhysicsOverrides)>,
    slots: Vec<(Head, Ground, ModelSlot)>,
}

/// A model compiled on first use; a load error is kept (as text) to report it per cell.
type ModelSlot = OnceLock<Result<Arc<RobotModel>, String>>;

impl ModelCache {
    pub fn new(source: MjcfSource, heads: &[Head], grounds: &[Ground]) -> ModelCache {
        let slots = heads
            .iter()
            .flat_map(|&h| grounds.iter().map(move |&g| (h, g, OnceLock::new())))
            .collect();
        ModelCache {
            source,
            physics: Vec::new(),
            slots,
        }
    }

    /// The grid's models from the experiment's MJCF, with its physics overrides.
    pub fn for_experiment(exp: &Experiment) -> ModelCache {
        let mut cache = ModelCache::new(exp.mjcf.clone(), &exp.grid.heads, &exp.grid.grounds);
        cache.physics = exp
            .grid
            .heads
            .iter()
            .map(|&h| (h, exp.physics.overrides(h)))
            .collect();
        cache
    }

    /// The physics overrides models of `head` are compiled with.
    pub fn overrides(&self, head: Head) -> PhysicsOverrides {
        self.physics
            .iter()
            .find(|(h, _)| *h == head)
            .map_or_else(PhysicsOverrides::default, |(_, o)| *o)
    }

    /// The model of a (head, ground) of the grid.
    pub fn get(&self, head: Head, ground: Ground) -> Result<Arc<RobotModel>, CellError> {
        let (_, _, slot) = self
            .slots
            .iter()
            .find(|(h, g, _)| *h == head && *g == ground)
            .ok_or_else(|| {
                CellError::failed(format!(
                    "no model for head {head}, ground {ground} in the grid"
                ))
            })?;
        slot.get_or_init(|| {
            RobotModel::load(&self.source, head, ground, self.overrides(head))
                .map(Arc::new)
                .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(CellError::Failed)
    }

    /// The MJCF the models are built from (for variants such as a half-timestep twin).
    pub fn source(&self) -> &MjcfSource {
        &self.source
    }

    /// The MJCF texts and generated ground files: part of the config hash.
    pub fn fingerprint_texts(&self) -> Vec<String> {
        let mut texts: Vec<String> = self.source.texts().map(str::to_owned).collect();
        let mut grounds: Vec<(String, String)> = self
            .slots
            .iter()
            .map(|(_, g, _)| (g.name(), g.mjcf()))
            .collect();
        grounds.sort();
        grounds.dedup();
        texts.extend(grounds.into_iter().map(|(_, xml)| xml));
        texts
    }
}

/// The config hash: the canonical configuration, the model sources, MuJoCo's version and the
/// cell computer's fingerprint. Worker count is not part of it.
pub fn config_hash(exp: &Experiment, models: &ModelCache, computer: &dyn CellComputer) -> String {
    let mut h = Sha256::new();
    let mut part = |bytes: &[u8]| {
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    };
    part(b"minidog experiment v1");
    part(exp.canonical_json().as_bytes());
    for text in models.fingerprint_texts() {
        part(text.as_bytes());
    }
    part(crate::mujoco::version_string().as_bytes());
    part(computer.fingerprint().as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// What a running cell may use; handed to [`CellComputer::compute`].
pub struct CellContext<'a> {
    pub(crate) cell: &'a CellId,
    pub(crate) experiment: &'a Experiment,
    pub(crate) seed: u64,
    pub(crate) models: &'a ModelCache,
    pub(crate) prerequisite: Option<&'a CellRecord>,
    pub(crate) progress: progress::WorkerHandle<'a>,
    pub(crate) cancel: &'a AtomicBool,
    pub(crate) log: LogSlot,
}

/// A cell's log, opened on first use (a cell that logs nothing leaves no file).
pub(crate) struct LogSlot {
    pub(crate) level: LogLevel,
    pub(crate) dir: PathBuf,
    pub(crate) key: String,
    pub(crate) metadata: BTreeMap<String, String>,
    /// The results folder's `experiment.json`, attached to the log.
    pub(crate) experiment_json: Arc<Vec<u8>>,
    /// Why the cell logs nothing, as the computer said ([`CellContext::no_log`]).
    pub(crate) why_none: RefCell<Option<String>>,
    pub(crate) log: RefCell<Option<CellLog>>,
}

impl<'a> CellContext<'a> {
    pub fn cell(&self) -> &CellId {
        self.cell
    }
    pub fn experiment(&self) -> &Experiment {
        self.experiment
    }
    /// The cell's seed (see [`cell_seed`]); use [`sub_seed`] for independent streams.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// This cell's robot model, shared read-only with other workers.
    pub fn model(&self) -> Result<Arc<RobotModel>, CellError> {
        self.models.get(self.cell.head, self.cell.ground)
    }
    /// Another (head, ground) of the grid.
    pub fn model_for(&self, head: Head, ground: Ground) -> Result<Arc<RobotModel>, CellError> {
        self.models.get(head, ground)
    }
    /// The MJCF source of the grid's models.
    pub fn mjcf(&self) -> &MjcfSource {
        self.models.source()
    }
    /// The physics overrides this cell's model was compiled with (for variants of it).
    pub fn physics(&self) -> PhysicsOverrides {
        self.models.overrides(self.cell.head)
    }
    /// The stored record of [`CellComputer::prerequisite`]'s cell (any status but failed: a
    /// failed prerequisite fails this cell before it starts).
    pub fn prerequisite(&self) -> Option<&CellRecord> {
        self.prerequisite
    }
    /// What the cell is doing now, for its worker's progress line ("search depth 3", ...).
    pub fn phase(&self, phase: impl Into<String>) {
        self.progress.phase(phase.into());
    }
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
    /// The cancellation as the simulation layers read it: a search, replay or learning run
    /// stops before its next primitive ([`Stop`]), and the cell returns `Err(Cancelled)`.
    pub fn stop(&self) -> Stop<'_> {
        Stop::on(self.cancel)
    }
    /// `Err(Cancelled)` after Ctrl-C; call it between simulations to stop promptly.
    pub fn check_cancelled(&self) -> Result<(), CellError> {
        if self.is_cancelled() {
            Err(CellError::Cancelled)
        } else {
            Ok(())
        }
    }
    /// Whether the logging level includes `kind` (to skip preparing what would not be logged).
    pub fn logs(&self, kind: LogKind) -> bool {
        match (self.log.level, kind) {
            (LogLevel::None, _) | (LogLevel::Solutions, LogKind::Exploration) => false,
            (LogLevel::Solutions, LogKind::Solution) | (LogLevel::All, _) => true,
        }
    }

    /// The cell's MCAP log if the logging level includes `kind`; the file is created on the
    /// first call that returns it. A borrow of `self` only, so [`CellContext::phase`] and
    /// [`CellContext::check_cancelled`] stay usable while logging; hold one at a time.
    pub fn log(&self, kind: LogKind) -> Result<Option<RefMut<'_, CellLog>>, CellError> {
        if !self.logs(kind) {
            return Ok(None);
        }
        let mut slot = self.log.log.borrow_mut();
        if slot.is_none() {
            let path = log_path(&self.log.dir, &self.log.key);
            *slot = Some(CellLog::create(
                &path,
                &self.log.metadata,
                self.log_attachments()?,
            )?);
        }
        Ok(Some(RefMut::map(slot, |l| {
            l.as_mut().expect("created above")
        })))
    }
}

impl CellContext<'_> {
    /// Says why this cell writes no log (stored in its record if it indeed writes none).
    pub fn no_log(&self, why: impl Into<String>) {
        *self.log.why_none.borrow_mut() = Some(why.into());
    }

    /// What makes a cell's log self-contained: the compiled model (MJB, exact), its MJCF as
    /// MuJoCo saves it, and `experiment.json`.
    fn log_attachments(&self) -> Result<Vec<log::LogAttachment>, CellError> {
        let model = self.model()?;
        let mjcf = RobotModel::saved_mjcf(self.mjcf(), self.cell.head, self.cell.ground)?;
        let attachment = |name: &str, media_type: &str, data: Vec<u8>| log::LogAttachment {
            name: name.to_owned(),
            media_type: media_type.to_owned(),
            data,
        };
        Ok(vec![
            attachment(
                log::MJB_ATTACHMENT,
                log::MJB_MEDIA_TYPE,
                model.model.to_mjb(),
            ),
            attachment(
                log::MJCF_ATTACHMENT,
                log::MJCF_MEDIA_TYPE,
                mjcf.into_bytes(),
            ),
            attachment(
                log::EXPERIMENT_ATTACHMENT,
                log::EXPERIMENT_MEDIA_TYPE,
                self.log.experiment_json.as_ref().clone(),
            ),
        ])
    }
}
