//! The report of a grid: Table 2 beside the paper's, rank stability, the Section 5 claims as
//! checks, and plots, all from a results folder alone (`runner report <dir>`; the main command
//! runs it at the end of a grid). Reading and writing files happens here; `table2`, `claims`
//! and `stats` are pure functions of the loaded results. Interpretations: docs/report.md.

pub mod claims;
pub mod ensemble;
pub mod knockdown_seeds;
pub mod markdown;
pub mod pilot;
pub mod plots;
pub mod stats;
pub mod table2;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::experiment::CellId;
use crate::experiment::paper::PaperCellResult;
use crate::experiment::store::{
    CellRecord, ExperimentRecord, RecordedAxes, Status, Store, atomic_write,
};
use crate::primitives::Vocabularies;
use crate::robot::{Ground, Head};

pub use claims::{Claim, Outcome};
pub use table2::Table2;

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{path}: {message}")]
    Read { path: PathBuf, message: String },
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
                    let path = dir.join(Store::cell_file(&id));
                    let key = id.key();
                    let record: CellRecord = match std::fs::read(&path) {
                        Ok(bytes) => {
                            serde_json::from_slice(&bytes).map_err(|e| read_error(&path, e))?
                        }
                        Err(_) => {
                            not_ok.push((key, "missing".into(), String::new()));
                            continue;
                        }
                    };
                    if record.config_hash != experiment.config_hash {
                        not_ok.push((key, "foreign".into(), "another config's result".into()));
                        continue;
                    }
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
    let table = table2::table2(results);
    let claims = claims::check(results, &table);
    let stability = claims::stability_lists(results);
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

/// `runner report <dir>`: writes table2.json, table2.md, report.md and plots/ into `dir`.
pub fn write(dir: &Path) -> Result<Written, ReportError> {
    write_with_seed_runs(dir, &[])
}

/// [`write`], adding the BDI ranks under the knockdown seeds of the results in `seed_runs`.
pub fn write_with_seed_runs(dir: &Path, seed_runs: &[PathBuf]) -> Result<Written, ReportError> {
    let results = GridResults::load(dir)?;
    let runs = seed_runs
        .iter()
        .map(|d| GridResults::load(d))
        .collect::<Result<Vec<_>, _>>()?;
    let doc = build(&results, &runs)?;
    let mut json = serde_json::to_string_pretty(&doc).expect("report serialises");
    json.push('\n');
    write_file(dir, "table2.json", json.as_bytes())?;
    write_file(dir, "table2.md", markdown::table2(&doc).as_bytes())?;
    let mut files = vec!["table2.json".to_owned(), "table2.md".to_owned()];
    let plots = plots::write_all(&results, &doc, &dir.join("plots"));
    let (plot_files, plots_skipped) = match plots {
        Ok(written) => (written, None),
        Err(e) => (Vec::new(), Some(e.to_string())),
    };
    write_file(
        dir,
        "report.md",
        markdown::report(&results, &doc, &plot_files, plots_skipped.as_deref()).as_bytes(),
    )?;
    files.push("report.md".to_owned());
    files.extend(plot_files.into_iter().map(|p| format!("plots/{p}")));
    Ok(Written {
        files,
        plots_skipped,
    })
}
