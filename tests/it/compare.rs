//! `runner compare A B` as a user meets it: two small results folders built from the committed
//! reproduction (`results/full_grid/`), identical, then with one value, one cell or one line
//! changed, and folders that are not results.

use crate::common;

use std::path::{Path, PathBuf};

const CELLS: [&str; 3] = ["V1_original_flat", "V1_original_up22", "V5_round_flat"];

/// Runs `runner compare` with `args` (folders, flags).
fn runner(args: &[&Path]) -> (i32, String, String) {
    let mut all = vec!["compare"];
    all.extend(
        args.iter()
            .map(|p| p.to_str().expect("UTF-8 temporary paths")),
    );
    common::output(common::runner(Path::new("."), &all, None))
}

/// A results folder with a few committed cells and the committed table2.json/md.
fn folder(root: &Path, name: &str) -> PathBuf {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/full_grid");
    let dir = root.join(name);
    std::fs::create_dir_all(dir.join("cells")).unwrap();
    for cell in CELLS {
        let file = format!("cells/{cell}.json");
        std::fs::copy(full.join(&file), dir.join(&file)).unwrap();
    }
    for file in ["table2.json", "table2.md"] {
        std::fs::copy(full.join(file), dir.join(file)).unwrap();
    }
    dir
}

/// Rewrites one value of a cell record (a JSON Pointer into the record), with the digest a run
/// that computed that value would have given it (compare refuses a record whose digest does not
/// match).
fn edit(dir: &Path, cell: &str, pointer: &str, value: serde_json::Value) {
    let path = dir.join(format!("cells/{cell}.json"));
    let mut record: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    *record.pointer_mut(pointer).expect("the value exists") = value;
    let record: minidog::experiment::CellRecord = serde_json::from_value(record).unwrap();
    std::fs::write(&path, serde_json::to_vec_pretty(&record.sealed()).unwrap()).unwrap();
}

#[test]
fn identical_folders_exit_0_with_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (folder(tmp.path(), "a"), folder(tmp.path(), "b"));
    // Another configuration hash (e.g. the file's formatting changed) is not a difference.
    edit(&b, CELLS[0], "/config_hash", "0123".into());
    let (code, stdout, stderr) = runner(&[&a, &b]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert_eq!(
        stdout,
        "compare: 3 cells, results identical; table2.json, table2.md identical\n"
    );
    assert!(stderr.is_empty(), "{stderr}");

    let (code, stdout, _) = runner(&[&a, &b, Path::new("--json")]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["cells_compared"], 3);
    assert_eq!(v["identical"], true);
    assert_eq!(v["mismatches"], serde_json::json!([]));
    assert_eq!(v["files"]["table2.json"]["state"], "identical");
}

#[test]
fn one_bit_deep_in_a_result_exits_1_naming_cell_path_and_values() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (folder(tmp.path(), "a"), folder(tmp.path(), "b"));
    let pointer = "/result/learning/runs/1/evaluations/1/success";
    let record: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("cells/V1_original_flat.json")).unwrap())
            .unwrap();
    let x = record.pointer(pointer).unwrap().as_f64().unwrap();
    let y = f64::from_bits(x.to_bits() + 1);
    edit(&b, "V1_original_flat", pointer, y.into());

    let (code, stdout, stderr) = runner(&[&a, &b]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    let line = format!(
        "V1_original_flat: result.learning.runs[1].evaluations[1].success: A {}, B {}",
        serde_json::to_string(&x).unwrap(),
        serde_json::to_string(&y).unwrap()
    );
    assert!(stdout.lines().any(|l| l == line), "{line}\n{stdout}");
    assert_eq!(
        stdout.lines().last().unwrap(),
        "compare: 3 cells, 1 with different results (1 value differs); table2.json, \
         table2.md identical",
        "{stdout}"
    );

    let (code, stdout, _) = runner(&[&a, &b, Path::new("--json")]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["identical"], false);
    assert_eq!(
        v["mismatches"],
        serde_json::json!([{
            "cell": "V1_original_flat",
            "path": "result.learning.runs[1].evaluations[1].success",
            "a": serde_json::to_string(&x).unwrap(),
            "b": serde_json::to_string(&y).unwrap(),
        }])
    );
}

#[test]
fn a_missing_cell_or_a_changed_table_exits_1() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (folder(tmp.path(), "a"), folder(tmp.path(), "b"));
    std::fs::remove_file(b.join("cells/V5_round_flat.json")).unwrap();
    let (code, stdout, stderr) = runner(&[&a, &b]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(
        stdout.contains("V5_round_flat: only in A (missing in B)"),
        "{stdout}"
    );
    assert!(
        stdout.contains("compare: 2 cells, results identical, 1 only in A: V5_round_flat;"),
        "{stdout}"
    );

    // Both sides complete again; one line of table2.md differs, table2.json is missing in B.
    let b = folder(tmp.path(), "b2");
    let md = std::fs::read_to_string(b.join("table2.md")).unwrap();
    let mut lines: Vec<&str> = md.lines().collect();
    let original = lines[4].to_owned();
    lines[4] = "changed";
    std::fs::write(b.join("table2.md"), lines.join("\n") + "\n").unwrap();
    std::fs::remove_file(b.join("table2.json")).unwrap();
    let (code, stdout, _) = runner(&[&a, &b]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("table2.json: missing in B"), "{stdout}");
    let want = format!("table2.md: line 5: A {original:?}, B \"changed\"");
    assert!(stdout.lines().any(|l| l == want), "{want}\n{stdout}");
}

#[test]
fn folders_that_are_not_results_exit_2_naming_them() {
    let tmp = tempfile::tempdir().unwrap();
    let a = folder(tmp.path(), "a");
    let empty = tmp.path().join("not_results");
    std::fs::create_dir(&empty).unwrap();
    for args in [[a.as_path(), &empty], [&empty, &a]] {
        let (code, stdout, stderr) = runner(&args);
        assert_eq!(code, 2, "{stdout}{stderr}");
        assert!(stdout.is_empty(), "{stdout}");
        assert!(
            stderr.starts_with("error: ")
                && stderr.contains(&empty.display().to_string())
                && stderr.contains("no cells/ folder"),
            "{stderr}"
        );
    }
    // A record that does not parse is named.
    let b = folder(tmp.path(), "b");
    std::fs::write(b.join("cells/V1_original_up22.json"), "{\"status\": ").unwrap();
    let (code, stdout, stderr) = runner(&[&a, &b]);
    assert_eq!(code, 2, "{stdout}{stderr}");
    assert!(
        stderr.contains("V1_original_up22.json") && stderr.contains("not valid JSON"),
        "{stderr}"
    );
}
