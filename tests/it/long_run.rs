//! Settings that would make a run endless or absurdly long, and MJCF options the runner cannot
//! simulate with: each is refused with exit code 2 and a message that names the setting,
//! before anything is written, and `runner check` answers within seconds. Every command runs
//! as a child process with a deadline, so a regression that hangs fails instead of stalling CI.

use std::path::Path;
use std::time::Duration;

use crate::common::{self, with_line, write_experiment};

/// The longest any command here may take (debug build, two shared cores): a refusal needs a
/// few compiled models and at most a bounded probe of the simulation speed.
const DEADLINE: Duration = Duration::from_secs(20);

/// Runs the runner in `dir` with `args` (the real cell computer); one still running at
/// [`DEADLINE`] fails the test.
fn run(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let (code, stdout, stderr) = common::run_with_deadline(dir, args, DEADLINE);
    let code = code
        .unwrap_or_else(|| panic!("runner {args:?} still running after {DEADLINE:?}: {stderr}"));
    (code, stdout, stderr)
}

/// A refusal: exit code 2, nothing on stdout, one `error: ` line holding every fragment, no
/// panic.
fn assert_refused((code, stdout, stderr): &(i32, String, String), fragments: &[&str]) {
    assert_eq!(*code, 2, "stdout: {stdout}\nstderr: {stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for f in fragments {
        assert!(stderr.contains(f), "missing {f:?} in: {stderr}");
    }
    if std::env::var_os("SHOW_ERRORS").is_some() {
        eprint!("{stderr}");
    }
}

/// `exp.yaml` of `text` in a fresh folder, with an `mjcf/` folder whose robot file has `from`
/// replaced by `to` (none if `from` is empty).
fn folder(text: &str, mjcf: Option<(&str, &str)>) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    write_experiment(dir.path(), text);
    if let Some((from, to)) = mjcf {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
        let robot = std::fs::read_to_string(root.join("minidog6m.xml")).unwrap();
        assert!(robot.contains(from), "{from}");
        std::fs::create_dir_all(dir.path().join("mjcf/heads")).unwrap();
        std::fs::write(
            dir.path().join("mjcf/minidog6m.xml"),
            robot.replace(from, to),
        )
        .unwrap();
        for head in ["original", "vertical", "round"] {
            let rel = format!("heads/{head}.xml");
            std::fs::copy(root.join(&rel), dir.path().join("mjcf").join(&rel)).unwrap();
        }
    }
    dir
}

/// The run is refused with `fragments` and creates no results folder; `runner check` either
/// refuses it too (`check_refuses`) or answers, within the deadline, with a multi-day estimate.
fn refused_before_writing(dir: &Path, fragments: &[&str], check_refuses: bool) {
    let run_out = run(dir, &["exp.yaml", "--out", "out", "--quiet"]);
    assert_refused(&run_out, fragments);
    assert!(!dir.join("out").exists(), "a results folder was created");
    let check = run(dir, &["check", "exp.yaml"]);
    if check_refuses {
        assert_refused(&check, fragments);
    } else {
        let (code, stdout, stderr) = &check;
        assert_eq!(*code, 0, "{stderr}");
        assert!(
            stdout.contains("days") || stdout.contains("years"),
            "check does not see the run is long: {stdout}"
        );
    }
    assert!(!dir.join("out").exists());
}

const OPTION: &str = r#"<option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>"#;

#[test]
fn an_mjcf_zero_timestep_is_refused() {
    let dir = folder(
        &with_line(15, "mjcf: mjcf"),
        Some((
            OPTION,
            r#"<option timestep="0" integrator="implicitfast"/>"#,
        )),
    );
    refused_before_writing(
        dir.path(),
        &[
            "exp.yaml",
            "mjcf/minidog6m.xml",
            r#"<option timestep="0">"#,
            "positive, finite number of seconds",
            "MiniDog6M uses 0.002",
        ],
        true,
    );
}

#[test]
fn an_mjcf_nan_gravity_is_refused() {
    let dir = folder(
        &with_line(15, "mjcf: mjcf"),
        Some(("gravity=\"0 0 -9.81\"", "gravity=\"0 0 nan\"")),
    );
    refused_before_writing(
        dir.path(),
        &[
            "mjcf/minidog6m.xml",
            r#"<option gravity="0 0 NaN">"#,
            "three finite numbers",
        ],
        true,
    );
}

