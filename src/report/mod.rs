//! The report of a grid: Table 2 beside the paper's, rank stability, the Section 5 claims as
//! checks, and plots, all from a results folder alone (`runner report <dir>`; the main command
//! runs it at the end of a grid). Reading and writing files happens here; `table2`, `claims`
//! and `stats` are pure functions of the loaded results. Interpretations: docs/report.md.

pub mod claims;
pub mod ensemble;
pub mod facts;
pub mod knockdown_seeds;
pub mod markdown;
pub mod physics;
pub mod pilot;
pub mod plots;
pub mod readings;
pub mod stats;
pub mod table2;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::diversity::Sequence;
use crate::experiment::CellId;
use crate::experiment::results::{
    CellRecord, ExperimentRecord, RecordedAxes, ResultsFolder, Status, Stored, atomic_write,
};
use crate::paper::PaperCellResult;
use crate::primitives::Vocabularies;
use crate::robot::{Ground, Head, Posture};

pub use claims::{Claim, Outcome};
pub use table2::Table2;

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{path}: {message}")]
    Read { path: PathBuf, message: String },
    /// Compact files refused by their seal (the message names the file and line).
    #[error("{0}")]
    Compact(String),
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("plot {path}: {message}")]
    Plot { path: PathBuf, message: String },
}

pub(crate) fn read_error(path: &Path, message: impl std::fmt::Display) -> ReportError {
    ReportError::Read {
        path: path.to_owned(),
        message: message.to_string(),
    }
}

/// A grid's results as the report needs them.
pub struct GridResults {
    pub dir: PathBuf,
    pub experiment: ExperimentRecord,
    /// Grid axes, in file order.
    pub vocabularies: Vec<String>,
    pub heads: Vec<Head>,
    pub grounds: Vec<Ground>,
    /// The vocabularies' definitions as the experiment used them.
    pub definitions: Vocabularies,
    /// Cells whose status is ok, by key (`V5_original_flat`).
    cells: BTreeMap<String, PaperCellResult>,
    /// Cells of the grid that are missing or not ok: (key, status or "missing", reason).
    pub not_ok: Vec<(String, String, String)>,
}

/// A results folder's `experiment.json`: the record, its grid axes and the vocabularies as the
/// experiment used them.
pub(crate) fn read_experiment(
    dir: &Path,
) -> Result<(ExperimentRecord, RecordedAxes, Vocabularies), ReportError> {
    let meta = dir.join("experiment.json");
    let experiment = ExperimentRecord::read(dir).map_err(|(path, why)| read_error(&path, why))?;
    let axes = experiment.grid_axes().map_err(|e| read_error(&meta, e))?;
    let document = &experiment.config["vocabularies"]["document"];
    let definitions = Vocabularies::from_yaml(&document.to_string())
        .map_err(|e| read_error(&meta, format!("config.vocabularies: {e}")))?;
    Ok((experiment, axes, definitions))
}

impl GridResults {
    /// Reads `experiment.json` and every cell file of the grid it describes.
    pub fn load(dir: &Path) -> Result<GridResults, ReportError> {
        let (
            experiment,
            RecordedAxes {
                vocabularies,
                heads,
                grounds,
            },
            definitions,
        ) = read_experiment(dir)?;
        let mut cells = BTreeMap::new();
        let mut not_ok = Vec::new();
        for v in &vocabularies {
            for &head in &heads {
                for ground in &grounds {
                    let id = CellId::new(v.clone(), head, *ground);
                    let path = dir.join(ResultsFolder::cell_file(&id));
                    let key = id.key();
                    // Only records whose digest matches: an edited or damaged one is refused.
                    let stored = Stored::read(&path, &experiment.config_hash, &id);
                    if let Some(why) = stored.refusal(dir) {
                        return Err(read_error(&path, why));
                    }
                    let record: CellRecord = match stored {
                        Stored::Valid(record) => record,
                        Stored::Other(_) => {
                            not_ok.push((key, "foreign".into(), "another config's result".into()));
                            continue;
                        }
                        _ => {
                            not_ok.push((key, "missing".into(), String::new()));
                            continue;
                        }
                    };
                    if record.status != Status::Ok {
                        let reason = record.reason.clone().unwrap_or_default();
                        not_ok.push((key, record.status.name().into(), reason));
                        continue;
                    }
                    let result: PaperCellResult = serde_json::from_value(record.result)
                        .map_err(|e| read_error(&path, format!("not a paper cell: {e}")))?;
                    cells.insert(key, result);
                }
            }
        }
        Ok(GridResults {
            dir: dir.to_owned(),
            experiment,
            vocabularies,
            heads,
            grounds,
            definitions,
            cells,
            not_ok,
        })
    }

