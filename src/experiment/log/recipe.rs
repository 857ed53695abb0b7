//! What a logged sequence executed, and executing it again. A cell logs a sequence with
//! [`log_sequence`]: every message of every channel (`/sequence`, `/log`, `/scene`, `/tf`,
//! `/robot`, `/state`) follows from its [`SequenceHeader`] and the physics. `runner replay`
//! runs the same recipe from the logged start state on the model attached to the log, checks
//! every tick's state against the logged one bit for bit, then logs the sequence again in
//! memory through the same function and checks every message of every channel, and that the
//! log holds every sequence its contents record lists. A log therefore proves what happened.
//!
//! Reading a log is I/O-free here: [`LoggedCell::parse`] takes the file's bytes.

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::{
    CONTENTS_FORMAT, CONTENTS_METADATA, CellLog, EXPERIMENT_ATTACHMENT, FrameScalars, LogError,
    LoggedMessage, MJB_ATTACHMENT, MJCF_ATTACHMENT, NoteLevel,
};
use crate::mujoco::{self, Model};
use crate::primitives::Primitive;
use crate::primitives::execute_observed;
use crate::robot::gait::GaitParams;
use crate::robot::initial::InitialState;
use crate::robot::knockdown::{
    KnockdownOutcome, KnockdownParams, KnockdownPhase, KnockdownTick, knock_down_observed,
    trial_seed,
};
use crate::robot::servo::ServoParams;
use crate::robot::sim::{RobotSnapshot, SnapshotRecord};
use crate::robot::{Ground, Head, MotorTargets, Robot, RobotModel};

/// What a sequence executed, enough to execute it again from its start state.
// One per logged sequence: the size of the knockdown variant does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Recipe {
    /// One knockdown trial from the spawn pose: settle, run-up, pushes, fall, rest
    /// (docs/knockdown.md); the pushes are drawn from `trial_seed`.
    Knockdown {
        /// Index of the trial in its (head, ground)'s scan.
        trial: u64,
        /// The trial's seed, as decimal text (u64 values above 2^53 lose digits as JSON numbers).
        trial_seed: String,
        gait: GaitParams,
        knockdown: KnockdownParams,
    },
    /// Primitives executed one after another through the one primitive path, each held
    /// `hold_s`.
    Primitives { hold_s: f64, steps: Vec<RecipeStep> },
}

/// One primitive of a [`Recipe::Primitives`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecipeStep {
    pub name: String,
    /// Index in its vocabulary.
    pub index: usize,
    /// The motor string, e.g. `+-0D0+`.
    pub motors: Primitive,
}

/// Where a control tick of a recipe is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Moment {
    Knockdown(KnockdownTick),
    /// Executing step `step` of a [`Recipe::Primitives`]; `first` on its first tick.
    Primitive {
        step: usize,
        first: bool,
    },
}

impl Recipe {
    /// The knockdown trial that produced an initial state, whose (head, ground) trials draw
    /// from `initial_seed` ([`crate::cell::initial_seed`]).
    pub fn knockdown_of(
        state: &InitialState,
        initial_seed: u64,
        gait: GaitParams,
        knockdown: KnockdownParams,
    ) -> Recipe {
        Recipe::Knockdown {
            trial: state.trial,
            trial_seed: trial_seed(initial_seed, state.trial).to_string(),
            gait,
            knockdown,
        }
    }

