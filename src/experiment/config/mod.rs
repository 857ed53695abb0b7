//! Experiment files (YAML): parsing, validation and the resolved [`Experiment`].
//!
//! Every error names the file, line and column, the offending value (as the user wrote it, cut
//! at 80 characters) and what would be valid. Values are range-checked while they are
//! deserialised (the newtypes below), so serde-saphyr attaches the location of the value itself;
//! parameter sections (gait, servo, knockdown, criteria) are read as written values with their
//! locations and checked against the table of [`super::ranges`]; checks across values (a
//! duration against the control tick) use [`Spanned`] locations. serde-saphyr's own messages
//! that speak of the library (options, functions, budgets, Rust types) are said again in the
//! file's terms (`reworded`), and text that YAML would read as a number, boolean or null
//! (`motors: 000000`) is refused with the advice to quote it (`check_texts`).
//!
//! The grid's vocabularies are a list of names defined in the vocabularies document, or `all`:
//!
//! ```yaml
//! grid:
//!   vocabularies: [V1, V3]   # these, in this order
//!   vocabularies: all        # or: every vocabulary of the document, in its order
//! ```
//!
//! `all` resolves to the list of names, so it is the same experiment (and config hash) as
//! listing every name in document order.
//!
//! Besides the grid, search, learning and parameter overrides (README), two optional keys serve
//! studies of the model itself and fault injection:
//!
//! ```yaml
//! mjcf: my_mjcf            # a folder laid out like mjcf/ (minidog6m.xml, heads/*.xml),
//!                          # relative to this file; default: the built-in models
//! physics:                 # replaces the MJCF's values; heads override the common ones
//!   timestep: 0.002        # s, positive and finite
//!   memory_bytes: 4194304  # arena of each simulation (MuJoCo's <size memory>), 1024 to 2^36
//!   heads:
//!     round: { timestep: 0.5 }
//!   # The robot's physical parameters, every head alike (docs/physics.md; `BODY_RANGES`):
//!   friction: 1.0          # sliding friction of every geom
//!   servo_kp: 15           # N·m/rad; servo_kv (N·m·s/rad), servo_torque (± N·m) likewise
//!   armature: 0.002        # kg·m², the six motor joints; joint_damping (N·m·s/rad) likewise
//!   leg_spring: 600        # N/m, the four leg slides
//!   head_mass: 0.12        # kg, inertia scaled with it
//!   contact_timeconst: 0.012  # s, every contact's solref time constant (damping ratio 1)
//! ```
//!
//! The folder's texts are part of the config hash (its path is not); `physics:` is part of the
//! canonical form only when it changes something, so files without it keep their hash.
//!
//! The rooms: `file` (the schema as written), `scalars` (the range-checked newtypes),
//! `wording` (messages in the user's words), `texts` (text YAML would retype), [`ranges`]
//! (the valid range of every parameter); this module resolves a file into an [`Experiment`].

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_saphyr::{Location, Spanned};

mod file;
pub mod ranges;
mod scalars;
mod texts;
mod wording;

use file::{ExperimentFile, GridFile, LearningFile, Overrides, PhysicsFile, VocabularyAxis};
use scalars::{
    HeadName, MemoryBytes, Name, Timestep, Written, check_field, check_name, strip_location,
};
use texts::check_texts;
use wording::{limit, reworded, shown, source_at, unknown_key};

use crate::interval::Interval;
use crate::primitives::{Vocabularies, VocabularyError};
use crate::robot::gait::{GaitParams, Sinusoid};
use crate::robot::knockdown::KnockdownParams;
use crate::robot::model::{BodyParams, MjcfSource, PhysicsOverrides};
use crate::robot::rest::RECENT_TICKS;
use crate::robot::servo::ServoParams;
use crate::robot::stand::StandCriteria;
use crate::robot::{Ground, Head};

/// A bad experiment file (or a file it includes).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("{}:{line}:{column}: {message}", path.display())]
    At {
        path: PathBuf,
        line: u64,
        column: u64,
        message: String,
    },
    #[error("{}: {message}", path.display())]
    File { path: PathBuf, message: String },
}

impl ConfigError {
    fn at(path: &Path, location: Location, message: impl Into<String>) -> ConfigError {
        let message = limit(&message.into());
        if location.line() == 0 {
            return ConfigError::File {
                path: path.to_owned(),
                message,
            };
        }
        ConfigError::At {
            path: path.to_owned(),
            line: location.line(),
            column: location.column(),
            message,
        }
    }

    /// A serde-saphyr error in `text` (the file at `path`), in the user's words.
    fn yaml(path: &Path, text: &str, err: &serde_saphyr::Error) -> ConfigError {
        let options = serde_saphyr::render_options! { snippets: serde_saphyr::SnippetMode::Off };
        // The plain rendering includes " at line L, column C"; we put the location in front.
        let plain = strip_location(&err.render_with_options(options));
        let location = err.location().unwrap_or(Location::UNKNOWN);
        let message = reworded(err, text, location).unwrap_or(plain);
        ConfigError::at(path, location, message)
    }
}

/// Parses YAML text into `T`, with errors located in `path`.
pub fn parse_yaml<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T, ConfigError> {
    serde_saphyr::from_str(text).map_err(|e| ConfigError::yaml(path, text, &e))
}

