//! The real cell computer on the smoke grid: it completes, and its results are byte-identical
//! for one and two worker threads.

mod common;

use std::path::Path;
use std::process::Command;

use common::assert_same_tree;

fn run(out: &Path, jobs: &str) -> (i32, String) {
    let smoke = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/smoke.yaml");
    let o = Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg(&smoke)
        .args(["--quiet", "--jobs", jobs, "--out"])
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr),
    )
}

#[test]
fn smoke_grid_is_identical_for_one_and_two_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    let (code, text) = run(&one, "1");
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("4 of 4 cells ok"), "{text}");
    let (code, text) = run(&two, "2");
    assert_eq!(code, 0, "{text}");
    assert_same_tree(&one, &two);
    // Every cell document has the search fields, and flat cells learned.
    for cell in [
        "V1_original_flat",
        "V4_original_flat",
        "V1_original_up22",
        "V4_original_up22",
    ] {
        let text = std::fs::read_to_string(one.join(format!("cells/{cell}.json"))).unwrap();
        let record: serde_json::Value = serde_json::from_str(&text).unwrap();
        let result = &record["result"];
        for key in [
            "vocabulary",
            "head",
            "ground",
            "flx",
            "co",
            "bdi",
            "initial_positions",
        ] {
            assert!(!result[key].is_null(), "{cell}: {key} missing");
        }
        assert_eq!(
            result["learning"].is_null(),
            cell.ends_with("up22"),
            "{cell}"
        );
        assert_eq!(
            result["robustness"].is_null(),
            cell.ends_with("flat"),
            "{cell}"
        );
    }
}