    /// Runs the recipe on `robot` (at its start state), calling `observe` after every control
    /// tick. The one execution path for logging and replay. A knockdown returns its outcome.
    pub fn run(
        &self,
        robot: &mut Robot,
        mut observe: impl FnMut(&Robot, Moment),
    ) -> Result<Option<KnockdownOutcome>, RecipeError> {
        match self {
            Recipe::Knockdown {
                trial_seed,
                gait,
                knockdown,
                ..
            } => {
                let seed: u64 = trial_seed
                    .parse()
                    .map_err(|_| RecipeError::Invalid(format!("trial_seed {trial_seed:?}")))?;
                let outcome = knock_down_observed(robot, gait, knockdown, seed, |r, tick| {
                    observe(r, Moment::Knockdown(tick))
                })?;
                Ok(Some(outcome))
            }
            Recipe::Primitives { hold_s, steps } => {
                for (step, s) in steps.iter().enumerate() {
                    let mut first = true;
                    execute_observed(robot, &s.motors, *hold_s, |r| {
                        observe(r, Moment::Primitive { step, first });
                        first = false;
                    })?;
                }
                Ok(None)
            }
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RecipeError {
    #[error("the simulation failed: {0}")]
    Simulation(#[from] mujoco::Error),
    #[error("the recipe is not valid: {0}")]
    Invalid(String),
}

/// The `/sequence` message's fields besides `id`, `label` and `ground_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceHeader {
    pub recipe: Recipe,
    pub servo: ServoParams,
    /// The state the recipe starts from, exact.
    pub start: SnapshotRecord,
    /// [`RobotSnapshot::digest`] of `start`.
    pub start_sha256: String,
    /// A learning episode's plotted numbers, when the sequence is one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub episode: Option<EpisodeScalars>,
}

/// What `/robot` plots of a learning episode besides the physics: which evaluation it belongs
/// to and the reward of each step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeScalars {
    /// Training episodes done before it.
    pub after_episodes: u64,
    /// One reward per recipe step.
    pub rewards: Vec<f64>,
}

impl SequenceHeader {
    pub fn new(recipe: Recipe, servo: ServoParams, start: &RobotSnapshot) -> SequenceHeader {
        SequenceHeader {
            recipe,
            servo,
            start: start.record(),
            start_sha256: start.digest(),
            episode: None,
        }
    }

    /// The plotted numbers of a control tick at `moment`: the push, the primitive executed
    /// (its vocabulary index), and an episode's number and the step's reward.
    fn scalars(&self, moment: Moment) -> FrameScalars {
        match (moment, &self.recipe) {
            (Moment::Knockdown(tick), _) => FrameScalars {
                push: match tick.phase {
                    KnockdownPhase::Pushed { force } | KnockdownPhase::Nudged { force } => {
                        Some(force)
                    }
                    _ => None,
                },
                ..FrameScalars::default()
            },
            (Moment::Primitive { step, .. }, Recipe::Primitives { steps, .. }) => FrameScalars {
                primitive: Some(steps[step].index),
                episode: self.episode.as_ref().map(|e| e.after_episodes),
                reward: self
                    .episode
                    .as_ref()
                    .and_then(|e| e.rewards.get(step).copied())
                    .unwrap_or(0.0),
                push: None,
            },
            (Moment::Primitive { .. }, Recipe::Knockdown { .. }) => FrameScalars::default(),
        }
    }

    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("a sequence header serialises")
    }
}

/// A sequence as read back from a log.
#[derive(Debug, Clone)]
pub struct LoggedSequence {
    pub id: u64,
    pub label: String,
    pub header: SequenceHeader,
    /// Log time of its `/sequence` message, ns.
    pub start_ns: u64,
    /// Side of the ground plate its scenes show, m.
    pub ground_m: f64,
    /// The `/state` of every frame, in order.
    pub frames: Vec<LoggedFrame>,
    /// Every message of the sequence, of every channel, in log order (its `/sequence` message
    /// first).
    pub messages: Vec<LoggedMessage>,
}

/// Everything `runner replay` needs from a log.
pub struct LoggedCell {
    /// The `cell` metadata record (vocabulary, head, ground, ...).
    pub metadata: BTreeMap<String, String>,
    /// Attachments by name: media type and bytes.
    pub attachments: BTreeMap<String, (String, Vec<u8>)>,
    pub sequences: Vec<LoggedSequence>,
    /// The contents record: every sequence the log was written with, `(id, frames)` in order.
    pub contents: Vec<(u64, u64)>,
}

/// The contents record's sequences; a log without one (or of another format) is refused.
fn parse_contents(record: Option<BTreeMap<String, String>>) -> Result<Vec<(u64, u64)>, ReadError> {
    let refuse = |why: String| {
        ReadError::Content(format!(
            "{why}: the log was written by an older runner or damaged; re-run its cell to write \
             it again (log format {CONTENTS_FORMAT})"
        ))
    };
    let record =
        record.ok_or_else(|| refuse(format!("no {CONTENTS_METADATA:?} metadata record")))?;
    match record.get("format") {
        Some(f) if f == CONTENTS_FORMAT => {}
        Some(other) => return Err(refuse(format!("log format {other}"))),
        None => return Err(refuse("the contents record names no log format".into())),
    }
    let sequences = record
        .get("sequences")
        .ok_or_else(|| refuse("the contents record lists no sequences".into()))?;
    serde_json::from_str(sequences).map_err(|e| {
        refuse(format!(
            "the contents record's sequences do not parse ({e})"
        ))
    })
}

/// Why a log without its closing magic is refused: where it ends, and which sequences began
/// before the cut (read leniently up to it).
fn truncation(bytes: &[u8]) -> String {
    let options = mcap::read::Options::IgnoreEndMagic.into();
    let mut started = Vec::new();
    if let Ok(stream) = mcap::MessageStream::new_with_options(bytes, options) {
        for message in stream {
            let Ok(message) = message else { break };
            if message.channel.topic == "/sequence"
                && let Ok(s) = serde_json::from_slice::<SequenceMessage>(&message.data)
            {
                started.push(s.id);
            }
        }
    }
    let read = match (started.first(), started.last()) {
        (Some(a), Some(z)) if started.len() > 1 => format!(
            "{} sequences began before the cut (ids {a} to {z}); all but the last are complete, \
             the last may not be",
            started.len()
        ),
        (Some(a), _) => format!("one sequence (id {a}) began before the cut, perhaps incomplete"),
        _ => "no sequence began before the cut".to_owned(),
    };
    format!(
        "the log is truncated: it ends at byte {} without MCAP's closing magic (a killed write, \
         a partial copy?); {read}; re-run its cell to write it again (a run regenerates a log \
         whose sha256 differs from its record's)",
        bytes.len()
    )
}

#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("not a readable MCAP file: {0}")]
    Mcap(#[from] mcap::McapError),
    #[error("{0}")]
    Content(String),
}

#[derive(Deserialize)]
struct SequenceMessage {
    id: u64,
    label: String,
    ground_m: f64,
    #[serde(flatten)]
    header: SequenceHeader,
}

#[derive(Deserialize)]
struct StateMessage {
    sequence: u64,
    frame: u64,
    qpos: Vec<f64>,
    qvel: Vec<f64>,
    act: Vec<f64>,
    servo_target: MotorTargets,
    servo_setpoint: MotorTargets,
    sha256: String,
    #[serde(default)]
    state: Option<SnapshotRecord>,
}

/// One frame as logged.
#[derive(Debug, Clone, PartialEq)]
pub struct LoggedFrame {
    pub qpos: Vec<f64>,
    pub qvel: Vec<f64>,
    pub act: Vec<f64>,
    pub servo_target: MotorTargets,
    pub servo_setpoint: MotorTargets,
    /// [`RobotSnapshot::digest`] of the complete state after this frame's tick.
    pub sha256: String,
    /// The complete state, on key frames.
    pub state: Option<SnapshotRecord>,
}

impl LoggedFrame {
    /// The frame `robot` would log now.
    pub fn of(robot: &Robot) -> LoggedFrame {
        let snapshot = robot.snapshot();
        let data = robot.data();
        LoggedFrame {
            qpos: data.qpos().to_vec(),
            qvel: data.qvel().to_vec(),
            act: data.act().to_vec(),
            servo_target: robot.targets(),
            servo_setpoint: robot.setpoints(),
            sha256: snapshot.digest(),
            state: Some(snapshot.record()),
        }
    }
}

impl LoggedCell {
    /// Reads a log written by [`super::CellLog`] (a log of an older format, without `/state`
    /// or attachments, is refused saying so).
    pub fn parse(bytes: &[u8]) -> Result<LoggedCell, ReadError> {
        let content = |m: String| ReadError::Content(m);
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(content(
                "not an MCAP file (it does not begin with MCAP's magic bytes)".into(),
            ));
        }
        if !bytes.ends_with(mcap::MAGIC) {
            return Err(content(truncation(bytes)));
        }
        let summary = mcap::Summary::read(bytes)?
            .ok_or_else(|| content("the file has no summary section (not finished?)".into()))?;
        let mut attachments = BTreeMap::new();
        for index in &summary.attachment_indexes {
            let a = mcap::read::attachment(bytes, index)?;
            attachments.insert(a.name, (a.media_type, a.data.into_owned()));
        }
        let mut metadata = BTreeMap::new();
        let mut contents = None;
        for index in &summary.metadata_indexes {
            let m = mcap::read::metadata(bytes, index)?;
            if m.name == "cell" {
                metadata = m.metadata;
            } else if m.name == CONTENTS_METADATA {
                contents = Some(m.metadata);
            }
        }
        let contents = parse_contents(contents)?;
        let mut sequences: Vec<LoggedSequence> = Vec::new();
        let mut open: BTreeMap<u64, usize> = BTreeMap::new();
        // Chunk CRCs checked: a flipped byte inside a compressed chunk is refused, not decoded.
        let options = mcap::read::Options::ValidateChunkCrcs.into();
        for message in mcap::MessageStream::new_with_options(bytes, options)? {
            let message = message?;
            let topic = message.channel.topic.as_str();
            if topic == "/sequence" {
                let s: SequenceMessage = serde_json::from_slice(&message.data).map_err(|e| {
                    content(format!(
                        "a /sequence message lacks what replay needs ({e}); logs written by an \
                         older runner (before log format {CONTENTS_FORMAT}) cannot be replayed: \
                         re-run the cell"
                    ))
                })?;
                open.insert(s.id, sequences.len());
                sequences.push(LoggedSequence {
                    id: s.id,
                    label: s.label,
                    header: s.header,
                    start_ns: message.log_time,
                    ground_m: s.ground_m,
                    frames: Vec::new(),
                    messages: Vec::new(),
                });
            }
            match sequences.last_mut() {
                Some(last) => last.messages.push(LoggedMessage {
                    topic: topic.to_owned(),
                    log_time: message.log_time,
                    data: message.data.to_vec(),
                }),
                None => {
                    return Err(content(format!(
                        "a {topic} message before the first /sequence message"
                    )));
                }
            }
            match topic {
                "/sequence" => {}
                "/state" => {
                    let f: StateMessage = serde_json::from_slice(&message.data)
                        .map_err(|e| content(format!("a /state message does not parse: {e}")))?;
                    let &i = open.get(&f.sequence).ok_or_else(|| {
                        content(format!(
                            "a /state message of unknown sequence {}",
                            f.sequence
                        ))
                    })?;
                    let frames = &mut sequences[i].frames;
                    if f.frame != frames.len() as u64 {
                        return Err(content(format!(
                            "sequence {}: frame {} logged where frame {} was due",
                            f.sequence,
                            f.frame,
                            frames.len()
                        )));
                    }
                    frames.push(LoggedFrame {
                        qpos: f.qpos,
                        qvel: f.qvel,
                        act: f.act,
                        servo_target: f.servo_target,
                        servo_setpoint: f.servo_setpoint,
                        sha256: f.sha256,
                        state: f.state,
                    });
                }
                _ => {}
            }
        }
        Ok(LoggedCell {
            metadata,
            attachments,
            sequences,
            contents,
        })
    }