// ---- the resolved experiment ----

/// How much of a cell's simulation goes into its MCAP log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LogLevel {
    /// No logs.
    None,
    /// The sequences that solve the task (what a person wants to watch).
    #[default]
    Solutions,
    /// Everything the cell simulates (large).
    All,
}

impl fmt::Display for LogLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            LogLevel::None => "none",
            LogLevel::Solutions => "solutions",
            LogLevel::All => "all",
        })
    }
}

/// The grid's axes, in file order (which is also the order of cells in summaries).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridAxes {
    pub vocabularies: Vec<String>,
    pub heads: Vec<Head>,
    pub grounds: Vec<Ground>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchConfig {
    /// Longest sequence searched (the paper's L).
    pub depth: usize,
    /// How long each primitive is held before the next starts, s.
    pub hold_s: f64,
    /// Replay every flat solution at half the timestep (the paper grid does; `runner
    /// --no-sensitivity` or `sensitivity: false` skips it).
    pub sensitivity: bool,
}

/// Q(λ) settings; the defaults are the paper's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LearningConfig {
    pub enabled: bool,
    pub epsilon: f64,
    pub alpha: f64,
    pub gamma: f64,
    pub lambda: f64,
    /// Independent learning runs per cell.
    pub seeds: u64,
    pub episodes: u64,
    /// The grounds whose cells learn (default: flat only).
    pub grounds: Vec<Ground>,
}

impl LearningConfig {
    pub const PAPER_EPSILON: f64 = 0.3;
    pub const PAPER_ALPHA: f64 = 0.4;
    pub const PAPER_GAMMA: f64 = 0.95;
    pub const PAPER_LAMBDA: f64 = 0.9;

    /// Whether cells on `ground` run the learner.
    pub fn applies_to(&self, ground: &Ground) -> bool {
        self.enabled && self.grounds.contains(ground)
    }
}

/// Physics settings that replace the MJCF's: the integration timestep and the size of each
/// simulation's arena (MuJoCo's `<size memory>`). `None` keeps the MJCF's value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PhysicsSettings {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timestep: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub memory_bytes: Option<u64>,
}

impl PhysicsSettings {
    /// `self` with the fields `other` sets replaced.
    fn then(self, other: PhysicsSettings) -> PhysicsSettings {
        PhysicsSettings {
            timestep: other.timestep.or(self.timestep),
            memory_bytes: other.memory_bytes.or(self.memory_bytes),
        }
    }
}

/// The `physics:` section: settings for every head, and per head (which win), and the robot's
/// physical parameters, for every head alike.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct PhysicsConfig {
    #[serde(flatten)]
    pub all: PhysicsSettings,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub heads: BTreeMap<Head, PhysicsSettings>,
    /// In the canonical form only the parameters set (none: files without them keep their hash).
    #[serde(flatten)]
    pub body: BodyParams,
}

/// The valid range and unit of each robot parameter `physics:` may set, in
/// [`BodyParams::NAMES`]' order (docs/physics.md gives the levels studied): wide enough for any
/// plausible MiniDog6M, never zero where zero would make the robot meaningless (no friction, no
/// servo, no spring, no head).
const BODY_RANGES: [(Interval, &str); 9] = [
    (Interval::positive(10.0), ""),
    (Interval::positive(1000.0), "N·m/rad"),
    (Interval::non_negative(100.0), "N·m·s/rad"),
    (Interval::positive(100.0), "N·m"),
    (Interval::non_negative(1.0), "kg·m²"),
    (Interval::non_negative(100.0), "N·m·s/rad"),
    (Interval::positive(1e5), "N/m"),
    (Interval::positive(10.0), "kg"),
    (Interval::positive(1.0), "s"),
];

/// The robot parameters of a `physics:` section, each checked against [`BODY_RANGES`].
fn body_params(path: &Path, p: &PhysicsFile) -> Result<BodyParams, ConfigError> {
    let written = [
        &p.friction,
        &p.servo_kp,
        &p.servo_kv,
        &p.servo_torque,
        &p.armature,
        &p.joint_damping,
        &p.leg_spring,
        &p.head_mass,
        &p.contact_timeconst,
    ];
    let mut body = BodyParams::default();
    let rules = BodyParams::NAMES.into_iter().zip(BODY_RANGES);
    for ((value, (name, (range, unit))), slot) in written.iter().zip(rules).zip(body.fields_mut()) {
        let Some(v) = value else { continue };
        if !range.admits(v.value) {
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            return Err(ConfigError::at(
                path,
                v.referenced,
                format!(
                    "physics.{name} {}{unit} is out of range; valid: a number {}",
                    ranges::num(v.value),
                    range.words(unit.trim())
                ),
            ));
        }
        *slot = Some(v.value);
    }
    Ok(body)
}

impl PhysicsConfig {
    pub fn is_default(&self) -> bool {
        *self == PhysicsConfig::default()
    }

    /// The overrides models of `head` are compiled with.
    pub fn overrides(&self, head: Head) -> PhysicsOverrides {
        let s = self
            .heads
            .get(&head)
            .map_or(self.all, |h| self.all.then(*h));
        PhysicsOverrides {
            timestep: s.timestep,
            memory_bytes: s.memory_bytes,
            body: self.body,
            ..PhysicsOverrides::default()
        }
    }
}

