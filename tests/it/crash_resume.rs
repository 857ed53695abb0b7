//! Interrupted runs: SIGKILL at set points of a seeded grid (start-up, about 10 %, 50 % and 90 %
//! of the cells, and in the middle of writing a result file), and SIGINT and SIGTERM through the graceful
//! path, each followed by a re-run. After every interruption nothing unfinished looks finished
//! (every record under its final name parses, every `.mcap` reads back completely), the re-run
//! keeps exactly the complete records, and the final files are byte-identical to an
//! uninterrupted run's. The grid uses the fake computer (fast, logs real robot frames); one test
//! (ignored by default: slow) interrupts the real computer on a tiny experiment.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{
    assert_mcap_complete, assert_same_tree, complete_records, output, runner, with_line,
    write_experiment,
};

/// 12 cells, 2 workers; each cell sleeps 40–120 ms and logs 10 gait ticks twice.
const SPEC: &str = "sleep_ms=40,log_ticks=10";
const CELLS: usize = 12;

fn experiment(dir: &Path) {
    write_experiment(dir, &with_line(14, "logging: solutions"));
}

/// The uninterrupted run's results, in `dir/reference`.
fn reference(dir: &Path) -> PathBuf {
    let (code, _, stderr) = output(runner(
        dir,
        &["exp.yaml", "--out", "reference", "--quiet"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
    dir.join("reference")
}

fn spawn(dir: &Path, env: &[(&str, &str)]) -> Child {
    let mut cmd = runner(dir, &["exp.yaml", "--out", "out", "--quiet"], Some(SPEC));
    cmd.envs(env.iter().copied())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    cmd.spawn().unwrap()
}

/// Waits until `ready` holds (or the child has exited: then `false`).
fn wait_for(child: &mut Child, mut ready: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    loop {
        if ready() {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "nothing happened"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
}

/// What an interruption may leave: complete records, complete `.mcap` logs, and only
/// temporary or `.partial` files besides. Returns the complete records.
fn assert_nothing_unfinished_looks_finished(out: &Path) -> Vec<String> {
    let records = complete_records(out);
    // The lock files hold nothing (only their locks matter): nothing to leave half written.
    for e in std::fs::read_dir(out).into_iter().flatten() {
        let e = e.unwrap();
        if e.file_name().to_string_lossy().starts_with(".lock") {
            assert_eq!(e.metadata().unwrap().len(), 0, "{:?}", e.file_name());
        }
    }
    if let Ok(entries) = std::fs::read_dir(out.join("logs")) {
        for e in entries {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if name.ends_with(".mcap") {
                assert_mcap_complete(&path);
            } else {
                assert!(name.ends_with(".partial"), "{name}");
            }
        }
    }
    records
}

/// The final re-run: it keeps exactly the complete records and ends with the reference's files.
fn resume_and_compare(dir: &Path, reference: &Path, kept: usize) {
    let (code, stdout, stderr) = output(runner(dir, &["exp.yaml", "--out", "out"], Some(SPEC)));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains(&format!("{kept} kept from earlier runs")),
        "expected {kept} kept: {stdout}"
    );
    assert_same_tree(reference, &dir.join("out"));
    for e in std::fs::read_dir(dir.join("out/logs")).unwrap() {
        assert_mcap_complete(&e.unwrap().path());
    }
}

#[test]
fn sigkill_at_10_50_and_90_percent_then_rerun_gives_the_uninterrupted_results() {
    let dir = tempfile::tempdir().unwrap();
    experiment(dir.path());
    let reference = reference(dir.path());
    let out = dir.path().join("out");
    let mut stored_at_kill = Vec::new();
    // Each run resumes the one before; a target of 0 kills during start-up.
    for target in [0, CELLS / 10 + 1, CELLS / 2, CELLS * 9 / 10] {
        let mut child = spawn(dir.path(), &[]);
        let reached = wait_for(&mut child, || complete_records(&out).len() >= target);
        assert!(reached, "the run ended before {target} cells were stored");
        child.kill().unwrap(); // SIGKILL
        assert!(!child.wait().unwrap().success());
        let records = assert_nothing_unfinished_looks_finished(&out);
        assert!(records.len() < CELLS, "killed after the last cell");
        stored_at_kill.push(records.len());
    }
    eprintln!("cells stored at each kill: {stored_at_kill:?}");
    assert!(stored_at_kill.windows(2).all(|w| w[0] <= w[1]));
    // A record that was damaged after the fact (a disk that lost the file's end) is not kept.
    let records = complete_records(&out);
    let victim = out.join("cells").join(&records[0]);
    let bytes = std::fs::read(&victim).unwrap();
    std::fs::write(&victim, &bytes[..bytes.len() / 2]).unwrap();
    resume_and_compare(dir.path(), &reference, records.len() - 1);
}

#[test]
fn sigkill_in_the_middle_of_writing_a_result_file() {
    let dir = tempfile::tempdir().unwrap();
    experiment(dir.path());
    let reference = reference(dir.path());
    let out = dir.path().join("out");
    // Every result file pauses half written (test hook), so the kill lands inside a write.
    let mut child = spawn(dir.path(), &[("RUNNER_FAULT_WRITE_DELAY_MS", "300")]);
    let temp_record = || {
        std::fs::read_dir(out.join("cells")).is_ok_and(|d| {
            d.filter_map(Result::ok)
                .any(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        })
    };
    // Let two records complete first, then catch the next one half written.
    assert!(wait_for(&mut child, || complete_records(&out).len() >= 2));
    assert!(wait_for(&mut child, temp_record));
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(temp_record(), "the half-written record is still there");
    let records = assert_nothing_unfinished_looks_finished(&out);
    resume_and_compare(dir.path(), &reference, records.len());
    assert!(!temp_record(), "the re-run removed it");
}

#[test]
fn sigint_at_10_50_and_90_percent_stops_cleanly_and_resumes_identically() {
    stops_cleanly_and_resumes_identically("-INT", 130);
}

/// SIGTERM (a cluster's time limit, preemption) takes the same graceful path, with 143.
#[test]
fn sigterm_at_10_50_and_90_percent_stops_cleanly_and_resumes_identically() {
    stops_cleanly_and_resumes_identically("-TERM", 143);
}

/// `kill SIGNAL` at about 10 %, 50 % and 90 % of the cells: exit `code`, the resume command, no
/// unfinished log, summaries with the missing cells; then a byte-identical resume.
fn stops_cleanly_and_resumes_identically(signal: &str, code: i32) {
    let dir = tempfile::tempdir().unwrap();
    experiment(dir.path());
    let reference = reference(dir.path());
    let out = dir.path().join("out");
    let mut stored = Vec::new();
    for target in [CELLS / 10 + 1, CELLS / 2, CELLS * 9 / 10] {
        let mut child = spawn(dir.path(), &[]);
        assert!(wait_for(&mut child, || complete_records(&out).len() >= target));
        let sent = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let result = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(code), "{stderr}");
        assert!(
            stderr.contains("resume with: runner exp.yaml --out out"),
            "{stderr}"
        );
        let records = assert_nothing_unfinished_looks_finished(&out);
        assert!(records.len() < CELLS, "interrupted after the last cell");
        // The graceful path leaves no unfinished log and writes the summaries.
        let partial = std::fs::read_dir(out.join("logs")).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .ends_with(".partial")
            })
            .count()
        });
        assert_eq!(partial, 0, "abandoned cells leave no unfinished log");
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!(
            summary["counts"]["missing"].as_u64(),
            Some((CELLS - records.len()) as u64)
        );
        stored.push(records.len());
    }
    eprintln!("cells stored at each interrupt: {stored:?}");
    let kept = *stored.last().unwrap();
    resume_and_compare(dir.path(), &reference, kept);
}

