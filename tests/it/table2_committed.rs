//! The committed reproduction, results/full_grid (CI re-simulates it from nothing and compares
//! with `runner compare`, see .ci/run; this test needs no simulation):
//! * Co and Flx rank exactly as the paper's columns (by design of the vocabularies);
//! * rebuilding the report from the committed cells and seed runs gives the committed
//!   table2.json and table2.md byte for byte.
//!
//! It prints Spearman's ρ per column without asserting it.

use std::path::Path;

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

#[test]
fn the_committed_table2_rebuilds_from_the_committed_cells() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let committed = root.join("results/full_grid");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("full_grid");
    std::fs::create_dir_all(out.join("cells")).unwrap();
    for file in ["experiment.json", "summary.json", "summary.csv"] {
        std::fs::copy(committed.join(file), out.join(file)).unwrap();
    }
    for entry in std::fs::read_dir(committed.join("cells")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), out.join("cells").join(entry.file_name())).unwrap();
    }
    let seed_runs: Vec<_> = (2..=5)
        .map(|s| root.join(format!("results/knockdown_seeds_seed{s}")))
        .collect();
    minidog::report::write_with_seed_runs(&out, &seed_runs).unwrap();
    for file in ["table2.json", "table2.md"] {
        assert!(
            std::fs::read(out.join(file)).unwrap() == std::fs::read(committed.join(file)).unwrap(),
            "{file} rebuilt from results/full_grid/cells differs from the committed one"
        );
    }

    let ours = json(&out.join("table2.json"));
    for v in ["V1", "V2", "V3", "V4", "V5", "V6"] {
        for c in ["Co", "Flx"] {
            assert_eq!(
                ours["ours"][v][c], ours["paper"][v][c],
                "{v} {c}: ours vs the paper's"
            );
        }
    }
    println!("Spearman rho per column (results/full_grid, ours vs the paper's):");
    for c in ours["columns"].as_array().unwrap() {
        let c = c.as_str().unwrap();
        println!("  {c:6} {}", ours["spearman"][c]);
    }
}

/// Copies a results folder's experiment record, summaries (where present) and cells.
fn copy_results(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.join("cells")).unwrap();
    for file in ["experiment.json", "summary.json", "summary.csv"] {
        if from.join(file).is_file() {
            std::fs::copy(from.join(file), to.join(file)).unwrap();
        }
    }
    for entry in std::fs::read_dir(from.join("cells")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), to.join("cells").join(entry.file_name())).unwrap();
    }
}

/// The report remembers its seed runs (docs/report.md, "BDI over knockdown seeds"):
/// results/full_grid/seed_runs.json is what `runner report --seed-runs` writes for the committed
/// runs; a later report without them uses them; a missing one leaves the report without the
/// numbers but saying how to restore them; runs given again replace the list.
#[test]
fn the_report_remembers_its_seed_runs() {
    use minidog::report::{SEED_RUNS_FILE, remembered_seed_runs, write, write_with_seed_runs};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("results");
    let out = results.join("full_grid");
    copy_results(&root.join("results/full_grid"), &out);
    let runs: Vec<_> = (2..=5)
        .map(|s| {
            let run = results.join(format!("knockdown_seeds_seed{s}"));
            copy_results(&root.join(format!("results/knockdown_seeds_seed{s}")), &run);
            run
        })
        .collect();
    let read = |file: &str| std::fs::read_to_string(out.join(file)).unwrap();

    let written = write_with_seed_runs(&out, &runs).unwrap();
    assert!(written.files.iter().any(|f| f == SEED_RUNS_FILE));
    assert_eq!(
        read(SEED_RUNS_FILE),
        std::fs::read_to_string(root.join("results/full_grid").join(SEED_RUNS_FILE)).unwrap(),
        "results/full_grid/seed_runs.json is not what the report remembers"
    );
    let (table, md, report) = (read("table2.json"), read("table2.md"), read("report.md"));
    assert!(md.contains("## BDI over knockdown seeds"));

    // Remembered: the same report without naming the runs.
    for file in ["table2.json", "table2.md", "report.md"] {
        std::fs::remove_file(out.join(file)).unwrap();
    }
    write(&out).unwrap();
    assert!(read("table2.json") == table && read("table2.md") == md);
    assert!(read("report.md") == report);

    // A remembered run goes missing: the report is still written, without the numbers, and
    // table2.md and report.md say how to restore them.
    std::fs::remove_dir_all(&runs[1]).unwrap();
    write(&out).unwrap();
    let json: serde_json::Value = serde_json::from_str(&read("table2.json")).unwrap();
    assert!(json.get("knockdown_seeds").is_none());
    for file in ["table2.md", "report.md"] {
        let text = read(file);
        let (_, note) = text
            .split_once("## BDI over knockdown seeds")
            .unwrap_or_else(|| panic!("{file}: no note"));
        assert!(note.contains("Not shown"), "{file}: {note}");
        assert!(
            note.contains("runner experiments/knockdown_seeds.yaml --seed 3 --out")
                && !note.contains("--seed 2 ")
                && note.contains(&format!("runner report {}", out.display())),
            "{file}: {note}"
        );
    }

    // Runs given again replace the remembered ones.
    write_with_seed_runs(&out, &runs[..1]).unwrap();
    let remembered = remembered_seed_runs(&out).unwrap().unwrap();
    assert_eq!(remembered.len(), 1);
    assert_eq!(remembered[0].path, "../knockdown_seeds_seed2");
    assert_eq!(remembered[0].seed, 2);
    write(&out).unwrap();
    let json: serde_json::Value = serde_json::from_str(&read("table2.json")).unwrap();
    assert_eq!(json["knockdown_seeds"]["seeds"], serde_json::json!([1, 2]));
}

/// docs/report.md's data dictionary names exactly the columns of the committed summary.csv:
/// each row's backticked names, with `X` for every fallen class and `<phase>` for the phases
/// its text lists, expand to the header's columns.
#[test]
fn the_data_dictionary_names_every_summary_column() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/report.md")).unwrap();
    let section = doc
        .split("## The summary tables: a data dictionary")
        .nth(1)
        .expect("the dictionary section");
    let ticked = |text: &str| -> Vec<String> {
        text.split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_owned)
            .collect()
    };
    let mut named = std::collections::BTreeSet::new();
    for row in section.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = row.split(" | ").collect();
        let phases: Vec<String> = ticked(cells[3]);
        for name in ticked(cells[0]) {
            if name.contains(".X") || name.ends_with(".X") {
                for class in ["Head", "Left", "Right", "Back"] {
                    named.insert(name.replace(".X", &format!(".{class}")));
                }
            } else if name.contains("<phase>") {
                for phase in phases.iter().filter(|p| !p.contains('.')) {
                    named.insert(name.replace("<phase>", phase));
                }
            } else {
                named.insert(name);
            }
        }
    }
    let csv = std::fs::read_to_string(root.join("results/full_grid/summary.csv")).unwrap();
    let header: std::collections::BTreeSet<String> = csv
        .lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let missing: Vec<&String> = header.difference(&named).collect();
    let extra: Vec<&String> = named.difference(&header).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "not in the dictionary: {missing:?}; not in summary.csv: {extra:?}"
    );
}