/// The vocabularies document: kept as data here (checked with `primitives`' own parser, so a
/// bad vocabulary is reported with its location when the experiment is loaded).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VocabularyDoc {
    /// The included file, or `None` when written inline in the experiment file.
    #[serde(skip)]
    pub source: Option<PathBuf>,
    /// YAML text of the whole document (`vocabularies: [...]`), for a YAML parser.
    #[serde(skip)]
    pub yaml: String,
    /// The document as data (what the config hash covers: comments and layout do not count).
    pub document: serde_json::Value,
}

impl VocabularyDoc {
    /// Names and primitive counts, if the document has the shape
    /// `vocabularies: [{name, primitives: [...]}, ...]`; `None` for any other shape.
    pub fn outline(&self) -> Option<Vec<(String, usize)>> {
        self.document
            .get("vocabularies")?
            .as_array()?
            .iter()
            .map(|v| {
                let name = v.get("name")?.as_str()?.to_owned();
                let n = v.get("primitives")?.as_array()?.len();
                Some((name, n))
            })
            .collect()
    }

    /// Where the vocabularies are written, for messages.
    fn origin(&self) -> String {
        self.source.as_ref().map_or_else(
            || "the inline vocabularies".to_owned(),
            |p| p.display().to_string(),
        )
    }
}

/// A validated experiment with its included files resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Experiment {
    pub name: String,
    pub seed: u64,
    /// Worker threads; not part of the configuration's identity.
    #[serde(skip)]
    pub jobs: usize,
    /// The experiment file it was read from.
    #[serde(skip)]
    pub file: PathBuf,
    pub grid: GridAxes,
    pub search: SearchConfig,
    pub gait: GaitParams,
    pub knockdown: KnockdownParams,
    pub servo: ServoParams,
    pub criteria: StandCriteria,
    pub learning: LearningConfig,
    pub logging: LogLevel,
    pub vocabularies: VocabularyDoc,
    /// The MJCF the models are built from: the built-in `mjcf/`, or the folder `mjcf:` names
    /// (its texts are part of the config hash, its path is not).
    #[serde(skip)]
    pub mjcf: MjcfSource,
    /// Physics overrides (`physics:`); absent from the canonical form when empty, so files
    /// without the section keep their config hash.
    #[serde(skip_serializing_if = "PhysicsConfig::is_default")]
    pub physics: PhysicsConfig,
}

/// Default worker threads when neither the file nor the command line says.
pub const DEFAULT_JOBS: usize = 2;

impl Experiment {
    /// Reads and validates an experiment file and the files it names.
    pub fn load(path: &Path) -> Result<Experiment, ConfigError> {
        let text = crate::files::read_text(path, crate::files::TEXT_LIMIT).map_err(|e| {
            ConfigError::File {
                path: path.to_owned(),
                message: format!(
                    "cannot read the experiment file: {e}{}",
                    Experiment::suggestion(path)
                ),
            }
        })?;
        Experiment::from_yaml(path, &text)
    }

    /// For a relative path that names no file: "; did you mean experiments/<path>?" when that
    /// file exists (the experiments live there), else nothing.
    fn suggestion(path: &Path) -> String {
        let nearby = Path::new("experiments").join(path);
        if path.is_relative() && !path.exists() && nearby.is_file() {
            format!("; did you mean {}?", nearby.display())
        } else {
            String::new()
        }
    }

