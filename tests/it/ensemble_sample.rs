//! `runner ensemble sample`: the sampled vocabularies file as a user meets it (docs/ensemble.md).

use crate::common;

use std::path::Path;
use std::process::Command;

use minidog::primitives::Vocabularies;

/// Runs the binary (the real cell computer; no experiment folder needed).
fn runner(args: &[&str]) -> (i32, String, String) {
    common::output(common::runner(Path::new("."), args, None))
}

fn names(yaml: &str) -> Vec<String> {
    Vocabularies::from_yaml(yaml)
        .unwrap_or_else(|e| panic!("{e}\n{yaml}"))
        .all()
        .iter()
        .map(|v| v.name().to_owned())
        .collect()
}

#[test]
fn sample_is_deterministic_yaml_of_named_vocabularies() {
    let args = ["ensemble", "sample", "--count", "5", "--seed", "1"];
    let (code, first, stderr) = runner(&args);
    assert_eq!(code, 0, "{stderr}");
    let (code, second, _) = runner(&args);
    assert_eq!(code, 0);
    assert_eq!(first, second, "same count and seed, same bytes");
    assert_eq!(names(&first), ["E0001", "E0002", "E0003", "E0004", "E0005"]);
    assert!(first.contains("ensemble-grammar/1"), "{first}");
    assert!(first.contains("  # E0001: 6 primitives, Co "), "{first}");
    let (_, other, _) = runner(&["ensemble", "sample", "--count", "5", "--seed", "2"]);
    assert_ne!(first, other, "another seed, another ensemble");
}

#[test]
fn include_paper_puts_v1_to_v6_first() {
    let (code, stdout, stderr) = runner(&[
        "ensemble",
        "sample",
        "--count",
        "2",
        "--seed",
        "1",
        "--include-paper",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        names(&stdout),
        ["V1", "V2", "V3", "V4", "V5", "V6", "E0001", "E0002"]
    );
    let builtin = Vocabularies::builtin();
    let read = Vocabularies::from_yaml(&stdout).unwrap();
    assert_eq!(read.all()[..6], builtin.all()[..]);
    // The sampled ones do not depend on the flag.
    let (_, alone, _) = runner(&["ensemble", "sample", "--count", "2", "--seed", "1"]);
    assert_eq!(
        read.all()[6..],
        Vocabularies::from_yaml(&alone).unwrap().all()[..]
    );
}

#[test]
fn out_writes_once_and_refuses_to_overwrite_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("ensemble.yaml");
    let path = file.to_str().unwrap();
    let args = [
        "ensemble", "sample", "--count", "3", "--seed", "4", "--out", path,
    ];
    let (code, stdout, stderr) = runner(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("written to"), "{stdout}");
    let written = std::fs::read_to_string(&file).unwrap();
    assert_eq!(names(&written), ["E0001", "E0002", "E0003"]);
    let (_, to_stdout, _) = runner(&args[..6]);
    assert_eq!(written, to_stdout, "--out writes what stdout shows");

    let (code, _, stderr) = runner(&args);
    assert_eq!(code, 2, "an existing file is refused");
    assert!(stderr.contains("--force"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        written,
        "untouched"
    );

    let mut forced = args.to_vec();
    forced[5] = "5";
    forced.push("--force");
    let (code, _, stderr) = runner(&forced);
    assert_eq!(code, 0, "{stderr}");
    assert_ne!(std::fs::read_to_string(&file).unwrap(), written);
    let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(leftovers, 1, "no temporary file left behind");
}

#[test]
fn counts_out_of_range_exit_2() {
    for count in ["0", "100001"] {
        let (code, stdout, stderr) =
            runner(&["ensemble", "sample", "--count", count, "--seed", "1"]);
        assert_eq!(code, 2, "--count {count}: {stderr}");
        assert!(stdout.is_empty(), "{stdout}");
        assert!(stderr.starts_with("error: "), "{stderr}");
    }
    let (code, stdout, _) = runner(&["ensemble", "sample", "--help"]);
    assert_eq!(code, 0);
    for flag in ["--count", "--seed", "--out", "--force", "--include-paper"] {
        assert!(stdout.contains(flag), "{flag}: {stdout}");
    }
}

/// The independent Python re-implementation of the pre-registered steps
/// (scripts/ensemble/reference_sampler.py, written from docs/ensemble.md alone) draws the same
/// vocabularies, primitives in the same action order. Skipped where python3 is missing.
#[test]
fn the_reference_sampler_draws_the_same_vocabularies() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let Ok(reference) = Command::new("python3")
        .arg(root.join("scripts/ensemble/reference_sampler.py"))
        .args(["20", "1"])
        .output()
    else {
        eprintln!("python3 not found: skipped");
        return;
    };
    assert!(reference.status.success(), "{reference:?}");
    let reference = String::from_utf8(reference.stdout).unwrap();
    let (code, yaml, stderr) = runner(&["ensemble", "sample", "--count", "20", "--seed", "1"]);
    assert_eq!(code, 0, "{stderr}");
    let ours: Vec<String> = Vocabularies::from_yaml(&yaml)
        .unwrap()
        .all()
        .iter()
        .map(|v| {
            let motors: Vec<String> = v
                .primitives()
                .iter()
                .map(|p| p.motors.to_string())
                .collect();
            format!("{} {}", v.name(), motors.join(" "))
        })
        .collect();
    let reference: Vec<&str> = reference.lines().collect();
    assert_eq!(ours, reference);
}

/// The committed ensemble is what the sampler writes, and its experiment is an ordinary grid
/// of every vocabulary in it.
#[test]
fn the_committed_ensemble_is_the_samplers_and_runs_as_a_grid() {
    let (code, yaml, stderr) = runner(&[
        "ensemble",
        "sample",
        "--count",
        "300",
        "--seed",
        "1",
        "--include-paper",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let committed = std::fs::read_to_string("experiments/ensemble_vocabularies.yaml").unwrap();
    assert!(
        committed == yaml,
        "experiments/ensemble_vocabularies.yaml is not the sampler's"
    );
    let (code, check, stderr) = runner(&["check", "experiments/ensemble.yaml", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let check: serde_json::Value = serde_json::from_str(&check).unwrap();
    assert_eq!(check["cells"], 306 * 27, "{check}");
}

/// The seeds pilot, computed from the committed full grid, decides the seed count written in
/// experiments/ensemble.yaml (docs/ensemble.md §3).
#[test]
fn the_seeds_pilot_decides_the_ensembles_learning_seeds() {
    let (code, json, stderr) = runner(&["ensemble", "pilot", "results/full_grid", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let pilot: serde_json::Value = serde_json::from_str(&json).unwrap();
    let rhos: Vec<f64> = pilot["heads"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h["rho"].as_f64().unwrap())
        .collect();
    // The figures quoted in experiments/ensemble.yaml.
    let quoted = [0.886, 0.771, 0.943];
    for (rho, q) in rhos.iter().zip(quoted) {
        assert!((rho - q).abs() < 5e-4, "{rhos:?} vs {quoted:?}");
    }
    let exp =
        minidog::experiment::Experiment::load(Path::new("experiments/ensemble.yaml")).unwrap();
    assert_eq!(
        exp.learning.seeds,
        pilot["seeds"].as_u64().unwrap(),
        "{pilot}"
    );
    let (code, _, stderr) = runner(&["ensemble", "pilot", "experiments"]);
    assert_eq!(code, 2, "not a results folder: {stderr}");
    assert!(stderr.contains("experiments"), "{stderr}");
}
