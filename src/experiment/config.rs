//! Experiment files (YAML): parsing, validation and the resolved [`Experiment`].
//!
//! Every error names the file, line and column, the offending value and what would be valid.
//! Values are range-checked while they are deserialised (the newtypes below), so serde-saphyr
//! attaches the location of the value itself; checks across values use [`Spanned`] locations.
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
//! ```
//!
//! The folder's texts are part of the config hash (its path is not); `physics:` is part of the
//! canonical form only when it changes something, so files without it keep their hash.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer, Serialize};
use serde_saphyr::{Location, Spanned};

use crate::primitives::{Vocabularies, VocabularyError};
use crate::robot::gait::GaitParams;
use crate::robot::knockdown::KnockdownParams;
use crate::robot::model::{MjcfSource, PhysicsOverrides};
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
        if location.line() == 0 {
            return ConfigError::File {
                path: path.to_owned(),
                message: message.into(),
            };
        }
        ConfigError::At {
            path: path.to_owned(),
            line: location.line(),
            column: location.column(),
            message: message.into(),
        }
    }

    fn yaml(path: &Path, err: &serde_saphyr::Error) -> ConfigError {
        let options = serde_saphyr::render_options! { snippets: serde_saphyr::SnippetMode::Off };
        // The plain rendering includes " at line L, column C"; we put the location in front.
        let message = strip_location(&err.render_with_options(options));
        ConfigError::at(path, err.location().unwrap_or(Location::UNKNOWN), message)
    }
}

/// Parses YAML text into `T`, with errors located in `path`.
pub fn parse_yaml<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T, ConfigError> {
    serde_saphyr::from_str(text).map_err(|e| ConfigError::yaml(path, &e))
}

// ---- validated scalars: the error is raised where the value is, naming it and the range ----

/// A YAML scalar read as a number, or an error that shows what was there instead.
enum Num {
    Float(f64),
    Int(i128),
}

struct NumVisitor;

impl serde::de::Visitor<'_> for NumVisitor {
    type Value = Num;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number")
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Num, E> {
        Ok(Num::Float(v))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Num, E> {
        Ok(Num::Int(v as i128))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Num, E> {
        Ok(Num::Int(v as i128))
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Num, E> {
        Err(E::custom(format!("'{v}' is not a number")))
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<Num, E> {
        Err(E::custom(format!("{v} is not a number")))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<Num, E> {
        Err(E::custom("an empty value is not a number"))
    }
}

fn number<'de, D: Deserializer<'de>>(d: D, what: &str) -> Result<Num, D::Error> {
    d.deserialize_any(NumVisitor)
        .map_err(|e| D::Error::custom(format!("{}; {what}", strip_location(&e.to_string()))))
}

fn finite_number<'de, D: Deserializer<'de>>(d: D, what: &str) -> Result<f64, D::Error> {
    let v = match number(d, what)? {
        Num::Float(v) => v,
        Num::Int(i) => i as f64,
    };
    if !v.is_finite() {
        return Err(D::Error::custom(format!("{v} is not finite; {what}")));
    }
    Ok(v)
}

/// Removes serde-saphyr's " at line L, column C" from a message (we print the location first).
fn strip_location(message: &str) -> String {
    fn digits(s: &str) -> usize {
        s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len())
    }
    let mut out = message.to_owned();
    let mut from = 0;
    while let Some(found) = out[from..].find(" at line ") {
        let at = from + found;
        let mut end = at + " at line ".len();
        let n = digits(&out[end..]);
        end += n;
        let rest = &out[end..];
        let sep = [", column ", " column "]
            .into_iter()
            .find(|p| rest.starts_with(p));
        match sep {
            Some(p) if n > 0 && digits(&rest[p.len()..]) > 0 => {
                end += p.len() + digits(&rest[p.len()..]);
                out.replace_range(at..end, "");
            }
            _ => from = at + 1,
        }
    }
    out.trim_end().to_owned()
}

/// A positive, finite duration in seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
struct Seconds(f64);

impl<'de> Deserialize<'de> for Seconds {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let what = "valid: a positive, finite number of seconds";
        let v = finite_number(d, what)?;
        if v <= 0.0 {
            return Err(D::Error::custom(format!("{v} s is not positive; {what}")));
        }
        Ok(Seconds(v))
    }
}

/// A probability or rate in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
struct Unit(f64);

impl<'de> Deserialize<'de> for Unit {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let what = "valid: a number from 0 to 1";
        let v = finite_number(d, what)?;
        if !(0.0..=1.0).contains(&v) {
            return Err(D::Error::custom(format!("{v} is outside [0, 1]; {what}")));
        }
        Ok(Unit(v))
    }
}

/// An integer within an inclusive range, named for the message.
fn bounded<'de, D: Deserializer<'de>>(d: D, lo: u64, hi: u64, what: &str) -> Result<u64, D::Error> {
    let valid = format!("valid: a whole number of {what} from {lo} to {hi}");
    let v = match number(d, &valid)? {
        Num::Int(i) => i,
        Num::Float(f) => {
            return Err(D::Error::custom(format!(
                "{f} is not a whole number; {valid}"
            )));
        }
    };
    if v < lo as i128 || v > hi as i128 {
        return Err(D::Error::custom(format!("{v} is out of range; {valid}")));
    }
    Ok(v as u64)
}

macro_rules! bounded_int {
    ($name:ident, $lo:expr, $hi:expr, $what:expr) => {
        #[derive(Debug, Clone, Copy, PartialEq, Serialize)]
        #[serde(transparent)]
        struct $name(u64);
        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                bounded(d, $lo, $hi, $what).map($name)
            }
        }
    };
}

