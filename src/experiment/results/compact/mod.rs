//! The compact cell form: one JSON line per cell holding what the ensemble report reads and no
//! more (no learning curves, evaluations, actions, step counts), so that a whole ensemble can be
//! committed (docs/ensemble-results.md). A full cell record is ~70–560 kB, its compact line
//! ~0.1–6 kB.
//!
//! ```text
//! <out>/compact/<vocabulary>.jsonl   the vocabulary's cells, one line each, in grid order
//! ```
//!
//! A compact line is a pure function of the full record (the paper's is
//! `paper::compact::compact_cell`), written by [`CompactLine::to_line`] with a fixed field order and sealed with its own sha256, and
//! `compact/manifest.json` seals the files ([`seal`]), so a re-simulated cell can be compared
//! with a committed one byte for byte and a damaged line is never read as a result.

pub mod seal;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::atomic::atomic_write;
use super::error::StoreError;
use super::record::{ExperimentRecord, RecordedAxes, Status};
use crate::experiment::plan::CellId;

/// Version of the compact line layout: 2 is 1 with the line's sha256 at its end ([`seal`]).
pub const COMPACT_FORMAT: &str = "compact/2";
/// The layout before the seal, read only by `runner upgrade`.
pub const UNSEALED_FORMAT: &str = "compact/1";

/// One cell, compact: the envelope the runner reads (cell, configuration, status) around the
/// computer's own compact result `R` (the paper's: `paper::compact::CompactResult`). The runner
/// reads lines as `CompactLine<serde_json::Value>`: a line stands for a cell whatever its
/// result holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompactLine<R> {
    pub format: String,
    pub cell: CellId,
    pub config_hash: String,
    pub seed: u64,
    pub status: Status,
    pub reason: Option<String>,
    /// `None` unless the status is ok.
    pub result: Option<R>,
}

/// A line as the runner reads it to resume: the envelope, the computer's result left as JSON.
pub type OpaqueLine = CompactLine<serde_json::Value>;

impl<R: Serialize> CompactLine<R> {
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
pub fn vocabulary_text<R: Serialize>(cells: &[CompactLine<R>]) -> String {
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
pub fn read_vocabularies<R: DeserializeOwned + Clone>(
    out: &Path,
    vocabularies: &[String],
) -> Result<BTreeMap<String, CompactLine<R>>, String> {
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
pub fn write_vocabulary<R: Serialize>(
    out: &Path,
    vocabulary: &str,
    cells: &[CompactLine<R>],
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