    /// Validates experiment text as if read from `path` (included files are relative to it).
    pub fn from_yaml(path: &Path, text: &str) -> Result<Experiment, ConfigError> {
        let file: ExperimentFile = parse_yaml(path, text).map_err(|e| {
            // A motor string YAML read as a number (`.inf`) may fail the parse; say that.
            check_texts(path, text).err().unwrap_or(e)
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        let mut grid = resolve_grid(path, &file.grid)?;
        let vocabularies = resolve_vocabularies(path, text, base, &file.vocabularies)?;
        match &vocabularies.source {
            Some(included) => check_texts(included, &vocabularies.yaml)?,
            None => check_texts(path, text)?,
        }
        check_vocabularies(path, &file.vocabularies, &vocabularies)?;
        match &file.grid.vocabularies.value {
            VocabularyAxis::All => {
                grid.vocabularies =
                    all_vocabularies(path, file.grid.vocabularies.referenced, &vocabularies)?;
            }
            VocabularyAxis::Listed(listed) => {
                if let Some(outline) = vocabularies.outline() {
                    let defined: Vec<&str> = outline.iter().map(|(n, _)| n.as_str()).collect();
                    for v in listed {
                        if !defined.contains(&v.value.0.as_str()) {
                            return Err(ConfigError::at(
                                path,
                                v.referenced,
                                format!(
                                    "grid.vocabularies: '{}' is not defined in {}; defined: {}",
                                    v.value.0,
                                    vocabularies.origin(),
                                    defined.join(", ")
                                ),
                            ));
                        }
                    }
                }
            }
        }
        let gait = match &file.gait {
            None => GaitParams::builtin(),
            Some(p) => {
                let gait_path = base.join(&p.value);
                let text =
                    crate::files::read_text(&gait_path, crate::files::TEXT_LIMIT).map_err(|e| {
                        ConfigError::at(
                            path,
                            p.referenced,
                            format!("gait: cannot read '{}': {e}", gait_path.display()),
                        )
                    })?;
                parse_gait(&gait_path, &text)?
            }
        };
        let learning = resolve_learning(path, file.learning.as_ref(), &grid)?;
        let mjcf = match &file.mjcf {
            None => MjcfSource::builtin(),
            Some(dir) => MjcfSource::from_dir(&base.join(&dir.value)).map_err(|e| {
                ConfigError::at(
                    path,
                    dir.referenced,
                    format!(
                        "mjcf: {e}; valid: a folder laid out like mjcf/ (minidog6m.xml, \
                         heads/original.xml, heads/vertical.xml, heads/round.xml), relative to \
                         this file"
                    ),
                )
            })?,
        };
        let physics = match file.physics {
            None => PhysicsConfig::default(),
            Some(p) => {
                let settings =
                    |timestep: Option<Timestep>, memory: Option<MemoryBytes>| PhysicsSettings {
                        timestep: timestep.map(|s| s.0),
                        memory_bytes: memory.map(|m| m.0),
                    };
                let body = body_params(path, &p)?;
                PhysicsConfig {
                    all: settings(p.timestep, p.memory_bytes),
                    heads: p
                        .heads
                        .into_iter()
                        .map(|(h, f)| (h.0, settings(f.timestep, f.memory_bytes)))
                        .collect(),
                    body,
                }
            }
        };
        let servo: ServoParams = overridden(path, text, "servo", file.servo.as_ref(), 0.0)?;
        // Durations must span at least one control tick: a shorter one simulates nothing.
        let tick = servo.control_period_s;
        let hold = &file.search.hold_s;
        let rule = ranges::rule("search.hold_s").expect("search.hold_s has a rule");
        check_field(
            text,
            hold.referenced,
            "search.hold_s",
            rule,
            &ranges::Value::Number(hold.value.0),
            tick,
        )
        .map_err(|m| ConfigError::at(path, hold.referenced, m))?;
        let criteria: StandCriteria =
            overridden(path, text, "criteria", file.criteria.as_ref(), tick)?;
        let knockdown: KnockdownParams =
            overridden(path, text, "knockdown", file.knockdown.as_ref(), tick)?;
        let window_ticks = (criteria.still_for_s / servo.control_period_s).ceil();
        if window_ticks > RECENT_TICKS as f64 {
            let location = file
                .criteria
                .as_ref()
                .and_then(|c| c.get("still_for_s"))
                .map_or(Location::UNKNOWN, |v| v.referenced);
            return Err(ConfigError::at(
                path,
                location,
                format!(
                    "criteria.still_for_s: {} s is {window_ticks} control ticks; the robot \
                     remembers its motion for {RECENT_TICKS} ticks ({} s), so use at most that",
                    criteria.still_for_s,
                    RECENT_TICKS as f64 * servo.control_period_s
                ),
            ));
        }
        Ok(Experiment {
            name: file.name.0,
            seed: file.seed.0,
            jobs: file.jobs.map_or(DEFAULT_JOBS, |j| j.0 as usize),
            file: path.to_owned(),
            grid,
            search: SearchConfig {
                depth: file.search.depth.0 as usize,
                hold_s: file.search.hold_s.value.0,
                sensitivity: file.search.sensitivity.0,
            },
            gait,
            knockdown,
            servo,
            criteria,
            learning,
            logging: file.logging.0,
            vocabularies,
            mjcf,
            physics,
        })
    }

    /// The configuration as canonical JSON (sorted keys, no layout): what the hash covers and
    /// what logs and `experiment.json` record.
    pub fn canonical_json(&self) -> String {
        let value = serde_json::to_value(self).expect("an experiment serialises");
        canonical(&value)
    }
}

/// JSON text with object keys sorted at every level, whatever map type serde_json was built with.
pub fn canonical(value: &serde_json::Value) -> String {
    fn sorted(v: &serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Object(map) => {
                let ordered: BTreeMap<&String, serde_json::Value> =
                    map.iter().map(|(k, v)| (k, sorted(v))).collect();
                serde_json::Value::Object(
                    ordered.into_iter().map(|(k, v)| (k.clone(), v)).collect(),
                )
            }
            serde_json::Value::Array(items) => {
                serde_json::Value::Array(items.iter().map(sorted).collect())
            }
            other => other.clone(),
        }
    }
    serde_json::to_string(&sorted(value)).expect("JSON values serialise")
}

fn resolve_grid(path: &Path, grid: &GridFile) -> Result<GridAxes, ConfigError> {
    /// `list` is written at `at`.
    fn axis<T: Clone, K: Ord + fmt::Display>(
        path: &Path,
        name: &str,
        at: Location,
        list: &[Spanned<T>],
        key: impl Fn(&T) -> K,
        valid: &str,
    ) -> Result<Vec<T>, ConfigError> {
        if list.is_empty() {
            return Err(ConfigError::at(
                path,
                at,
                format!("grid.{name} is empty; list at least one ({valid})"),
            ));
        }
        let mut seen = BTreeSet::new();
        for item in list {
            let k = key(&item.value);
            let text = k.to_string();
            if !seen.insert(k) {
                return Err(ConfigError::at(
                    path,
                    item.referenced,
                    format!(
                        "grid.{name}: '{text}' is listed twice; each cell must be unique, so \
                         list each {} once",
                        match name {
                            "vocabularies" => "vocabulary",
                            other => other.trim_end_matches('s'),
                        }
                    ),
                ));
            }
        }
        Ok(list.iter().map(|s| s.value.clone()).collect())
    }
    Ok(GridAxes {
        vocabularies: match &grid.vocabularies.value {
            VocabularyAxis::Listed(names) => axis(
                path,
                "vocabularies",
                grid.vocabularies.referenced,
                names,
                |n: &Name| n.0.clone(),
                "vocabulary names, or all",
            )?
            .into_iter()
            .map(|n| n.0)
            .collect(),
            // Filled in from the vocabularies document once it is read (`all_vocabularies`).
            VocabularyAxis::All => Vec::new(),
        },
        heads: axis(
            path,
            "heads",
            grid.heads.referenced,
            &grid.heads.value,
            |h: &HeadName| h.0.name(),
            "original, vertical, round",
        )?
        .into_iter()
        .map(|h| h.0)
        .collect(),
        // Only canonical ground names parse ("up22.5" is refused: it is written "up22").
        grounds: axis(
            path,
            "grounds",
            grid.grounds.referenced,
            &grid.grounds.value,
            |g: &Ground| g.name(),
            crate::robot::ground::GROUND_HELP,
        )?,
    })
}

/// `grid.vocabularies: all` (written at `at`): the names of every vocabulary in `doc`, in its
/// order. Each must be usable as a name, as if it were listed.
fn all_vocabularies(
    path: &Path,
    at: Location,
    doc: &VocabularyDoc,
) -> Result<Vec<String>, ConfigError> {
    let origin = doc.origin();
    let Some(outline) = doc.outline() else {
        return Err(ConfigError::at(
            path,
            at,
            format!(
                "grid.vocabularies: all needs the vocabularies in {origin} written as \
                 vocabularies: [{{name, primitives: [...]}}, ...] with text names, and they are \
                 not; valid: that shape, or a list of the vocabulary names to grid"
            ),
        ));
    };
    if outline.is_empty() {
        return Err(ConfigError::at(
            path,
            at,
            format!(
                "grid.vocabularies: all, but {origin} defines no vocabularies; define at least \
                 one there"
            ),
        ));
    }
    let mut names = Vec::with_capacity(outline.len());
    for (name, _) in outline {
        check_name(&name).map_err(|m| {
            ConfigError::at(
                path,
                at,
                format!(
                    "grid.vocabularies: all takes every vocabulary of {origin}, and vocabulary \
                     {m}; rename it there, or list the vocabularies to grid"
                ),
            )
        })?;
        names.push(name);
    }
    Ok(names)
}

fn resolve_vocabularies(
    path: &Path,
    text: &str,
    base: &Path,
    value: &Spanned<serde_json::Value>,
) -> Result<VocabularyDoc, ConfigError> {
    match &value.value {
        serde_json::Value::String(include) => {
            let file = base.join(include);
            let yaml = crate::files::read_text(&file, crate::files::TEXT_LIMIT).map_err(|e| {
                ConfigError::at(
                    path,
                    value.referenced,
                    format!(
                        "vocabularies: cannot read '{}': {e}; valid: a path relative to this \
                         file, or the vocabularies written inline",
                        file.display()
                    ),
                )
            })?;
            let document: serde_json::Value = parse_yaml(&file, &yaml)
                .map_err(|e| check_texts(&file, &yaml).err().unwrap_or(e))?;
            Ok(VocabularyDoc {
                source: Some(file),
                yaml,
                document,
            })
        }
        serde_json::Value::Array(_) | serde_json::Value::Object(_) => {
            let document = serde_json::json!({ "vocabularies": value.value });
            let yaml = serde_saphyr::to_string(&document).map_err(|e| {
                ConfigError::at(path, value.referenced, format!("vocabularies: {e}"))
            })?;
            Ok(VocabularyDoc {
                source: None,
                yaml,
                document,
            })
        }
        _ => Err(ConfigError::at(
            path,
            value.referenced,
            format!(
                "vocabularies: {} is neither a file name nor a list; valid: a path such as \
                 vocabularies.yaml (relative to this file, quoted if YAML could read it as a \
                 number), or the vocabularies inline",
                match source_at(text, value.referenced) {
                    written if written.is_empty() => "an empty value".to_owned(),
                    written => shown(&written),
                }
            ),
        )),
    }
}

/// Parses the vocabularies the way the cells will, so a broken rule (wrong number of motors, a
/// bad motor symbol, too few primitives, a duplicate) is reported now, where it is written.
fn check_vocabularies(
    path: &Path,
    value: &Spanned<serde_json::Value>,
    doc: &VocabularyDoc,
) -> Result<(), ConfigError> {
    let Err(err) = Vocabularies::from_yaml(&doc.yaml) else {
        return Ok(());
    };
    // Included: locations are in that file. Inline: the text was regenerated, so point at the
    // experiment file's `vocabularies:`.
    let (file, fallback) = match &doc.source {
        Some(file) => (file.as_path(), Location::UNKNOWN),
        None => (path, value.referenced),
    };
    match &err {
        VocabularyError::Yaml(e) if doc.source.is_some() => {
            Err(ConfigError::yaml(file, &doc.yaml, e))
        }
        VocabularyError::Yaml(e) => {
            let (ConfigError::At { message, .. } | ConfigError::File { message, .. }) =
                ConfigError::yaml(file, &doc.yaml, e);
            Err(ConfigError::at(
                path,
                fallback,
                // The regenerated text's own keys may already say `vocabularies`.
                if message.starts_with("vocabularies") {
                    message
                } else {
                    format!("vocabularies: {message}")
                },
            ))
        }
        other => {
            // Rules about one vocabulary: point at its name.
            #[derive(Deserialize)]
            struct Named {
                name: Spanned<String>,
            }
            #[derive(Deserialize)]
            struct Outline {
                vocabularies: Vec<Named>,
            }
            let name = match other {
                VocabularyError::Size { vocabulary, .. }
                | VocabularyError::BadName { vocabulary, .. }
                | VocabularyError::DuplicatePrimitive { vocabulary, .. }
                | VocabularyError::DuplicateMotors { vocabulary, .. }
                | VocabularyError::DuplicateVocabulary(vocabulary) => Some(vocabulary.as_str()),
                _ => None,
            };
            let location = match (&doc.source, name) {
                (Some(_), Some(name)) => serde_saphyr::from_str::<Outline>(&doc.yaml)
                    .ok()
                    .and_then(|o| {
                        o.vocabularies
                            .into_iter()
                            .rfind(|v| v.name.value == name)
                            .map(|v| v.name.referenced)
                    })
                    .unwrap_or(Location::UNKNOWN),
                _ => fallback,
            };
            Err(ConfigError::at(
                file,
                location,
                format!("vocabularies: {other}"),
            ))
        }
    }
}

fn resolve_learning(
    path: &Path,
    learning: Option<&Spanned<LearningFile>>,
    grid: &GridAxes,
) -> Result<LearningConfig, ConfigError> {
    let Some(spanned) = learning else {
        return Ok(LearningConfig {
            enabled: false,
            epsilon: LearningConfig::PAPER_EPSILON,
            alpha: LearningConfig::PAPER_ALPHA,
            gamma: LearningConfig::PAPER_GAMMA,
            lambda: LearningConfig::PAPER_LAMBDA,
            seeds: 0,
            episodes: 0,
            grounds: Vec::new(),
        });
    };
    let l = &spanned.value;
    let need = |field: &str, v: Option<u64>| -> Result<u64, ConfigError> {
        match (v, l.enabled.0) {
            (Some(c), _) => Ok(c),
            (None, false) => Ok(0),
            (None, true) => Err(ConfigError::at(
                path,
                spanned.referenced,
                format!(
                    "learning.{field} is missing; learning is enabled, so give a whole number of \
                     at least 1 (or set enabled: false)"
                ),
            )),
        }
    };
    let grounds = match &l.grounds {
        None => vec![Ground::FLAT],
        Some(list) => {
            let mut out = Vec::new();
            for g in list {
                if !grid.grounds.contains(&g.value) {
                    return Err(ConfigError::at(
                        path,
                        g.referenced,
                        format!(
                            "learning.grounds: '{}' is not one of grid.grounds ({})",
                            g.value,
                            grid.grounds
                                .iter()
                                .map(Ground::name)
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    ));
                }
                if !out.contains(&g.value) {
                    out.push(g.value);
                }
            }
            out
        }
    };
    Ok(LearningConfig {
        enabled: l.enabled.0,
        epsilon: l.epsilon.map_or(LearningConfig::PAPER_EPSILON, |u| u.0),
        alpha: l.alpha.map_or(LearningConfig::PAPER_ALPHA, |u| u.0),
        gamma: l.gamma.map_or(LearningConfig::PAPER_GAMMA, |u| u.0),
        lambda: l.lambda.map_or(LearningConfig::PAPER_LAMBDA, |u| u.0),
        seeds: need("seeds", l.seeds.map(|c| c.0))?,
        episodes: need("episodes", l.episodes.map(|c| c.0))?,
        grounds,
    })
}

/// `T::default()` with the fields given in the file replaced; each replaced field is checked
/// alone against its rule in [`ranges::FIELDS`] so an error points at it, shows it as written
/// and says what is valid. `tick` is one control tick, s (the shortest valid duration).
fn overridden<T>(
    path: &Path,
    text: &str,
    section: &str,
    overrides: Option<&Overrides>,
    tick: f64,
) -> Result<T, ConfigError>
where
    T: Default + Serialize + DeserializeOwned,
{
    let defaults = serde_json::to_value(T::default()).expect("parameters serialise");
    let Some(overrides) = overrides else {
        return Ok(T::default());
    };
    let serde_json::Value::Object(fields) = &defaults else {
        unreachable!("parameter structs serialise to objects")
    };
    let valid: Vec<&str> = fields.keys().map(String::as_str).collect();
    let mut merged = fields.clone();
    for (key, value) in overrides {
        let at = |message: String| ConfigError::at(path, value.referenced, message);
        if !fields.contains_key(key) {
            return Err(at(unknown_key(section, key, &valid)));
        }
        let name = format!("{section}.{key}");
        if let Some(field) = ranges::rule(&name) {
            check_field(text, value.referenced, &name, field, &value.value.0, tick).map_err(&at)?;
        }
        let json = value.value.to_json();
        let mut one = fields.clone();
        one.insert(key.clone(), json.clone());
        if serde_json::from_value::<T>(serde_json::Value::Object(one)).is_err() {
            return Err(at(format!(
                "{name} {} is not valid here; the default is {}",
                shown(&source_at(text, value.referenced)),
                fields[key]
            )));
        }
        merged.insert(key.clone(), json);
    }
    Ok(serde_json::from_value(serde_json::Value::Object(merged))
        .expect("each field was checked alone"))
}

/// One motor's sinusoid in a gait file, each number with its location.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SinusoidFile {
    amplitude_deg: Spanned<Written>,
    frequency_hz: Spanned<Written>,
    offset_deg: Spanned<Written>,
    phase_deg: Spanned<Written>,
}

/// A gait file as written (the fields of [`GaitParams`]).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GaitFile {
    front_left: SinusoidFile,
    front_right: SinusoidFile,
    hind_left: SinusoidFile,
    hind_right: SinusoidFile,
    bend: SinusoidFile,
    twist: SinusoidFile,
}