bounded_int!(Jobs, 1, 512, "worker threads");
bounded_int!(Depth, 1, 12, "primitives per sequence");
bounded_int!(Count, 1, 1_000_000_000, "repetitions");
bounded_int!(MemoryBytes, 1024, 1 << 36, "bytes");

/// A random seed: any whole number from 0 to 2^64 − 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
struct Seed(u64);

impl<'de> Deserialize<'de> for Seed {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let valid = format!("valid: a whole number from 0 to {}", u64::MAX);
        match number(d, &valid)? {
            Num::Int(i) if (0..=u64::MAX as i128).contains(&i) => Ok(Seed(i as u64)),
            Num::Int(i) => Err(D::Error::custom(format!("{i} is out of range; {valid}"))),
            Num::Float(f) => Err(D::Error::custom(format!(
                "{f} is not a whole number; {valid}"
            ))),
        }
    }
}

/// A yes/no setting: `true` or `false`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(transparent)]
struct Flag(bool);

struct FlagVisitor;

impl serde::de::Visitor<'_> for FlagVisitor {
    type Value = Flag;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("true or false")
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<Flag, E> {
        Ok(Flag(v))
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Flag, E> {
        Err(E::custom(format!(
            "'{v}' is not true or false; valid: true, false"
        )))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Flag, E> {
        Err(E::custom(format!(
            "{v} is not true or false; valid: true, false"
        )))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Flag, E> {
        Err(E::custom(format!(
            "{v} is not true or false; valid: true, false"
        )))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Flag, E> {
        Err(E::custom(format!(
            "{v} is not true or false; valid: true, false"
        )))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<Flag, E> {
        Err(E::custom(
            "an empty value is not true or false; valid: true, false",
        ))
    }
}

impl<'de> Deserialize<'de> for Flag {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(FlagVisitor)
    }
}

/// A name that is safe as a file-name component: letters, digits, `_`, `-`, `.`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(transparent)]
struct Name(String);

const NAME_RULE: &str = "valid: letters, digits, '_', '-' and '.', not starting with '.'";

fn check_name(s: &str) -> Result<(), String> {
    let ok = !s.is_empty()
        && !s.starts_with('.')
        && s.len() <= 100
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(format!("'{s}' is not a usable name; {NAME_RULE}"))
    }
}

impl<'de> Deserialize<'de> for Name {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        check_name(&s).map_err(D::Error::custom)?;
        Ok(Name(s))
    }
}

// ---- the file as written ----

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    name: Name,
    seed: Seed,
    #[serde(default)]
    jobs: Option<Jobs>,
    grid: GridFile,
    search: SearchFile,
    #[serde(default)]
    gait: Option<Spanned<PathBuf>>,
    #[serde(default)]
    knockdown: Option<Overrides>,
    #[serde(default)]
    servo: Option<Overrides>,
    #[serde(default)]
    criteria: Option<Overrides>,
    #[serde(default)]
    learning: Option<Spanned<LearningFile>>,
    #[serde(default)]
    logging: LogLevel,
    vocabularies: Spanned<serde_json::Value>,
    #[serde(default)]
    mjcf: Option<Spanned<PathBuf>>,
    #[serde(default)]
    physics: Option<PhysicsFile>,
}

/// `physics:` — overrides of the MJCF's physics for every head, and per head.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PhysicsFile {
    #[serde(default)]
    timestep: Option<Seconds>,
    #[serde(default)]
    memory_bytes: Option<MemoryBytes>,
    #[serde(default)]
    heads: BTreeMap<Head, PhysicsHeadFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PhysicsHeadFile {
    #[serde(default)]
    timestep: Option<Seconds>,
    #[serde(default)]
    memory_bytes: Option<MemoryBytes>,
}