    pub fn cell(&self, vocabulary: &str, head: Head, ground: &Ground) -> Option<&PaperCellResult> {
        self.cells
            .get(&CellId::new(vocabulary.to_owned(), head, *ground).key())
    }

    pub fn flat_cell(&self, vocabulary: &str, head: Head) -> Option<&PaperCellResult> {
        self.cell(vocabulary, head, &Ground::FLAT)
    }

    /// The flat cell's solution lists, per reachable initial position.
    pub fn flat_solutions(
        &self,
        vocabulary: &str,
        head: Head,
    ) -> Option<BTreeMap<Posture, Vec<Sequence>>> {
        let cell = self.flat_cell(vocabulary, head)?;
        Some(
            cell.cell
                .initial_positions
                .iter()
                .filter(|(_, p)| p.reachable)
                .map(|(k, p)| (*k, p.solutions.clone()))
                .collect(),
        )
    }

    /// Every ok cell of a vocabulary.
    pub fn cells_of<'a>(
        &'a self,
        vocabulary: &'a str,
    ) -> impl Iterator<Item = &'a PaperCellResult> {
        self.cells
            .values()
            .filter(move |c| c.cell.vocabulary == vocabulary)
    }

    pub fn expected_cells(&self) -> usize {
        self.vocabularies.len() * self.heads.len() * self.grounds.len()
    }

    pub fn ok_cells(&self) -> usize {
        self.cells.len()
    }

    /// The paper's full grid: its six vocabularies, three heads and nine grounds.
    pub fn is_full_paper_grid(&self) -> bool {
        let paper_grounds: Vec<String> = Ground::paper_set().iter().map(|g| g.name()).collect();
        let ours: Vec<String> = self.grounds.iter().map(|g| g.name()).collect();
        self.vocabularies == ["V1", "V2", "V3", "V4", "V5", "V6"]
            && self.heads == Head::ALL
            && ours == paper_grounds
    }
}

/// What `table2.json` holds.
#[derive(Debug, Clone, Serialize)]
pub struct ReportDocument {
    pub experiment: String,
    pub config_hash: String,
    pub cells_expected: usize,
    pub cells_ok: usize,
    pub full_paper_grid: bool,
    #[serde(flatten)]
    pub table: Table2,
    pub claims: Vec<Claim>,
    /// Every documented reading of the emergent columns beside the headline, and the equal
    /// ranks split into by-construction and emergent with their chance baseline.
    pub readings: readings::Readings,
    /// Per vocabulary, its flat solutions by stability class (docs/report.md).
    pub stability: BTreeMap<String, claims::StabilityLists>,
    /// BDI ranked again under other knockdown seeds, when seed runs were given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub knockdown_seeds: Option<knockdown_seeds::KnockdownSeeds>,
}

/// The files a report wrote, relative to the results folder.
#[derive(Debug, Clone)]
pub struct Written {
    pub files: Vec<String>,
    /// Why plots are missing, if they are.
    pub plots_skipped: Option<String>,
}

