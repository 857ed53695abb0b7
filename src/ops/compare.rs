//! `runner compare A B`: are two results folders' results the same, and where do they differ?
//!
//! For runs of one experiment on two machines (or before and after a change that should not
//! change results). A is the reference, B the other. Compared:
//!
//! - every cell record `cells/<key>.json` of either folder: a cell on one side only is a
//!   mismatch; otherwise the records' `status`, `reason` and `result`. A `result` counts as
//!   identical when its serde_json serialisation (float_roundtrip, so every bit of a number) is
//!   the same string on both sides; otherwise both trees are walked and every differing leaf is
//!   listed with its path;
//! - `table2.json` and `table2.md`, if A has them: byte for byte; B must have them too. For
//!   table2.json the differing leaves are listed, for table2.md the first differing line.
//!
//! Not compared: `experiment.json`, the records' `config_hash`, `experiment`, `seed` and `cell`
//! (a configuration hash differs when only the file's formatting did), summaries, logs, plots
//! and report.md.
//!
//! Paths name a value inside a record (or table2.json): object keys joined by `.`, array
//! indices in brackets, e.g. `result.initial_positions.Left.solutions[3][1]`; a key that is not
//! made of letters, digits, `_` and `-` is quoted, `result["a.b"]`. Values are printed as JSON;
//! [`ABSENT`] stands for a key or array element one side does not have.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::experiment::results::{self, CellRecord};

/// The value shown for a key or array element (or a whole cell) that one side does not have.
pub const ABSENT: &str = "(absent)";

/// The report files compared when the reference folder has them.
pub const REPORT_FILES: [&str; 2] = ["table2.json", "table2.md"];

/// Differences printed per cell (and per file) by [`Comparison::text`]; the rest are counted.
pub const PRINTED_PER_CELL: usize = 20;
/// Differences printed in all by [`Comparison::text`].
pub const PRINTED_TOTAL: usize = 200;
/// Cells only one side has that the summary line names; the rest are counted.
pub const NAMED_IN_SUMMARY: usize = 10;
/// Characters of a value printed by [`Comparison::text`]; longer values are cut.
pub const PRINTED_VALUE_CHARS: usize = 200;

#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A folder that is not a results folder, a file that cannot be read or does not parse.
    #[error("{}: {message}", path.display())]
    Input { path: PathBuf, message: String },
}

fn input_error(path: &Path, message: impl Into<String>) -> CompareError {
    CompareError::Input {
        path: path.to_owned(),
        message: message.into(),
    }
}

/// One differing value of one cell. For a cell that one side lacks, `path` is empty and that
/// side's value is [`ABSENT`] (the other side's is its file name).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mismatch {
    pub cell: String,
    pub path: String,
    pub a: String,
    pub b: String,
}

/// How a report file of B compares with A's.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileState {
    Identical,
    /// A has no such file: not compared.
    NotInA,
    /// A has it, B does not.
    MissingInB,
    /// The bytes differ: (path, a, b) per differing JSON leaf, or for a text file the first
    /// differing line as ("line N", line in A, line in B) ([`ABSENT`] past the end of a file).
    Differs(Vec<(String, String, String)>),
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileComparison {
    pub name: String,
    pub state: FileState,
}

/// The outcome of [`compare_folders`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comparison {
    /// Cells both folders have (whose records were compared).
    pub cells: usize,
    /// Every difference, cells in key order; cells one side lacks included.
    pub mismatches: Vec<Mismatch>,
    /// [`REPORT_FILES`], in that order.
    pub files: Vec<FileComparison>,
}

impl Comparison {
    /// No mismatch in any cell, and every report file A has is identical in B.
    pub fn identical(&self) -> bool {
        self.mismatches.is_empty()
            && self
                .files
                .iter()
                .all(|f| matches!(f.state, FileState::Identical | FileState::NotInA))
    }

