//! `runner upgrade DIR`: brings a results folder of an older format to the current one —
//! format-1 cell records and `experiment.json` given their digests, compact/1 lines sealed —
//! checking everything before writing anything.

use std::path::Path;

use crate::experiment::results::compact::{
    COMPACT_FORMAT, UNSEALED_FORMAT, compact_dir, folder_grid, seal, write_manifest,
};
use crate::experiment::results::error::io_err;
use crate::experiment::results::folder::lock_folder;
use crate::experiment::results::{
    CellRecord, EXPERIMENT_FORMAT_WITHOUT_DIGEST, ExperimentRecord, FORMAT, FORMAT_WITHOUT_DIGEST,
    ResultsFolder, StoreError, atomic_write, file_sha256, log_path, record::record_bytes,
};
use crate::paper::compact::{CompactCell, CompactResult};

/// What [`upgrade`] did to a results folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Upgrade {
    /// Records given their digest (format 1 to 2), by file (`cells/<key>.json`).
    pub upgraded: Vec<String>,
    /// Records of format 2 already, digest intact: left as they were.
    pub current: usize,
    /// Of the upgraded, those whose log (`logs/<key>.mcap`) was there: its sha256 went into
    /// the record, so a later run regenerates it if it goes missing.
    pub logs: usize,
    /// Records of another configuration, left as they were (a run ignores them).
    pub foreign: Vec<String>,
    /// Whether experiment.json was of format 1 and was given its digest.
    pub experiment_sealed: bool,
}

/// `runner upgrade DIR`: gives every format-1 record of results folder `dir` (which carried no
/// digest) its digest and, where its log is there, the log's sha256, rewriting it atomically.
/// The records' content is trusted as format 1 trusted it: a record edited before the upgrade
/// keeps the edit. Idempotent. Checks everything before writing anything: a folder that is not
/// a results folder, or holds a record that is not one (unreadable, misnamed, an unknown
/// format) or one whose digest does not match, is refused and left as it was.
pub fn upgrade(dir: &Path) -> Result<Upgrade, StoreError> {
    if !dir.join("experiment.json").is_file() {
        let why = if dir.is_dir() {
            "it has no experiment.json"
        } else {
            "there is no such folder"
        };
        return Err(StoreError::Upgrade {
            message: format!(
                "{} is not a results folder ({why}); runner upgrade rewrites the cell records \
                 of a folder a run wrote (runner <experiment.yaml> --out DIR)",
                dir.display()
            ),
        });
    }
    let refuse = |path: &Path, why: &str| StoreError::Upgrade {
        message: format!(
            "{}: {why}; runner upgrade rewrites the cell records of a folder a run wrote",
            path.display()
        ),
    };
    let (meta, experiment) =
        ExperimentRecord::read_unchecked(dir).map_err(|(path, why)| refuse(&path, &why))?;
    // Format 1 (no digest) is sealed, trusted as format 1 trusted it; format 2 must be intact.
    let seal_meta = experiment.format == EXPERIMENT_FORMAT_WITHOUT_DIGEST;
    if !seal_meta {
        experiment
            .clone()
            .verified(meta.clone(), dir)
            .map_err(|(path, why)| refuse(&path, &why))?;
    }
    let write_meta = |done: &mut Upgrade| -> Result<(), StoreError> {
        if seal_meta {
            atomic_write(&meta, &experiment.file_bytes())?;
            done.experiment_sealed = true;
        }
        Ok(())
    };
    let mut done = Upgrade {
        upgraded: Vec::new(),
        current: 0,
        logs: 0,
        foreign: Vec::new(),
        experiment_sealed: false,
    };
    let cells = dir.join("cells");
    if !cells.is_dir() {
        write_meta(&mut done)?;
        return Ok(done);
    }
    let lock = lock_folder(dir)?;
    let mut names: Vec<String> = std::fs::read_dir(&cells)
        .map_err(io_err(&cells))?
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.') && n.ends_with(".json"))
        .collect();
    names.sort();
    let mut problems = Vec::new();
    let mut rewrite = Vec::new();
    for name in names {
        let path = cells.join(&name);
        let file = format!("cells/{name}");
        let bytes = std::fs::read(&path).map_err(io_err(&path))?;
        let record: CellRecord = match serde_json::from_slice(&bytes) {
            Ok(r) => r,
            Err(e) => {
                problems.push(format!(
                    "  {}: not a complete cell record ({e})",
                    path.display()
                ));
                continue;
            }
        };
        if ResultsFolder::cell_file(&record.cell) != file {
            problems.push(format!(
                "  {}: the record is of cell {}, whose file is {}",
                path.display(),
                record.cell.key(),
                ResultsFolder::cell_file(&record.cell)
            ));
            continue;
        }
        match record.format {
            FORMAT if record.digest_matches() => done.current += 1,
            FORMAT => problems.push(format!(
                "  {}: its digest does not match its content (edited or damaged)",
                path.display()
            )),
            FORMAT_WITHOUT_DIGEST
                if record.config_hash != experiment.config_hash
                    || record.experiment != experiment.experiment =>
            {
                done.foreign.push(file)
            }
            FORMAT_WITHOUT_DIGEST => rewrite.push((path, file, record)),
            other => problems.push(format!(
                "  {}: record format {other}; this runner reads {FORMAT_WITHOUT_DIGEST} and \
                 {FORMAT}",
                path.display()
            )),
        }
    }
    if !problems.is_empty() {
        return Err(StoreError::Upgrade {
            message: format!(
                "{} holds records runner upgrade cannot vouch for; nothing was rewritten. \
                 Restore them, or delete them and re-run the experiment on the folder to \
                 recompute them, then upgrade again:\n{}",
                dir.display(),
                problems.join("\n")
            ),
        });
    }
    for (path, file, mut record) in rewrite {
        let log = log_path(&dir.join("logs"), &record.cell.key());
        if record.log.is_none() && log.is_file() {
            record.log_sha256 = Some(file_sha256(&log).map_err(io_err(&log))?);
            done.logs += 1;
        }
        atomic_write(&path, &record_bytes(&record.sealed()))?;
        done.upgraded.push(file);
    }
    write_meta(&mut done)?;
    drop(lock);
    Ok(done)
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
        seal::read_folder::<CompactResult>(dir)?;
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