/// Reads a gait file, every number checked against its range (`ranges`: frequencies above 0,
/// offsets within the joint's range, …) where it is written.
fn parse_gait(path: &Path, text: &str) -> Result<GaitParams, ConfigError> {
    let file: GaitFile = parse_yaml(path, text)?;
    let sinusoid = |motor: &str, s: &SinusoidFile| -> Result<Sinusoid, ConfigError> {
        let get = |field: &str, v: &Spanned<Written>| -> Result<f64, ConfigError> {
            let name = format!("{motor}.{field}");
            let rule = ranges::rule(&format!("gait.{name}")).expect("every gait field has a rule");
            check_field(text, v.referenced, &name, rule, &v.value.0, 0.0)
                .map_err(|m| ConfigError::at(path, v.referenced, m))?;
            match v.value.0 {
                ranges::Value::Number(n) => Ok(n),
                _ => unreachable!("a rule for numbers passed only a number"),
            }
        };
        Ok(Sinusoid {
            amplitude_deg: get("amplitude_deg", &s.amplitude_deg)?,
            frequency_hz: get("frequency_hz", &s.frequency_hz)?,
            offset_deg: get("offset_deg", &s.offset_deg)?,
            phase_deg: get("phase_deg", &s.phase_deg)?,
        })
    };
    Ok(GaitParams {
        front_left: sinusoid("front_left", &file.front_left)?,
        front_right: sinusoid("front_right", &file.front_right)?,
        hind_left: sinusoid("hind_left", &file.hind_left)?,
        hind_right: sinusoid("hind_right", &file.hind_right)?,
        bend: sinusoid("bend", &file.bend)?,
        twist: sinusoid("twist", &file.twist)?,
    })
}