    /// Cells only one side has: (only in A, only in B).
    pub fn one_sided(&self) -> (Vec<&str>, Vec<&str>) {
        let pick = |absent_in_b: bool| {
            self.mismatches
                .iter()
                .filter(|m| m.path.is_empty() && (m.b == ABSENT) == absent_in_b)
                .map(|m| m.cell.as_str())
                .collect()
        };
        (pick(true), pick(false))
    }

    /// Cells both sides have whose records differ.
    pub fn differing_cells(&self) -> usize {
        let cells: BTreeSet<&str> = self
            .mismatches
            .iter()
            .filter(|m| !m.path.is_empty())
            .map(|m| m.cell.as_str())
            .collect();
        cells.len()
    }

    /// The report for a person: the differences (at most [`PRINTED_PER_CELL`] per cell and file,
    /// [`PRINTED_TOTAL`] in all, values cut at [`PRINTED_VALUE_CHARS`]; the rest counted), then
    /// one summary line.
    pub fn text(&self) -> String {
        let mut out = String::new();
        let mut printed = 0;
        let mut left_out = 0;
        let mut i = 0;
        while i < self.mismatches.len() {
            let cell = &self.mismatches[i].cell;
            let n = self.mismatches[i..]
                .iter()
                .take_while(|m| &m.cell == cell)
                .count();
            for (k, m) in self.mismatches[i..i + n].iter().enumerate() {
                if printed >= PRINTED_TOTAL {
                    left_out += n - k;
                    break;
                }
                if k >= PRINTED_PER_CELL {
                    let rest = n - k;
                    left_out += rest;
                    let _ = writeln!(out, "{cell}: ... and {rest} more differences");
                    break;
                }
                printed += 1;
                if m.path.is_empty() {
                    let (has, lacks) = if m.a == ABSENT {
                        ("B", "A")
                    } else {
                        ("A", "B")
                    };
                    let _ = writeln!(out, "{cell}: only in {has} (missing in {lacks})");
                } else {
                    let _ = writeln!(out, "{cell}: {}: A {}, B {}", m.path, cut(&m.a), cut(&m.b));
                }
            }
            i += n;
        }
        for f in &self.files {
            match &f.state {
                FileState::Identical | FileState::NotInA => {}
                FileState::MissingInB => {
                    let _ = writeln!(out, "{}: missing in B", f.name);
                }
                FileState::Differs(diffs) => {
                    for (k, (path, a, b)) in diffs.iter().enumerate() {
                        if printed >= PRINTED_TOTAL {
                            left_out += diffs.len() - k;
                            break;
                        }
                        if k >= PRINTED_PER_CELL {
                            let rest = diffs.len() - k;
                            left_out += rest;
                            let _ = writeln!(out, "{}: ... and {rest} more differences", f.name);
                            break;
                        }
                        printed += 1;
                        let _ = writeln!(out, "{}: {path}: A {}, B {}", f.name, cut(a), cut(b));
                    }
                }
            }
        }
        if left_out > 0 {
            let _ = writeln!(
                out,
                "({printed} differences printed, {left_out} more not; --json lists every one)"
            );
        }
        out += &self.summary();
        out
    }

