//! Shared helpers for the runner's tests: experiment folders and folder comparison.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A small vocabularies file: V1 with 4 primitives, V2 with 5.
pub const VOCABULARIES: &str = "\
vocabularies:
  - name: V1
    primitives:
      - { name: stand, motors: \"000000\" }
      - { name: tuck,  motors: \"++++xx\" }
      - { name: reach, motors: \"----xx\" }
      - { name: roll,  motors: \"+-+-x+\" }
  - name: V2
    primitives:
      - { name: stand, motors: \"000000\" }
      - { name: reach, motors: \"----xx\" }
      - { name: twist, motors: \"0000x+\" }
      - { name: spread, motors: \"--++xx\" }
      - { name: untwist, motors: \"0000x-\" }
";

/// 2 vocabularies × 2 heads × 3 grounds = 12 cells; line numbers matter to the config tests.
pub const EXPERIMENT: &str = "\
name: t
seed: 3
grid:
  vocabularies: [V1, V2]
  heads: [original, round]
  grounds: [flat, up22, left30]
search:
  depth: 2
  hold_s: 0.5
vocabularies: vocabularies.yaml
learning:
  seeds: 2
  episodes: 10
logging: none
";

/// Writes `vocabularies.yaml` and `exp.yaml` (with `text`) into `dir`; returns the latter.
pub fn write_experiment(dir: &Path, text: &str) -> PathBuf {
    std::fs::write(dir.join("vocabularies.yaml"), VOCABULARIES).unwrap();
    let path = dir.join("exp.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

/// `EXPERIMENT` with one line replaced (1-based), or lines appended when `line` is past the end.
pub fn with_line(line: usize, new: &str) -> String {
    let mut lines: Vec<&str> = EXPERIMENT.lines().collect();
    if line <= lines.len() {
        lines[line - 1] = new;
    } else {
        lines.push(new);
    }
    lines.join("\n") + "\n"
}

/// Every file under `dir` (relative path → bytes), except the lock files (`.lock`, and the
/// `.lock-*` files of shard runs: empty, only their locks matter) and `timings/` (what the run
/// cost: wall seconds and the steps simulated depend on scheduling, not results).
pub fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            if p.is_dir() {
                if dir == root && e.file_name() == "timings" {
                    continue;
                }
                walk(root, &p, out);
            } else if !e.file_name().to_string_lossy().starts_with(".lock") {
                let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Asserts two result folders hold the same files with the same bytes.
pub fn assert_same_tree(a: &Path, b: &Path) {
    let (ta, tb) = (tree(a), tree(b));
    let names = |t: &BTreeMap<String, Vec<u8>>| t.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(&ta), names(&tb), "{} vs {}", a.display(), b.display());
    for (name, bytes) in &ta {
        assert!(
            bytes == &tb[name],
            "{name} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// The `runner` binary in `dir`, with the fake cell computer (`Some(spec)`) or the real one.
pub fn runner(dir: &Path, args: &[&str], fake: Option<&str>) -> std::process::Command {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_runner"));
    cmd.current_dir(dir)
        .args(args)
        .stdin(std::process::Stdio::null());
    match fake {
        Some(spec) => cmd.env("RUNNER_FAKE_CELLS", spec),
        None => cmd.env_remove("RUNNER_FAKE_CELLS"),
    };
    cmd
}

/// Runs a command to the end: exit code (-1 for a signal), stdout, stderr.
pub fn output(mut cmd: std::process::Command) -> (i32, String, String) {
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Runs the real binary (the paper's cell computer) in `dir` with `args`, killing it once it
/// has run for `deadline`, so a bad input that slipped through fails a test instead of hanging
/// it: the exit code (`None` when killed), stdout, stderr.
pub fn run_with_deadline(
    dir: &Path,
    args: &[&str],
    deadline: std::time::Duration,
) -> (Option<i32>, String, String) {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_runner"))
        .current_dir(dir)
        .args(args)
        .env_remove("RUNNER_FAKE_CELLS")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > deadline {
            child.kill().unwrap();
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Reads an MCAP file back completely: every chunk's CRC, every message, and the summary's
/// message count equal to the messages read. Returns the message count.
pub fn assert_mcap_complete(path: &Path) -> u64 {
    let bytes = std::fs::read(path).unwrap();
    let what = path.display();
    let summary = mcap::Summary::read(&bytes)
        .unwrap_or_else(|e| panic!("{what}: {e}"))
        .unwrap_or_else(|| panic!("{what}: no summary section"));
    let options = enumset::EnumSet::only(mcap::read::Options::ValidateChunkCrcs);
    let mut n = 0;
    for m in mcap::read::MessageStream::new_with_options(&bytes, options)
        .unwrap_or_else(|e| panic!("{what}: {e}"))
    {
        m.unwrap_or_else(|e| panic!("{what}: message {n}: {e}"));
        n += 1;
    }
    let stats = summary
        .stats
        .unwrap_or_else(|| panic!("{what}: no statistics"));
    assert_eq!(stats.message_count, n, "{what}: messages read vs counted");
    n
}

/// The stored cell records under `out/cells` (final names only), each checked to parse as a
/// complete record: a file under its final name is never half written.
pub fn complete_records(out: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(out.join("cells")) else {
        return Vec::new();
    };
    let mut names = Vec::new();
    for e in entries {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name.starts_with('.') || !name.ends_with(".json") {
            continue;
        }
        let bytes = std::fs::read(out.join("cells").join(&name)).unwrap();
        let record: Result<minidog::experiment::CellRecord, _> = serde_json::from_slice(&bytes);
        assert!(record.is_ok(), "{name} is not a complete record");
        names.push(name);
    }
    names.sort();
    names
}

/// Four postures as levels (−1, 0, +1) of FL, FR, HL, HR, bend, twist: a tiny action set for
/// the search and learning tests, independent of the vocabularies.
pub const POSTURES: [[i8; 6]; 4] = [
    [0, 0, 0, 0, 0, 0],
    [1, 1, -1, -1, 0, 1],
    [1, 1, 1, 1, 0, 0],
    [-1, -1, 1, 1, 0, -1],
];

/// The targets one of [`POSTURES`] commands (all six).
pub fn posture_targets(
    robot: &minidog::robot::Robot,
    posture: &[i8; 6],
) -> minidog::robot::MotorTargets {
    minidog::robot::MOTORS.map(|m| robot.model().position(m, posture[m.index()]))
}

/// Executes one of [`POSTURES`]: all six targets, held 0.6 s.
/// The stand-up task over [`POSTURES`]: executed by [`execute_posture`], keyed by
/// [`posture_targets`], judged by the default criteria.
pub fn posture_task(
    gait: &minidog::robot::gait::GaitParams,
) -> minidog::primitives::StandUpTask<'_, [i8; 6], PostureExecutor> {
    minidog::primitives::StandUpTask {
        actions: &POSTURES,
        execute: execute_posture,
        commands: posture_targets,
        criteria: minidog::robot::stand::StandCriteria::default(),
        gait,
    }
}

/// How [`posture_task`] executes a posture.
pub type PostureExecutor = fn(&mut minidog::robot::Robot, &[i8; 6]) -> minidog::mujoco::Result<()>;

pub fn execute_posture(
    robot: &mut minidog::robot::Robot,
    posture: &[i8; 6],
) -> minidog::mujoco::Result<()> {
    robot.set_targets(posture_targets(robot, posture));
    robot.advance(0.6)
}

/// The original head on flat ground, default physics.
pub fn original_flat() -> std::sync::Arc<minidog::robot::model::RobotModel> {
    use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
    std::sync::Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            minidog::robot::Head::Original,
            minidog::robot::Ground::FLAT,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    )
}

/// Marks the child process [`alone`] starts, naming the one test it runs.
const ALONE: &str = "MINIDOG_TEST_ALONE";

/// For a test that needs the process to itself (one that measures the process's resident
/// memory, which the tests running beside it in other threads change): `true` in a child process
/// of this test binary that runs only `test` (its full name, `module::function`), where the test
/// then does its work; anywhere else it starts that child, asserts that it ran the one test and
/// passed, and returns `false`.
pub fn alone(test: &str) -> bool {
    if std::env::var_os(ALONE).is_some_and(|v| v == test) {
        return true;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", test, "--test-threads=1"])
        .env(ALONE, test)
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && stdout.contains("test result: ok. 1 passed;"),
        "{test}, alone in a child process ({}):\n{stdout}\n{stderr}",
        out.status
    );
    false
}
