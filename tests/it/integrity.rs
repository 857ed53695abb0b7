//! The results store's integrity: records carry a digest of their content and of their log, so
//! an edited or damaged record (a flipped digit, an edited seed) or a deleted or truncated log
//! is recomputed on resume and refused by `runner report`, `runner merge` and `runner compare`;
//! a folder that lost its experiment.json says so and `--fresh` clears it; plots are never seen
//! half written; `runner upgrade` turns format-1 records into digested ones. The grid runs use
//! the fake computer (12 cells, seconds); the report tests use a copy of the committed
//! results/knockdown_seeds_seed2 (no simulation).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

use crate::common::{self, assert_same_tree, output, runner, tree, with_line, write_experiment};

/// 12 cells, 2 workers; each cell sleeps 5–15 ms and logs 10 gait ticks twice.
const SPEC: &str = "sleep_ms=5,log_ticks=10";
const CELLS: usize = 12;

/// A fake-computer experiment in `dir` and its uninterrupted run, `dir/reference`.
fn setup(dir: &Path) -> PathBuf {
    write_experiment(dir, &with_line(14, "logging: solutions"));
    let (code, _, stderr) = run(dir, &["--out", "reference"]);
    assert_eq!(code, 0, "{stderr}");
    dir.join("reference")
}

/// `runner exp.yaml --quiet ARGS` with the fake computer.
fn run(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let mut all = vec!["exp.yaml", "--quiet"];
    all.extend_from_slice(args);
    output(runner(dir, &all, Some(SPEC)))
}

/// A copy of `from` (every file, the lock file left out) at `to`.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let name = e.file_name();
        if name.to_string_lossy().starts_with(".lock") {
            continue;
        }
        if e.file_type().unwrap().is_dir() {
            copy_tree(&e.path(), &to.join(&name));
        } else {
            std::fs::copy(e.path(), to.join(&name)).unwrap();
        }
    }
}

/// Every file and folder under `dir`, lock files included, with their bytes: what "nothing
/// written" compares.
fn everything(dir: &Path) -> Vec<(String, Option<Vec<u8>>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, Option<Vec<u8>>)>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                out.push((rel, None));
                walk(root, &p, out);
            } else {
                out.push((rel, Some(std::fs::read(&p).unwrap())));
            }
        }
    }
    let mut out = Vec::new();
    if dir.exists() {
        walk(dir, dir, &mut out);
    }
    out.sort();
    out
}

/// Flips the first digit of the record's `result` (9 becomes 8, any other digit d becomes
/// d + 1: the JSON stays valid).
fn flip_a_result_digit(path: &Path) {
    let mut text = std::fs::read_to_string(path).unwrap();
    let start = text.find("\"result\"").expect("a result");
    let at = start + text[start..].find(|c: char| c.is_ascii_digit()).unwrap();
    let d = text.as_bytes()[at];
    let flipped = if d == b'9' { '8' } else { (d + 1) as char };
    text.replace_range(at..at + 1, &flipped.to_string());
    std::fs::write(path, text).unwrap();
}

/// Rewrites a record's JSON with `edit` applied (pretty, as the runner writes it).
fn edit_record(path: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    edit(&mut v);
    let mut bytes = serde_json::to_vec_pretty(&v).unwrap();
    bytes.push(b'\n');
    std::fs::write(path, bytes).unwrap();
}

/// A record as format 1 wrote it: no digest, no log digest.
fn downgrade(path: &Path) {
    edit_record(path, |v| {
        let map = v.as_object_mut().unwrap();
        map.insert("format".into(), 1.into());
        map.remove("digest");
        map.remove("log_sha256");
    });
}

fn kept(stdout: &str) -> usize {
    let at = stdout.find(" kept from earlier runs").expect(stdout);
    let digits: String = stdout[..at]
        .chars()
        .rev()
        .take_while(char::is_ascii_digit)
        .collect();
    digits.chars().rev().collect::<String>().parse().unwrap()
}

