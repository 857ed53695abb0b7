//! `runner ensemble compact DIR`: the compact lines of a results folder's committed
//! vocabularies, written from the full records (or kept from the existing lines) and sealed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::experiment::plan::CellId;
use crate::experiment::results::compact::{
    BLOCK, committed, compact_dir, folder_grid, is_sampled_name, seal, vocabulary_file,
    vocabulary_text, write_manifest, write_vocabulary,
};
use crate::experiment::results::{ExperimentRecord, ResultsFolder, Status, parse_record, sync_dir};
use crate::paper::compact::{CompactCell, CompactResult, compact_cell};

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
    // Every existing file checked against its seal first: damage is refused, never rebuilt on.
    let sealed: Sealed = seal::read_folder(dir)?.unwrap_or_default();
    let mut reading = read_vocabularies(dir, &record, &sealed, &vocabularies, &cells)?;
    let chosen = committed(&vocabularies, &reading.complete, BLOCK);
    let mut out = Compaction {
        left_out: left_out(&vocabularies, &chosen, &reading),
        ..Compaction::default()
    };
    write_committed(dir, &vocabularies, &chosen, &mut reading.gathered, &mut out)?;
    settle_uncommitted(&sealed, &vocabularies, &record.config_hash, &mut out)?;
    if !out.removed.is_empty() {
        sync_dir(&compact_dir(dir));
    }
    write_manifest(dir, &record)?;
    Ok(out)
}

/// The folder's existing compact files, each checked against its seal.
type Sealed = seal::SealedFolder<CompactResult>;

/// One vocabulary's lines in grid order (None: no final cell) and where they came from.
struct Gathered {
    lines: Vec<Option<CompactCell>>,
    from_compact: usize,
    replaced: Vec<String>,
}

/// The grid's vocabularies as read: what [`committed`] chooses from.
struct Reading {
    /// Per vocabulary; `None` for the sampled ones after an incomplete block (not read).
    gathered: Vec<Option<Gathered>>,
    complete: Vec<bool>,
    /// The first sampled vocabulary not read.
    broken_at: Option<usize>,
    /// Cells of each vocabulary.
    per_vocabulary: usize,
}

/// Reads every vocabulary in grid order, except the sampled ones after an incomplete block,
/// which are never committed.
fn read_vocabularies(
    dir: &Path,
    record: &ExperimentRecord,
    sealed: &Sealed,
    vocabularies: &[String],
    cells: &[CellId],
) -> Result<Reading, String> {
    let per_vocabulary = cells.len() / vocabularies.len().max(1);
    let mut gathered: Vec<Option<Gathered>> = Vec::with_capacity(vocabularies.len());
    let mut complete = vec![false; vocabularies.len()];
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
        let g = gather(dir, record, sealed, v, ids)?;
        complete[k] = g.lines.iter().all(Option::is_some);
        if sampled && !complete[k] {
            block_ok = false;
        }
        gathered.push(Some(g));
    }
    Ok(Reading {
        gathered,
        complete,
        broken_at,
        per_vocabulary,
    })
}

/// Vocabulary `v`'s lines for cells `ids`: from the full record where there is one of the
/// folder's configuration, else from the existing compact line if it is final.
fn gather(
    dir: &Path,
    record: &ExperimentRecord,
    sealed: &Sealed,
    v: &str,
    ids: &[CellId],
) -> Result<Gathered, String> {
    let hash = record.config_hash.as_str();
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
        let full = std::fs::read(dir.join(ResultsFolder::cell_file(id)))
            .ok()
            .and_then(|b| parse_record(&b, hash, id))
            .filter(|r| r.experiment == record.experiment);
        let line = match full {
            Some(r) => {
                let c = compact_cell(&r).map_err(|e| {
                    format!("{}: {e}", dir.join(ResultsFolder::cell_file(id)).display())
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
}

/// The sampled vocabularies (their indices in the grid) in blocks of [`BLOCK`].
struct Blocks<'a> {
    vocabularies: &'a [String],
    sampled: Vec<usize>,
}

impl<'a> Blocks<'a> {
    fn new(vocabularies: &'a [String]) -> Self {
        let sampled = (0..vocabularies.len())
            .filter(|&i| is_sampled_name(&vocabularies[i]))
            .collect();
        Blocks {
            vocabularies,
            sampled,
        }
    }

    /// The block of vocabulary `i`, if it is sampled.
    fn of(&self, i: usize) -> Option<usize> {
        self.sampled.iter().position(|&j| j == i).map(|p| p / BLOCK)
    }

    fn members(&self, b: usize) -> &[usize] {
        self.sampled.chunks(BLOCK).nth(b).unwrap_or(&[])
    }

    /// "E0011–E0020": block `b`'s first and last names.
    fn range(&self, b: usize) -> String {
        let members = self.members(b);
        match (members.first(), members.last()) {
            (Some(&a), Some(&z)) => format!("{}–{}", self.vocabularies[a], self.vocabularies[z]),
            _ => String::new(),
        }
    }
}

/// Why each vocabulary not chosen is left out, in grid order; the sampled ones from the first
/// broken block on as one entry at the end.
fn left_out(vocabularies: &[String], chosen: &[usize], reading: &Reading) -> Vec<(String, String)> {
    let blocks = Blocks::new(vocabularies);
    let first_broken_block = reading.broken_at.and_then(|k| blocks.of(k));
    let mut left = Vec::new();
    for (k, v) in vocabularies.iter().enumerate() {
        if chosen.contains(&k) {
            continue;
        }
        if first_broken_block.is_some_and(|b| blocks.of(k).is_some_and(|bk| bk >= b)) {
            continue; // one entry below
        }
        left.push((v.clone(), why_left_out(k, reading, &blocks)));
    }
    if let (Some(b), Some(&last)) = (first_broken_block, blocks.sampled.last()) {
        let first = blocks.sampled[b * BLOCK];
        left.push((
            format!("{}–{}", vocabularies[first], vocabularies[last]),
            format!(
                "sampled vocabularies after the incomplete block {}: not read",
                blocks.range(b - 1)
            ),
        ));
    }
    left
}

/// Why read vocabulary `k` is not committed: cells missing, or its block is not complete.
fn why_left_out(k: usize, reading: &Reading, blocks: &Blocks) -> String {
    let done = reading.gathered[k]
        .as_ref()
        .map_or(0, |g| g.lines.iter().filter(|l| l.is_some()).count());
    if !reading.complete[k] {
        return format!(
            "{done} of {} cells present and final",
            reading.per_vocabulary
        );
    }
    let b = blocks.of(k).unwrap_or(0);
    let members = blocks.members(b);
    if members.len() < BLOCK {
        format!(
            "complete, but its block {} holds {} of {BLOCK} sampled vocabularies",
            blocks.range(b),
            members.len()
        )
    } else {
        format!("complete, but its block {} is not", blocks.range(b))
    }
}

/// Writes the chosen vocabularies' files where their bytes change, and lists them in `out`.
fn write_committed(
    dir: &Path,
    vocabularies: &[String],
    chosen: &[usize],
    gathered: &mut [Option<Gathered>],
    out: &mut Compaction,
) -> Result<(), String> {
    for &k in chosen {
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
    Ok(())
}

/// Existing files of vocabularies not committed now: removed when stale (no line of the
/// folder's configuration `hash`), else kept; each listed in `out` with why.
fn settle_uncommitted(
    sealed: &Sealed,
    vocabularies: &[String],
    hash: &str,
    out: &mut Compaction,
) -> Result<(), String> {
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
    Ok(())
}
