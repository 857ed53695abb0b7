//! The summaries at the top of a results folder: `summary.json` and `summary.csv` (one row per
//! cell of the grid: status, file, the result's scalars) and the computer's own summary files
//! ([`crate::experiment::CellComputer::summaries`]).

use std::collections::BTreeMap;

use serde::Serialize;

use super::atomic::atomic_write;
use super::compact::OpaqueLine;
use super::error::StoreError;
use super::folder::ResultsFolder;
use super::record::CellRecord;
use crate::experiment::plan::CellId;

/// The summaries [`ResultsFolder::write_summary`] writes (`--fresh` removes them): its own two, and
/// the names of the files the paper's computer adds ([`SummaryFile`]: its learning CSVs), so
/// that a folder check and `--fresh` know them without knowing the computer.
pub const SUMMARY_FILES: [&str; 4] = [
    "summary.csv",
    "summary.json",
    "learning_curves.csv",
    "learning_evaluations.csv",
];

/// A summary file the cell computer derives from the records
/// ([`crate::experiment::CellComputer::summaries`]), written beside `summary.json`.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryFile {
    /// One of [`SUMMARY_FILES`].
    pub name: &'static str,
    pub text: String,
}

/// One row of the summaries: identity, status, the cell's seed and the result's scalar values
/// by dotted path.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryRow {
    pub vocabulary: String,
    pub head: String,
    pub ground: String,
    pub status: String,
    pub reason: Option<String>,
    pub file: String,
    /// The cell's seed (a u64) as decimal text: JSON readers that hold numbers as doubles
    /// (jq 1.6, JavaScript) would round seeds above 2^53. `None` for a missing cell. Named
    /// `cell_seed`, so that no table calls two seeds `seed` (the learning tables have
    /// `learning_seed`).
    pub cell_seed: Option<String>,
    /// Without the result's keys, at any depth, that repeat a leading column with the same
    /// value (`vocabulary`, `learning.head`, …); a top-level one that differs is kept as
    /// `result.<key>`.
    pub values: std::collections::BTreeMap<String, serde_json::Value>,
}

/// The summaries' leading columns, before the result's values.
const LEADING_COLUMNS: [&str; 7] = [
    "vocabulary",
    "head",
    "ground",
    "status",
    "reason",
    "file",
    "cell_seed",
];

/// Nesting depth of result objects flattened into summary columns.
const FLATTEN_DEPTH: usize = 3;

impl SummaryRow {
    fn new(cell: &CellId, record: Option<&CellRecord>) -> SummaryRow {
        let mut values = std::collections::BTreeMap::new();
        if let Some(r) = record {
            flatten("", &r.result, FLATTEN_DEPTH, &mut values);
        }
        let mut row = SummaryRow {
            vocabulary: cell.vocabulary.clone(),
            head: cell.head.name().into(),
            ground: cell.ground.name(),
            status: record.map_or("missing", |r| r.status.name()).into(),
            reason: record.and_then(|r| r.reason.clone()),
            file: ResultsFolder::cell_file(cell),
            cell_seed: record.map(|r| r.seed.to_string()),
            values: std::collections::BTreeMap::new(),
        };
        row.values = values
            .into_iter()
            .filter_map(|(k, v)| {
                let last = k.rsplit('.').next().unwrap_or(&k);
                match row.leading(last) {
                    Some(same) if v.as_str() == Some(same) => None,
                    Some(_) if last == k => Some((format!("result.{k}"), v)),
                    _ => Some((k, v)),
                }
            })
            .collect();
        row
    }

    /// The value of leading column `name` (`Some("")` for an empty one), `None` if `name` is
    /// not a leading column.
    fn leading(&self, name: &str) -> Option<&str> {
        Some(match name {
            "vocabulary" => &self.vocabulary,
            "head" => &self.head,
            "ground" => &self.ground,
            "status" => &self.status,
            "reason" => self.reason.as_deref().unwrap_or(""),
            "file" => &self.file,
            "cell_seed" => self.cell_seed.as_deref().unwrap_or(""),
            _ => return None,
        })
    }

    /// A cell known only by its compact line: status and reason, no values.
    fn compact(cell: &CellId, line: &OpaqueLine) -> SummaryRow {
        SummaryRow {
            vocabulary: cell.vocabulary.clone(),
            head: cell.head.name().into(),
            ground: cell.ground.name(),
            status: line.status.name().into(),
            reason: line.reason.clone(),
            file: format!("compact/{}.jsonl", cell.vocabulary),
            cell_seed: Some(line.seed.to_string()),
            values: std::collections::BTreeMap::new(),
        }
    }
}

