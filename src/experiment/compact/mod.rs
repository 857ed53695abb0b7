//! The compact cell form: one JSON line per cell holding what the ensemble report reads and no
//! more (no learning curves, evaluations, actions, step counts), so that a whole ensemble can be
//! committed (docs/ensemble-results.md). A full cell record is ~70–560 kB, its compact line
//! ~0.1–6 kB.
//!
//! ```text
//! <out>/compact/<vocabulary>.jsonl   the vocabulary's cells, one line each, in grid order
//! ```
//!
//! A compact line is a pure function of the full record ([`CompactCell::from_record`]), written
//! by [`CompactCell::to_line`] with a fixed field order and sealed with its own sha256, and
//! `compact/manifest.json` seals the files ([`seal`]), so a re-simulated cell can be compared
//! with a committed one byte for byte and a damaged line is never read as a result.

pub mod seal;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::CellId;
use super::paper::PaperCellResult;
use super::store::RecordedAxes;
use super::store::{
    CellRecord, ExperimentRecord, Status, Store, StoreError, atomic_write, parse_record, sync_dir,
};
use crate::robot::Posture;
use crate::robustness::Tally;

/// Version of the compact line layout: 2 is 1 with the line's sha256 at its end ([`seal`]).
pub const COMPACT_FORMAT: &str = "compact/2";
/// The layout before the seal, read only by `runner upgrade`.
pub const UNSEALED_FORMAT: &str = "compact/1";