    /// What the log lacks or holds beyond its contents record: sequences listed but absent,
    /// present but not listed, or with another number of frames than listed. Empty for a
    /// complete log.
    pub fn against_contents(&self) -> Vec<String> {
        let found: BTreeMap<u64, usize> = self
            .sequences
            .iter()
            .map(|s| (s.id, s.frames.len()))
            .collect();
        let listed: BTreeMap<u64, u64> = self.contents.iter().copied().collect();
        let mut problems = Vec::new();
        for (&id, &frames) in &listed {
            match found.get(&id) {
                None => problems.push(format!(
                    "sequence {id} ({frames} frames) is listed in the log's contents but missing"
                )),
                Some(&n) if n as u64 != frames => problems.push(format!(
                    "sequence {id} has {n} frames; the log's contents list {frames}"
                )),
                Some(_) => {}
            }
        }
        for id in found.keys().filter(|id| !listed.contains_key(id)) {
            problems.push(format!(
                "sequence {id} is in the log but not in its contents"
            ));
        }
        if self.sequences.len() != self.contents.len() {
            problems.push(format!(
                "the log holds {} sequence messages; its contents list {}",
                self.sequences.len(),
                self.contents.len()
            ));
        }
        problems
    }

    /// The robot model the log was written with: its MJB attachment, compiled back, for the
    /// head and ground its metadata names.
    pub fn model(&self) -> Result<Arc<RobotModel>, String> {
        let (_, mjb) = self.attachments.get(MJB_ATTACHMENT).ok_or_else(|| {
            format!(
                "the log has no {MJB_ATTACHMENT} attachment (attachments: {})",
                self.attachment_names()
            )
        })?;
        let field = |key: &str| {
            self.metadata
                .get(key)
                .ok_or_else(|| format!("the log's cell metadata has no {key:?}"))
        };
        let head: Head = field("head")?.parse().map_err(|e| format!("head: {e}"))?;
        let ground: Ground = field("ground")?
            .parse()
            .map_err(|e| format!("ground: {e}"))?;
        let model = Model::from_mjb(mjb, MJB_ATTACHMENT).map_err(|e| e.to_string())?;
        RobotModel::from_compiled(model, head, ground, MJB_ATTACHMENT)
            .map(Arc::new)
            .map_err(|e| e.to_string())
    }

