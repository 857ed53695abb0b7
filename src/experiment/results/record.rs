//! The record formats of a results folder: a cell's record (`cells/<key>.json`, format 2 with
//! its digest) and `experiment.json` ([`ExperimentRecord`]), their versions and digests.

use std::fs::File;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::experiment::plan::CellId;
use crate::robot::{Ground, Head};

/// Version of the cell record layout: 2 added `digest` and `log_sha256`.
pub const FORMAT: u32 = 2;
/// The cell record layout before digests; `runner upgrade` turns it into [`FORMAT`].
pub const FORMAT_WITHOUT_DIGEST: u32 = 1;
/// Version of the `experiment.json` layout: 2 added `digest`, the sha256 of its own content.
pub const EXPERIMENT_FORMAT: u32 = 2;
/// The `experiment.json` layout before its digest; `runner upgrade` turns it into
/// [`EXPERIMENT_FORMAT`].
pub const EXPERIMENT_FORMAT_WITHOUT_DIGEST: u32 = 1;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Ok,
    Failed,
    Diverged,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Diverged => "diverged",
        }
    }
}

/// The content of `cells/<key>.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellRecord {
    pub format: u32,
    pub experiment: String,
    pub config_hash: String,
    pub cell: CellId,
    pub seed: u64,
    pub status: Status,
    pub reason: Option<String>,
    pub result: serde_json::Value,
    /// Why the cell wrote no MCAP log although its experiment logs (absent when it wrote one,
    /// or when the experiment logs nothing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log: Option<String>,
    /// sha256 (hex) of `logs/<key>.mcap` as the cell wrote it; absent when it wrote none. A run
    /// recomputes a cell whose log is missing or differs, so the log comes back.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log_sha256: Option<String>,
    /// sha256 (hex) of the rest of the record ([`CellRecord::content_digest`]), set when the
    /// record is stored ([`CellRecord::sealed`]); absent in format 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digest: Option<String>,
}

impl CellRecord {
    /// The record of `cell` in a run of `experiment` (config hash `config_hash`, the cell's seed
    /// `seed`) with these parts, format [`FORMAT`], before it is stored: no log yet, no digest
    /// ([`CellRecord::sealed`] adds it).
    pub fn unsealed(
        experiment: &str,
        config_hash: &str,
        cell: &CellId,
        seed: u64,
        status: Status,
        reason: Option<String>,
        result: serde_json::Value,
    ) -> CellRecord {
        CellRecord {
            format: FORMAT,
            experiment: experiment.to_owned(),
            config_hash: config_hash.to_owned(),
            cell: cell.clone(),
            seed,
            status,
            reason,
            result,
            log: None,
            log_sha256: None,
            digest: None,
        }
    }

    /// Whether a stored record stands: failed cells are redone (their failure may be fixed).
    pub fn is_final(&self) -> bool {
        self.status != Status::Failed
    }

    /// sha256 (hex) of the record's canonical content: its compact JSON (fields in declaration
    /// order, maps sorted) with `digest` absent. Reformatting the file keeps it; changing any
    /// value does not.
    pub fn content_digest(&self) -> String {
        let mut content = self.clone();
        content.digest = None;
        sha256_hex(&serde_json::to_vec(&content).expect("JSON serialises"))
    }

    /// The record as stored: format [`FORMAT`], its values as they read back from the file
    /// (float_roundtrip makes that exact) and the digest of that content.
    pub fn sealed(&self) -> CellRecord {
        let mut record = self.clone();
        record.format = FORMAT;
        record.digest = None;
        let mut record: CellRecord =
            serde_json::from_slice(&record_bytes(&record)).expect("a record reads back");
        record.digest = Some(record.content_digest());
        record
    }

    /// Whether the record carries a digest that matches its content.
    pub fn digest_matches(&self) -> bool {
        self.digest.as_deref() == Some(self.content_digest().as_str())
    }
}

/// Lower-case hex sha256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Lower-case hex sha256 of a file, read in pieces (logs may be large).
pub fn file_sha256(path: &Path) -> std::io::Result<String> {
    use sha2::{Digest, Sha256};
    use std::io::Read;
    let mut file = File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        hasher.update(&buf[..n]);
    }
    Ok(hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// The content of `experiment.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentRecord {
    pub format: u32,
    pub experiment: String,
    pub config_hash: String,
    pub mujoco: String,
    pub computer: String,
    pub config: serde_json::Value,
    /// sha256 of the record's compact JSON without this field (format 2): an edited
    /// configuration whose config hash was kept is told from the one the results were made of.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub digest: Option<String>,
}

