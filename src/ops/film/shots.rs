//! What a film shows: a sequence of an MCAP log, or stand-ups of a results folder's flat cell
//! (its solutions re-simulated from the class's initial state, recomputed from the experiment,
//! through the same path as the search), optionally after their knockdowns.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use crate::cell;
use crate::experiment::log::recipe::{LoggedCell, Recipe, RecipeStep, SequenceHeader};
use crate::experiment::results::Stored;
use crate::experiment::{CellId, Experiment, ModelCache, config_hash};
use crate::paper::{PaperCellResult, PaperCells};
use crate::robot::{Posture, Robot, RobotModel};

/// The sequences to film on one model.
pub struct Shots {
    pub model: Arc<RobotModel>,
    pub sequences: Vec<SequenceHeader>,
    /// What each shot of a cell shows (class, knockdown trial, primitives), to tell the user.
    pub notes: Vec<String>,
}

/// Stand-ups of a results folder's cell to film.
pub struct CellShots<'a> {
    /// The results folder holding the cell's record.
    pub results: &'a Path,
    /// The experiment file the results were computed with.
    pub experiment: &'a Path,
    /// The cell's key, e.g. `V5_original_flat`.
    pub key: &'a str,
    /// The fallen classes to stand up from, in order; `None`: every class with a solution.
    pub classes: Option<Vec<Posture>>,
    /// Which of a class's solutions (index in the record's list); `None`: the shortest.
    pub solution: Option<usize>,
    /// Film the knockdown that produced each initial state first.
    pub with_knockdown: bool,
}

/// The sequence `sequence` of the log at `path` (default: sequence 0, the first stand-up, else
/// the log's first sequence), on the log's own model.
pub fn from_log(path: &Path, sequence: Option<u64>) -> Result<Shots, String> {
    let shown = path.display();
    let bytes = crate::files::read_bytes(path, crate::files::LOG_LIMIT)
        .map_err(|e| format!("{shown}: {e}"))?;
    let cell = LoggedCell::parse(&bytes).map_err(|e| format!("{shown}: {e}"))?;
    let model = cell.model().map_err(|e| format!("{shown}: {e}"))?;
    let chosen = match sequence {
        Some(id) => cell.sequences.iter().find(|s| s.id == id),
        None => cell
            .sequences
            .iter()
            .find(|s| s.id == 0)
            .or(cell.sequences.first()),
    };
    let chosen = chosen.ok_or_else(|| {
        let ids: Vec<String> = cell.sequences.iter().map(|s| s.id.to_string()).collect();
        format!(
            "{shown}: no sequence {}; the log has {}",
            sequence.map_or_else(|| "at all".to_owned(), |s| s.to_string()),
            if ids.is_empty() {
                "none".into()
            } else {
                ids.join(", ")
            }
        )
    })?;
    Ok(Shots {
        model,
        sequences: vec![chosen.header.clone()],
        notes: Vec::new(),
    })
}

