//! The paper's summary files beside `summary.json`: the records' learning runs in a tidy long
//! format, `learning_curves.csv` and `learning_evaluations.csv`.

use crate::experiment::plan::CellId;
use crate::experiment::results::summary::csv_field;
use crate::experiment::results::{CellRecord, SummaryFile};

/// Both learning files of `records` (grid order; `None`: not done).
pub fn learning_summaries(cells: &[CellId], records: &[Option<CellRecord>]) -> Vec<SummaryFile> {
    let (curves, evaluations) = learning_csvs(cells, records);
    vec![
        SummaryFile {
            name: LEARNING_CURVES,
            text: curves,
        },
        SummaryFile {
            name: LEARNING_EVALUATIONS,
            text: evaluations,
        },
    ]
}

/// One row per (cell, learning seed, training episode): whether that ε-greedy training
/// episode succeeded.
pub const LEARNING_CURVES: &str = "learning_curves.csv";
/// One row per (cell, learning seed, greedy evaluation): the greedy policy's success share.
pub const LEARNING_EVALUATIONS: &str = "learning_evaluations.csv";

/// `learning_curves.csv` and `learning_evaluations.csv`, in grid order, then by seed index and
/// episode. From full records' `result.learning.runs` only (compact lines keep no episodes).
/// `learning_seed` is the learning seed's index; in the curves `episode` numbers the training episodes
/// from 1 and `success` is 0 or 1; in the evaluations `episode` is the training episodes done
/// before the greedy evaluation (0: before any).
fn learning_csvs(cells: &[CellId], records: &[Option<CellRecord>]) -> (String, String) {
    use std::fmt::Write as _;
    let mut curves = String::from("vocabulary,head,ground,learning_seed,episode,success\n");
    let mut evaluations =
        String::from("vocabulary,head,ground,learning_seed,episode,greedy_success_share\n");
    for (cell, record) in cells.iter().zip(records) {
        let Some(runs) = record
            .as_ref()
            .and_then(|r| r.result.get("learning")?.get("runs")?.as_array())
        else {
            continue;
        };
        let id = format!(
            "{},{},{}",
            csv_field(&cell.vocabulary),
            csv_field(cell.head.name()),
            csv_field(&cell.ground.name())
        );
        for run in runs {
            let Some(seed) = run.get("seed_index").and_then(serde_json::Value::as_u64) else {
                continue;
            };
            let episodes = run.get("success").and_then(serde_json::Value::as_array);
            for (i, s) in episodes.into_iter().flatten().enumerate() {
                let s = u8::from(s.as_bool().unwrap_or(false));
                writeln!(curves, "{id},{seed},{},{s}", i + 1).expect("a String takes it");
            }
            let evals = run.get("evaluations").and_then(serde_json::Value::as_array);
            for e in evals.into_iter().flatten() {
                let (Some(after), Some(share)) = (
                    e.get("after_episodes").and_then(serde_json::Value::as_u64),
                    e.get("success").and_then(serde_json::Value::as_f64),
                ) else {
                    continue;
                };
                writeln!(evaluations, "{id},{seed},{after},{}", share_text(share))
                    .expect("a String takes it");
            }
        }
    }
    (curves, evaluations)
}

/// A share as its shortest exact decimal text, whole numbers without a fraction (`0`, `1`).
fn share_text(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::results::SUMMARY_FILES;

    /// The generic folder knows the computer's summary files by name only (for `--fresh` and
    /// the folder check): these names must be among them.
    #[test]
    fn the_learning_summaries_are_among_the_folder_s_summary_files() {
        let names: Vec<&str> = learning_summaries(&[], &[])
            .iter()
            .map(|f| f.name)
            .collect();
        assert_eq!(names, [LEARNING_CURVES, LEARNING_EVALUATIONS]);
        for name in names {
            assert!(
                SUMMARY_FILES.contains(&name),
                "{name} not in {SUMMARY_FILES:?}"
            );
        }
    }
}
