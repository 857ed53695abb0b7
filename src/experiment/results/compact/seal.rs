//! Sealed compact lines (docs/ensemble-results.md, "The seal"): every line carries the sha256
//! of its own content, and `compact/manifest.json` lists every compact file with its number of
//! lines and its sha256, and carries its own. So an edited value or config hash (the line's
//! digest), a deleted, added or moved line, an emptied or deleted file, a file added beside the
//! others (the manifest) and an edited manifest (its digest) are all told apart from the
//! committed lines, and every reader refuses them (exit 2) instead of rebuilding on what is
//! left.
//!
//! ```text
//! {"format":"compact/2",…,"result":…,"sha256":"<sha256 of the line up to the seal, closed>"}
//! ```
//!
//! The digest is over the line's bytes with `,"sha256":"…"` removed, so it is checked on the
//! text itself, before anything is parsed.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use serde::de::DeserializeOwned;

use super::{CompactLine, compact_dir, folder_grid};
use crate::experiment::plan::CellId;
use crate::experiment::results::record::sha256_hex;

/// The manifest's file name inside `compact/`.
pub const MANIFEST: &str = "manifest.json";
/// Version of the manifest's layout.
pub const MANIFEST_FORMAT: &str = "compact-manifest/1";

const SEAL_KEY: &str = ",\"sha256\":\"";
/// Hex digits of a sha256.
const HEX_LEN: usize = 64;

/// What to do about damaged compact files, said after every refusal.
pub fn remedy(dir: &Path) -> String {
    format!(
        "the committed compact lines are damaged: restore them (`git checkout -- {c}`), or \
         where the full records are, remove {c} and run `runner ensemble compact {d}`",
        c = compact_dir(dir).display(),
        d = dir.display()
    )
}

/// The sealed line of a compact line's content (`body`, a JSON object on one line).
pub fn seal(body: &str) -> String {
    let digest = sha256_hex(body.as_bytes());
    let open = body.strip_suffix('}').expect("a JSON object");
    format!("{open}{SEAL_KEY}{digest}\"}}")
}

/// The content of a sealed line, checked against its digest; why not, in words.
pub fn open(line: &str) -> Result<String, String> {
    let unsealed = || {
        if line.contains("\"format\":\"compact/1\"") {
            "a line of format compact/1, which carries no seal; `runner upgrade DIR` seals the \
             lines of an older folder"
                .to_owned()
        } else {
            "not a sealed compact line (no \"sha256\" at its end)".to_owned()
        }
    };
    let start = line.len().checked_sub(SEAL_KEY.len() + HEX_LEN + 2);
    let Some(start) = start.filter(|&s| line.is_char_boundary(s)) else {
        return Err(unsealed());
    };
    let (body_open, seal) = line.split_at(start);
    let Some(hex) = seal
        .strip_prefix(SEAL_KEY)
        .and_then(|s| s.strip_suffix("\"}"))
        .filter(|h| h.bytes().all(|b| b.is_ascii_hexdigit()))
    else {
        return Err(unsealed());
    };
    let body = format!("{body_open}}}");
    if sha256_hex(body.as_bytes()) != hex {
        return Err("its sha256 does not match its content (an edited or damaged line)".into());
    }
    Ok(body)
}

/// One compact file as the manifest seals it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SealedFile {
    /// The file's name inside `compact/`, e.g. `E0001.jsonl`.
    pub file: String,
    pub lines: usize,
    /// sha256 of the file's bytes.
    pub sha256: String,
}

/// `compact/manifest.json`: every compact file of the folder, sealed.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub format: String,
    pub experiment: String,
    /// The folder's config hash when the files were sealed.
    pub config_hash: String,
    /// By file name.
    pub files: Vec<SealedFile>,
    /// sha256 of the manifest's compact JSON without this field.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
}

impl Manifest {
    /// The manifest of `files` (name, bytes), sorted by name, with its digest.
    pub fn of(experiment: &str, config_hash: &str, files: &[(String, Vec<u8>)]) -> Manifest {
        let mut sealed: Vec<SealedFile> = files
            .iter()
            .map(|(name, bytes)| SealedFile {
                file: name.clone(),
                lines: bytes.iter().filter(|b| **b == b'\n').count(),
                sha256: sha256_hex(bytes),
            })
            .collect();
        sealed.sort_by(|a, b| a.file.cmp(&b.file));
        let mut m = Manifest {
            format: MANIFEST_FORMAT.to_owned(),
            experiment: experiment.to_owned(),
            config_hash: config_hash.to_owned(),
            files: sealed,
            sha256: None,
        };
        m.sha256 = Some(m.digest());
        m
    }

