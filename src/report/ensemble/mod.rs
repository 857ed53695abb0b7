//! The ensemble report ([Ensemble II]; analysis plan: docs/ensemble.md §4, pre-registered):
//! per vocabulary its indices and emergent values, the null distribution of Table 2 agreement,
//! the paper's design rules as estimates with bootstrap intervals and verdicts, and what
//! predicts the emergent columns — from a results folder alone (`runner ensemble report DIR`).
//!
//! Input is the compact cell form (`src/experiment/compact.rs`): when the folder has a
//! `compact/` (the committed form, `runner ensemble compact`), its files alone, so that the
//! report is the same on a fresh clone as where the cells were computed; otherwise the full
//! records of `cells/`, made compact. Reading and
//! writing happen here; [`units`], [`null`], [`rules`] are pure functions of the loaded data.

pub mod markdown;
pub mod null;
pub mod plots;
pub mod power;
pub mod rules;
pub mod units;

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::{ReportError, Written, read_error, write_file};
use crate::experiment::CellId;
use crate::experiment::results::compact;
use crate::experiment::results::{ExperimentRecord, RecordedAxes, ResultsFolder, Stored};
use crate::paper::compact::{CompactCell, compact_cell};
use crate::primitives::Vocabularies;
use crate::robot::{Ground, Head};

pub use units::{HeadData, Unit, VocabularyRow};

/// Version of ensemble.json's layout.
/// 2: 1 with the power figures of the amendment of 2026-12-24 (`max_under_permutation`, each
/// rule's `mde` and `power`, `by_k`).
pub const ENSEMBLE_FORMAT: &str = "ensemble-report/2";

/// The loaded ensemble: every vocabulary of the grid with all its cells ok, in file order.
#[derive(Debug, Clone)]
pub struct EnsembleData {
    pub experiment: ExperimentRecord,
    pub heads: Vec<Head>,
    pub grounds: Vec<Ground>,
    /// Complete vocabularies, sampled (units) and not (V1–V6), in file order.
    pub vocabularies: Vec<Unit>,
    /// Vocabularies of the grid left out: (name, why).
    pub incomplete: Vec<(String, String)>,
    /// Read from `compact/` alone (else from `cells/`).
    pub from_compact: bool,
}

impl EnsembleData {
    /// The sampled vocabularies: the units of every estimate.
    pub fn units(&self) -> Vec<&Unit> {
        self.vocabularies.iter().filter(|u| u.sampled).collect()
    }

    /// Reads `experiment.json` and every vocabulary's cells (compact file, else full records).
    pub fn load(dir: &Path) -> Result<EnsembleData, ReportError> {
        EnsembleData::of(&CompactCells::load(dir)?, dir)
    }

    /// The complete vocabularies of loaded cells (`dir` names the folder in errors).
    pub fn of(loaded: &CompactCells, dir: &Path) -> Result<EnsembleData, ReportError> {
        let hash = &loaded.experiment.config_hash;
        let (heads, grounds) = (&loaded.axes.heads, &loaded.axes.grounds);
        let mut vocabularies = Vec::new();
        let mut incomplete = Vec::new();
        for name in &loaded.axes.vocabularies {
            let definition = loaded.definitions.get(name).ok_or_else(|| {
                read_error(
                    &dir.join("experiment.json"),
                    format!("vocabulary {name} of the grid is not defined"),
                )
            })?;
            let cells = &loaded.by_vocabulary[name];
            match units::Unit::from_cells(definition, heads, grounds, cells, hash) {
                Ok(unit) => vocabularies.push(unit),
                Err(why) => incomplete.push((name.clone(), why)),
            }
        }
        Ok(EnsembleData {
            experiment: loaded.experiment.clone(),
            heads: heads.clone(),
            grounds: grounds.clone(),
            vocabularies,
            incomplete,
            from_compact: loaded.from_compact,
        })
    }
}

