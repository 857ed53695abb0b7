//! Faults during a run: a cell whose simulation diverges, a MuJoCo error inside one worker, and
//! a full disk. Each affects only what it must: the other cells complete, the process survives,
//! the outcome is reported (exit code 1 and the failure table), MuJoCo writes no
//! MUJOCO_LOG.TXT, and nothing corrupt ever counts as done.

use std::path::Path;
use std::process::Command;

use crate::common::{
    self, assert_mcap_complete, assert_same_tree, complete_records, output, runner,
    write_experiment,
};
use minidog::experiment::schedule::{self, RunOptions};
use minidog::experiment::{CellRecord, Experiment, Status};
use minidog::paper::PaperCells;

/// One vocabulary on two heads on flat ground, depth 1, no learning: two real cells.
const TWO_HEADS: &str = "\
name: faults
seed: 2
jobs: 2
grid:
  vocabularies: [V1]
  heads: [original, round]
  grounds: [flat]
search:
  depth: 1
  hold_s: 0.5
vocabularies: vocabularies.yaml
logging: none
";

fn record(out: &Path, key: &str) -> CellRecord {
    let bytes = std::fs::read(out.join(format!("cells/{key}.json"))).unwrap();
    serde_json::from_slice(&bytes).unwrap()
}

/// No MUJOCO_LOG.TXT anywhere under `dir`.
fn assert_no_mujoco_log(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        assert!(
            p.file_name().unwrap() != "MUJOCO_LOG.TXT",
            "{} exists",
            p.display()
        );
        if p.is_dir() {
            assert_no_mujoco_log(&p);
        }
    }
}

/// Runs the real computer on `TWO_HEADS` with `physics` appended; the round head's cell must
/// end with `status` and a reason containing `reason`, the original head's cell ok.
fn one_bad_head(physics: &str, status: Status, reason: &str) {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), &format!("{TWO_HEADS}{physics}"));
    let (code, stdout, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "out", "--quiet"],
        None,
    ));
    assert_eq!(code, 1, "{stdout}\n{stderr}");
    let out = dir.path().join("out");
    let bad = record(&out, "V1_round_flat");
    assert_eq!(bad.status, status, "{bad:?}");
    let why = bad.reason.clone().unwrap_or_default();
    assert!(why.contains(reason), "{why}");
    let good = record(&out, "V1_original_flat");
    assert_eq!(good.status, Status::Ok, "{:?}", good.reason);
    assert!(good.result["initial_positions"].is_object(), "{good:?}");
    // The failure table: the bad cell, its status and reason, its file.
    assert!(
        stdout.contains("1 of 2 cells ok") && stdout.contains("reason, file"),
        "{stdout}"
    );
    let row = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("V1_round_flat"))
        .unwrap_or_else(|| panic!("no row for the bad cell: {stdout}"));
    assert!(row.contains(status.name()) && row.contains(reason), "{row}");
    assert!(row.contains("cells/V1_round_flat.json"), "{row}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["counts"]["ok"], 1);
    assert_eq!(summary["counts"][status.name()], 1);
    assert_no_mujoco_log(dir.path());
}

#[test]
fn a_diverging_cell_is_marked_diverged_and_the_others_complete() {
    // A half-second timestep for the round head only: its first simulation blows up.
    one_bad_head(
        "physics:\n  heads:\n    round: { timestep: 0.5 }\n",
        Status::Diverged,
        "diverged",
    );
}

#[test]
fn a_mujoco_error_in_one_worker_fails_that_cell_only() {
    // An arena far too small for the round head's simulations: mju_error inside the worker.
    one_bad_head(
        "physics:\n  heads:\n    round: { memory_bytes: 16384 }\n",
        Status::Failed,
        "out of memory",
    );
}

/// A control MuJoCo has to zero (a NaN gait target, set after loading: the loader refuses
/// it) fails the cell with MuJoCo's warning and the time: never stored ok, nor counted as a
/// divergence. Through the library, in about a second.
#[test]
fn bad_controls_fail_the_cell_with_the_warning() {
    let dir = tempfile::tempdir().unwrap();
    let one_head = TWO_HEADS.replace("[original, round]", "[original]");
    let mut exp = Experiment::load(&write_experiment(dir.path(), &one_head)).unwrap();
    exp.gait.front_left.frequency_hz = f64::NAN;
    let computer = PaperCells::new(&exp).unwrap();
    let out = dir.path().join("out");
    schedule::run(&exp, &computer, &RunOptions::new(&out, 1)).unwrap();
    let bad = record(&out, "V1_original_flat");
    assert_eq!(bad.status, Status::Failed, "{bad:?}");
    let why = bad.reason.unwrap_or_default();
    if std::env::var_os("SHOW_ERRORS").is_some() {
        eprintln!("{why}");
    }
    assert!(
        why.contains("MuJoCo: Nan, Inf or huge value in CTRL (actuator ")
            && why.contains(" at t = "),
        "{why}"
    );
    assert_no_mujoco_log(dir.path());
}