    fn digest(&self) -> String {
        let mut content = self.clone();
        content.sha256 = None;
        sha256_hex(&serde_json::to_vec(&content).expect("JSON serialises"))
    }

    /// The file's text (pretty JSON, a final newline).
    pub fn to_text(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("JSON serialises");
        text.push('\n');
        text
    }
}

/// One compact file, read and checked: its lines as written and as parsed.
#[derive(Debug, Clone)]
pub struct CheckedFile<R> {
    pub path: PathBuf,
    pub lines: Vec<String>,
    pub cells: Vec<CompactLine<R>>,
}

/// A folder's compact files, every one checked against its seal, by vocabulary.
#[derive(Debug, Clone)]
pub struct SealedFolder<R> {
    pub files: BTreeMap<String, CheckedFile<R>>,
}

impl<R> Default for SealedFolder<R> {
    fn default() -> Self {
        SealedFolder {
            files: BTreeMap::new(),
        }
    }
}

/// The compact files in `compact/` (`*.jsonl`, not hidden), by name.
pub fn compact_files(dir: &Path) -> Result<Vec<String>, String> {
    let d = compact_dir(dir);
    let mut names: Vec<String> = std::fs::read_dir(&d)
        .map_err(|e| format!("{}: {e}", d.display()))?
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".jsonl") && !n.starts_with('.'))
        .collect();
    names.sort();
    Ok(names)
}

/// The text of compact file `path`: each line opened with its seal and parsed. Errors name
/// the file and line.
fn parse_sealed<R: DeserializeOwned>(path: &Path, text: &str) -> Result<CheckedFile<R>, String> {
    let mut out = CheckedFile {
        path: path.to_owned(),
        lines: Vec::new(),
        cells: Vec::new(),
    };
    for (i, line) in text.split_terminator('\n').enumerate() {
        let at = format!("{}:{}", path.display(), i + 1);
        let body = open(line).map_err(|why| format!("{at}: {why}"))?;
        let cell = parse_body(&body).map_err(|why| format!("{at}: {why}"))?;
        out.lines.push(line.to_owned());
        out.cells.push(cell);
    }
    Ok(out)
}

/// A line's content as a compact cell.
pub fn parse_body<R: DeserializeOwned>(body: &str) -> Result<CompactLine<R>, String> {
    let c: CompactLine<R> = serde_json::from_str(body)
        .map_err(|e| format!("not a compact cell line ({}): {e}", super::COMPACT_FORMAT))?;
    if c.format != super::COMPACT_FORMAT {
        return Err(format!(
            "compact line format {}; this runner reads {}",
            c.format,
            super::COMPACT_FORMAT
        ));
    }
    Ok(c)
}

/// Reads the manifest of `dir`'s compact files; errors say what is wrong with it.
pub fn read_manifest(dir: &Path) -> Result<Manifest, String> {
    let path = compact_dir(dir).join(MANIFEST);
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(format!(
                "{}: missing; it seals the compact files beside it (a folder of unsealed \
                 compact/1 lines is sealed by `runner upgrade {}`)",
                path.display(),
                dir.display()
            ));
        }
        Err(e) => return Err(format!("{}: {e}", path.display())),
    };
    let m: Manifest = serde_json::from_slice(&bytes).map_err(|e| {
        format!(
            "{}:{}:{}: not a manifest: {e}",
            path.display(),
            e.line(),
            e.column()
        )
    })?;
    if m.format != MANIFEST_FORMAT {
        return Err(format!(
            "{}: manifest format {}; this runner reads {MANIFEST_FORMAT}",
            path.display(),
            m.format
        ));
    }
    if m.sha256.as_deref() != Some(m.digest().as_str()) {
        return Err(format!(
            "{}: its sha256 does not match its content (an edited or damaged manifest)",
            path.display()
        ));
    }
    Ok(m)
}

