//! `runner ensemble compact DIR`: the compact lines of a results folder's committed
//! vocabularies, written from the full records (or kept from the existing lines) and sealed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::experiment::plan::CellId;
use crate::experiment::results::compact::{
    BLOCK, committed, compact_dir, folder_grid, is_sampled_name, seal, vocabulary_file,
    vocabulary_text, write_manifest, write_vocabulary,
};
use crate::experiment::results::{ResultsFolder, Status, parse_record, sync_dir};
use crate::paper::compact::{CompactCell, compact_cell};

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
