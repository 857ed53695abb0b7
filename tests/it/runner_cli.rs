//! `runner <experiment.yaml>` and `runner check` as a user meets them, with the fake cell
//! computer (`RUNNER_FAKE_CELLS`, test-only): output streams, exit codes, resume and the config
//! guard. Interruptions (SIGKILL, Ctrl-C) are in tests/it/crash_resume.rs.

use std::path::Path;

use crate::common::{EXPERIMENT, output, runner, with_line, write_experiment};

#[test]
fn check_validates_and_estimates_without_running() {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), EXPERIMENT);
    let (code, stdout, stderr) = output(runner(dir.path(), &["check", "exp.yaml"], None));
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("exp.yaml: valid"), "{stdout}");
    assert!(
        stdout.contains("cells        12 = 2 vocabularies x 2 heads x 3 grounds"),
        "{stdout}"
    );
    assert!(stdout.contains("models       6 compiled"), "{stdout}");
    // The paper computer's step model (docs/performance.md): every phase the grid has.
    assert!(stdout.contains("steps        about"), "{stdout}");
    for phase in [
        "knockdown",
        "search",
        "half_dt",
        "slope_replays",
        "learning",
    ] {
        assert!(stdout.contains(&format!("{phase} ")), "{phase}: {stdout}");
    }
    assert!(stdout.contains("time         about"), "{stdout}");
    assert!(stdout.contains("0 of 12 cells complete"), "{stdout}");
    assert!(!dir.path().join("results").exists(), "check writes nothing");

    // --json: the figures scripts need, consistent with each other; --jobs changes the rate.
    let json = |jobs: &str| {
        let (code, stdout, stderr) = output(runner(
            dir.path(),
            &["check", "exp.yaml", "--json", "--jobs", jobs],
            None,
        ));
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str::<serde_json::Value>(&stdout).unwrap()
    };
    let j = json("1");
    assert_eq!(j["cells"], 12);
    assert_eq!(j["jobs"], 1);
    let steps = j["simulated_steps"].as_u64().unwrap();
    let phases: u64 = j["phases"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(steps, phases);
    let (wall, rate) = (
        j["estimated_wall_s"].as_f64().unwrap(),
        j["steps_per_s"].as_f64().unwrap(),
    );
    assert!(wall > 0.0 && rate > 0.0);
    assert!((wall - steps as f64 / rate).abs() < 1e-6 * wall);
    assert_eq!(
        json("2")["simulated_steps"],
        steps,
        "the steps do not depend on jobs"
    );
    assert!(
        !dir.path().join("results").exists(),
        "check --json writes nothing"
    );
}

#[test]
fn bad_files_exit_2_with_the_location() {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), &with_line(9, "  hold_s: 0"));
    for args in [&["check", "exp.yaml"][..], &["exp.yaml"]] {
        let (code, stdout, stderr) = output(runner(dir.path(), args, None));
        assert_eq!(code, 2, "{args:?}");
        assert!(stdout.is_empty());
        assert!(
            stderr.contains("error: exp.yaml:9:") && stderr.contains("positive"),
            "{stderr}"
        );
    }
}

#[test]
fn progress_goes_to_stderr_and_results_to_the_out_folder() {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), EXPERIMENT);
    let (code, stdout, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "o", "--jobs", "2"],
        Some("sleep_ms=1"),
    ));
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(
        stdout.contains("12 of 12 cells ok") && stdout.contains("12 computed now"),
        "{stdout}"
    );
    // Not a terminal: one plain line per finished cell.
    assert_eq!(
        stderr.lines().filter(|l| l.starts_with('[')).count(),
        12,
        "{stderr}"
    );
    assert!(stderr.contains("[12/12]"), "{stderr}");
    // Each finished cell's line carries its wall time: "[3/12] V1_original_flat: ok (0.0 s)".
    for line in stderr.lines().filter(|l| l.starts_with('[')) {
        let (_, time) = line.rsplit_once(": ok (").expect("an ok line");
        let secs = time.strip_suffix(" s)").expect("ends with the time");
        assert!(secs.parse::<f64>().is_ok_and(|s| s >= 0.0), "{line}");
    }
    // Same command again: everything kept.
    let (code, stdout, _) = output(runner(dir.path(), &["exp.yaml", "--out", "o"], Some("")));
    assert_eq!(code, 0);
    assert!(
        stdout.contains("12 kept from earlier runs, 0 computed now"),
        "{stdout}"
    );
    // The one line says how to simulate after all.
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(
        stdout.contains("to re-simulate, add --fresh") && stdout.contains("--out DIR"),
        "{stdout}"
    );
    // Another configuration into the same folder: refused, naming the ways out.
    write_experiment(dir.path(), &with_line(2, "seed: 9"));
    let (code, _, stderr) = output(runner(dir.path(), &["exp.yaml", "--out", "o"], Some("")));
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--fresh") && stderr.contains("--out"),
        "{stderr}"
    );
    let (code, stdout, _) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "o", "--fresh"],
        Some(""),
    ));
    assert_eq!(code, 0);
    assert!(stdout.contains("12 computed now"), "{stdout}");
}