/// A results folder's cells in the compact form: its sealed `compact/` alone when it has one
/// (every file checked against its seal), else the full records of `cells/` made compact.
#[derive(Debug, Clone)]
pub struct CompactCells {
    pub experiment: ExperimentRecord,
    pub axes: RecordedAxes,
    pub definitions: Vocabularies,
    /// Per vocabulary of the grid (every one, possibly empty): its lines by cell key.
    pub by_vocabulary: BTreeMap<String, BTreeMap<String, CompactCell>>,
    /// Read from `compact/` alone (else from `cells/`).
    pub from_compact: bool,
}

impl CompactCells {
    pub fn load(dir: &Path) -> Result<CompactCells, ReportError> {
        let (experiment, axes, definitions) = super::read_experiment(dir)?;
        let hash = experiment.config_hash.clone();
        // The committed form, every file checked against its seal (damage is refused).
        let sealed = compact::seal::read_folder(dir).map_err(ReportError::Compact)?;
        let mut by_vocabulary = BTreeMap::new();
        for name in &axes.vocabularies {
            let cells = match &sealed {
                Some(folder) => folder
                    .files
                    .get(name)
                    .into_iter()
                    .flat_map(|f| &f.cells)
                    .map(|c| (c.cell.key(), c.clone()))
                    .collect(),
                None => record_cells(dir, &hash, name, &axes.heads, &axes.grounds)?,
            };
            by_vocabulary.insert(name.clone(), cells);
        }
        Ok(CompactCells {
            experiment,
            axes,
            definitions,
            by_vocabulary,
            from_compact: sealed.is_some(),
        })
    }

    /// Every line, vocabulary by vocabulary.
    pub fn lines(&self) -> impl Iterator<Item = &CompactCell> {
        self.by_vocabulary.values().flat_map(|c| c.values())
    }
}

/// A vocabulary's cells by key, from its full records in `cells/` made compact.
fn record_cells(
    dir: &Path,
    hash: &str,
    name: &str,
    heads: &[Head],
    grounds: &[Ground],
) -> Result<BTreeMap<String, CompactCell>, ReportError> {
    let mut cells = BTreeMap::new();
    for &head in heads {
        for ground in grounds {
            let id = CellId::new(name.to_owned(), head, *ground);
            let path = dir.join(ResultsFolder::cell_file(&id));
            // Only records whose digest matches: an edited or damaged one is refused.
            let record = match Stored::read(&path, hash, &id) {
                Stored::Absent => continue,
                Stored::Valid(record) | Stored::Other(record) => record,
                refused => {
                    let why = refused.refusal(dir).unwrap_or_default();
                    return Err(read_error(&path, why));
                }
            };
            let c = compact_cell(&record).map_err(|e| read_error(&path, e))?;
            cells.insert(id.key(), c);
        }
    }
    Ok(cells)
}

/// What ensemble.json holds (docs/ensemble-results.md).
#[derive(Debug, Clone, Serialize)]
pub struct EnsembleDocument {
    pub format: &'static str,
    pub experiment: String,
    pub config_hash: String,
    /// Sampled vocabularies with every cell ok: the K of every estimate.
    pub units: usize,
    /// "compact" (the committed files) or "cells" (full records).
    pub source: &'static str,
    /// Vocabularies of the grid not complete: (name, why); they take no part.
    pub incomplete: Vec<(String, String)>,
    /// Each column's direction: "lower" or "higher" is better, as Table 2 ranks it.
    pub better: BTreeMap<String, &'static str>,
    pub vocabularies: Vec<VocabularyRow>,
    pub null_distribution: null::NullDistribution,
    pub permutation_baseline: null::PermutationBaseline,
    pub rules: Vec<rules::RuleResult>,
    pub side_results: rules::SideResults,
    pub regression: Vec<rules::Fit>,
    /// Every verdict at K = 80, 100, … and the committed K (nested prefixes of the units).
    pub by_k: Vec<power::AtK>,
    pub amendments: Vec<String>,
}

