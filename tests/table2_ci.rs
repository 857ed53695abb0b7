//! The Table 2 reproduction in CI (issue [Table2]): runs experiments/ci_grid.yaml — the largest
//! grid that fits the CI budget (all six vocabularies at depth 3 with the original head, on flat
//! and up22, 2 learning seeds × 60 episodes; the paper's full grid is results/full_grid, about
//! 20 minutes on 2 cores) — builds its report, and checks that
//! * Co and Flx rank exactly as the paper's columns;
//! * every rank and every value behind it equals the committed reference in results/ci_grid/
//!   (determinism across machines and runs);
//!
//! It prints Spearman's ρ per column without asserting it.

use std::path::Path;

use minidog::experiment::Experiment;
use minidog::experiment::grid::{self, RunOptions};
use minidog::experiment::paper::PaperCells;

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

#[test]
fn ci_grid_reproduces_the_committed_table2() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let exp = Experiment::load(&root.join("experiments/ci_grid.yaml")).unwrap();
    let computer = PaperCells::new(&exp).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ci_grid");
    let report = grid::run(&exp, &computer, &RunOptions::new(&out, 2)).unwrap();
    assert_eq!(report.ok, report.total, "{:?}", report.problems);
    minidog::report::write(&out).unwrap();

    let ours = json(&out.join("table2.json"));
    let reference = json(&root.join("results/ci_grid/table2.json"));
    for v in ["V1", "V2", "V3", "V4", "V5", "V6"] {
        for c in ["Co", "Flx"] {
            assert_eq!(
                ours["ours"][v][c], ours["paper"][v][c],
                "{v} {c}: ours vs the paper's"
            );
        }
    }
    for key in [
        "ours",
        "values",
        "spearman",
        "kendall",
        "rank_stability",
        "claims",
        "stability",
    ] {
        assert!(
            ours[key] == reference[key],
            "table2.json `{key}` differs from results/ci_grid/table2.json"
        );
    }
    println!("Spearman rho per column (ci_grid, ours vs the paper's):");
    for c in ours["columns"].as_array().unwrap() {
        let c = c.as_str().unwrap();
        println!("  {c:6} {}", ours["spearman"][c]);
    }
}
