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