    fn attachment_names(&self) -> String {
        let names: Vec<&str> = self.attachments.keys().map(String::as_str).collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }

    /// Whether the log carries every attachment a self-contained log has.
    pub fn missing_attachments(&self) -> Vec<&'static str> {
        [MJB_ATTACHMENT, MJCF_ATTACHMENT, EXPERIMENT_ATTACHMENT]
            .into_iter()
            .filter(|n| !self.attachments.contains_key(*n))
            .collect()
    }
}

/// How a replayed sequence compared with its log.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Every frame equal, bit for bit.
    Identical { frames: usize },
    /// The first frame that differs, and what differs in it.
    Differs { frame: usize, what: String },
    /// The replay made another number of frames than the log holds (all common ones equal).
    Length { logged: usize, replayed: usize },
    /// Every state equal, but message `index` of the sequence (of any channel, in log order)
    /// is not the one logging the sequence again writes.
    Message { index: usize, what: String },
}

/// Re-simulates one logged sequence on `model` and compares it with the log.
pub fn verify(model: &Arc<RobotModel>, sequence: &LoggedSequence) -> Result<Verdict, String> {
    let h = &sequence.header;
    let start = RobotSnapshot::from_record(model, &h.start)
        .map_err(|e| format!("sequence {}: the start state: {e}", sequence.id))?;
    if start.digest() != h.start_sha256 {
        return Err(format!(
            "sequence {}: the start state's sha256 is {}, the log says {}: the log is damaged",
            sequence.id,
            start.digest(),
            h.start_sha256
        ));
    }
    let mut robot = Robot::new(model.clone(), h.servo).map_err(|e| e.to_string())?;
    robot.restore(&start).map_err(|e| e.to_string())?;
    // One re-simulation: logged again in memory, each tick's state compared on the way.
    let mut log = CellLog::in_memory(sequence.start_ns);
    log.ground_half_m = sequence.ground_m / 2.0;
    let mut replayed = 0usize;
    let mut first_difference = None;
    let run = log_sequence_observed(&mut log, sequence.id, &sequence.label, h, &mut robot, |r| {
        if first_difference.is_none()
            && let Some(logged) = sequence.frames.get(replayed)
            && let Some(what) = difference(logged, &LoggedFrame::of(r))
        {
            first_difference = Some((replayed, what));
        }
        replayed += 1;
    });
    if let Some((frame, what)) = first_difference {
        return Ok(Verdict::Differs { frame, what });
    }
    run.map_err(|e| match e {
        SequenceLogError::Recipe(e) => format!("sequence {}: {e}", sequence.id),
        SequenceLogError::Log(e) => format!("sequence {}: logging it again: {e}", sequence.id),
    })?;
    if replayed != sequence.frames.len() {
        return Ok(Verdict::Length {
            logged: sequence.frames.len(),
            replayed,
        });
    }
    if let Some((index, what)) = message_difference(sequence, log.messages()) {
        return Ok(Verdict::Message { index, what });
    }
    Ok(Verdict::Identical { frames: replayed })
}

