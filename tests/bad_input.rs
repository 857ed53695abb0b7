//! Bad input, one case each: the real binary, in a folder of its own, must exit with code 2 and
//! a message that names the file (with line and column where there is one), says what is wrong
//! and what would be valid, and must leave every file in the folder as it was (no results, no
//! logs, no MUJOCO_LOG.TXT, no empty results folder).

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{EXPERIMENT, VOCABULARIES, with_line};

/// One bad input: the files to write (over the default `exp.yaml` and `vocabularies.yaml`), the
/// arguments, and what stderr must contain.
struct Case {
    name: &'static str,
    files: Vec<(&'static str, String)>,
    args: Vec<&'static str>,
    expect: Vec<&'static str>,
    /// Run before the snapshot, e.g. to leave results of another configuration.
    setup: Option<fn(&Path)>,
}

fn case(name: &'static str, files: Vec<(&'static str, String)>, expect: &[&'static str]) -> Case {
    Case {
        name,
        files,
        args: vec!["exp.yaml", "--out", "out"],
        expect: expect.to_vec(),
        setup: None,
    }
}

/// `exp.yaml` with one line replaced (see `common::EXPERIMENT` for the line numbers).
fn exp(line: usize, new: &str) -> Vec<(&'static str, String)> {
    vec![("exp.yaml", with_line(line, new))]
}

/// `vocabularies.yaml` with a text replaced.
fn vocab(from: &str, to: &str) -> Vec<(&'static str, String)> {
    assert!(VOCABULARIES.contains(from), "{from}");
    vec![("vocabularies.yaml", VOCABULARIES.replacen(from, to, 1))]
}

/// A copy of the repository's `mjcf/` under `mjcf/`, with a text of minidog6m.xml replaced,
/// and `exp.yaml` pointing at it.
fn mjcf(from: &str, to: &str) -> Vec<(&'static str, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    let read = |rel: &str| std::fs::read_to_string(root.join(rel)).unwrap();
    let robot = read("minidog6m.xml");
    assert!(robot.contains(from), "{from}");
    vec![
        ("mjcf/minidog6m.xml", robot.replace(from, to)),
        ("mjcf/heads/original.xml", read("heads/original.xml")),
        ("mjcf/heads/vertical.xml", read("heads/vertical.xml")),
        ("mjcf/heads/round.xml", read("heads/round.xml")),
        ("exp.yaml", with_line(15, "mjcf: mjcf")),
    ]
}

/// The repository's gait file.
fn gait() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/gait.yaml"))
        .unwrap()
}