    /// The one summary line, e.g. `compare: 162 cells, results identical; table2.json,
    /// table2.md identical`.
    pub fn summary(&self) -> String {
        let (only_a, only_b) = self.one_sided();
        let differing = self.differing_cells();
        let mut line = format!(
            "compare: {} cell{}",
            self.cells,
            if self.cells == 1 { "" } else { "s" }
        );
        if differing == 0 {
            line += ", results identical";
        } else {
            let values = self.mismatches.len() - only_a.len() - only_b.len();
            line += &format!(
                ", {differing} with different results ({values} {})",
                if values == 1 {
                    "value differs"
                } else {
                    "values differ"
                }
            );
        }
        for (cells, side) in [(&only_a, "A"), (&only_b, "B")] {
            if !cells.is_empty() {
                let mut names = cells[..cells.len().min(NAMED_IN_SUMMARY)].join(", ");
                if cells.len() > NAMED_IN_SUMMARY {
                    names += &format!(", ... ({} more)", cells.len() - NAMED_IN_SUMMARY);
                }
                line += &format!(", {} only in {side}: {names}", cells.len());
            }
        }
        let group = |pick: fn(&FileState) -> bool| -> Vec<&str> {
            self.files
                .iter()
                .filter(|f| pick(&f.state))
                .map(|f| f.name.as_str())
                .collect()
        };
        for (names, what) in [
            (group(|s| *s == FileState::Identical), "identical"),
            (group(|s| matches!(s, FileState::Differs(_))), "differ"),
            (group(|s| *s == FileState::MissingInB), "missing in B"),
            (
                group(|s| *s == FileState::NotInA),
                "not in A (not compared)",
            ),
        ] {
            if !names.is_empty() {
                line += &format!("; {} {what}", names.join(", "));
            }
        }
        line
    }

    /// The machine-readable report: `{cells_compared, identical, mismatches: [{cell, path, a,
    /// b}], cells_only_in_a, cells_only_in_b, files: {name: {state, differences: [{path, a,
    /// b}]}}}`, every difference included and no value cut.
    pub fn to_json(&self) -> Value {
        let (only_a, only_b) = self.one_sided();
        let mismatches: Vec<Value> = self
            .mismatches
            .iter()
            .map(|m| serde_json::json!({ "cell": m.cell, "path": m.path, "a": m.a, "b": m.b }))
            .collect();
        let files: serde_json::Map<String, Value> = self
            .files
            .iter()
            .map(|f| {
                let (state, diffs): (&str, &[(String, String, String)]) = match &f.state {
                    FileState::Identical => ("identical", &[]),
                    FileState::NotInA => ("not_in_a", &[]),
                    FileState::MissingInB => ("missing_in_b", &[]),
                    FileState::Differs(d) => ("differs", d),
                };
                let diffs: Vec<Value> = diffs
                    .iter()
                    .map(|(path, a, b)| serde_json::json!({ "path": path, "a": a, "b": b }))
                    .collect();
                (
                    f.name.clone(),
                    serde_json::json!({ "state": state, "differences": diffs }),
                )
            })
            .collect();
        serde_json::json!({
            "cells_compared": self.cells,
            "identical": self.identical(),
            "mismatches": mismatches,
            "cells_only_in_a": only_a,
            "cells_only_in_b": only_b,
            "files": files,
        })
    }
}

/// A value cut to [`PRINTED_VALUE_CHARS`] characters.
fn cut(value: &str) -> String {
    match value.char_indices().nth(PRINTED_VALUE_CHARS) {
        None => value.to_owned(),
        Some((end, _)) => format!(
            "{}... ({} characters)",
            &value[..end],
            value.chars().count()
        ),
    }
}