/// The first of `sequence`'s logged messages (of every channel: the scene, transforms, plotted
/// numbers, notes) that differs from `derived`, the sequence logged again, with what differs;
/// `None` when all are identical.
fn message_difference(
    sequence: &LoggedSequence,
    derived: &[LoggedMessage],
) -> Option<(usize, String)> {
    for (index, (logged, again)) in sequence.messages.iter().zip(derived).enumerate() {
        let what = if logged.topic != again.topic {
            format!("a {} message where {} was due", logged.topic, again.topic)
        } else if logged.log_time != again.log_time {
            format!(
                "{} at log time {} ns where {} ns was due",
                logged.topic, logged.log_time, again.log_time
            )
        } else if logged.data != again.data {
            let byte = logged
                .data
                .iter()
                .zip(&again.data)
                .position(|(a, b)| a != b)
                .unwrap_or(logged.data.len().min(again.data.len()));
            format!(
                "{} at log time {} ns: {} bytes logged, {} re-derived, first different at byte \
                 {byte}",
                logged.topic,
                logged.log_time,
                logged.data.len(),
                again.data.len()
            )
        } else {
            continue;
        };
        return Some((index, what));
    }
    (sequence.messages.len() != derived.len()).then(|| {
        let index = sequence.messages.len().min(derived.len());
        (
            index,
            format!(
                "{} messages logged in the sequence, {} re-derived",
                sequence.messages.len(),
                derived.len()
            ),
        )
    })
}