impl ExperimentRecord {
    /// The bytes of `experiment.json`: the record sealed (format [`EXPERIMENT_FORMAT`], its
    /// digest), pretty JSON and a newline.
    pub fn file_bytes(&self) -> Vec<u8> {
        let mut bytes = serde_json::to_vec_pretty(&self.sealed()).expect("JSON serialises");
        bytes.push(b'\n');
        bytes
    }

    /// sha256 of the record's compact JSON with `digest` absent.
    pub fn content_digest(&self) -> String {
        let mut content = self.clone();
        content.digest = None;
        sha256_hex(&serde_json::to_vec(&content).expect("JSON serialises"))
    }

    /// The record as written: format [`EXPERIMENT_FORMAT`] and the digest of that content.
    pub fn sealed(&self) -> ExperimentRecord {
        let mut r = self.clone();
        r.format = EXPERIMENT_FORMAT;
        r.digest = None;
        r.digest = Some(r.content_digest());
        r
    }

    /// Reads `<dir>/experiment.json` and checks its digest: an edited or damaged file, or one
    /// of format 1 (no digest: `runner upgrade DIR` adds it), is refused. The error names the
    /// file and what to do.
    pub fn read(dir: &Path) -> Result<ExperimentRecord, (PathBuf, String)> {
        let (meta, record) = Self::read_unchecked(dir)?;
        record.verified(meta, dir)
    }

    /// This record as read from `meta` (the experiment.json of `dir`), if its digest matches;
    /// else why not, as [`ExperimentRecord::read`] says it.
    pub fn verified(
        self,
        meta: PathBuf,
        dir: &Path,
    ) -> Result<ExperimentRecord, (PathBuf, String)> {
        match self.format {
            EXPERIMENT_FORMAT if self.digest.as_deref() == Some(&self.content_digest()) => Ok(self),
            EXPERIMENT_FORMAT => Err((
                meta,
                "its digest does not match its content: the file was edited or damaged after \
                 the run wrote it (a configuration that is not the one the results were made \
                 of); restore it, or re-run the experiment with --fresh"
                    .to_owned(),
            )),
            EXPERIMENT_FORMAT_WITHOUT_DIGEST => Err((
                meta,
                format!(
                    "format {EXPERIMENT_FORMAT_WITHOUT_DIGEST}, which carries no digest to check \
                     it by; run `runner upgrade {}` to add it (it trusts the file's content)",
                    dir.display()
                ),
            )),
            other => Err((
                meta,
                format!("experiment.json format {other}; this runner reads {EXPERIMENT_FORMAT}"),
            )),
        }
    }

    /// Reads `<dir>/experiment.json` without checking its digest (for `runner upgrade`).
    pub fn read_unchecked(dir: &Path) -> Result<(PathBuf, ExperimentRecord), (PathBuf, String)> {
        let meta = dir.join("experiment.json");
        let bytes = crate::files::read_bytes(&meta, crate::files::TEXT_LIMIT).map_err(|e| {
            let why =
                format!("{e}; is this a results folder (runner <experiment.yaml> --out DIR)?");
            (meta.clone(), why)
        })?;
        let record = serde_json::from_slice(&bytes)
            .map_err(|e| (meta.clone(), format!("not an experiment record: {e}")))?;
        Ok((meta, record))
    }

    /// The grid's axes as recorded, each in file order.
    pub fn grid_axes(&self) -> Result<RecordedAxes, String> {
        let grid = &self.config["grid"];
        let names = |key: &str| -> Result<Vec<String>, String> {
            grid[key]
                .as_array()
                .ok_or_else(|| format!("config.grid.{key} is not a list"))?
                .iter()
                .map(|v| {
                    v.as_str()
                        .map(str::to_owned)
                        .ok_or_else(|| format!("config.grid.{key} holds a non-string"))
                })
                .collect()
        };
        let heads = names("heads")?
            .iter()
            .map(|h| h.parse::<Head>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("config.grid.heads: {e}"))?;
        let grounds = names("grounds")?
            .iter()
            .map(|g| g.parse::<Ground>())
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("config.grid.grounds: {e}"))?;
        Ok(RecordedAxes {
            vocabularies: names("vocabularies")?,
            heads,
            grounds,
        })
    }
}

/// A results folder's grid axes as `experiment.json` records them.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedAxes {
    pub vocabularies: Vec<String>,
    pub heads: Vec<Head>,
    pub grounds: Vec<Ground>,
}