/// Field-by-field replacements of a parameter struct's defaults.
type Overrides = BTreeMap<String, Spanned<serde_json::Value>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFile {
    /// A list of names, or `all`; see [`VocabularyAxis`].
    vocabularies: Spanned<VocabularyAxis>,
    heads: Spanned<Vec<Spanned<Head>>>,
    grounds: Spanned<Vec<Spanned<Ground>>>,
}

/// `grid.vocabularies` as written: names of vocabularies in the vocabularies document (each with
/// its location, for the errors about it), or `all`: every vocabulary the document defines, in
/// its order (expanded to the names once the document is read, see [`all_vocabularies`]).
#[derive(Debug)]
enum VocabularyAxis {
    All,
    Listed(Vec<Spanned<Name>>),
}

const VOCABULARY_AXIS_RULE: &str = "valid: a list of vocabulary names such as [V1, V2], or all \
     (every vocabulary of the vocabularies document, in its order)";

/// Accepts a sequence of names or the string `all`, without buffering (serde-saphyr's [`Spanned`]
/// locations of the listed names survive only if they are read straight from the YAML).
struct VocabularyAxisVisitor;

impl<'de> serde::de::Visitor<'de> for VocabularyAxisVisitor {
    type Value = VocabularyAxis;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a list of vocabulary names, or all")
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> Result<VocabularyAxis, A::Error> {
        let mut names = Vec::new();
        while let Some(name) = seq.next_element::<Spanned<Name>>()? {
            names.push(name);
        }
        Ok(VocabularyAxis::Listed(names))
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<VocabularyAxis, E> {
        if v == "all" {
            return Ok(VocabularyAxis::All);
        }
        Err(E::custom(format!(
            "grid.vocabularies: '{v}' is neither a list of vocabulary names nor all; \
             {VOCABULARY_AXIS_RULE}"
        )))
    }
    fn visit_bool<E: serde::de::Error>(self, v: bool) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<VocabularyAxis, E> {
        Err(not_an_axis(v))
    }
    fn visit_unit<E: serde::de::Error>(self) -> Result<VocabularyAxis, E> {
        Err(not_an_axis("an empty value"))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, _: A) -> Result<VocabularyAxis, A::Error> {
        Err(not_an_axis("a mapping"))
    }
}

fn not_an_axis<E: serde::de::Error>(what: impl fmt::Display) -> E {
    E::custom(format!(
        "grid.vocabularies: {what} is neither a list of vocabulary names nor all; \
         {VOCABULARY_AXIS_RULE}"
    ))
}

impl<'de> Deserialize<'de> for VocabularyAxis {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(VocabularyAxisVisitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SearchFile {
    depth: Depth,
    hold_s: Seconds,
    #[serde(default = "yes")]
    sensitivity: Flag,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LearningFile {
    #[serde(default = "yes")]
    enabled: Flag,
    #[serde(default)]
    epsilon: Option<Unit>,
    #[serde(default)]
    alpha: Option<Unit>,
    #[serde(default)]
    gamma: Option<Unit>,
    #[serde(default)]
    lambda: Option<Unit>,
    #[serde(default)]
    seeds: Option<Count>,
    #[serde(default)]
    episodes: Option<Count>,
    #[serde(default)]
    grounds: Option<Vec<Spanned<Ground>>>,
}

fn yes() -> Flag {
    Flag(true)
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

/// The `physics:` section: settings for every head, and per head (which win).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct PhysicsConfig {
    #[serde(flatten)]
    pub all: PhysicsSettings,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub heads: BTreeMap<Head, PhysicsSettings>,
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
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::File {
            path: path.to_owned(),
            message: format!("cannot read the experiment file: {e}"),
        })?;
        Experiment::from_yaml(path, &text)
    }

    /// Validates experiment text as if read from `path` (included files are relative to it).
    pub fn from_yaml(path: &Path, text: &str) -> Result<Experiment, ConfigError> {
        let file: ExperimentFile = parse_yaml(path, text)?;
        let base = path.parent().unwrap_or(Path::new("."));
        let mut grid = resolve_grid(path, &file.grid)?;
        let vocabularies = resolve_vocabularies(path, base, &file.vocabularies)?;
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
                let text = std::fs::read_to_string(&gait_path).map_err(|e| {
                    ConfigError::at(
                        path,
                        p.referenced,
                        format!("gait: cannot read '{}': {e}", gait_path.display()),
                    )
                })?;
                parse_yaml(&gait_path, &text)?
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
        let physics = file.physics.map_or_else(PhysicsConfig::default, |p| {
            let settings =
                |timestep: Option<Seconds>, memory: Option<MemoryBytes>| PhysicsSettings {
                    timestep: timestep.map(|s| s.0),
                    memory_bytes: memory.map(|m| m.0),
                };
            PhysicsConfig {
                all: settings(p.timestep, p.memory_bytes),
                heads: p
                    .heads
                    .into_iter()
                    .map(|(h, f)| (h, settings(f.timestep, f.memory_bytes)))
                    .collect(),
            }
        });
        let servo: ServoParams = overridden(path, "servo", file.servo.as_ref())?;
        let criteria: StandCriteria = overridden(path, "criteria", file.criteria.as_ref())?;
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
                hold_s: file.search.hold_s.0,
                sensitivity: file.search.sensitivity.0,
            },
            gait,
            knockdown: overridden(path, "knockdown", file.knockdown.as_ref())?,
            servo,
            criteria,
            learning,
            logging: file.logging,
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
            |h: &Head| h.name(),
            "original, vertical, round",
        )?,
        // Ground names are canonical, so "up22" and "up22.5" are the same ground.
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
    base: &Path,
    value: &Spanned<serde_json::Value>,
) -> Result<VocabularyDoc, ConfigError> {
    match &value.value {
        serde_json::Value::String(include) => {
            let file = base.join(include);
            let yaml = std::fs::read_to_string(&file).map_err(|e| {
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
            let document: serde_json::Value = parse_yaml(&file, &yaml)?;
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
        other => Err(ConfigError::at(
            path,
            value.referenced,
            format!(
                "vocabularies: {other} is neither a file name nor a list; valid: a path such as \
                 vocabularies.yaml (relative to this file), or the vocabularies inline"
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
        VocabularyError::Yaml(e) if doc.source.is_some() => Err(ConfigError::yaml(file, e)),
        VocabularyError::Yaml(e) => {
            let (ConfigError::At { message, .. } | ConfigError::File { message, .. }) =
                ConfigError::yaml(file, e);
            Err(ConfigError::at(
                path,
                fallback,
                format!("vocabularies: {message}"),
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
    let need = |field: &str, v: Option<Count>| -> Result<u64, ConfigError> {
        match (v, l.enabled.0) {
            (Some(c), _) => Ok(c.0),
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
        seeds: need("seeds", l.seeds)?,
        episodes: need("episodes", l.episodes)?,
        grounds,
    })
}

/// `T::default()` with the fields given in the file replaced; each replaced field is checked
/// alone so an error points at it.
fn overridden<T>(
    path: &Path,
    section: &str,
    overrides: Option<&Overrides>,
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
            return Err(at(format!(
                "{section}: unknown field '{key}'; valid fields: {}",
                valid.join(", ")
            )));
        }
        let mut one = fields.clone();
        one.insert(key.clone(), value.value.clone());
        if let Err(e) = serde_json::from_value::<T>(serde_json::Value::Object(one)) {
            return Err(at(format!(
                "{section}.{key}: {} is not valid here ({e}); the default is {}",
                value.value, fields[key]
            )));
        }
        check_ranges(key, &value.value).map_err(|m| at(format!("{section}.{key}: {m}")))?;
        merged.insert(key.clone(), value.value.clone());
    }
    Ok(serde_json::from_value(serde_json::Value::Object(merged))
        .expect("each field was checked alone"))
}

/// Generic rules for parameter fields: numbers finite, `*_s` durations positive (a `[lo, hi]`
/// range of durations non-negative), and every `[lo, hi]` range ordered.
fn check_ranges(key: &str, value: &serde_json::Value) -> Result<(), String> {
    let duration = key.ends_with("_s");
    match value {
        serde_json::Value::Number(n) => {
            let v = n.as_f64().unwrap_or(f64::NAN);
            if duration && !(v > 0.0 && v.is_finite()) {
                return Err(format!("{v} is not a positive, finite number of seconds"));
            }
        }
        serde_json::Value::Array(items) if items.len() == 2 => {
            let lo = items[0].as_f64().unwrap_or(f64::NAN);
            let hi = items[1].as_f64().unwrap_or(f64::NAN);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(format!(
                    "[{lo}, {hi}] is not a range; valid: [low, high] with low <= high"
                ));
            }
            if duration && lo < 0.0 {
                return Err(format!("[{lo}, {hi}]: durations cannot be negative"));
            }
        }
        _ => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
