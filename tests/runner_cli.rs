//! `runner <experiment.yaml>` and `runner check` as a user meets them, with the fake cell
//! computer (`RUNNER_FAKE_CELLS`, test-only): output streams, exit codes, SIGKILL and Ctrl-C at
//! any moment followed by a re-run give the same files as an uninterrupted run.

mod common;

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{EXPERIMENT, assert_same_tree, with_line, write_experiment};

fn runner(dir: &Path, args: &[&str], fake: Option<&str>) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_runner"));
    cmd.current_dir(dir).args(args).stdin(Stdio::null());
    match fake {
        Some(spec) => cmd.env("RUNNER_FAKE_CELLS", spec),
        None => cmd.env_remove("RUNNER_FAKE_CELLS"),
    };
    cmd
}

fn output(mut cmd: Command) -> (i32, String, String) {
    let Output {
        status,
        stdout,
        stderr,
    } = cmd.output().unwrap();
    (
        status.code().unwrap_or(-1),
        String::from_utf8_lossy(&stdout).into(),
        String::from_utf8_lossy(&stderr).into(),
    )
}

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
    // The paper computer's estimate: flat cells 4 positions x (n + n^2) sequences plus
    // 2 seeds x 10 episodes; slope cells replay about 4n sequences. V1 has 4 primitives, V2 5;
    // 2 heads, one flat and two sloped grounds.
    let per_head = |n: u64| 4 * (n + n * n) + 2 * 10 + 2 * 4 * n;
    let sims = 2 * (per_head(4) + per_head(5));
    assert!(
        stdout.contains(&format!("simulations  {sims} (")),
        "{stdout}"
    );
    assert!(stdout.contains("time         about"), "{stdout}");
    assert!(stdout.contains("0 of 12 cells complete"), "{stdout}");
    assert!(!dir.path().join("results").exists(), "check writes nothing");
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
    // Same command again: everything kept.
    let (code, stdout, _) = output(runner(dir.path(), &["exp.yaml", "--out", "o"], Some("")));
    assert_eq!(code, 0);
    assert!(
        stdout.contains("12 kept from earlier runs, 0 computed now"),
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

const SPEC: &str = "sleep_ms=15,log_ticks=10";

fn reference(dir: &Path) -> std::path::PathBuf {
    let (code, _, stderr) = output(runner(
        dir,
        &["exp.yaml", "--out", "reference", "--quiet"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    dir.join("reference")
}

fn spawn(dir: &Path) -> Child {
    let mut cmd = runner(dir, &["exp.yaml", "--out", "out", "--quiet"], Some(SPEC));
    cmd.stdout(Stdio::piped()).stderr(Stdio::piped());
    cmd.spawn().unwrap()
}

#[test]
fn sigkill_at_any_moment_then_rerun_gives_the_uninterrupted_results() {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), &with_line(14, "logging: solutions"));
    let reference = reference(dir.path());
    let cells = |dir: &Path| {
        std::fs::read_dir(dir.join("out/cells")).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .ends_with(".json")
            })
            .count()
        })
    };
    let mut done_after_kills = Vec::new();
    // Growing delays: early ones land in start-up, later ones mid-run (each run resumes the
    // last), until a run completes.
    for delay_ms in (0..40).map(|k| 5 + 25 * k) {
        let mut child = spawn(dir.path());
        std::thread::sleep(Duration::from_millis(delay_ms));
        child.kill().unwrap(); // SIGKILL
        let status = child.wait().unwrap();
        done_after_kills.push(cells(dir.path()));
        if status.success() {
            break;
        }
        // Whatever was left, nothing unfinished looks finished.
        if let Ok(entries) = std::fs::read_dir(dir.path().join("out/logs")) {
            for e in entries {
                let name = e.unwrap().file_name().to_string_lossy().into_owned();
                assert!(
                    name.ends_with(".mcap") || name.ends_with(".partial"),
                    "{name}"
                );
            }
        }
    }
    // Some kill landed between the first and the last cell (else the test proves nothing).
    assert!(
        done_after_kills.iter().any(|&n| n > 0 && n < 12),
        "{done_after_kills:?}"
    );
    eprintln!("cells stored after each kill: {done_after_kills:?}");
    let (code, _, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "out", "--quiet"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    assert_same_tree(&reference, &dir.path().join("out"));
}

#[test]
fn ctrl_c_stops_cleanly_prints_how_to_resume_and_resumes_identically() {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), &with_line(14, "logging: solutions"));
    let reference = reference(dir.path());
    let child = spawn(dir.path());
    // Interrupt once some cells are stored.
    let cells = dir.path().join("out/cells");
    let start = Instant::now();
    while std::fs::read_dir(&cells).map_or(0, |d| d.count()) < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no cell finished"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("resume with: runner exp.yaml --out out"),
        "{stderr}"
    );
    let partial = std::fs::read_dir(dir.path().join("out/logs"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".partial")
        })
        .count();
    assert_eq!(partial, 0, "abandoned cells leave no unfinished log");
    let (code, stdout, stderr) = output(runner(
        dir.path(),
        &["exp.yaml", "--out", "out"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    assert!(!stdout.contains(" 0 kept"), "{stdout}");
    assert_same_tree(&reference, &dir.path().join("out"));
}

#[test]
fn check_and_run_have_help() {
    for args in [&["check", "--help"][..], &["--help"]] {
        let (code, stdout, _) = output(runner(Path::new("."), args, None));
        assert_eq!(code, 0);
        assert!(stdout.contains("Usage"), "{stdout}");
    }
    let (_, stdout, _) = output(runner(Path::new("."), &["--help"], None));
    for flag in ["--jobs", "--out", "--fresh", "--quiet", "check"] {
        assert!(stdout.contains(flag), "{flag}: {stdout}");
    }
}