/// One cell, compact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactCell {
    pub format: String,
    pub cell: CellId,
    pub config_hash: String,
    pub seed: u64,
    pub status: Status,
    pub reason: Option<String>,
    /// `None` unless the status is ok.
    pub result: Option<CompactResult>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactResult {
    pub co: f64,
    pub flx: f64,
    pub bdi: f64,
    pub bdi_per_position: BTreeMap<Posture, f64>,
    pub positions: BTreeMap<Posture, CompactPosition>,
    /// Slope cells: the flat solutions replayed here and how many still succeed.
    pub robustness: Option<Tally>,
    /// Flat cells with learning.
    pub learning: Option<CompactLearning>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactPosition {
    pub reachable: bool,
    pub tried: u64,
    /// Solutions as primitive names, in search order (as in the full record).
    pub solutions: Vec<Vec<String>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactLearning {
    /// Training episodes per seed.
    pub episodes: usize,
    /// One per learning seed, by seed index.
    pub runs: Vec<CompactRun>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactRun {
    pub seed_index: usize,
    /// Training episodes before the first greedy evaluation with 100% success; `None`: never.
    pub episodes_to_full_success: Option<usize>,
    /// Training episodes that succeeded (ε-greedy), of `trained`.
    pub successes: usize,
    pub trained: usize,
}

impl CompactRun {
    /// The training success rate (Table 2's tie-breaker).
    pub fn success_rate(&self) -> f64 {
        self.successes as f64 / self.trained.max(1) as f64
    }
}

impl CompactCell {
    /// The compact form of a full record. Errors when an ok record does not hold a paper cell.
    pub fn from_record(record: &CellRecord) -> Result<CompactCell, String> {
        let result = if record.status == Status::Ok {
            let full: PaperCellResult = serde_json::from_value(record.result.clone())
                .map_err(|e| format!("{}: not a paper cell: {e}", record.cell.key()))?;
            let cell = &full.cell;
            Some(CompactResult {
                co: cell.co,
                flx: cell.flx,
                bdi: cell.bdi,
                bdi_per_position: cell.bdi_per_position.clone(),
                positions: cell
                    .initial_positions
                    .iter()
                    .map(|(p, r)| {
                        let compact = CompactPosition {
                            reachable: r.reachable,
                            tried: r.tried,
                            solutions: r.solutions.clone(),
                        };
                        (*p, compact)
                    })
                    .collect(),
                robustness: cell.robustness,
                learning: full.learning.as_ref().map(|l| CompactLearning {
                    episodes: l.episodes,
                    runs: l
                        .runs
                        .iter()
                        .map(|r| CompactRun {
                            seed_index: r.seed_index,
                            episodes_to_full_success: r.episodes_to_full_success,
                            successes: r.success.iter().filter(|s| **s).count(),
                            trained: r.success.len(),
                        })
                        .collect(),
                }),
            })
        } else {
            None
        };
        Ok(CompactCell {
            format: COMPACT_FORMAT.to_owned(),
            cell: record.cell.clone(),
            config_hash: record.config_hash.clone(),
            seed: record.seed,
            status: record.status,
            reason: record.reason.clone(),
            result,
        })
    }

    /// The line as committed, sealed (no trailing newline).
    pub fn to_line(&self) -> String {
        seal::seal(&serde_json::to_string(self).expect("a compact cell serialises"))
    }

    /// Whether it stands as a result of `hash` (failed cells are redone, as full records are).
    pub fn is_final_for(&self, hash: &str) -> bool {
        self.config_hash == hash && self.status != Status::Failed
    }
}

/// `<out>/compact`.
pub fn compact_dir(out: &Path) -> PathBuf {
    out.join("compact")
}

/// `<out>/compact/<vocabulary>.jsonl`.
pub fn vocabulary_file(out: &Path, vocabulary: &str) -> PathBuf {
    compact_dir(out).join(format!("{vocabulary}.jsonl"))
}

/// A vocabulary's lines, one per cell, each ending in a newline.
pub fn vocabulary_text(cells: &[CompactCell]) -> String {
    let mut text = String::new();
    for c in cells {
        text += &c.to_line();
        text.push('\n');
    }
    text
}

/// Every compact line of `vocabularies` under `<out>/compact` (a vocabulary without a file:
/// none), by cell key, each checked against its seal and the folder's manifest
/// ([`seal::read_folder`]): damaged files are refused, naming the file and line.
pub fn read_vocabularies(
    out: &Path,
    vocabularies: &[String],
) -> Result<BTreeMap<String, CompactCell>, String> {
    let Some(folder) = seal::read_folder(out)? else {
        return Ok(BTreeMap::new());
    };
    let mut cells = BTreeMap::new();
    for v in vocabularies {
        for c in folder.files.get(v).into_iter().flat_map(|f| &f.cells) {
            cells.insert(c.cell.key(), c.clone());
        }
    }
    Ok(cells)
}

/// Whether a vocabulary name is a sampled one (`runner ensemble sample`'s): `E` followed by at
/// least four digits. Sampled vocabularies are committed in whole blocks ([`BLOCK`]); the others
/// (the paper's V1–V6) each on its own.
pub fn is_sampled_name(name: &str) -> bool {
    name.strip_prefix('E')
        .is_some_and(|d| d.len() >= 4 && d.bytes().all(|b| b.is_ascii_digit()))
}

/// Sampled vocabularies are committed in blocks of this many, in file order (E0001–E0010,
/// E0011–E0020, …): the ensemble grows by whole blocks (docs/ensemble.md).
pub const BLOCK: usize = 10;

/// Which vocabularies (indices into `names`, in order) a compacted folder commits, given which
/// are complete (every cell present and final): every complete vocabulary whose name is not
/// sampled, and the sampled ones of the longest prefix of whole blocks of `block` sampled
/// vocabularies (counted in file order among the sampled ones) that are all complete.
pub fn committed(names: &[String], complete: &[bool], block: usize) -> Vec<usize> {
    let block = block.max(1);
    let sampled: Vec<usize> = (0..names.len())
        .filter(|&i| is_sampled_name(&names[i]))
        .collect();
    let whole = sampled
        .chunks(block)
        .take_while(|b| b.len() == block && b.iter().all(|&i| complete[i]))
        .count();
    let mut chosen: Vec<usize> = (0..names.len())
        .filter(|&i| !is_sampled_name(&names[i]) && complete[i])
        .chain(sampled[..whole * block].iter().copied())
        .collect();
    chosen.sort_unstable();
    chosen
}

/// Writes a vocabulary's compact file atomically (temporary file, sync, rename), creating
/// `compact/`; returns its bytes.
pub fn write_vocabulary(
    out: &Path,
    vocabulary: &str,
    cells: &[CompactCell],
) -> Result<String, StoreError> {
    let dir = compact_dir(out);
    std::fs::create_dir_all(&dir).map_err(|e| StoreError::Io {
        path: dir.clone(),
        message: e.to_string(),
    })?;
    let text = vocabulary_text(cells);
    atomic_write(&vocabulary_file(out, vocabulary), text.as_bytes())?;
    Ok(text)
}

/// One vocabulary's compact file as [`compact_folder`] left it.
#[derive(Debug, Clone, PartialEq)]
pub struct VocabularyFile {
    pub vocabulary: String,
    pub path: PathBuf,
    pub cells: usize,
    pub bytes: usize,
    /// Whether the file was (re)written: false when it already held these bytes.
    pub written: bool,
    /// Cells whose line came from the existing compact file (no full record in `cells/`).
    pub from_compact: usize,
    /// Cells whose full record gives another line than the existing compact file held (the
    /// line is rewritten from the record): a sign of a changed computation.
    pub replaced: Vec<String>,
}

/// What [`compact_folder`] did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Compaction {
    /// The committed vocabularies' files, in grid order.
    pub files: Vec<VocabularyFile>,
    /// How many of them are sampled (`K`).
    pub sampled: usize,
    /// The grid's vocabularies not committed, with why (in grid order; the sampled ones after
    /// the first incomplete block as one entry).
    pub left_out: Vec<(String, String)>,
    /// Existing compact files left as they are although their vocabulary is not committed now,
    /// with why.
    pub kept: Vec<(PathBuf, String)>,
    /// Existing compact files removed, with why.
    pub removed: Vec<(PathBuf, String)>,
}

impl Compaction {
    pub fn bytes(&self) -> usize {
        self.files.iter().map(|f| f.bytes).sum()
    }
    pub fn cells(&self) -> usize {
        self.files.iter().map(|f| f.cells).sum()
    }
}

/// The experiment record of a results folder and its grid's cells, in grid order.
pub fn folder_grid(dir: &Path) -> Result<(ExperimentRecord, Vec<String>, Vec<CellId>), String> {
    let record =
        ExperimentRecord::read(dir).map_err(|(path, why)| format!("{}: {why}", path.display()))?;
    let meta = dir.join("experiment.json");
    let RecordedAxes {
        vocabularies,
        heads,
        grounds,
    } = record
        .grid_axes()
        .map_err(|e| format!("{}: {e}", meta.display()))?;
    let mut cells = Vec::with_capacity(vocabularies.len() * heads.len() * grounds.len());
    for v in &vocabularies {
        for &h in &heads {
            for &g in &grounds {
                cells.push(CellId::new(v.clone(), h, g));
            }
        }
    }
    Ok((record, vocabularies, cells))
}

/// `runner ensemble compact DIR`: writes `DIR/compact/<vocabulary>.jsonl` for the vocabularies
/// [`committed`] picks (blocks of [`BLOCK`]), one line per cell in grid order, each from the
/// cell's full record in `cells/` if it has one of the folder's configuration, else from the
/// existing compact line. A cell counts when its record (or line) is of the folder's config
/// hash and final (ok or diverged). Files that would not change are not rewritten, so a second
/// run changes nothing. An existing compact file of a vocabulary not committed now is removed
/// only when none of its lines is of the folder's configuration (stale: no run resumes from
/// it); otherwise it is kept, and `kept` says why. Writes nothing outside `DIR/compact`.
pub fn compact_folder(dir: &Path) -> Result<Compaction, String> {
    let (record, vocabularies, cells) = folder_grid(dir)?;
    let hash = record.config_hash.as_str();
    // Every existing file checked against its seal first: damage is refused, never rebuilt on.
    let sealed = seal::read_folder(dir)?.unwrap_or_default();
    let per_vocabulary = cells.len() / vocabularies.len().max(1);
    // Per vocabulary: its lines in grid order (None: no final cell) and where they came from.
    struct Gathered {
        lines: Vec<Option<CompactCell>>,
        from_compact: usize,
        replaced: Vec<String>,
    }
    let gather = |v: &str, ids: &[CellId]| -> Result<Gathered, String> {
        let by_key: BTreeMap<String, &CompactCell> = sealed
            .files
            .get(v)
            .into_iter()
            .flat_map(|f| &f.cells)
            .map(|c| (c.cell.key(), c))
            .collect();
        let mut g = Gathered {
            lines: Vec::with_capacity(ids.len()),
            from_compact: 0,
            replaced: Vec::new(),
        };
        for id in ids {
            let full = std::fs::read(dir.join(Store::cell_file(id)))
                .ok()
                .and_then(|b| parse_record(&b, hash, id))
                .filter(|r| r.experiment == record.experiment);
            let line = match full {
                Some(r) => {
                    let c = CompactCell::from_record(&r).map_err(|e| {
                        format!("{}: {e}", dir.join(Store::cell_file(id)).display())
                    })?;
                    if let Some(old) = by_key.get(&id.key())
                        && old.config_hash == hash
                        && old.to_line() != c.to_line()
                    {
                        g.replaced.push(id.key());
                    }
                    Some(c).filter(|c| c.status != Status::Failed)
                }
                None => match by_key.get(&id.key()) {
                    Some(c) if c.is_final_for(hash) => {
                        g.from_compact += 1;
                        Some((*c).clone())
                    }
                    _ => None,
                },
            };
            g.lines.push(line);
        }
        Ok(g)
    };
    let mut gathered: Vec<Option<Gathered>> = Vec::with_capacity(vocabularies.len());
    let mut complete = vec![false; vocabularies.len()];
    // Sampled vocabularies after an incomplete block are never committed: not read.
    let mut sampled_seen = 0;
    let mut block_ok = true;
    let mut broken_at: Option<usize> = None;
    for (k, v) in vocabularies.iter().enumerate() {
        let sampled = is_sampled_name(v);
        if sampled {
            if sampled_seen % BLOCK == 0 && !block_ok && broken_at.is_none() {
                broken_at = Some(k);
            }
            sampled_seen += 1;
            if broken_at.is_some() {
                gathered.push(None);
                continue;
            }
        }
        let ids = &cells[k * per_vocabulary..(k + 1) * per_vocabulary];
        let g = gather(v, ids)?;
        complete[k] = g.lines.iter().all(Option::is_some);
        if sampled && !complete[k] {
            block_ok = false;
        }
        gathered.push(Some(g));
    }
    let chosen = committed(&vocabularies, &complete, BLOCK);
    let mut out = Compaction::default();
    // Why each vocabulary not chosen is left out.
    let sampled_names: Vec<usize> = (0..vocabularies.len())
        .filter(|&i| is_sampled_name(&vocabularies[i]))
        .collect();
    let block_of = |i: usize| {
        sampled_names
            .iter()
            .position(|&j| j == i)
            .map(|p| p / BLOCK)
    };
    let block_range = |b: usize| {
        let members = sampled_names.chunks(BLOCK).nth(b).unwrap_or(&[]);
        match (members.first(), members.last()) {
            (Some(&a), Some(&z)) => format!("{}–{}", vocabularies[a], vocabularies[z]),
            _ => String::new(),
        }
    };
    let first_broken_block = broken_at.and_then(block_of);
    for (k, v) in vocabularies.iter().enumerate() {
        if chosen.contains(&k) {
            continue;
        }
        if first_broken_block.is_some_and(|b| block_of(k).is_some_and(|bk| bk >= b)) {
            continue; // one entry below
        }
        let done = gathered[k]
            .as_ref()
            .map_or(0, |g| g.lines.iter().filter(|l| l.is_some()).count());
        let why = if !complete[k] {
            format!("{done} of {per_vocabulary} cells present and final")
        } else {
            let b = block_of(k).unwrap_or(0);
            let members = sampled_names.chunks(BLOCK).nth(b).unwrap_or(&[]);
            if members.len() < BLOCK {
                format!(
                    "complete, but its block {} holds {} of {BLOCK} sampled vocabularies",
                    block_range(b),
                    members.len()
                )
            } else {
                format!("complete, but its block {} is not", block_range(b))
            }
        };
        out.left_out.push((v.clone(), why));
    }
    if let (Some(b), Some(&last)) = (first_broken_block, sampled_names.last()) {
        let first = sampled_names[b * BLOCK];
        out.left_out.push((
            format!("{}–{}", vocabularies[first], vocabularies[last]),
            format!(
                "sampled vocabularies after the incomplete block {}: not read",
                block_range(b - 1)
            ),
        ));
    }
    for &k in &chosen {
        let v = &vocabularies[k];
        let g = gathered[k].take().expect("a committed vocabulary was read");
        let lines: Vec<CompactCell> = g.lines.into_iter().map(|l| l.expect("complete")).collect();
        let text = vocabulary_text(&lines);
        let path = vocabulary_file(dir, v);
        let same = std::fs::read(&path).is_ok_and(|b| b == text.as_bytes());
        if !same {
            write_vocabulary(dir, v, &lines).map_err(|e| e.to_string())?;
        }
        if is_sampled_name(v) {
            out.sampled += 1;
        }
        out.files.push(VocabularyFile {
            vocabulary: v.clone(),
            path,
            cells: lines.len(),
            bytes: text.len(),
            written: !same,
            from_compact: g.from_compact,
            replaced: g.replaced,
        });
    }
    // Existing files of vocabularies not committed now.
    for (name, file) in &sealed.files {
        let path = file.path.clone();
        if out.files.iter().any(|f| f.vocabulary == *name) {
            continue;
        }
        let lines = &file.cells;
        let current = lines.iter().filter(|c| c.config_hash == hash).count();
        if current == 0 && !lines.is_empty() {
            std::fs::remove_file(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let theirs: std::collections::BTreeSet<&str> = lines
                .iter()
                .map(|c| &c.config_hash[..c.config_hash.len().min(12)])
                .collect();
            out.removed.push((
                path,
                format!(
                    "its {} lines are of config hash {}, the folder's is {}: results of \
                     another configuration, which no run resumes from",
                    lines.len(),
                    theirs.into_iter().collect::<Vec<_>>().join(", "),
                    &hash[..hash.len().min(12)]
                ),
            ));
        } else {
            let why = if vocabularies.contains(name) {
                "its vocabulary is not committed now (above); kept as it is".to_owned()
            } else {
                "not a vocabulary of the folder's grid; kept as it is".to_owned()
            };
            out.kept.push((path, why));
        }
    }
    if !out.removed.is_empty() {
        sync_dir(&compact_dir(dir));
    }
    write_manifest(dir, &record)?;
    Ok(out)
}

/// Seals the compact files now in `dir/compact` with a new manifest, written atomically (and
/// only if its bytes change).
pub fn write_manifest(dir: &Path, record: &ExperimentRecord) -> Result<(), String> {
    let names = seal::compact_files(dir)?;
    if names.is_empty() && !compact_dir(dir).join(seal::MANIFEST).exists() {
        return Ok(());
    }
    let mut files = Vec::with_capacity(names.len());
    for name in names {
        let path = compact_dir(dir).join(&name);
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        files.push((name, bytes));
    }
    let text = seal::Manifest::of(&record.experiment, &record.config_hash, &files).to_text();
    let path = compact_dir(dir).join(seal::MANIFEST);
    if std::fs::read(&path).is_ok_and(|b| b == text.as_bytes()) {
        return Ok(());
    }
    atomic_write(&path, text.as_bytes()).map_err(|e| e.to_string())
}

/// What [`seal_folder`] did.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SealedNow {
    /// Files rewritten with their lines sealed (compact/1 lines made compact/2).
    pub files: usize,
    pub lines: usize,
    /// Whether the folder was sealed already (then nothing was written).
    pub already: bool,
}

/// `runner upgrade DIR` for the compact form: seals a folder's unsealed compact files (lines of
/// format compact/1 become compact/2 with their sha256; their content is trusted as compact/1
/// trusted it) and writes the manifest. A folder already sealed is checked and left as it is; a
/// line that is neither compact/1 nor intact compact/2 is refused (file and line named) and
/// nothing is written. No `compact/`: nothing to do.
pub fn seal_folder(dir: &Path) -> Result<SealedNow, String> {
    if !compact_dir(dir).is_dir() {
        return Ok(SealedNow::default());
    }
    let (record, _, _) = folder_grid(dir)?;
    if compact_dir(dir).join(seal::MANIFEST).exists() {
        seal::read_folder(dir)?;
        return Ok(SealedNow {
            already: true,
            ..SealedNow::default()
        });
    }
    let mut rewritten = Vec::new();
    let mut done = SealedNow::default();
    for name in seal::compact_files(dir)? {
        let path = compact_dir(dir).join(&name);
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut out = String::with_capacity(text.len() + 100 * text.lines().count());
        for (i, line) in text.split_terminator('\n').enumerate() {
            let cell = unsealed_or_sealed(line)
                .map_err(|why| format!("{}:{}: {why}", path.display(), i + 1))?;
            out += &cell.to_line();
            out.push('\n');
            done.lines += 1;
        }
        rewritten.push((path, out));
    }
    for (path, text) in &rewritten {
        atomic_write(path, text.as_bytes()).map_err(|e| e.to_string())?;
    }
    done.files = rewritten.len();
    write_manifest(dir, &record)?;
    Ok(done)
}

/// A compact/1 line as the cell it holds (made compact/2), or an intact sealed line's cell.
fn unsealed_or_sealed(line: &str) -> Result<CompactCell, String> {
    if let Ok(body) = seal::open(line) {
        return seal::parse_body(&body);
    }
    let mut c: CompactCell = serde_json::from_str(line)
        .map_err(|e| format!("neither a compact/1 line nor an intact sealed one: {e}"))?;
    if c.format != UNSEALED_FORMAT {
        return Err(format!(
            "format {} without an intact seal: neither a compact/1 line nor an intact sealed one",
            c.format
        ));
    }
    c.format = COMPACT_FORMAT.to_owned();
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampled_names_are_e_and_four_or_more_digits() {
        for (name, sampled) in [
            ("E0001", true),
            ("E12345", true),
            ("E001", false),
            ("V1", false),
            ("E00a1", false),
            ("e0001", false),
            ("E", false),
        ] {
            assert_eq!(is_sampled_name(name), sampled, "{name}");
        }
    }

    #[test]
    fn committed_are_complete_paper_vocabularies_and_whole_complete_blocks() {
        // V1, V2, then E0001..E0007 in blocks of 3: E0001-3, E0004-6, E0007 (partial).
        let names: Vec<String> = ["V1", "V2"]
            .into_iter()
            .map(str::to_owned)
            .chain((1..=7).map(|i| format!("E{i:04}")))
            .collect();
        let pick = |complete: &[bool]| committed(&names, complete, 3);
        let all = [true; 9];
        // The partial block E0007 never counts.
        assert_eq!(pick(&all), [0, 1, 2, 3, 4, 5, 6, 7]);
        // V2 incomplete: only itself is left out.
        let mut c = all;
        c[1] = false;
        assert_eq!(pick(&c), [0, 2, 3, 4, 5, 6, 7]);
        // E0002 incomplete: no block counts, whatever follows.
        let mut c = all;
        c[3] = false;
        assert_eq!(pick(&c), [0, 1]);
        // E0005 incomplete: the first block only.
        let mut c = all;
        c[6] = false;
        assert_eq!(pick(&c), [0, 1, 2, 3, 4]);
        // Paper vocabularies anywhere in the file count on their own.
        let names: Vec<String> = ["E0001", "V1", "E0002"].map(str::to_owned).to_vec();
        assert_eq!(committed(&names, &[true, true, true], 2), [0, 1, 2]);
        assert_eq!(committed(&names, &[true, true, false], 2), [1]);
    }
}