/// `dir`'s compact files, each checked against its seal and the manifest; `None` when the folder
/// has no `compact/`. Refused (the message names the file and, where it can, the line, and says
/// what to do): a missing or edited manifest, one sealed for another configuration than
/// `experiment.json`'s, a file it lists that is missing or one it does not list, a line whose
/// digest does not match, a line missing, added or moved, a line of another vocabulary.
pub fn read_folder<R: DeserializeOwned>(dir: &Path) -> Result<Option<SealedFolder<R>>, String> {
    if !compact_dir(dir).is_dir() {
        return Ok(None);
    }
    let damaged = |why: String| format!("{why}; {}", remedy(dir));
    let (record, _, grid) = folder_grid(dir)?;
    let manifest = read_manifest(dir).map_err(|why| unsealed_or_damaged(dir, why))?;
    let manifest_path = compact_dir(dir).join(MANIFEST);
    if manifest.config_hash != record.config_hash || manifest.experiment != record.experiment {
        return Err(damaged(format!(
            "{}: sealed for experiment {} of config hash {}, but {} is experiment {} of config \
             hash {}",
            manifest_path.display(),
            manifest.experiment,
            short(&manifest.config_hash),
            dir.join("experiment.json").display(),
            record.experiment,
            short(&record.config_hash)
        )));
    }
    let present: BTreeSet<String> = compact_files(dir)?.into_iter().collect();
    let sealed: BTreeSet<String> = manifest.files.iter().map(|f| f.file.clone()).collect();
    if let Some(extra) = present.difference(&sealed).next() {
        return Err(damaged(format!(
            "{}: not in {} (a compact file the seal does not cover)",
            compact_dir(dir).join(extra).display(),
            manifest_path.display()
        )));
    }
    let mut folder = SealedFolder::default();
    for f in &manifest.files {
        let path = compact_dir(dir).join(&f.file);
        if !present.contains(&f.file) {
            return Err(damaged(format!(
                "{}: missing ({} lists it with {} lines)",
                path.display(),
                manifest_path.display(),
                f.lines
            )));
        }
        let vocabulary = f.file.strip_suffix(".jsonl").unwrap_or(&f.file).to_owned();
        let checked = check_file(&path, f, &vocabulary, &grid).map_err(damaged)?;
        folder.files.insert(vocabulary, checked);
    }
    Ok(Some(folder))
}

/// A missing manifest beside compact/1 files is an older folder (`runner upgrade` seals it);
/// otherwise the folder is damaged.
fn unsealed_or_damaged(dir: &Path, why: String) -> String {
    let older = compact_files(dir).unwrap_or_default().iter().any(|n| {
        std::fs::read_to_string(compact_dir(dir).join(n)).is_ok_and(|t| {
            t.lines()
                .next()
                .is_some_and(|l| l.starts_with("{\"format\":\"compact/1\""))
        })
    });
    if older && !compact_dir(dir).join(MANIFEST).exists() {
        format!(
            "{}: compact files of format compact/1, which carry no seal; `runner upgrade {}` \
             seals them (their content trusted as compact/1 trusted it)",
            compact_dir(dir).display(),
            dir.display()
        )
    } else {
        format!("{why}; {}", remedy(dir))
    }
}

/// One file against its manifest entry: every line's seal, its vocabulary, its count and
/// bytes. A count that differs names the first line out of grid order.
fn check_file<R: DeserializeOwned>(
    path: &Path,
    sealed: &SealedFile,
    vocabulary: &str,
    grid: &[CellId],
) -> Result<CheckedFile<R>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.is_empty() && sealed.lines > 0 {
        return Err(format!(
            "{}: empty, sealed with {} lines",
            path.display(),
            sealed.lines
        ));
    }
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| format!("{}: not UTF-8 text ({e})", path.display()))?;
    let checked = parse_sealed(path, text)?;
    for (i, c) in checked.cells.iter().enumerate() {
        if c.cell.vocabulary != vocabulary {
            return Err(format!(
                "{}:{}: holds a cell of vocabulary {} ({}); each file holds its own \
                 vocabulary's",
                path.display(),
                i + 1,
                c.cell.vocabulary,
                c.cell.key()
            ));
        }
    }
    if checked.cells.len() != sealed.lines {
        let order: Vec<&CellId> = grid.iter().filter(|c| c.vocabulary == vocabulary).collect();
        let first_off = (0..checked.cells.len().max(order.len()))
            .find(|&i| checked.cells.get(i).map(|c| &c.cell) != order.get(i).copied());
        let where_ = match first_off {
            Some(i) => match (checked.cells.get(i), order.get(i)) {
                (Some(c), Some(o)) => format!(
                    "; line {} holds {} where grid order puts {}",
                    i + 1,
                    c.cell.key(),
                    o.key()
                ),
                (None, Some(o)) => {
                    format!("; line {} ({}) is missing at the end", i + 1, o.key())
                }
                (Some(c), None) => {
                    format!("; line {} ({}) is past the grid's", i + 1, c.cell.key())
                }
                (None, None) => String::new(),
            },
            None => String::new(),
        };
        return Err(format!(
            "{}: {} lines, sealed with {} (a line deleted or added){where_}",
            path.display(),
            checked.cells.len(),
            sealed.lines
        ));
    }
    if sha256_hex(&bytes) != sealed.sha256 {
        return Err(format!(
            "{}: its lines are sealed one by one, but the file's sha256 is not the manifest's \
             (lines moved, or replaced by sealed lines of another file)",
            path.display()
        ));
    }
    Ok(checked)
}

fn short(hash: &str) -> &str {
    &hash[..hash.len().min(12)]
}