/// The first value where a logged frame and a replayed one differ bitwise, named; `None` when
/// they are identical (the complete states' digests equal, and every logged value).
pub fn difference(logged: &LoggedFrame, replayed: &LoggedFrame) -> Option<String> {
    fn first(name: &str, a: &[f64], b: &[f64]) -> Option<String> {
        if a.len() != b.len() {
            return Some(format!(
                "{name}: {} values logged, {} replayed",
                a.len(),
                b.len()
            ));
        }
        a.iter()
            .zip(b)
            .position(|(x, y)| x.to_bits() != y.to_bits())
            .map(|i| format!("{name}[{i}]: logged {:e}, replayed {:e}", a[i], b[i]))
    }
    let speeds =
        |r: &SnapshotRecord| -> Vec<f64> { r.recent_speeds.iter().flatten().copied().collect() };
    let values = first("qpos", &logged.qpos, &replayed.qpos)
        .or_else(|| first("qvel", &logged.qvel, &replayed.qvel))
        .or_else(|| first("act", &logged.act, &replayed.act))
        .or_else(|| first("servo_target", &logged.servo_target, &replayed.servo_target))
        .or_else(|| {
            first(
                "servo_setpoint",
                &logged.servo_setpoint,
                &replayed.servo_setpoint,
            )
        });
    if values.is_some() {
        return values;
    }
    if let (Some(l), Some(r)) = (&logged.state, &replayed.state) {
        let complete = first("integration", &l.integration, &r.integration)
            .or_else(|| first("recent_speeds", &speeds(l), &speeds(r)))
            .or_else(|| {
                (l.ticks != r.ticks)
                    .then(|| format!("ticks: logged {}, replayed {}", l.ticks, r.ticks))
            })
            .or_else(|| {
                (l.recent_next != r.recent_next || l.recent_len != r.recent_len)
                    .then(|| "the motion history's ring position".to_owned())
            });
        if complete.is_some() {
            return complete;
        }
    }
    (logged.sha256 != replayed.sha256).then(|| {
        format!(
            "the complete state's sha256 (warm start, applied forces or motion history): logged \
             {}, replayed {}",
            logged.sha256, replayed.sha256
        )
    })
}