/// Builds the report document from results, with the knockdown-seed analysis when `seed_runs`
/// are given (results of experiments/knockdown_seeds.yaml under other seeds).
pub fn build(
    results: &GridResults,
    seed_runs: &[GridResults],
) -> Result<ReportDocument, ReportError> {
    let facts = facts::GridFacts::of(results);
    let table = table2::table2(&facts);
    let claims = claims::check(&facts, &table);
    let readings = readings::readings(results, &table);
    let stability = claims::stability_lists(&facts);
    let knockdown_seeds = if seed_runs.is_empty() {
        None
    } else {
        Some(knockdown_seeds::knockdown_seeds(
            results, &table, seed_runs,
        )?)
    };
    Ok(ReportDocument {
        experiment: results.experiment.experiment.clone(),
        config_hash: results.experiment.config_hash.clone(),
        cells_expected: results.expected_cells(),
        cells_ok: results.ok_cells(),
        full_paper_grid: results.is_full_paper_grid(),
        table,
        claims,
        readings,
        stability,
        knockdown_seeds,
    })
}

pub(crate) fn write_file(dir: &Path, name: &str, bytes: &[u8]) -> Result<(), ReportError> {
    atomic_write(&dir.join(name), bytes).map_err(|e| ReportError::Write {
        path: dir.join(name),
        source: std::io::Error::other(e.to_string()),
    })
}

/// `runner report <dir>`: writes table2.json, table2.md, report.md and plots/ into `dir`, with
/// the BDI ranks over the knockdown seed runs remembered in `dir`'s [`SEED_RUNS_FILE`], if any.
pub fn write(dir: &Path) -> Result<Written, ReportError> {
    write_with_seed_runs(dir, &[])
}

/// [`write`] for a results folder of the paper's cells (the last step of a grid run and of
/// `runner merge`); `None` for a folder of another cell computer (the tests' fake), which has
/// no report.
pub fn write_if_paper_cells(dir: &Path) -> Result<Option<Written>, ReportError> {
    let path = dir.join("experiment.json");
    let bytes = std::fs::read(&path).map_err(|e| {
        read_error(
            &path,
            format!(
                "cannot read: {e}; it was there when the run started (deleted since?): restore \
                 it, or run again with --fresh to recompute the folder"
            ),
        )
    })?;
    let meta: serde_json::Value = serde_json::from_slice(&bytes)
        .map_err(|e| read_error(&path, format!("not an experiment record: {e}")))?;
    if !meta["computer"]
        .as_str()
        .is_some_and(crate::paper::made_by_paper_cells)
    {
        return Ok(None);
    }
    write(dir).map(Some)
}

