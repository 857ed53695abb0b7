//! Simulation shared across vocabularies is exact: a vocabulary's cells computed alone equal,
//! bitwise, its cells computed inside a larger ensemble, with the run's transition store
//! roomy or so small that it forgets most of what it simulated.

use std::path::Path;

use crate::common::{self, output, runner};

/// The tests' V1 and V2 (common::VOCABULARIES) and a third, C: they share some primitives
/// (`000000`, `----xx`, `0000x+`, `+-+-x+`) and differ in others, so their searches and learners
/// meet the same decision steps only in part.
fn vocabularies() -> String {
    format!(
        "{}{}",
        common::VOCABULARIES,
        "  - name: C
    primitives:
      - { name: twist, motors: \"0000x+\" }
      - { name: untwist, motors: \"0000x-\" }
      - { name: home, motors: \"000000\" }
      - { name: roll,  motors: \"+-+-x+\" }
"
    )
}

fn experiment(vocabularies: &str) -> String {
    format!(
        "\
name: shared
seed: 5
grid:
  vocabularies: {vocabularies}
  heads: [original]
  grounds: [flat, left22]
search:
  depth: 2
  hold_s: 0.5
vocabularies: vocabularies.yaml
learning:
  seeds: 2
  episodes: 12
logging: none
"
    )
}

/// Runs `text` into `dir/out` with extra arguments; returns the results folder.
fn run(dir: &Path, name: &str, text: &str, args: &[&str]) -> std::path::PathBuf {
    let folder = dir.join(name);
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("vocabularies.yaml"), vocabularies()).unwrap();
    std::fs::write(folder.join("exp.yaml"), text).unwrap();
    let mut all = vec!["exp.yaml", "--out", "out", "--quiet", "--jobs", "2"];
    all.extend_from_slice(args);
    let (code, stdout, stderr) = output(runner(&folder, &all, None));
    assert_eq!(code, 0, "{name}: {stdout}\n{stderr}");
    folder.join("out")
}

/// A cell's seed and result (the file also holds the config hash, which names the grid).
fn cell(out: &Path, key: &str) -> (serde_json::Value, serde_json::Value) {
    let text = std::fs::read_to_string(out.join("cells").join(format!("{key}.json")))
        .unwrap_or_else(|e| panic!("{key} in {}: {e}", out.display()));
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(doc["status"], "ok", "{key}: {doc}");
    (doc["seed"].clone(), doc["result"].clone())
}

fn sharing(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("timings/run.json")).unwrap();
    let run: serde_json::Value = serde_json::from_str(&text).unwrap();
    run["sharing"]["transitions"].clone()
}

#[test]
fn a_vocabulary_alone_equals_itself_in_an_ensemble() {
    let dir = tempfile::tempdir().unwrap();
    let alone: Vec<_> = ["V1", "V2", "C"]
        .iter()
        .map(|v| {
            run(
                dir.path(),
                &format!("alone_{v}"),
                &experiment(&format!("[{v}]")),
                &[],
            )
        })
        .collect();
    let ensemble = run(dir.path(), "ensemble", &experiment("all"), &[]);
    // 1 MiB holds a few hundred records: the store forgets most of the run as it goes.
    let forgetful = run(
        dir.path(),
        "forgetful",
        &experiment("all"),
        &["--share-memory", "1"],
    );
    for (v, alone) in ["V1", "V2", "C"].iter().zip(&alone) {
        for ground in ["flat", "left22"] {
            let key = format!("{v}_original_{ground}");
            let lone = cell(alone, &key);
            assert!(
                lone == cell(&ensemble, &key),
                "{key}: alone ≠ in the ensemble"
            );
            assert!(
                lone == cell(&forgetful, &key),
                "{key}: alone ≠ with a small store"
            );
        }
    }
    // The ensemble's vocabularies met each other's steps: more hits than the lone runs had
    // among themselves, and the small store did forget, within its budget.
    let hits = |s: &serde_json::Value| s["hits"].as_u64().unwrap();
    let lone_hits: u64 = alone.iter().map(|a| hits(&sharing(a))).sum();
    let shared = sharing(&ensemble);
    assert!(
        hits(&shared) > lone_hits,
        "{shared} vs {lone_hits} hits alone"
    );
    assert_eq!(shared["evicted"], 0, "{shared}");
    let small = sharing(&forgetful);
    assert!(small["evicted"].as_u64().unwrap() > 0, "{small}");
    let peak = small["peak_bytes"].as_u64().unwrap();
    // The budget, plus at most the one record whose insertion triggered forgetting.
    assert!(peak <= (1 << 20) + 16_384, "{small}");
}