fn cases() -> Vec<Case> {
    vec![
        // ---- YAML syntax ----
        case(
            "yaml: unclosed list",
            exp(5, "  heads: [original, round"),
            &["exp.yaml:6:", "':'"],
        ),
        case(
            "yaml: bad indentation",
            exp(9, "   hold_s: 0.5"),
            &[
                "exp.yaml:8:10",
                "'2 hold_s' is not a number",
                "from 1 to 12",
            ],
        ),
        case(
            "yaml: duplicate key",
            exp(3, "seed: 4\ngrid:"),
            &["exp.yaml:3:1", "seed"],
        ),
        case(
            "yaml: syntax error in an included file",
            vocab("  - name: V2\n", "  - name: V2\n   - {"),
            &["vocabularies.yaml:"],
        ),
        // ---- unknown keys at every level ----
        case(
            "unknown key at the top",
            exp(14, "loging: none"),
            &["exp.yaml:14:1", "loging", "logging", "expected one of"],
        ),
        case(
            "unknown key in grid",
            exp(5, "  head: [original]"),
            &["exp.yaml:5:3", "head", "heads"],
        ),
        case(
            "unknown key in search",
            exp(8, "  deph: 2"),
            &["exp.yaml:8:3", "deph", "depth"],
        ),
        case(
            "unknown key in learning",
            exp(13, "  episodes: 10\n  epsilonn: 0.3"),
            &["exp.yaml:14:3", "epsilonn", "epsilon"],
        ),
        case(
            "unknown field in a parameter override",
            exp(15, "knockdown:\n  force: 3"),
            &["exp.yaml:16:", "force", "valid fields", "force_n"],
        ),
        case(
            "unknown key in physics",
            exp(15, "physics:\n  timestp: 0.001"),
            &["exp.yaml:16:3", "timestp", "timestep", "memory_bytes"],
        ),
        case(
            "unknown key in one head's physics",
            exp(
                15,
                "physics:\n  heads:\n    round: { timestep: 0.001, arena: 5 }",
            ),
            &["exp.yaml:17:", "arena", "memory_bytes"],
        ),
        case(
            "unknown key in the gait file",
            vec![
                ("exp.yaml", with_line(15, "gait: gait.yaml")),
                ("gait.yaml", format!("{}stride: 3\n", gait())),
            ],
            &["gait.yaml:", "stride", "expected one of"],
        ),
        case(
            "unknown key in a vocabulary",
            vocab("  - name: V1\n", "  - name: V1\n    colour: red\n"),
            &["vocabularies.yaml:3:5", "colour", "primitives"],
        ),
        case(
            "unknown key in a primitive",
            vocab("{ name: tuck,  motors:", "{ name: tuck,  motor:"),
            &["vocabularies.yaml:5:", "motor", "motors"],
        ),
        // ---- wrong types ----
        case(
            "wrong type: seed",
            exp(2, "seed: abc"),
            &[
                "exp.yaml:2:7",
                "'abc' is not a number",
                "valid: a whole number",
            ],
        ),
        case(
            "wrong type: a list given a name",
            exp(5, "  heads: original"),
            &["exp.yaml:5:10", "sequence"],
        ),
        case(
            "wrong type: a flag",
            exp(11, "learning:\n  enabled: maybe"),
            &[
                "exp.yaml:12:12",
                "'maybe' is not true or false",
                "valid: true, false",
            ],
        ),
        // ---- unknown names ----
        case(
            "unknown vocabulary",
            exp(4, "  vocabularies: [V1, V9]"),
            &["exp.yaml:4:", "V9", "defined: V1, V2"],
        ),
        case(
            "unknown head",
            exp(5, "  heads: [original, square]"),
            &["exp.yaml:5:", "square", "original", "vertical", "round"],
        ),
        case(
            "unknown ground",
            exp(6, "  grounds: [flat, sideways]"),
            &["exp.yaml:6:", "sideways", "valid grounds", "up22", "left30"],
        ),
        case(
            "unknown head in physics",
            exp(15, "physics:\n  heads:\n    square: { timestep: 0.001 }"),
            &["exp.yaml:17:", "square", "original", "vertical", "round"],
        ),
        // ---- primitives and vocabularies ----
        case(
            "primitive with five motors",
            vocab("\"++++xx\"", "\"++++x\""),
            &["vocabularies.yaml:5:", "++++x", "6"],
        ),
        case(
            "primitive with an invalid motor value",
            vocab("\"++++xx\"", "\"++y+xx\""),
            &["vocabularies.yaml:5:", "position 3", "'y'"],
        ),
        case(
            "vocabulary with too few primitives",
            vocab("      - { name: roll,  motors: \"+-+-x+\" }\n", ""),
            &["vocabularies.yaml:2:", "V1", "3 primitives", "4 to 8"],
        ),
        case(
            "vocabulary with the same motors twice",
            vocab("\"+-+-x+\"", "\"----xx\""),
            &["vocabularies.yaml:2:", "reach", "roll", "----xx"],
        ),
        // ---- the grid ----
        case(
            "empty grid axis",
            exp(6, "  grounds: []"),
            &["exp.yaml:6:", "grid.grounds is empty", "valid grounds"],
        ),
        case(
            "duplicate cell: a vocabulary listed twice",
            exp(4, "  vocabularies: [V1, V2, V1]"),
            &[
                "exp.yaml:4:26",
                "'V1' is listed twice",
                "each vocabulary once",
            ],
        ),
        case(
            "duplicate cell: the same ground spelled two ways",
            exp(6, "  grounds: [flat, up22, up22.5]"),
            &["exp.yaml:6:", "up22", "listed twice"],
        ),
        // ---- numbers out of range ----
        case(
            "zero duration",
            exp(9, "  hold_s: 0"),
            &["exp.yaml:9:11", "0 s is not positive", "valid: a positive"],
        ),
        case(
            "negative duration",
            exp(9, "  hold_s: -0.5"),
            &["exp.yaml:9:11", "-0.5", "not positive"],
        ),
        case(
            "NaN duration",
            exp(9, "  hold_s: .nan"),
            &["exp.yaml:9:11", ".nan", "positive, finite"],
        ),
        case(
            "infinite duration",
            exp(9, "  hold_s: .inf"),
            &["exp.yaml:9:11", "inf", "finite"],
        ),
        case(
            "zero duration in an override",
            exp(15, "criteria:\n  run_s: 0"),
            &["exp.yaml:16:", "criteria.run_s", "positive"],
        ),
        case(
            "stillness window longer than the robot remembers",
            exp(15, "criteria:\n  still_for_s: 0.5"),
            &[
                "exp.yaml:16:",
                "criteria.still_for_s",
                "50 control ticks",
                "at most",
            ],
        ),
        case(
            "slope too steep",
            exp(6, "  grounds: [flat, up75]"),
            &["exp.yaml:6:", "up75", "below 60"],
        ),
        case(
            "negative slope",
            exp(6, "  grounds: [flat, up-10]"),
            &["exp.yaml:6:", "up-10", "valid grounds"],
        ),
        case(
            "NaN seed",
            exp(2, "seed: .nan"),
            &["exp.yaml:2:7", "valid: a whole number"],
        ),
        case(
            "negative seed",
            exp(2, "seed: -1"),
            &["exp.yaml:2:7", "-1 is out of range", "from 0 to"],
        ),
        case(
            "learning rate above 1",
            exp(13, "  episodes: 10\n  alpha: 1.5"),
            &["exp.yaml:14:10", "1.5", "[0, 1]"],
        ),
        case(
            "negative exploration rate",
            exp(13, "  episodes: 10\n  epsilon: -0.1"),
            &["exp.yaml:14:12", "-0.1", "[0, 1]"],
        ),
        case(
            "NaN discount",
            exp(13, "  episodes: 10\n  gamma: .nan"),
            &["exp.yaml:14:10", ".nan", "from 0 to 1"],
        ),
        case(
            "zero learning episodes",
            exp(13, "  episodes: 0"),
            &["exp.yaml:13:13", "0", "from 1 to"],
        ),
        case(
            "zero timestep",
            exp(15, "physics:\n  timestep: 0"),
            &["exp.yaml:16:13", "not positive"],
        ),
        case(
            "depth out of range",
            exp(8, "  depth: 13"),
            &["exp.yaml:8:10", "13", "from 1 to 12"],
        ),
        case(
            "depth that would take days",
            exp(8, "  depth: 12"),
            &[
                "exp.yaml",
                "would take about",
                "days",
                "search.depth",
                "--allow-long-run",
            ],
        ),
        // ---- files and folders ----
        Case {
            args: vec!["nothere.yaml", "--out", "out"],
            ..case(
                "missing experiment file",
                vec![],
                &[
                    "nothere.yaml",
                    "cannot read the experiment file",
                    "No such file",
                ],
            )
        },
        Case {
            args: vec!["check", "nothere.yaml"],
            ..case(
                "missing experiment file (check)",
                vec![],
                &["nothere.yaml", "cannot read the experiment file"],
            )
        },
        case(
            "missing included vocabularies file",
            exp(10, "vocabularies: nothere.yaml"),
            &[
                "exp.yaml:10:",
                "nothere.yaml",
                "cannot read",
                "relative to this file",
            ],
        ),
        case(
            "missing MJCF folder",
            exp(15, "mjcf: nothere"),
            &[
                "exp.yaml:15:7",
                "nothere",
                "minidog6m.xml",
                "heads/round.xml",
            ],
        ),
        case(
            "malformed MJCF",
            mjcf("<actuator>", "<actuator"),
            &["mjcf", "minidog6m.xml", "XML"],
        ),
        case(
            "MJCF without a required joint",
            mjcf("<joint name=\"bend\"", "<joint name=\"bow\"")
                .into_iter()
                .map(|(p, t)| (p, t.replace("joint=\"bend\"", "joint=\"bow\"")))
                .collect(),
            &["exp.yaml: mjcf:", "incomplete", "joint named 'bend'"],
        ),
        case(
            "MJCF without a required actuator",
            mjcf("<position name=\"twist\"", "<position name=\"spin\""),
            &["incomplete", "actuator named 'twist'"],
        ),
        Case {
            args: vec!["exp.yaml", "--out", "afile/out"],
            ..case(
                "output folder that cannot be written",
                vec![("afile", "not a folder\n".into())],
                &["afile/out", "Not a directory"],
            )
        },
        Case {
            args: vec!["exp.yaml", "--out", "elsewhere"],
            ..case(
                "output folder that is not a results folder",
                vec![("elsewhere/notes.txt", "mine\n".into())],
                &["elsewhere", "not a results folder", "--out"],
            )
        },
        Case {
            setup: Some(earlier_results),
            ..case(
                "results from another configuration",
                exp(2, "seed: 4"),
                &["out", "another configuration", "--fresh", "--out"],
            )
        },
        Case {
            args: vec!["exp.yaml", "--out", "out", "--jobs", "0"],
            ..case("zero jobs on the command line", vec![], &["--jobs", "0"])
        },
    ]
}