/// [`write`], adding the BDI ranks under the knockdown seeds of the results in `seed_runs`
/// (results of experiments/knockdown_seeds.yaml under other seeds). Given runs replace the
/// remembered ones: once the report is written they are remembered in `dir`'s
/// [`SEED_RUNS_FILE`]. Without any, the remembered runs are used; if one of them cannot be
/// used (missing, say), the report is written without the section and table2.md and report.md
/// say why and how to restore it, where given runs that cannot be used are an error.
pub fn write_with_seed_runs(dir: &Path, seed_runs: &[PathBuf]) -> Result<Written, ReportError> {
    let results = GridResults::load(dir)?;
    let (doc, runs, unused) = if seed_runs.is_empty() {
        match remembered_seed_runs(dir) {
            Ok(None) => (build(&results, &[])?, Vec::new(), None),
            Ok(Some(remembered)) => {
                let loaded = remembered
                    .iter()
                    .map(|r| {
                        GridResults::load(&shown(dir, &r.path)).map_err(|e| {
                            format!(
                                "the seed run {} (seed {}) cannot be read: {e}",
                                shown(dir, &r.path).display(),
                                r.seed
                            )
                        })
                    })
                    .collect::<Result<Vec<_>, String>>();
                match loaded.and_then(|runs| {
                    build(&results, &runs)
                        .map(|doc| (doc, runs))
                        .map_err(|e| e.to_string())
                }) {
                    Ok((doc, runs)) => (doc, runs, None),
                    Err(why) => (
                        build(&results, &[])?,
                        Vec::new(),
                        Some(seed_runs_note(dir, &remembered, &why)),
                    ),
                }
            }
            Err(e) => (
                build(&results, &[])?,
                Vec::new(),
                Some(memory_note(dir, &e)),
            ),
        }
    } else {
        let runs = seed_runs
            .iter()
            .map(|d| GridResults::load(d))
            .collect::<Result<Vec<_>, _>>()?;
        (build(&results, &runs)?, runs, None)
    };
    let mut json = serde_json::to_string_pretty(&doc).expect("report serialises");
    json.push('\n');
    write_file(dir, "table2.json", json.as_bytes())?;
    let mut table2_md = markdown::table2(&doc);
    if let Some(note) = &unused {
        table2_md.push_str(note);
    }
    write_file(dir, "table2.md", table2_md.as_bytes())?;
    let mut files = vec!["table2.json".to_owned(), "table2.md".to_owned()];
    let plots = plots::write_all(&results, &doc, &dir.join("plots"));
    let (plot_files, plots_skipped) = match plots {
        Ok(written) => (written, None),
        Err(e) => (Vec::new(), Some(e.to_string())),
    };
    let films: Vec<String> = results
        .heads
        .iter()
        .map(|h| film_file(h.name()))
        .filter(|f| dir.join(f).is_file())
        .collect();
    let mut report_md = markdown::report(
        &results,
        &doc,
        &plot_files,
        plots_skipped.as_deref(),
        &films,
    );
    if let Some(note) = &unused {
        report_md.push_str(note);
    }
    write_file(dir, "report.md", report_md.as_bytes())?;
    files.push("report.md".to_owned());
    files.extend(plot_files.into_iter().map(|p| format!("plots/{p}")));
    if !seed_runs.is_empty() {
        remember_seed_runs(dir, &runs)?;
        files.push(SEED_RUNS_FILE.to_owned());
    }
    Ok(Written {
        files,
        plots_skipped,
    })
}

/// Where a results folder keeps the rendered stand-ups of a head, which report.md embeds when
/// they exist: `runner render --cell V5_<head>_flat --class all --out DIR/render/<head>.gif`.
pub fn film_file(head: &str) -> String {
    format!("render/{head}.gif")
}

/// The file in a results folder that remembers the knockdown seed runs of its report (the last
/// `runner report DIR --seed-runs …`), so that every later report of the folder (the end of a
/// grid run, `runner merge`, `runner report DIR`) ranks BDI over them too.
pub const SEED_RUNS_FILE: &str = "seed_runs.json";

/// One remembered seed run.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RememberedSeedRun {
    /// Its results folder, relative to the remembering folder where both share a parent
    /// (`../knockdown_seeds_seed2`), else absolute.
    pub path: String,
    /// Its experiment's name and seed: what recomputes it if it goes missing.
    pub experiment: String,
    pub seed: u64,
}

#[derive(Debug, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SeedRunsMemory {
    about: String,
    seed_runs: Vec<RememberedSeedRun>,
}

/// The seed runs remembered in `dir` (none if it has no [`SEED_RUNS_FILE`]).
pub fn remembered_seed_runs(dir: &Path) -> Result<Option<Vec<RememberedSeedRun>>, ReportError> {
    let path = dir.join(SEED_RUNS_FILE);
    let bytes = match std::fs::read(&path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(read_error(&path, e)),
    };
    let memory: SeedRunsMemory =
        serde_json::from_slice(&bytes).map_err(|e| read_error(&path, e))?;
    Ok(Some(memory.seed_runs))
}

/// Writes `dir`'s [`SEED_RUNS_FILE`] (atomically): `runs`, in the order given.
fn remember_seed_runs(dir: &Path, runs: &[GridResults]) -> Result<(), ReportError> {
    let seed_runs = runs
        .iter()
        .map(|run| RememberedSeedRun {
            path: relative_path(dir, &run.dir),
            experiment: run.experiment.experiment.clone(),
            seed: run.experiment.config["seed"].as_u64().unwrap_or_default(),
        })
        .collect();
    let memory = SeedRunsMemory {
        about: "the knockdown seed runs this folder's report ranks BDI over (docs/report.md, \
                \"BDI over knockdown seeds\"), from the last `runner report DIR --seed-runs`; \
                paths relative to this folder"
            .into(),
        seed_runs,
    };
    let mut json = serde_json::to_string_pretty(&memory).expect("seed runs serialise");
    json.push('\n');
    write_file(dir, SEED_RUNS_FILE, json.as_bytes())
}