/// The amendments to docs/ensemble.md, as the report lists them.
pub const AMENDMENTS: [&str; 2] = [
    "2026-12-24: power figures added, reporting only (docs/ensemble.md, Amendments): the \
     maximum and median mean rho under a unit-level permutation null, each rule's minimum \
     detectable effect at 80% power, every verdict at K = 80, 100, ... and the committed K; \
     the pre-registered rules, thresholds and verdicts are unchanged",
    "2026-12-24, second: \"unreachable\" is called weak when chance alone would give it in at \
     least 5% of the shuffled ensembles (the first amendment said 20%; where the two cuts \
     differ the report says so); wording only",
];

/// Builds the document (no I/O).
pub fn build(data: &EnsembleData) -> EnsembleDocument {
    let rows: Vec<VocabularyRow> = data
        .vocabularies
        .iter()
        .map(|u| VocabularyRow::of(u, &data.heads))
        .collect();
    let units = data.units();
    let mut null_distribution = null::null_distribution(data);
    null_distribution.max_under_permutation = Some(power::max_under_permutation(
        &units,
        power::PERMUTATION_REPLICATES,
    ));
    let permutation_baseline = null::permutation_baseline(null::PERMUTATION_DRAWS);
    let bootstrap = rules::Bootstrap::new(&units, rules::REPLICATES);
    let (rules, side_results) = rules::all_rules(&units, &bootstrap);
    let regression = rules::regression(&units, &bootstrap);
    drop(bootstrap);
    let by_k = power::by_k(&units, &null_distribution, &rules);
    EnsembleDocument {
        format: ENSEMBLE_FORMAT,
        experiment: data.experiment.experiment.clone(),
        config_hash: data.experiment.config_hash.clone(),
        units: units.len(),
        source: if data.from_compact {
            "compact"
        } else {
            "cells"
        },
        incomplete: data.incomplete.clone(),
        better: units::better(),
        vocabularies: rows,
        null_distribution,
        permutation_baseline,
        rules,
        side_results,
        regression,
        by_k,
        amendments: AMENDMENTS.iter().map(|a| (*a).to_owned()).collect(),
    }
}

/// `runner ensemble report DIR`: writes ensemble.json, ensemble.md and plots/ensemble_* into
/// `dir`. With `check`, writes nothing and errors unless the files there are what it would
/// write, byte for byte (CI).
pub fn write(dir: &Path, check: bool) -> Result<Written, ReportError> {
    let data = EnsembleData::load(dir)?;
    let doc = build(&data);
    let mut json = serde_json::to_string_pretty(&doc).expect("ensemble report serialises");
    json.push('\n');
    let plot_dir = dir.join("plots");
    let plot_files: Result<Vec<String>, ReportError> = if check {
        Ok(Vec::new())
    } else {
        plots::write_all(&data, &doc, &plot_dir)
    };
    let (plot_files, plots_skipped) = match plot_files {
        Ok(files) => (files, None),
        Err(e) => (Vec::new(), Some(e.to_string())),
    };
    let md = markdown::ensemble(&data, &doc, plots_skipped.as_deref());
    let outputs = [("ensemble.json", json), ("ensemble.md", md)];
    if check {
        for (name, text) in &outputs {
            let path = dir.join(name);
            let old = std::fs::read(&path).map_err(|e| read_error(&path, e))?;
            if old != text.as_bytes() {
                return Err(read_error(
                    &path,
                    "differs from what the committed cells give; rebuild it with \
                     `runner ensemble report DIR` and look at the diff",
                ));
            }
        }
        return Ok(Written {
            files: outputs.iter().map(|(n, _)| (*n).to_owned()).collect(),
            plots_skipped: None,
        });
    }
    for (name, text) in &outputs {
        write_file(dir, name, text.as_bytes())?;
    }
    let mut files: Vec<String> = outputs.iter().map(|(n, _)| (*n).to_owned()).collect();
    files.extend(plot_files.into_iter().map(|p| format!("plots/{p}")));
    Ok(Written {
        files,
        plots_skipped,
    })
}

#[cfg(test)]
mod tests;