/// A resumed run with a failed cell never says "every cell was kept": the end line counts the
/// failure and the problem table names the cell, whether the failed cell is computed again or
/// kept.
#[test]
fn a_resumed_run_with_a_failed_cell_does_not_say_every_cell_was_kept() {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), EXPERIMENT);
    let fail = Some("fail=V1_original_flat");
    for attempt in ["first", "resumed"] {
        let (code, stdout, stderr) = output(runner(dir.path(), &["exp.yaml", "--out", "o"], fail));
        assert_eq!(code, 1, "{attempt}: {stderr}");
        // The flat cell and the two slope cells that need it.
        assert!(stdout.contains("3 failed"), "{attempt}: {stdout}");
        assert!(stdout.contains("V1_original_flat"), "{attempt}: {stdout}");
        assert!(
            !stdout.contains("every cell was kept"),
            "{attempt}: {stdout}"
        );
    }
}

#[test]
fn check_and_run_have_help() {
    for args in [&["check", "--help"][..], &["--help"]] {
        let (code, stdout, _) = output(runner(Path::new("."), args, None));
        assert_eq!(code, 0);
        assert!(stdout.contains("Usage"), "{stdout}");
    }
    let (_, stdout, _) = output(runner(Path::new("."), &["--help"], None));
    for flag in [
        "--jobs",
        "--out",
        "--fresh",
        "--quiet",
        "--allow-long-run",
        "check",
    ] {
        assert!(stdout.contains(flag), "{flag}: {stdout}");
    }
}

#[test]
fn subcommand_typos_get_a_suggestion() {
    let dir = Path::new(".");
    let (code, stdout, stderr) = output(runner(dir, &["knockdwn"], None));
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        stderr.contains("unrecognized subcommand 'knockdwn'")
            && stderr.contains("a similar subcommand exists: 'knockdown'"),
        "{stderr}"
    );
    assert!(!stderr.contains("cannot read"), "{stderr}");
    let (code, _, stderr) = output(runner(dir, &["serch", "--vocabulary", "V1"], None));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("unrecognized subcommand 'serch'")
            && stderr.contains("a similar subcommand exists: 'search'"),
        "{stderr}"
    );
    assert!(!stderr.contains("-- --vocabulary"), "{stderr}");
    // A word like no subcommand at all: unrecognized, and how experiment files are told apart.
    let (code, _, stderr) = output(runner(dir, &["zzzz"], None));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("unrecognized subcommand 'zzzz'") && stderr.contains(".yaml"),
        "{stderr}"
    );
}

#[test]
fn experiment_paths_still_run_as_experiments() {
    let dir = tempfile::tempdir().unwrap();
    // Ends in .yaml but is missing: an experiment file that cannot be read.
    let (code, _, stderr) = output(runner(dir.path(), &["nope.yaml"], None));
    assert_eq!(code, 2);
    assert!(
        stderr.contains("nope.yaml") && stderr.contains("cannot read the experiment file"),
        "{stderr}"
    );
    // Exists, without the extension: run as an experiment (here: invalid YAML for one).
    std::fs::write(dir.path().join("knockdwn"), "not: [an experiment").unwrap();
    let (code, _, stderr) = output(runner(dir.path(), &["knockdwn"], None));
    assert_eq!(code, 2);
    assert!(
        stderr.contains("knockdwn") && !stderr.contains("unrecognized subcommand"),
        "{stderr}"
    );
    // A valid one without the extension runs.
    write_experiment(dir.path(), EXPERIMENT);
    std::fs::rename(dir.path().join("exp.yaml"), dir.path().join("exp")).unwrap();
    let (code, stdout, stderr) = output(runner(
        dir.path(),
        &["exp", "--out", "o", "--quiet"],
        Some(""),
    ));
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("12 of 12 cells ok"), "{stdout}");
}

#[test]
fn bare_runner_prints_the_help() {
    let (code, stdout, stderr) = output(runner(Path::new("."), &[], None));
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    assert!(
        stdout.contains("Usage: runner") && stdout.contains("Commands:"),
        "{stdout}"
    );
    assert!(
        stdout.contains("knockdown") && stdout.contains("--jobs"),
        "{stdout}"
    );
}