/// The stand-ups `wanted` asks for, from the cell's record (digest checked, of the
/// experiment's configuration) and the class's initial state recomputed from the experiment.
pub fn from_cell(wanted: &CellShots<'_>) -> Result<Shots, String> {
    let key = wanted.key;
    let record_path = wanted.results.join("cells").join(format!("{key}.json"));
    let shown = record_path.display();
    let bytes = crate::files::read_bytes(&record_path, crate::files::TEXT_LIMIT)
        .map_err(|e| format!("{shown}: {e}"))?;
    let record: serde_json::Value =
        serde_json::from_slice(&bytes).map_err(|e| format!("{shown}: {e}"))?;
    let exp = Experiment::load(wanted.experiment).map_err(|e| e.to_string())?;
    let id: CellId = serde_json::from_value(record["cell"].clone())
        .map_err(|e| format!("{shown}: the record's cell: {e}"))?;
    let computer = PaperCells::new(&exp).map_err(|e| e.to_string())?;
    let models = ModelCache::for_experiment(&exp);
    let hash = config_hash(&exp, &models, &computer);
    if record["config_hash"].as_str() != Some(hash.as_str()) {
        return Err(format!(
            "{shown} was computed with another configuration than {} (config hash {} vs {}): \
             pass the experiment file of these results with --experiment",
            wanted.experiment.display(),
            record["config_hash"],
            hash
        ));
    }
    // Only a record whose digest matches its content: an edited one is refused.
    let stored = Stored::judge(&bytes, &hash, &id);
    if let Some(why) = stored.refusal(wanted.results) {
        return Err(format!("{shown}: {why}"));
    }
    let positions = match stored {
        Stored::Valid(record) => serde_json::from_value::<PaperCellResult>(record.result)
            .map(|r| r.cell.initial_positions)
            .unwrap_or_default(),
        _ => BTreeMap::new(),
    };
    if !id.ground.is_flat() {
        return Err(format!(
            "{key}: filming from a cell needs a flat cell (its solutions)"
        ));
    }
    let solutions_of = |class: Posture| -> Vec<Vec<String>> {
        positions
            .get(&class)
            .map(|p| p.solutions.clone())
            .unwrap_or_default()
    };
    let classes: Vec<Posture> = match &wanted.classes {
        None => Posture::FALLEN
            .into_iter()
            .filter(|&c| !solutions_of(c).is_empty())
            .collect(),
        Some(classes) => classes.clone(),
    };
    if classes.is_empty() {
        return Err(format!("{key}: no class has a solution"));
    }
    let vocabulary = computer.vocabulary_named(&id.vocabulary).ok_or_else(|| {
        format!(
            "{key}: vocabulary {} is not in the experiment",
            id.vocabulary
        )
    })?;
    let model = models.get(id.head, id.ground).map_err(|e| e.to_string())?;
    let settings = computer.settings();
    let prepared = cell::initial_states_and_bank(&model, &exp.gait, settings, exp.seed, false)
        .map_err(|e| e.to_string())?;
    let mut shots = Vec::new();
    let mut notes = Vec::new();
    for class in classes {
        let solutions = solutions_of(class);
        if solutions.is_empty() {
            return Err(format!("{key}: no solution stands up from {class}"));
        }
        let k = match wanted.solution {
            Some(k) if k < solutions.len() => k,
            Some(k) => {
                return Err(format!(
                    "{key}: {class} has {} solutions; --solution {k}",
                    solutions.len()
                ));
            }
            None => (0..solutions.len())
                .min_by_key(|&i| (solutions[i].len(), i))
                .expect("not empty"),
        };
        let state = prepared
            .states
            .get(&class)
            .ok_or_else(|| format!("{key}: no initial state of class {class}"))?;
        let steps = solutions[k]
            .iter()
            .map(|name| {
                let index = vocabulary
                    .primitives()
                    .iter()
                    .position(|p| &p.name == name)
                    .ok_or_else(|| format!("{key}: no primitive {name} in {}", id.vocabulary))?;
                Ok(RecipeStep {
                    name: name.clone(),
                    index,
                    motors: vocabulary.primitives()[index].motors,
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        if wanted.with_knockdown {
            let seed = cell::initial_seed(exp.seed, id.head, id.ground);
            let robot = Robot::new(model.clone(), settings.servo).map_err(|e| e.to_string())?;
            shots.push(SequenceHeader::new(
                Recipe::knockdown_of(state, seed, exp.gait, settings.knockdown),
                settings.servo,
                &robot.snapshot(),
            ));
        }
        shots.push(SequenceHeader::new(
            Recipe::Primitives {
                hold_s: settings.hold_s,
                steps,
            },
            settings.servo,
            &state.state,
        ));
        notes.push(format!(
            "{key}: from {class} (knockdown trial {}): {}",
            state.trial,
            solutions[k].join(" → ")
        ));
    }
    Ok(Shots {
        model,
        sequences: shots,
        notes,
    })
}