#[cfg(test)]
mod tests {
    use super::scalars::NAME_RULE;
    use super::wording::{keys_at, scalar_at};
    use super::*;

    #[test]
    fn unknown_keys_name_the_closest_valid_one() {
        let search = ["depth", "hold_s", "sensitivity"];
        for (section, key, message) in [
            (
                "search",
                "deph",
                "unknown key 'deph' in search; did you mean 'depth'? valid keys: depth, hold_s, \
                 sensitivity",
            ),
            (
                "search",
                "hold",
                "unknown key 'hold' in search; did you mean 'hold_s'? valid keys: depth, hold_s, \
                 sensitivity",
            ),
            (
                "",
                "colour",
                "unknown key 'colour'; valid keys: depth, hold_s, sensitivity",
            ),
        ] {
            assert_eq!(unknown_key(section, key, &search), message);
        }
    }

    #[test]
    fn locations_are_cut_out_of_messages() {
        for (raw, clean) in [
            (
                "invalid value at line 9, column 11; valid: x",
                "invalid value; valid: x",
            ),
            ("unknown field `a` at line 3 column 1", "unknown field `a`"),
            ("no location here", "no location here"),
            (
                "at line without numbers at line x",
                "at line without numbers at line x",
            ),
        ] {
            assert_eq!(strip_location(raw), clean);
        }
    }