#[test]
fn edited_records_are_recomputed_and_the_run_ends_as_an_uninterrupted_one() {
    let t0 = Instant::now();
    let dir = tempfile::tempdir().unwrap();
    let reference = setup(dir.path());
    let out = dir.path().join("out");
    copy_tree(&reference, &out);
    let cells = out.join("cells");
    let record: serde_json::Value =
        serde_json::from_slice(&std::fs::read(cells.join("V1_original_flat.json")).unwrap())
            .unwrap();
    assert_eq!(record["format"], 2);
    assert!(record["digest"].as_str().is_some_and(|d| d.len() == 64));
    assert!(record["log_sha256"].as_str().is_some_and(|d| d.len() == 64));

    flip_a_result_digit(&cells.join("V1_original_flat.json"));
    edit_record(&cells.join("V2_round_up22.json"), |v| {
        let seed = v["seed"].as_u64().unwrap();
        v["seed"] = (seed ^ 1).into();
    });
    // Written before digests: not counted as done; the run says how to keep such records.
    downgrade(&cells.join("V1_round_left30.json"));
    // Two records swapped (digests intact): neither is read as the other cell's result.
    let (a, b) = (
        cells.join("V2_original_flat.json"),
        cells.join("V2_original_left30.json"),
    );
    let (ta, tb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    std::fs::write(&a, tb).unwrap();
    std::fs::write(&b, ta).unwrap();
    let (code, stdout, stderr) = run(dir.path(), &["--out", "out"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(kept(&stdout), CELLS - 5, "{stdout}");
    assert!(
        stderr.contains(
            "out/cells/V2_original_flat.json: it holds the record of cell V2_original_left30"
        ),
        "{stderr}"
    );
    for file in ["V1_original_flat.json", "V2_round_up22.json"] {
        assert!(
            stderr.contains(&format!(
                "out/cells/{file}: its digest does not match its content"
            )),
            "{stderr}"
        );
    }
    assert!(stderr.contains("will be recomputed"), "{stderr}");
    assert!(
        stderr.contains("format 1") && stderr.contains("runner upgrade out"),
        "{stderr}"
    );
    assert_same_tree(&reference, &out);
    eprintln!("{:.1} s", t0.elapsed().as_secs_f64());
}

#[test]
fn deleted_and_truncated_logs_are_regenerated_on_resume() {
    let dir = tempfile::tempdir().unwrap();
    let reference = setup(dir.path());
    let out = dir.path().join("out");
    copy_tree(&reference, &out);
    let logs = out.join("logs");
    std::fs::remove_file(logs.join("V1_original_up22.mcap")).unwrap();
    let truncated = logs.join("V2_original_flat.mcap");
    let bytes = std::fs::read(&truncated).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() - 100]).unwrap();
    // A merge refuses to carry a record without the log it names.
    let before = everything(&out);
    let (code, _, stderr) = output(runner(
        dir.path(),
        &["merge", "out", "--out", "merged"],
        Some(SPEC),
    ));
    assert_eq!(code, 2, "{stderr}");
    for log in ["V1_original_up22.mcap", "V2_original_flat.mcap"] {
        assert!(
            stderr.contains(&format!(
                "out/logs/{log}: missing or not the log its record"
            )),
            "{stderr}"
        );
    }
    assert!(
        !dir.path().join("merged").exists(),
        "merge created its folder"
    );
    assert!(before == everything(&out), "merge wrote into out/");
    let (code, stdout, stderr) = run(dir.path(), &["--out", "out"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(kept(&stdout), CELLS - 2, "{stdout}");
    assert!(
        stderr.contains("out/logs/V1_original_up22.mcap: missing"),
        "{stderr}"
    );
    assert!(
        stderr.contains("out/logs/V2_original_flat.mcap: the log differs"),
        "{stderr}"
    );
    assert_same_tree(&reference, &out);
    // Nothing left to redo: the next run keeps every cell.
    let (code, stdout, stderr) = run(dir.path(), &["--out", "out"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(kept(&stdout), CELLS, "{stdout}");
    assert!(!stderr.contains("warning"), "{stderr}");
}

/// A folder with no `logs/` at all (a clone of committed results: logs are never committed)
/// keeps its records: the run computes nothing, merge carries the records.
#[test]
fn a_folder_without_logs_keeps_its_records() {
    let dir = tempfile::tempdir().unwrap();
    let reference = setup(dir.path());
    let out = dir.path().join("out");
    copy_tree(&reference, &out);
    std::fs::remove_dir_all(out.join("logs")).unwrap();
    let (code, stdout, stderr) = run(dir.path(), &["--out", "out"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(kept(&stdout), CELLS, "{stdout}");
    assert!(!stderr.contains("warning"), "{stderr}");
    assert!(!out.join("logs").exists(), "the run wrote logs");
    let (code, _, stderr) = output(runner(
        dir.path(),
        &["merge", "out", "--out", "merged"],
        Some(SPEC),
    ));
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn a_folder_without_its_experiment_json_is_explained_and_fresh_clears_it() {
    let dir = tempfile::tempdir().unwrap();
    let reference = setup(dir.path());
    let out = dir.path().join("out");
    // Deleted in the middle of a run: the report step names the file it misses.
    let child: Child = runner(
        dir.path(),
        &["exp.yaml", "--quiet", "--out", "out"],
        Some("sleep_ms=60,log_ticks=10"),
    )
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let start = Instant::now();
    while !out.join("cells").is_dir() || common::complete_records(&out).is_empty() {
        assert!(start.elapsed() < Duration::from_secs(60), "nothing stored");
        std::thread::sleep(Duration::from_millis(2));
    }
    std::fs::remove_file(out.join("experiment.json")).unwrap();
    let result = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("error: report: out/experiment.json: cannot read"),
        "{stderr}"
    );
    assert_eq!(std::fs::metadata(out.join(".lock")).unwrap().len(), 0);

    // Refused, with what happened and how to recover; nothing written.
    let before = everything(&out);
    let (code, stdout, stderr) = run(dir.path(), &["--out", "out"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        stderr.contains("error: out has cells/ but no experiment.json")
            && stderr.contains("--fresh")
            && stderr.contains("restore out/experiment.json"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(before == everything(&out), "the refusal wrote something");

    // A file the runner did not write still makes it a foreign folder, --fresh or not.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let before = everything(&out);
    let (code, _, stderr) = run(dir.path(), &["--out", "out", "--fresh"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("is not a results folder"), "{stderr}");
    assert!(before == everything(&out), "the refusal wrote something");
    std::fs::remove_file(out.join("notes.txt")).unwrap();

    let (code, _, stderr) = run(dir.path(), &["--out", "out", "--fresh"]);
    assert_eq!(code, 0, "{stderr}");
    assert_same_tree(&reference, &out);
}

/// A copy of the committed results/knockdown_seeds_seed2 (format 2, a paper-cells folder) at
/// `to`, its report rebuilt with this build.
fn committed_copy(to: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    copy_tree(&root.join("results/knockdown_seeds_seed2"), to);
    let (code, _, stderr) = output(runner(to, &["report", "."], None));
    assert_eq!(code, 0, "{stderr}");
}

/// A damage done to a copy of a committed folder, and what every refusal must say of it.
struct Damage {
    what: &'static str,
    apply: fn(&Path),
    /// The file named (relative to the test folder) and words of the message.
    file: &'static str,
    says: &'static [&'static str],
}

const DAMAGES: &[Damage] = &[
    Damage {
        what: "a flipped digit",
        apply: |bad| flip_a_result_digit(&bad.join("cells/V3_vertical_flat.json")),
        file: "bad/cells/V3_vertical_flat.json",
        says: &[
            "digest does not match its content",
            "re-run the experiment on bad",
            "restore the file",
        ],
    },
    Damage {
        what: "two cell files swapped",
        apply: |bad| {
            let (a, b) = (
                bad.join("cells/V3_vertical_flat.json"),
                bad.join("cells/V3_round_flat.json"),
            );
            let tmp = bad.join("cells/swap");
            std::fs::rename(&a, &tmp).unwrap();
            std::fs::rename(&b, &a).unwrap();
            std::fs::rename(&tmp, &b).unwrap();
        },
        file: "bad/cells/V3_",
        says: &[
            "it holds the record of cell V3_",
            "copied, renamed or swapped",
        ],
    },
    Damage {
        what: "an edited experiment.json (the depth changed, its config hash kept)",
        apply: |bad| {
            let path = bad.join("experiment.json");
            let mut v: serde_json::Value =
                serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
            let depth = v["config"]["search"]["depth"].as_u64().unwrap();
            v["config"]["search"]["depth"] = (depth + 1).into();
            std::fs::write(&path, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
        },
        file: "bad/experiment.json",
        says: &["its digest does not match its content", "--fresh"],
    },
    Damage {
        what: "a directory where a record belongs",
        apply: |bad| {
            let p = bad.join("cells/V3_vertical_flat.json");
            std::fs::remove_file(&p).unwrap();
            std::fs::create_dir(&p).unwrap();
        },
        file: "bad/cells/V3_vertical_flat.json",
        says: &["a directory"],
    },
];

#[test]
fn report_merge_and_compare_refuse_damaged_or_misplaced_records_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good");
    committed_copy(&good);
    for damage in DAMAGES {
        let bad = dir.path().join("bad");
        if bad.exists() {
            std::fs::remove_dir_all(&bad).unwrap();
        }
        copy_tree(&good, &bad);
        (damage.apply)(&bad);
        let before = everything(&bad);
        let check = |args: &[&str], code: i32| {
            let at = format!("{}: {args:?}", damage.what);
            let (got, stdout, stderr) = output(runner(dir.path(), args, None));
            assert_eq!(got, code, "{at}: {stderr}");
            assert!(stdout.is_empty(), "{at}: {stdout}");
            assert!(
                stderr.starts_with("error: ") && stderr.contains(damage.file),
                "{at}: {stderr}"
            );
            // `report` reads a directory as unreadable; merge and compare say what it is.
            let says = if damage.what.starts_with("a directory") && args[0] == "report" {
                &["Is a directory"][..]
            } else {
                damage.says
            };
            for words in says {
                assert!(stderr.contains(words), "{at}: {words:?} not in {stderr}");
            }
            assert!(!stderr.contains("panicked"), "{stderr}");
            assert!(before == everything(&bad), "{at} wrote into bad/");
        };
        check(&["report", "bad"], 2);
        check(&["merge", "bad", "--out", "merged"], 2);
        assert!(
            !dir.path().join("merged").exists(),
            "merge created its folder"
        );
        check(&["merge", "good", "bad", "--out", "bad"], 2);
        check(&["compare", "good", "bad"], 2);
        check(&["compare", "bad", "good"], 2);
    }
    // The intact folder compares and merges.
    let (code, stdout, stderr) = output(runner(dir.path(), &["compare", "good", "good"], None));
    assert_eq!(code, 0, "{stdout}{stderr}");
}

/// `runner upgrade` on a format-1 folder (the committed seed run as format 1 wrote it): report
/// and merge refuse it and suggest the upgrade; the upgraded records equal the committed ones
/// byte for byte; a second upgrade changes nothing; the report equals the one before.
#[test]
fn upgrade_gives_format_1_records_their_digests_and_the_report_is_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("reference");
    committed_copy(&reference);
    let old = dir.path().join("old");
    copy_tree(&reference, &old);
    let cells: Vec<PathBuf> = std::fs::read_dir(old.join("cells"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(cells.len(), 18);
    for c in &cells {
        downgrade(c);
    }
    let before = everything(&old);
    for args in [&["report", "old"][..], &["merge", "old", "--out", "merged"]] {
        let (code, _, stderr) = output(runner(dir.path(), args, None));
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.contains("a record of format 1") && stderr.contains("runner upgrade old"),
            "{args:?}: {stderr}"
        );
        assert!(before == everything(&old), "{args:?} wrote into old/");
    }
    // Compared as they are: the upgrade's own check against the committed records.
    let (code, stdout, stderr) = output(runner(dir.path(), &["compare", "reference", "old"], None));
    assert_eq!(code, 0, "{stdout}{stderr}");

    let (code, stdout, stderr) = output(runner(dir.path(), &["upgrade", "old"], None));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("18 records upgraded from format 1 to 2")
            && stdout.contains("trusted as format 1"),
        "{stdout}"
    );
    for c in &cells {
        let name = c.file_name().unwrap();
        assert!(
            std::fs::read(c).unwrap() == std::fs::read(reference.join("cells").join(name)).unwrap(),
            "{} differs from the committed record",
            c.display()
        );
    }
    let once = everything(&old);
    let (code, stdout, stderr) = output(runner(dir.path(), &["upgrade", "old"], None));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("0 records upgraded") && stdout.contains("18 already"),
        "{stdout}"
    );
    assert!(
        once == everything(&old),
        "a second upgrade changed something"
    );

    let (code, _, stderr) = output(runner(dir.path(), &["report", "old"], None));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        tree(&reference) == tree(&old),
        "the report after the upgrade differs"
    );

    // Not a results folder, or a damaged record: refused, nothing written.
    std::fs::create_dir(dir.path().join("plain")).unwrap();
    let (code, _, stderr) = output(runner(dir.path(), &["upgrade", "plain"], None));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("plain is not a results folder"), "{stderr}");
    assert!(everything(&dir.path().join("plain")).is_empty());
    downgrade(&cells[0]);
    flip_a_result_digit(&cells[1]);
    let before = everything(&old);
    let (code, _, stderr) = output(runner(dir.path(), &["upgrade", "old"], None));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains(&cells[1].file_name().unwrap().to_string_lossy().into_owned())
            && stderr.contains("nothing was rewritten"),
        "{stderr}"
    );
    assert!(
        before == everything(&old),
        "a refused upgrade wrote something"
    );
}

/// Whether a plot file is complete: an SVG ends with its closing tag, a PNG with its IEND
/// chunk.
fn plot_complete(path: &Path) -> bool {
    let bytes = std::fs::read(path).unwrap();
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => bytes.trim_ascii_end().ends_with(b"</svg>"),
        Some("png") => {
            bytes.ends_with(&[0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82])
        }
        _ => true,
    }
}

/// `runner report` killed while it writes plots (every file pauses half written, test hook):
/// whatever is under a plot's final name is complete; the rest are temporary names; the next
/// report writes the same plots as an uninterrupted one.
#[test]
fn a_killed_report_never_leaves_a_half_written_plot() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("reference");
    committed_copy(&reference);
    let out = dir.path().join("out");
    copy_tree(&reference, &out);
    std::fs::remove_dir_all(out.join("plots")).unwrap();
    let plots = out.join("plots");
    let temps = || -> BTreeSet<String> {
        std::fs::read_dir(&plots).map_or(BTreeSet::new(), |d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .filter(|n| n.contains(".tmp-"))
                .collect()
        })
    };
    let finals = || -> Vec<PathBuf> {
        std::fs::read_dir(&plots).map_or(Vec::new(), |d| {
            d.map(|e| e.unwrap().path())
                .filter(|p| !p.file_name().unwrap().to_string_lossy().starts_with('.'))
                .collect()
        })
    };
    // Killed inside the SVG's write (half written), then inside the PNG's (before its rename).
    for kill_after in [1, 2] {
        let stale = temps();
        let mut child = runner(dir.path(), &["report", "out"], None)
            .env("RUNNER_FAULT_WRITE_DELAY_MS", "200")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let start = Instant::now();
        let mut seen = BTreeSet::new();
        while seen.len() < kill_after {
            seen.extend(temps().difference(&stale).cloned());
            assert!(
                child.try_wait().unwrap().is_none(),
                "the report ended first"
            );
            assert!(start.elapsed() < Duration::from_secs(60));
            std::thread::sleep(Duration::from_millis(1));
        }
        child.kill().unwrap();
        child.wait().unwrap();
        assert!(
            temps().len() > stale.len(),
            "killed inside a write: its temporary file is left"
        );
        for p in finals() {
            assert!(plot_complete(&p), "{} is half written", p.display());
        }
    }
    let (code, _, stderr) = output(runner(dir.path(), &["report", "out"], None));
    assert_eq!(code, 0, "{stderr}");
    // The temporary files of the killed reports stay (a run removes them); the plots equal.
    for p in finals() {
        let name = p.file_name().unwrap();
        assert!(
            std::fs::read(&p).unwrap()
                == std::fs::read(reference.join("plots").join(name)).unwrap(),
            "{} differs",
            p.display()
        );
    }
    assert_eq!(
        finals().len(),
        std::fs::read_dir(reference.join("plots")).unwrap().count()
    );
}

/// experiment.json of format 1 (before its digest): report, merge and compare refuse it and
/// suggest `runner upgrade`, which gives it exactly the bytes a run writes.
#[test]
fn upgrade_gives_a_format_1_experiment_json_its_digest() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("reference");
    committed_copy(&reference);
    let old = dir.path().join("old");
    copy_tree(&reference, &old);
    let meta = old.join("experiment.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&meta).unwrap()).unwrap();
    assert_eq!(v["format"], 2);
    v.as_object_mut().unwrap().remove("digest");
    v["format"] = 1.into();
    std::fs::write(&meta, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    let before = everything(&old);
    for args in [
        &["report", "old"][..],
        &["merge", "old", "--out", "merged"],
        &["compare", "reference", "old"],
    ] {
        let (code, _, stderr) = output(runner(dir.path(), args, None));
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.contains("old/experiment.json") && stderr.contains("runner upgrade old"),
            "{args:?}: {stderr}"
        );
        assert!(before == everything(&old), "{args:?} wrote into old/");
    }
    let (code, stdout, stderr) = output(runner(dir.path(), &["upgrade", "old"], None));
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("experiment.json: given its digest"),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read(&meta).unwrap(),
        std::fs::read(reference.join("experiment.json")).unwrap()
    );
    let (code, stdout, _) = output(runner(dir.path(), &["upgrade", "old"], None));
    assert_eq!(code, 0);
    assert!(!stdout.contains("experiment.json"), "{stdout}");
}