/// The fake grid of `common::EXPERIMENT` with logs: 12 cells, a few kB of results each.
const SPEC: &str = "sleep_ms=1,log_ticks=40";

fn fake_experiment(dir: &Path) {
    write_experiment(dir, &common::with_line(14, "logging: solutions"));
}

/// After a full disk: the run ended with a clear error, every record under its final name is
/// complete, and a re-run with space again gives the uninterrupted run's files.
fn assert_full_disk_run(dir: &Path, out: &str, code: i32, stdout: &str, stderr: &str) {
    let all = format!("{stdout}\n{stderr}");
    assert_ne!(code, 0, "{all}");
    assert!(all.contains("No space left on device"), "{all}");
    assert!(!all.contains("panicked"), "{all}");
    let out = dir.join(out);
    let records = complete_records(&out);
    assert!(records.len() < 12, "the disk was never full: {all}");
    for e in std::fs::read_dir(out.join("logs")).into_iter().flatten() {
        let path = e.unwrap().path();
        if path.extension().is_some_and(|x| x == "mcap") {
            assert_mcap_complete(&path);
        }
    }
}

#[test]
fn a_full_disk_ends_with_a_clear_error_and_nothing_corrupt_counts_as_done() {
    // Test hook: the store may write this many bytes of result files, then the disk is full.
    let dir = tempfile::tempdir().unwrap();
    fake_experiment(dir.path());
    let (code, _, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "reference", "--quiet"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    // Room for experiment.json and about four records: the disk fills up mid-grid.
    let size = |rel: &str| {
        std::fs::metadata(dir.path().join("reference").join(rel))
            .unwrap()
            .len()
    };
    let limit = size("experiment.json") + 4 * size("cells/V1_original_flat.json");
    let mut cmd = runner(
        dir.path(),
        &["exp.yaml", "--out", "out", "--quiet"],
        Some(SPEC),
    );
    cmd.env("RUNNER_FAULT_WRITE_LIMIT", limit.to_string());
    let (code, stdout, stderr) = output(cmd);
    assert_full_disk_run(dir.path(), "out", code, &stdout, &stderr);
    // Space again: the re-run keeps the complete records and recomputes the rest.
    let kept = complete_records(&dir.path().join("out")).len();
    let (code, stdout, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "out"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains(&format!("{kept} kept from earlier runs")),
        "{stdout}"
    );
    assert_same_tree(&dir.path().join("reference"), &dir.path().join("out"));
}

/// A tmpfs that is unmounted when dropped.
struct Tmpfs(std::path::PathBuf);

impl Tmpfs {
    fn mount(at: &Path, size: &str) -> Option<Tmpfs> {
        std::fs::create_dir_all(at).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(at)
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        ok.then(|| Tmpfs(at.to_owned()))
    }

    fn resize(&self, size: &str) {
        let ok = Command::new("mount")
            .args(["-o", &format!("remount,size={size}")])
            .arg(&self.0)
            .status()
            .unwrap();
        assert!(ok.success());
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// The same on a real full file system (a 64 KiB tmpfs), where logs run out of space too.
/// Needs the right to mount (root); elsewhere it says so and passes.
#[test]
fn a_full_tmpfs_ends_with_a_clear_error_and_nothing_corrupt_counts_as_done() {
    let dir = tempfile::tempdir().unwrap();
    fake_experiment(dir.path());
    let Some(tmpfs) = Tmpfs::mount(&dir.path().join("tiny"), "64k") else {
        eprintln!(
            "cannot mount a tmpfs here (not root?); the RUNNER_FAULT_WRITE_LIMIT test covers this"
        );
        return;
    };
    let (code, _, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "reference", "--quiet"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    let (code, stdout, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "tiny/out", "--quiet"],
        Some(SPEC),
    ));
    assert_full_disk_run(dir.path(), "tiny/out", code, &stdout, &stderr);
    tmpfs.resize("16m");
    let (code, _, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "tiny/out", "--quiet"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    assert_same_tree(&dir.path().join("reference"), &dir.path().join("tiny/out"));
}