/// Scalars (numbers, booleans, strings) of nested objects, keyed by dotted path; arrays are
/// summarised by their length (`.len`), except series (arrays of numbers and nulls, such as a
/// learning curve), whose length the configuration gives and would repeat a column.
fn flatten(
    prefix: &str,
    v: &serde_json::Value,
    depth: usize,
    out: &mut std::collections::BTreeMap<String, serde_json::Value>,
) {
    let key = |k: &str| {
        if prefix.is_empty() {
            k.to_owned()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        serde_json::Value::Object(map) if depth > 0 => {
            for (k, v) in map {
                flatten(&key(k), v, depth - 1, out);
            }
        }
        serde_json::Value::Array(items) if !prefix.is_empty() => {
            let series = !items.is_empty() && items.iter().all(|x| x.is_number() || x.is_null());
            if !series {
                out.insert(format!("{prefix}.len"), items.len().into());
            }
        }
        serde_json::Value::Number(_)
        | serde_json::Value::Bool(_)
        | serde_json::Value::String(_)
            if !prefix.is_empty() =>
        {
            out.insert(prefix.to_owned(), v.clone());
        }
        _ => {}
    }
}

pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

fn summary_csv(rows: &[SummaryRow]) -> String {
    let columns: std::collections::BTreeSet<&String> =
        rows.iter().flat_map(|r| r.values.keys()).collect();
    let mut out = String::new();
    let header: Vec<String> = LEADING_COLUMNS
        .into_iter()
        .map(str::to_owned)
        .chain(columns.iter().map(|c| csv_field(c)))
        .collect();
    out.push_str(&header.join(","));
    out.push('\n');
    for r in rows {
        let mut fields = vec![
            csv_field(&r.vocabulary),
            csv_field(&r.head),
            csv_field(&r.ground),
            csv_field(&r.status),
            csv_field(r.reason.as_deref().unwrap_or("")),
            csv_field(&r.file),
            csv_field(r.cell_seed.as_deref().unwrap_or("")),
        ];
        for c in &columns {
            fields.push(match r.values.get(*c) {
                None | Some(serde_json::Value::Null) => String::new(),
                Some(serde_json::Value::String(s)) => csv_field(s),
                Some(other) => csv_field(&other.to_string()),
            });
        }
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

impl ResultsFolder {
    /// Writes `summary.json` and `summary.csv` for the cells in grid order (`None` = not done)
    /// and `extra`, the computer's summary files. A shard's store must hold
    /// [`ResultsFolder::lock_meta`] from reading the records to here.
    pub fn write_summary(
        &self,
        cells: &[CellId],
        records: &[Option<CellRecord>],
        extra: &[SummaryFile],
    ) -> Result<(), StoreError> {
        self.write_summary_with(cells, records, &BTreeMap::new(), extra)
    }

    /// [`ResultsFolder::write_summary`], where a cell with no record but a line in `compact` (by cell
    /// key) is listed with what the line says: its status and reason, `file`
    /// `compact/<vocabulary>.jsonl`, and no values. `counts.compact` (present only when some
    /// are) says how many rows came from compact lines; they count under their status too.
    pub fn write_summary_with(
        &self,
        cells: &[CellId],
        records: &[Option<CellRecord>],
        compact: &BTreeMap<String, OpaqueLine>,
        extra: &[SummaryFile],
    ) -> Result<(), StoreError> {
        if self.shard.is_some() {
            // Temporary files a killed shard left here; no one else writes here under the lock.
            self.clean_root_temps()?;
        }
        let rows: Vec<SummaryRow> = cells
            .iter()
            .zip(records)
            .map(|(cell, record)| match record {
                None => match compact.get(&cell.key()) {
                    Some(line) => SummaryRow::compact(cell, line),
                    None => SummaryRow::new(cell, None),
                },
                Some(r) => SummaryRow::new(cell, Some(r)),
            })
            .collect();
        let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
        let from_compact = rows
            .iter()
            .filter(|r| r.file.starts_with("compact/"))
            .count();
        let mut json = serde_json::json!({
            "experiment": self.experiment,
            "config_hash": self.hash,
            "counts": {
                "cells": rows.len(),
                "ok": count("ok"),
                "failed": count("failed"),
                "diverged": count("diverged"),
                "missing": count("missing"),
            },
            "cells": rows,
        });
        if from_compact > 0 {
            json["counts"]["compact"] = from_compact.into();
        }
        let mut bytes = serde_json::to_vec_pretty(&json).expect("JSON serialises");
        bytes.push(b'\n');
        atomic_write(&self.out.join("summary.json"), &bytes)?;
        atomic_write(&self.out.join("summary.csv"), summary_csv(&rows).as_bytes())?;
        for file in extra {
            atomic_write(&self.out.join(file.name), file.text.as_bytes())?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        for (raw, cell) in [
            ("plain", "plain"),
            ("a,b", "\"a,b\""),
            ("say \"hi\"", "\"say \"\"hi\"\"\""),
            ("two\nlines", "\"two\nlines\""),
            ("", ""),
        ] {
            assert_eq!(csv_field(raw), cell, "{raw}");
        }
    }

    #[test]
    fn results_flatten_to_dotted_scalars() {
        let v = serde_json::json!({
            "n": 1, "s": "x", "b": true, "nothing": null,
            "deep": { "a": { "b": 1, "too_deep": { "c": 1 } }, "list": [[1], [2]] },
            "curve": [0.5, null, 1], "empty": [],
        });
        let mut out = std::collections::BTreeMap::new();
        flatten("", &v, FLATTEN_DEPTH, &mut out);
        let keys: Vec<&str> = out.keys().map(String::as_str).collect();
        // A series (`curve`) is left out; other arrays are counted.
        assert_eq!(
            keys,
            ["b", "deep.a.b", "deep.list.len", "empty.len", "n", "s"]
        );
    }
}