    #[test]
    fn values_and_keys_are_read_from_the_text() {
        let text =
            "search:\n  depth: 2 # two\n  hold: [1, 2]\nv:\n  - { name: a, motors: 000000 }\n";
        assert_eq!(scalar_at(text, (2, 10)), "2");
        assert_eq!(scalar_at(text, (3, 9)), "[1, 2]");
        assert_eq!(scalar_at(text, (5, 24)), "000000");
        assert_eq!(keys_at(text, (2, 10)), ["search", "depth"]);
        assert_eq!(keys_at(text, (2, 3)), ["search"]);
        assert_eq!(keys_at(text, (5, 24)), ["v", "motors"]);
        assert_eq!(keys_at(text, (1, 1)), Vec::<String>::new());
        assert_eq!(scalar_at(text, (9, 1)), "");
        assert_eq!(scalar_at("a: \n", (1, 2)), "");
    }

    #[test]
    fn long_values_are_cut() {
        let long = "x".repeat(1_000_000);
        let s = shown(&long);
        assert!(
            s.ends_with("…(1000000 characters)") && s.chars().count() < 110,
            "{s}"
        );
        assert_eq!(shown("short"), "short");
        let m = limit(&format!("'{long}' and {}", "word ".repeat(10_000)));
        assert!(m.chars().count() < 2100, "{}", m.len());
    }