/// Compares results folder `b` against the reference `a` (see the module documentation).
pub fn compare_folders(a: &Path, b: &Path) -> Result<Comparison, CompareError> {
    let (cells_a, cells_b) = (cell_files(a)?, cell_files(b)?);
    // An experiment.json that is there must be intact (edited or damaged: bad input).
    for dir in [a, b] {
        if dir.join("experiment.json").exists() {
            results::ExperimentRecord::read(dir).map_err(|(path, why)| input_error(&path, why))?;
        }
    }
    let mut comparison = Comparison {
        cells: 0,
        mismatches: Vec::new(),
        files: Vec::new(),
    };
    let keys: BTreeSet<&String> = cells_a.iter().chain(&cells_b).collect();
    for key in keys {
        let file = format!("cells/{key}.json");
        let (in_a, in_b) = (cells_a.contains(key), cells_b.contains(key));
        if !(in_a && in_b) {
            let (va, vb) = if in_a {
                (file, ABSENT.to_owned())
            } else {
                (ABSENT.to_owned(), file)
            };
            comparison.mismatches.push(Mismatch {
                cell: key.clone(),
                path: String::new(),
                a: va,
                b: vb,
            });
            continue;
        }
        comparison.cells += 1;
        let (ra, rb) = (read_record(&a.join(&file))?, read_record(&b.join(&file))?);
        for field in ["status", "reason", "result"] {
            let (fa, fb) = (&ra[field], &rb[field]);
            if to_json(fa) == to_json(fb) {
                continue;
            }
            let mut diffs = json_differences(fa, fb);
            if diffs.is_empty() {
                // Cannot happen with serde_json's sorted maps; never report "identical" anyway.
                diffs.push((String::new(), to_json(fa), to_json(fb)));
            }
            comparison
                .mismatches
                .extend(diffs.into_iter().map(|(path, va, vb)| Mismatch {
                    cell: key.clone(),
                    path: join_path(field, &path),
                    a: va,
                    b: vb,
                }));
        }
    }
    for name in REPORT_FILES {
        let state = compare_file(&a.join(name), &b.join(name), name.ends_with(".json"))?;
        comparison.files.push(FileComparison {
            name: name.to_owned(),
            state,
        });
    }
    Ok(comparison)
}

/// The keys of the cell records in `dir/cells/` (file stems of `*.json`, temporary files of an
/// interrupted write left out), sorted.
fn cell_files(dir: &Path) -> Result<BTreeSet<String>, CompareError> {
    let cells = dir.join("cells");
    if !dir.is_dir() {
        return Err(input_error(dir, "not a folder"));
    }
    if !cells.is_dir() {
        return Err(input_error(
            dir,
            format!(
                "not a results folder: it has no cells/ folder ({} is missing)",
                cells.display()
            ),
        ));
    }
    let entries = std::fs::read_dir(&cells).map_err(|e| input_error(&cells, e.to_string()))?;
    let mut keys = BTreeSet::new();
    for entry in entries {
        let entry = entry.map_err(|e| input_error(&cells, e.to_string()))?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        if name.starts_with('.') {
            continue;
        }
        if let Some(key) = name.strip_suffix(".json") {
            // A directory (or FIFO, …) where a record belongs is bad input, not a missing cell.
            if !entry.path().is_file() {
                let what = if entry.path().is_dir() {
                    "a directory"
                } else {
                    "not a plain file"
                };
                return Err(input_error(
                    &entry.path(),
                    format!(
                        "{what} where a cell record belongs, not a regular file; remove it, or \
                         restore the record"
                    ),
                ));
            }
            keys.insert(key.to_owned());
        }
    }
    Ok(keys)
}

fn read(path: &Path) -> Result<Vec<u8>, CompareError> {
    crate::files::read_bytes(path, crate::files::TEXT_LIMIT).map_err(|e| match e {
        crate::files::ReadError::Io(e) => input_error(path, format!("cannot read: {e}")),
        other => input_error(path, other.to_string()),
    })
}

fn parse(path: &Path, bytes: &[u8]) -> Result<Value, CompareError> {
    serde_json::from_slice(bytes).map_err(|e| input_error(path, format!("not valid JSON: {e}")))
}