/// Leaves results of the default experiment (fake computer, fast) in `out/`.
fn earlier_results(dir: &Path) {
    std::fs::write(dir.join("exp.yaml"), EXPERIMENT).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_runner"))
        .current_dir(dir)
        .args(["exp.yaml", "--out", "out", "--quiet"])
        .env("RUNNER_FAKE_CELLS", "sleep_ms=0")
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    assert!(dir.join("out/cells/V1_original_flat.json").exists());
}

/// Every entry under `dir`: folders (as `None`) and files with their bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Option<Vec<u8>>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Option<Vec<u8>>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                out.insert(rel, None);
                walk(root, &p, out);
            } else {
                out.insert(rel, Some(std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Runs the binary with a time limit (a bad input that slipped through would start the grid).
fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_runner"))
        .current_dir(dir)
        .args(args)
        .env_remove("RUNNER_FAKE_CELLS")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(120) {
            child.kill().unwrap();
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn check(case: &Case) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("vocabularies.yaml"), VOCABULARIES).unwrap();
    std::fs::write(dir.path().join("exp.yaml"), EXPERIMENT).unwrap();
    if let Some(setup) = case.setup {
        setup(dir.path());
    }
    for (path, text) in &case.files {
        let path = dir.path().join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let before = snapshot(dir.path());
    let (code, stdout, stderr) = run(dir.path(), &case.args);
    if std::env::var_os("SHOW_ERRORS").is_some() {
        eprintln!(
            "{}:\n  {}",
            case.name,
            stderr.trim_end().replace('\n', "\n  ")
        );
    }
    let mut wrong = Vec::new();
    if code != Some(2) {
        wrong.push(format!("exit code {code:?}, not 2"));
    }
    if !stdout.is_empty() {
        wrong.push(format!("stdout is not empty: {stdout}"));
    }
    if !stderr.starts_with("error: ") {
        wrong.push("stderr does not start with 'error: '".into());
    }
    if stderr.contains("panicked") {
        wrong.push("a panic".into());
    }
    for e in &case.expect {
        if !stderr.contains(e) {
            wrong.push(format!("no '{e}' in the message"));
        }
    }
    let after = snapshot(dir.path());
    if after != before {
        let changed: Vec<&String> = before
            .keys()
            .chain(after.keys())
            .filter(|k| before.get(*k) != after.get(*k))
            .collect();
        wrong.push(format!("files changed: {changed:?}"));
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}: {}\n  stderr: {stderr}",
            case.name,
            wrong.join("; ")
        ))
    }
}

#[test]
fn every_bad_input_exits_2_with_a_located_message_and_writes_nothing() {
    let cases = cases();
    assert!(cases.len() >= 25, "{} cases", cases.len());
    let failures: Vec<String> = cases.iter().filter_map(|c| check(c).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases wrong:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// The long-run guard is a guard, not a wall: `runner check` shows the estimate, and with
/// `--allow-long-run` the run starts (the test stops it once its results folder exists).
#[test]
fn a_long_run_starts_when_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    common::write_experiment(dir.path(), &with_line(8, "  depth: 12"));
    let (code, stdout, stderr) = run(dir.path(), &["check", "exp.yaml"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stdout.contains("days") || stdout.contains("years"),
        "{stdout}"
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_runner"))
        .current_dir(dir.path())
        .args(["exp.yaml", "--out", "out", "--allow-long-run", "--quiet"])
        .env_remove("RUNNER_FAKE_CELLS")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let started = loop {
        if dir.path().join("out/experiment.json").exists() {
            break true;
        }
        if child.try_wait().unwrap().is_some() || start.elapsed() > Duration::from_secs(60) {
            break false;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    child.kill().unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(started, "{}", String::from_utf8_lossy(&out.stderr));
}