/// A running cell that does not stop for SIGTERM (a phase that cannot be abandoned) does not
/// hold the runner past its grace period: it exits 143 about `--grace-s` after the signal,
/// and the resume computes every cell as an uninterrupted run does.
#[test]
fn sigterm_exits_within_the_grace_period_when_a_cell_does_not_stop() {
    let dir = tempfile::tempdir().unwrap();
    experiment(dir.path());
    let reference = reference(dir.path());
    let out = dir.path().join("out");
    let mut cmd = runner(
        dir.path(),
        &["exp.yaml", "--out", "out", "--quiet", "--grace-s", "1"],
        Some(&format!("{SPEC},stubborn_ms=60000")),
    );
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A stubborn cell opens its log before it sleeps: once a `.partial` exists, a cell is
    // running (waiting a fixed time instead let a slow machine signal before any had started).
    assert!(wait_for(&mut child, || std::fs::read_dir(out.join("logs"))
        .into_iter()
        .flatten()
        .any(|e| e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .ends_with(".partial"))));
    let sent = Instant::now();
    let kill = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let result = child.wait_with_output().unwrap();
    let waited = sent.elapsed();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(143), "{stderr}");
    assert!(
        waited >= Duration::from_millis(900) && waited < Duration::from_secs(5),
        "exited {waited:?} after SIGTERM with a grace period of 1 s: {stderr}"
    );
    assert!(stderr.contains("did not stop within 1 s"), "{stderr}");
    assert!(
        stderr.contains("resume with: runner exp.yaml --out out --grace-s 1"),
        "{stderr}"
    );
    let records = assert_nothing_unfinished_looks_finished(&out);
    assert!(records.is_empty(), "no cell could finish: {records:?}");
    resume_and_compare(dir.path(), &reference, 0);
}

/// The real computer on a tiny experiment (one vocabulary, one head, flat and a slope, depth 1,
/// no learning): killed once the flat cell is stored, resumed; the slope cell then replays the
/// flat record as read back from disk, and the files equal an uninterrupted run's. About 80 s
/// in the dev profile (the flat cell's knockdowns dominate), so not part of `cargo test`:
/// `cargo test --test it crash_resume:: -- --ignored`.
#[test]
#[ignore = "about 80 s; run with --ignored"]
fn the_real_computer_resumes_identically_after_sigkill() {
    let dir = tempfile::tempdir().unwrap();
    let text = "\
name: tiny
seed: 5
jobs: 1
grid:
  vocabularies: [V1]
  heads: [original]
  grounds: [flat, up22]
search:
  depth: 1
  hold_s: 0.5
vocabularies: vocabularies.yaml
logging: solutions
";
    write_experiment(dir.path(), text);
    let run = |out: &str| runner(dir.path(), &["exp.yaml", "--out", out, "--quiet"], None);
    let start = Instant::now();
    let (code, _, stderr) = output(run("reference"));
    assert_eq!(code, 0, "{stderr}");
    eprintln!("tiny real run: {:.1} s", start.elapsed().as_secs_f64());
    let out = dir.path().join("out");
    let mut child = run("out").stdout(Stdio::null()).spawn().unwrap();
    assert!(wait_for(&mut child, || !complete_records(&out).is_empty()));
    child.kill().unwrap();
    child.wait().unwrap();
    let records = assert_nothing_unfinished_looks_finished(&out);
    assert_eq!(records, ["V1_original_flat.json"]);
    let (code, stdout, stderr) = output(runner(dir.path(), &["exp.yaml", "--out", "out"], None));
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("1 kept from earlier runs"), "{stdout}");
    assert_same_tree(&dir.path().join("reference"), &out);
}