/// `target` as seen from `base`: relative (`../x`, with `/`) when the two share a parent
/// folder, else absolute; as given if either cannot be resolved.
fn relative_path(base: &Path, target: &Path) -> String {
    use std::path::Component;
    let (Ok(base), Ok(target)) = (base.canonicalize(), target.canonicalize()) else {
        return target.to_string_lossy().into_owned();
    };
    let (b, t): (Vec<Component>, Vec<Component>) =
        (base.components().collect(), target.components().collect());
    let common = b.iter().zip(&t).take_while(|(x, y)| x == y).count();
    if !b[..common]
        .iter()
        .any(|c| matches!(c, Component::Normal(_)))
    {
        return target.to_string_lossy().into_owned();
    }
    let parts: Vec<String> = std::iter::repeat_n("..".to_owned(), b.len() - common)
        .chain(
            t[common..]
                .iter()
                .map(|c| c.as_os_str().to_string_lossy().into_owned()),
        )
        .collect();
    if parts.is_empty() {
        ".".into()
    } else {
        parts.join("/")
    }
}

/// `dir`/`path` with `x/..` pairs removed, as a user would type it.
fn shown(dir: &Path, path: &str) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in dir.join(path).components() {
        match c {
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            Component::CurDir => {}
            c => out.push(c),
        }
    }
    out
}

/// The BDI-over-knockdown-seeds section's stand-in when remembered runs cannot be used: why,
/// and the commands that restore it.
fn seed_runs_note(dir: &Path, remembered: &[RememberedSeedRun], why: &str) -> String {
    let command = |r: &RememberedSeedRun| {
        let folder = shown(dir, &r.path);
        let mut command = format!("runner experiments/{}.yaml --seed {}", r.experiment, r.seed);
        let default = Path::new("results").join(format!("{}_seed{}", r.experiment, r.seed));
        if folder != default {
            command += &format!(" --out {}", folder.display());
        }
        command
    };
    let missing: Vec<String> = remembered
        .iter()
        .filter(|r| GridResults::load(&shown(dir, &r.path)).is_err())
        .map(|r| format!("    {}\n", command(r)))
        .collect();
    let restore = if missing.is_empty() {
        format!(
            "The remembered runs do not fit these results; to restore this section, recompute \
             them with this folder's configuration (`{} --fresh`, and likewise for each seed) \
             and run `runner report {}`. ",
            remembered.first().map(command).unwrap_or_default(),
            dir.display()
        )
    } else {
        format!(
            "To restore this section, recompute the missing runs (a run resumes what it finds in \
             its folder) and rebuild the report:\n\n{}    runner report {}\n\n",
            missing.concat(),
            dir.display()
        )
    };
    let stop = if why.ends_with(['.', '?', '!']) {
        ""
    } else {
        "."
    };
    format!(
        "\n## BDI over knockdown seeds\n\nNot shown: {why}{stop} The seed runs are remembered in \
         {memory}. {restore}`runner report {dir} --seed-runs DIR …` replaces the remembered \
         runs; deleting {memory} drops the section (docs/report.md, \"BDI over knockdown \
         seeds\").\n",
        memory = dir.join(SEED_RUNS_FILE).display(),
        dir = dir.display(),
    )
}

/// The stand-in when the memory itself cannot be read.
fn memory_note(dir: &Path, e: &ReportError) -> String {
    format!(
        "\n## BDI over knockdown seeds\n\nNot shown: the remembered seed runs cannot be read \
         ({e}). To restore this section, name the runs again: `runner report {} --seed-runs \
         DIR …` (docs/report.md, \"BDI over knockdown seeds\").\n",
        dir.display()
    )
}