#[test]
fn mjcf_solver_iterations_out_of_range_are_refused() {
    for (iterations, shown) in [("0", "0"), ("2000000000", "2000000000")] {
        let dir = folder(
            &with_line(15, "mjcf: mjcf"),
            Some((
                "integrator=\"implicitfast\"",
                &format!("integrator=\"implicitfast\" iterations=\"{iterations}\""),
            )),
        );
        refused_before_writing(
            dir.path(),
            &[
                &format!("<option iterations=\"{shown}\">"),
                "from 1 to 10000",
            ],
            true,
        );
    }
}

/// A motor joint's range far beyond a turn would make controls beyond what MuJoCo accepts.
#[test]
fn an_mjcf_motor_range_beyond_a_turn_is_refused() {
    let dir = folder(
        &with_line(15, "mjcf: mjcf"),
        Some((r#"range="-45 45""#, r#"range="-45 1e12""#)),
    );
    refused_before_writing(
        dir.path(),
        &[
            "joint 'bend' has the range -45 to 1.000e12 degrees",
            "-360 to 360 degrees",
        ],
        true,
    );
}

#[test]
fn a_tiny_mjcf_timestep_is_a_long_run() {
    let dir = folder(
        &with_line(15, "mjcf: mjcf"),
        Some(("timestep=\"0.002\"", "timestep=\"1e-9\"")),
    );
    refused_before_writing(
        dir.path(),
        &[
            "would take about",
            "timestep 1e-9 s makes 1e9 steps per simulated second",
            "<option timestep> in the mjcf",
            "--allow-long-run",
        ],
        false,
    );
}

#[test]
fn a_tiny_physics_timestep_is_a_long_run() {
    let dir = folder(&with_line(15, "physics:\n  timestep: 1e-12"), None);
    refused_before_writing(
        dir.path(),
        &[
            "exp.yaml: this run would take about",
            "timestep 1e-12 s makes 1e12 steps per simulated second",
            "raise physics.timestep",
            "--allow-long-run",
        ],
        false,
    );
}

/// A control period of 1e6 s would make every tick 5e8 steps; the loader refuses it.
#[test]
fn a_long_control_period_is_refused() {
    let dir = folder(&with_line(15, "servo:\n  control_period_s: 1e6"), None);
    refused_before_writing(
        dir.path(),
        &["exp.yaml:16:", "servo.control_period_s"],
        true,
    );
}

#[test]
fn a_long_run_before_the_push_is_a_long_run() {
    let dir = folder(
        &with_line(15, "knockdown:\n  run_before_push_s: [1e6, 1e6]"),
        None,
    );
    refused_before_writing(
        dir.path(),
        &[
            "would take about",
            "knockdown trials",
            "knockdown.run_before_push_s (now [1e6, 1e6])",
            "--allow-long-run",
        ],
        false,
    );
}

#[test]
fn many_learning_episodes_are_a_long_run() {
    let dir = folder(&with_line(13, "  episodes: 10000000"), None);
    refused_before_writing(
        dir.path(),
        &[
            "would take about",
            "is learning",
            "learning.episodes (now 1e7)",
            "--allow-long-run",
        ],
        false,
    );
}

/// The single-run commands have the same guard, and `--allow-long-run` to pass it.
#[test]
fn long_single_runs_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &[&str]); 4] = [
        (
            &["knockdown", "--trials", "1e14"],
            &[
                "runner knockdown",
                "would take about",
                "--trials (now 100000000000000)",
            ],
        ),
        (
            &["gait", "--seconds", "1e300"],
            &["runner gait", "years", "--seconds (now 1e300)"],
        ),
        (
            &["search", "--vocabulary", "V1", "--hold", "1e6"],
            &["runner search", "--hold (now 1e6)"],
        ),
        (
            &[
                "learn",
                "--vocabulary",
                "V1",
                "--seeds",
                "1000",
                "--episodes",
                "100000",
            ],
            &["runner learn", "--episodes (now 100000)"],
        ),
    ];
    for (args, fragments) in cases {
        let out = run(dir.path(), args);
        assert_refused(&out, fragments);
        assert!(out.2.contains("--allow-long-run"), "{}", out.2);
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