/// A record's file: pretty JSON and a newline.
pub fn record_bytes(record: &CellRecord) -> Vec<u8> {
    let mut bytes = serde_json::to_vec_pretty(record).expect("JSON serialises");
    bytes.push(b'\n');
    bytes
}

/// A cell's record in a results folder: `cells/<key>.json`.
pub fn cell_file(cell: &CellId) -> String {
    format!("cells/{}.json", cell.key())
}

/// What a stored cell file holds, as a run, a report or a merge judge it.
#[derive(Debug, Clone, PartialEq)]
pub enum Stored {
    /// No file.
    Absent,
    /// A record of this cell and configuration whose digest matches its content.
    Valid(CellRecord),
    /// A record (digest intact) of this cell for another configuration.
    Other(CellRecord),
    /// A record (digest intact) of another cell: copied, renamed or swapped into this cell's
    /// file. Never read as this cell's result: report, merge and compare refuse it, a run
    /// recomputes the cell.
    Misplaced(CellRecord),
    /// A format-1 record of this cell and configuration: no digest to check it by.
    WithoutDigest(CellRecord),
    /// A record whose digest is missing or does not match its content: edited or damaged.
    Corrupt,
    /// Not a cell record this runner reads (truncated, not JSON, another layout): why.
    Unreadable(String),
}

impl Stored {
    /// Judges the bytes of the record file of `cell` for config `hash`.
    pub fn judge(bytes: &[u8], hash: &str, cell: &CellId) -> Stored {
        let record: CellRecord = match serde_json::from_slice(bytes) {
            Ok(r) => r,
            Err(e) => return Stored::Unreadable(format!("not a complete cell record ({e})")),
        };
        let ours = record.config_hash == hash && record.cell == *cell;
        match record.format {
            FORMAT if !record.digest_matches() => Stored::Corrupt,
            FORMAT | FORMAT_WITHOUT_DIGEST if record.cell != *cell => Stored::Misplaced(record),
            FORMAT if ours => Stored::Valid(record),
            FORMAT => Stored::Other(record),
            FORMAT_WITHOUT_DIGEST if ours => Stored::WithoutDigest(record),
            FORMAT_WITHOUT_DIGEST => Stored::Other(record),
            other => Stored::Unreadable(format!(
                "record format {other}; this runner reads format {FORMAT} (and {} through \
                 `runner upgrade`)",
                FORMAT_WITHOUT_DIGEST
            )),
        }
    }

    /// Reads and judges `path`, the record file of `cell` for config `hash`.
    pub fn read(path: &Path, hash: &str, cell: &CellId) -> Stored {
        match std::fs::read(path) {
            Ok(bytes) => Stored::judge(&bytes, hash, cell),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Stored::Absent,
            Err(e) => Stored::Unreadable(format!("cannot read: {e}")),
        }
    }

    /// Why a report or a merge refuses this file, and what to do (`None`: it does not). `dir`:
    /// the results folder the file is in.
    pub fn refusal(&self, dir: &Path) -> Option<String> {
        let redo = format!(
            "re-run the experiment on {} to recompute it (`runner <experiment.yaml> --out {}`), \
             or restore the file",
            dir.display(),
            dir.display()
        );
        Some(match self {
            Stored::Absent | Stored::Valid(_) | Stored::Other(_) => return None,
            Stored::Corrupt => format!(
                "its digest does not match its content: the file was edited or damaged after \
                 it was written; {redo}"
            ),
            Stored::Misplaced(record) => format!(
                "it holds the record of cell {} (whose file is {}), not of the cell its name \
                 says: a file copied, renamed or swapped; {redo}",
                record.cell.key(),
                cell_file(&record.cell)
            ),
            Stored::WithoutDigest(_) => format!(
                "a record of format {FORMAT_WITHOUT_DIGEST}, which carries no digest to check \
                 it by; run `runner upgrade {}` to add the digests (it trusts the records' \
                 content as format {FORMAT_WITHOUT_DIGEST} did)",
                dir.display()
            ),
            Stored::Unreadable(why) => format!("{why}; {redo}"),
        })
    }
}

/// The record in `bytes` if it is a complete record of `cell` for config `hash` whose digest
/// matches its content ([`Stored::judge`] says why not).
pub fn parse_record(bytes: &[u8], hash: &str, cell: &CellId) -> Option<CellRecord> {
    match Stored::judge(bytes, hash, cell) {
        Stored::Valid(r) => Some(r),
        _ => None,
    }
}