/// A cell record, as JSON: an object with at least `status` and `result`. A record of the
/// current format must carry a digest that matches its content (format 1 had none: compared as
/// it is, so a folder compares with its copy from before `runner upgrade`).
fn read_record(path: &Path) -> Result<Value, CompareError> {
    let bytes = read(path)?;
    let record = parse(path, &bytes)?;
    if !record.get("status").is_some_and(Value::is_string) || record.get("result").is_none() {
        return Err(input_error(
            path,
            "not a cell record (it has no `status` and `result`)",
        ));
    }
    // Judged as `Stored::judge` does, corruption first: a current-format record must carry a
    // digest that matches; then a record of another cell than its file's name says (copied,
    // renamed, swapped) is misplaced.
    let parsed = serde_json::from_slice::<CellRecord>(&bytes).ok();
    let current = record.get("format").and_then(Value::as_u64) == Some(u64::from(results::FORMAT));
    let refused = match parsed {
        _ if current && !parsed.as_ref().is_some_and(CellRecord::digest_matches) => {
            Some(results::Stored::Corrupt)
        }
        Some(r)
            if path.file_name()
                != Path::new(&results::ResultsFolder::cell_file(&r.cell)).file_name() =>
        {
            Some(results::Stored::Misplaced(r))
        }
        _ => None,
    };
    if let Some(stored) = refused {
        let dir = path
            .parent()
            .and_then(Path::parent)
            .unwrap_or(Path::new("."));
        let why = stored
            .refusal(dir)
            .expect("a corrupt or misplaced record is refused");
        return Err(input_error(path, why));
    }
    Ok(record)
}

fn compare_file(a: &Path, b: &Path, json: bool) -> Result<FileState, CompareError> {
    if !a.exists() {
        return Ok(FileState::NotInA);
    }
    let bytes_a = read(a)?;
    if !b.exists() {
        return Ok(FileState::MissingInB);
    }
    let bytes_b = read(b)?;
    if bytes_a == bytes_b {
        return Ok(FileState::Identical);
    }
    let mut diffs = if json {
        json_differences(&parse(a, &bytes_a)?, &parse(b, &bytes_b)?)
    } else {
        first_line_difference(&bytes_a, &bytes_b)
            .into_iter()
            .collect()
    };
    if diffs.is_empty() {
        // Same JSON (or same lines) in other bytes: whitespace or line endings.
        diffs.push((
            "(bytes)".to_owned(),
            format!("{} bytes", bytes_a.len()),
            format!("{} bytes", bytes_b.len()),
        ));
    }
    Ok(FileState::Differs(diffs))
}

/// The first line (1-based) where two texts differ, as ("line N", line of a, line of b);
/// [`ABSENT`] for a line past the end of one text. `None` when the lines are the same.
fn first_line_difference(a: &[u8], b: &[u8]) -> Option<(String, String, String)> {
    let (a, b) = (String::from_utf8_lossy(a), String::from_utf8_lossy(b));
    let (mut la, mut lb) = (a.lines(), b.lines());
    let mut n = 0;
    loop {
        n += 1;
        let show = |l: Option<&str>| l.map_or(ABSENT.to_owned(), |l| format!("{l:?}"));
        match (la.next(), lb.next()) {
            (None, None) => return None,
            (x, y) if x == y => {}
            (x, y) => return Some((format!("line {n}"), show(x), show(y))),
        }
    }
}

fn to_json(v: &Value) -> String {
    serde_json::to_string(v).expect("a serde_json::Value serialises")
}

/// `path` extended by an object key: `a.key`, or `a["k.y"]` for a key that is not plain.
fn join_key(path: &str, key: &str) -> String {
    let plain = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == '-');
    match (plain, path.is_empty()) {
        (true, true) => key.to_owned(),
        (true, false) => format!("{path}.{key}"),
        (false, _) => format!("{path}[{}]", to_json(&Value::String(key.to_owned()))),
    }
}

/// `path` followed by another path (`join_key` for its first key), for a tree's paths under a
/// field: `result` + `a.b[1]` = `result.a.b[1]`, `result` + `[0]` = `result[0]`.
fn join_path(prefix: &str, path: &str) -> String {
    if path.is_empty() || path.starts_with('[') {
        format!("{prefix}{path}")
    } else {
        format!("{prefix}.{path}")
    }
}