/// How logging a sequence failed: writing the log, or running the recipe.
#[derive(Debug, thiserror::Error)]
pub enum SequenceLogError {
    #[error(transparent)]
    Log(#[from] LogError),
    #[error(transparent)]
    Recipe(#[from] RecipeError),
}

/// The `/log` notes of a knockdown tick: the phase when it changes, and a detected fall.
fn knockdown_notes(
    tick: &KnockdownTick,
    last_phase: &mut Option<std::mem::Discriminant<KnockdownPhase>>,
) -> Vec<String> {
    let phase = std::mem::discriminant(&tick.phase);
    let mut notes = Vec::new();
    if *last_phase != Some(phase) {
        notes.push(match tick.phase {
            KnockdownPhase::Spawn => "settling at the spawn pose, motors at mid".into(),
            KnockdownPhase::Running => "running the gait".into(),
            KnockdownPhase::Pushed { force } => format!(
                "push on the head: {:.1} N, world ({:.1}, {:.1}, {:.1})",
                nalgebra::Vector3::from(force).norm(),
                force[0],
                force[1],
                force[2]
            ),
            KnockdownPhase::AfterPush => "push over, running on".into(),
            KnockdownPhase::Settling => "holding the targets until still".into(),
            KnockdownPhase::Nudged { .. } => "nudged sideways: a rest must survive it".into(),
        });
    }
    *last_phase = Some(phase);
    if tick.fall_detected {
        notes.push("fall detected: the reflex sets every motor to mid".to_owned());
    }
    notes
}

/// Logs sequence `id`: its `/sequence` message from `header`, then `header.recipe` run on
/// `robot` (at the header's start state) with every control tick's frame and the notes of
/// what happens (each primitive, the knockdown's phases and pushes, where it came to rest).
/// Everything written follows from the header and the physics, so `runner replay` re-derives
/// every message. Returns the knockdown's outcome, if the recipe is one; `robot` is left at
/// the end state.
pub fn log_sequence(
    log: &mut CellLog,
    id: u64,
    label: &str,
    header: &SequenceHeader,
    robot: &mut Robot,
) -> Result<Option<KnockdownOutcome>, SequenceLogError> {
    log_sequence_observed(log, id, label, header, robot, |_| {})
}

/// [`log_sequence`], calling `observe` after every control tick as well (replay compares each
/// tick's state there, in the same run that logs the sequence again).
pub fn log_sequence_observed(
    log: &mut CellLog,
    id: u64,
    label: &str,
    header: &SequenceHeader,
    robot: &mut Robot,
    mut observe: impl FnMut(&Robot),
) -> Result<Option<KnockdownOutcome>, SequenceLogError> {
    log.begin_sequence(id, label, header.to_json())?;
    let mut failure = None;
    let mut last_phase = None;
    let steps: &[RecipeStep] = match &header.recipe {
        Recipe::Primitives { steps, .. } => steps,
        Recipe::Knockdown { .. } => &[],
    };
    let run = header.recipe.run(robot, |r, moment| {
        observe(r);
        let notes = match moment {
            Moment::Knockdown(tick) => knockdown_notes(&tick, &mut last_phase),
            Moment::Primitive { step, first: true } => {
                let s = &steps[step];
                vec![format!("primitive {}: {} ({})", step + 1, s.name, s.motors)]
            }
            Moment::Primitive { .. } => Vec::new(),
        };
        for note in notes {
            if failure.is_none() {
                failure = log.note(NoteLevel::Info, &note).err();
            }
        }
        if failure.is_none() {
            failure = log.frame(r, &header.scalars(moment)).err();
        }
    });
    if let Some(e) = failure {
        return Err(e.into());
    }
    let outcome = run?;
    if let Some(outcome) = &outcome {
        log.note(NoteLevel::Info, &format!("at rest: {}", outcome.posture))?;
    }
    log.end_sequence();
    Ok(outcome)
}