    #[test]
    fn names_are_safe_as_file_names() {
        for ok in ["V1", "full_grid", "a-b.c"] {
            assert!(check_name(ok).is_ok(), "{ok}");
        }
        for bad in ["", ".hidden", "a/b", "a b", "é", &"x".repeat(101)] {
            assert!(check_name(bad).is_err(), "{bad}");
        }
    }

    fn grid_file(vocabularies: &str) -> Result<GridFile, String> {
        let text = format!("vocabularies: {vocabularies}\nheads: [round]\ngrounds: [flat]\n");
        parse_yaml(Path::new("g.yaml"), &text).map_err(|e| e.to_string())
    }

    #[test]
    fn grid_vocabularies_are_a_list_or_all() {
        let grid = grid_file("all").unwrap();
        assert!(matches!(grid.vocabularies.value, VocabularyAxis::All));
        assert_eq!(
            (
                grid.vocabularies.referenced.line(),
                grid.vocabularies.referenced.column()
            ),
            (1, 15)
        );
        let grid = grid_file("\"all\"").unwrap();
        assert!(matches!(grid.vocabularies.value, VocabularyAxis::All));
        // A listed name keeps its own location (for 'listed twice' and 'not defined').
        let grid = grid_file("[V1, V2]").unwrap();
        let VocabularyAxis::Listed(names) = &grid.vocabularies.value else {
            panic!("a list is Listed");
        };
        let at: Vec<(&str, u64, u64)> = names
            .iter()
            .map(|n| {
                let r = n.referenced;
                (n.value.0.as_str(), r.line(), r.column())
            })
            .collect();
        assert_eq!(at, [("V1", 1, 16), ("V2", 1, 20)]);
        let grid = grid_file("\n  - V1\n  - V2").unwrap();
        let VocabularyAxis::Listed(names) = &grid.vocabularies.value else {
            panic!("a block list is Listed");
        };
        assert_eq!(names[1].referenced.line(), 3);
        for bad in ["V1", "ALL", "'all, V1'", "3", "true", "{ V1: x }", "~"] {
            let err = grid_file(bad).expect_err(bad);
            assert!(err.starts_with("g.yaml:1:"), "{bad}: {err}");
            assert!(
                err.contains("neither a list of vocabulary names nor all")
                    && err.contains("valid: a list of vocabulary names such as [V1, V2], or all"),
                "{bad}: {err}"
            );
        }
        let err = grid_file("[V1, a/b]").unwrap_err();
        assert!(
            err.starts_with("g.yaml:1:") && err.contains("'a/b' is not a usable name"),
            "{err}"
        );
    }

    fn doc(document: serde_json::Value) -> VocabularyDoc {
        VocabularyDoc {
            source: Some(PathBuf::from("v.yaml")),
            yaml: String::new(),
            document,
        }
    }

    #[test]
    fn all_takes_the_names_in_document_order_or_says_why_not() {
        let at = grid_file("all").unwrap().vocabularies.referenced;
        let path = Path::new("g.yaml");
        let named = |names: &[&str]| {
            let list: Vec<serde_json::Value> = names
                .iter()
                .map(|n| serde_json::json!({ "name": n, "primitives": ["a", "b", "c", "d"] }))
                .collect();
            doc(serde_json::json!({ "vocabularies": list }))
        };
        assert_eq!(
            all_vocabularies(path, at, &named(&["V3", "V1", "V2"])).unwrap(),
            ["V3", "V1", "V2"]
        );
        let err = |d: &VocabularyDoc| all_vocabularies(path, at, d).unwrap_err().to_string();
        for shapeless in [
            serde_json::json!({ "vocabularies": "elsewhere" }),
            serde_json::json!({ "vocabularies": [{ "name": 7, "primitives": [] }] }),
            serde_json::json!({ "vocabularies": [{ "name": "V1" }] }),
        ] {
            let e = err(&doc(shapeless));
            assert!(
                e.starts_with(
                    "g.yaml:1:15: grid.vocabularies: all needs the vocabularies in v.yaml"
                ) && e.contains("valid: that shape, or a list of the vocabulary names"),
                "{e}"
            );
        }
        let e = err(&named(&[]));
        assert!(
            e.starts_with("g.yaml:1:15:") && e.contains("v.yaml defines no vocabularies"),
            "{e}"
        );
        let e = err(&named(&["V1", "../V2"]));
        assert!(
            e.starts_with("g.yaml:1:15:")
                && e.contains("'../V2' is not a usable name")
                && e.contains(NAME_RULE),
            "{e}"
        );
    }
}