/// Every leaf where `a` and `b` differ, as (path, value in a, value in b), in key order: values
/// as JSON text (serde_json's, so numbers compare bit for bit), [`ABSENT`] for a key or array
/// element only one side has (its subtree is the other side's value, whole). Objects are
/// compared key by key, arrays index by index; anything else (scalars, or two different kinds of
/// value) is a leaf. Paths as in the module documentation; the root is the empty path.
pub fn json_differences(a: &Value, b: &Value) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    walk(String::new(), a, b, &mut out);
    out
}

fn walk(path: String, a: &Value, b: &Value, out: &mut Vec<(String, String, String)>) {
    match (a, b) {
        (Value::Object(ma), Value::Object(mb)) => {
            let keys: BTreeSet<&String> = ma.keys().chain(mb.keys()).collect();
            for key in keys {
                let p = join_key(&path, key);
                match (ma.get(key), mb.get(key)) {
                    (Some(x), Some(y)) => walk(p, x, y, out),
                    (x, y) => out.push((p, shown(x), shown(y))),
                }
            }
        }
        (Value::Array(va), Value::Array(vb)) => {
            for i in 0..va.len().max(vb.len()) {
                let p = format!("{path}[{i}]");
                match (va.get(i), vb.get(i)) {
                    (Some(x), Some(y)) => walk(p, x, y, out),
                    (x, y) => out.push((p, shown(x), shown(y))),
                }
            }
        }
        _ => {
            let (sa, sb) = (to_json(a), to_json(b));
            if sa != sb {
                out.push((path, sa, sb));
            }
        }
    }
}

fn shown(v: Option<&Value>) -> String {
    v.map_or(ABSENT.to_owned(), to_json)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn diffs(a: &str, b: &str) -> Vec<(String, String, String)> {
        json_differences(
            &serde_json::from_str(a).unwrap(),
            &serde_json::from_str(b).unwrap(),
        )
    }

    /// (a, b, the expected (path, a, b) in order).
    type Case<'a> = (&'a str, &'a str, &'a [(&'a str, &'a str, &'a str)]);

    fn triple(p: &str, a: &str, b: &str) -> (String, String, String) {
        (p.to_owned(), a.to_owned(), b.to_owned())
    }

    #[test]
    fn json_differences_lists_every_differing_leaf() {
        let cases: &[Case] = &[
            (r#"{"x": 1}"#, r#"{"x": 1}"#, &[]),
            (r#"[1, [2, 3]]"#, r#"[1, [2, 3]]"#, &[]),
            ("1", "2", &[("", "1", "2")]),
            // One bit: the closest doubles to 0.1 and the next one up.
            (
                r#"{"v": 0.1}"#,
                r#"{"v": 0.10000000000000002}"#,
                &[("v", "0.1", "0.10000000000000002")],
            ),
            // An integer and a float of the same value are different text.
            (r#"{"v": 1}"#, r#"{"v": 1.0}"#, &[("v", "1", "1.0")]),
            (
                r#"{"k": 1, "only_a": [1, 2]}"#,
                r#"{"k": 1, "only_b": {"z": null}}"#,
                &[
                    ("only_a", "[1,2]", ABSENT),
                    ("only_b", ABSENT, r#"{"z":null}"#),
                ],
            ),
            (
                r#"{"s": [1, 2, 3]}"#,
                r#"{"s": [1, 5]}"#,
                &[("s[1]", "2", "5"), ("s[2]", "3", ABSENT)],
            ),
            (r#"[]"#, r#"[[1]]"#, &[("[0]", ABSENT, "[1]")]),
            (
                r#"{"initial_positions": {"Left": {"solutions": [["a"], ["b", "c"], [], ["d", "e"]]}}}"#,
                r#"{"initial_positions": {"Left": {"solutions": [["a"], ["b", "x"], [], ["d", "f"]]}}}"#,
                &[
                    ("initial_positions.Left.solutions[1][1]", r#""c""#, r#""x""#),
                    ("initial_positions.Left.solutions[3][1]", r#""e""#, r#""f""#),
                ],
            ),
            // Different kinds of value are one leaf, shown whole.
            (
                r#"{"t": {"a": 1}}"#,
                r#"{"t": [1]}"#,
                &[("t", r#"{"a":1}"#, "[1]")],
            ),
            (
                r#"{"n": null}"#,
                r#"{"n": false}"#,
                &[("n", "null", "false")],
            ),
            // Keys that are not plain identifiers are quoted.
            (
                r#"{"a.b": 1, "": 2}"#,
                r#"{"a.b": 3, "": 4}"#,
                &[(r#"[""]"#, "2", "4"), (r#"["a.b"]"#, "1", "3")],
            ),
        ];
        for (a, b, expected) in cases {
            let want: Vec<_> = expected.iter().map(|(p, x, y)| triple(p, x, y)).collect();
            assert_eq!(diffs(a, b), want, "{a} vs {b}");
            // And the other way round: the same paths, the values swapped.
            let back: Vec<_> = expected.iter().map(|(p, x, y)| triple(p, y, x)).collect();
            assert_eq!(diffs(b, a), back, "{b} vs {a}");
        }
    }

    #[test]
    fn one_bit_survives_the_round_trip() {
        let x = 0.1f64;
        let y = f64::from_bits(x.to_bits() + 1);
        let (a, b) = (json!({ "v": x }), json!({ "v": y }));
        let d = json_differences(&a, &b);
        assert_eq!(d.len(), 1);
        let back: f64 = d[0].2.parse().unwrap();
        assert_eq!(back.to_bits(), y.to_bits());
    }

    #[test]
    fn join_path_and_cut() {
        assert_eq!(join_path("result", ""), "result");
        assert_eq!(join_path("result", "[2]"), "result[2]");
        assert_eq!(join_path("result", "a.b"), "result.a.b");
        assert_eq!(join_path("status", ""), "status");
        assert_eq!(join_key("", "a.b"), r#"["a.b"]"#);
        assert_eq!(cut("abc"), "abc");
        let long = "é".repeat(250);
        let c = cut(&long);
        assert!(c.starts_with(&"é".repeat(200)) && c.ends_with("... (250 characters)"));
    }

    #[test]
    fn first_line_difference_names_the_line() {
        assert_eq!(first_line_difference(b"a\nb\n", b"a\nb\n"), None);
        assert_eq!(
            first_line_difference(b"a\nb\nc\n", b"a\nx\nc\n"),
            Some(triple("line 2", r#""b""#, r#""x""#))
        );
        assert_eq!(
            first_line_difference(b"a\n", b"a\nmore\n"),
            Some(triple("line 2", ABSENT, r#""more""#))
        );
    }

    fn mismatch(cell: &str, path: &str, a: &str, b: &str) -> Mismatch {
        Mismatch {
            cell: cell.into(),
            path: path.into(),
            a: a.into(),
            b: b.into(),
        }
    }

    #[test]
    fn text_caps_the_differences_and_ends_with_a_summary() {
        let mut mismatches: Vec<Mismatch> = (0..25)
            .map(|i| mismatch("V1_original_flat", &format!("result.s[{i}]"), "1", "2"))
            .collect();
        mismatches.push(mismatch(
            "V2_round_up22",
            "",
            "cells/V2_round_up22.json",
            ABSENT,
        ));
        let c = Comparison {
            cells: 3,
            mismatches,
            files: vec![
                FileComparison {
                    name: "table2.json".into(),
                    state: FileState::Identical,
                },
                FileComparison {
                    name: "table2.md".into(),
                    state: FileState::Differs(vec![triple("line 3", "\"a\"", "\"b\"")]),
                },
            ],
        };
        assert!(!c.identical());
        let text = c.text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "V1_original_flat: result.s[0]: A 1, B 2");
        assert_eq!(lines[19], "V1_original_flat: result.s[19]: A 1, B 2");
        assert_eq!(lines[20], "V1_original_flat: ... and 5 more differences");
        assert_eq!(lines[21], "V2_round_up22: only in A (missing in B)");
        assert_eq!(lines[22], "table2.md: line 3: A \"a\", B \"b\"");
        assert_eq!(
            lines[23],
            "(22 differences printed, 5 more not; --json lists every one)"
        );
        assert_eq!(
            lines[24],
            "compare: 3 cells, 1 with different results (25 values differ), 1 only in A: \
             V2_round_up22; table2.json identical; table2.md differ"
        );
        let j = c.to_json();
        assert_eq!(j["cells_compared"], 3);
        assert_eq!(j["identical"], false);
        assert_eq!(j["mismatches"].as_array().unwrap().len(), 26);
        assert_eq!(j["cells_only_in_a"], json!(["V2_round_up22"]));
        assert_eq!(j["files"]["table2.md"]["state"], "differs");
    }

    #[test]
    fn identical_summary() {
        let c = Comparison {
            cells: 162,
            mismatches: vec![],
            files: REPORT_FILES
                .iter()
                .map(|n| FileComparison {
                    name: (*n).into(),
                    state: FileState::Identical,
                })
                .collect(),
        };
        assert!(c.identical());
        assert_eq!(
            c.text(),
            "compare: 162 cells, results identical; table2.json, table2.md identical"
        );
    }

    fn folder(root: &Path, name: &str, cells: &[(&str, Value)]) -> PathBuf {
        let dir = root.join(name);
        std::fs::create_dir_all(dir.join("cells")).unwrap();
        for (key, result) in cells {
            let record = json!({
                "format": 1, "experiment": name, "config_hash": name, "seed": 1,
                "status": "ok", "reason": null, "result": result,
            });
            std::fs::write(
                dir.join("cells").join(format!("{key}.json")),
                serde_json::to_vec_pretty(&record).unwrap(),
            )
            .unwrap();
        }
        dir
    }

    #[test]
    fn compare_folders_ignores_hashes_and_finds_values() {
        let tmp = tempfile::tempdir().unwrap();
        let a = folder(
            tmp.path(),
            "a",
            &[("c1", json!({ "x": [1, 2] })), ("c2", json!({ "y": 0.5 }))],
        );
        let b = folder(
            tmp.path(),
            "b",
            &[("c1", json!({ "x": [1, 3] })), ("c3", json!({}))],
        );
        // A temporary file of an interrupted write is not a cell.
        std::fs::write(b.join("cells/.c2.json.tmp-1-0"), "{").unwrap();
        std::fs::write(a.join("table2.md"), "x\n").unwrap();
        let c = compare_folders(&a, &b).unwrap();
        assert_eq!(c.cells, 1);
        assert_eq!(
            c.mismatches,
            vec![
                mismatch("c1", "result.x[1]", "2", "3"),
                mismatch("c2", "", "cells/c2.json", ABSENT),
                mismatch("c3", "", ABSENT, "cells/c3.json"),
            ]
        );
        assert_eq!(c.files[0].state, FileState::NotInA);
        assert_eq!(c.files[1].state, FileState::MissingInB);
        // Same results under another configuration hash: identical.
        let a2 = folder(tmp.path(), "a2", &[("c1", json!({ "x": [1, 3] }))]);
        let b2 = folder(tmp.path(), "b2", &[("c1", json!({ "x": [1, 3] }))]);
        assert!(compare_folders(&a2, &b2).unwrap().identical());
        // A bad record is an error naming the file.
        std::fs::write(b2.join("cells/c1.json"), "{not json").unwrap();
        let e = compare_folders(&a2, &b2).unwrap_err().to_string();
        assert!(e.contains("c1.json") && e.contains("not valid JSON"), "{e}");
        let e = compare_folders(&a2, tmp.path()).unwrap_err().to_string();
        assert!(e.contains("no cells/ folder"), "{e}");
    }
}
