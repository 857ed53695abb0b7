//! The compact committed form (docs/ensemble-results.md) with the real cell computer on a tiny
//! grid (V1, V2 × original × flat, up22; depth 1, one learning seed of 3 episodes): `runner
//! ensemble compact` writes one file per complete vocabulary and is idempotent; a run resumes
//! from compact lines, recomputing only cells no line holds and the flat cells those need as
//! prerequisites (in a two-stage run too), and the recomputed cells compact to the same bytes; `runner ensemble verify`
//! re-simulates a sample byte for byte, writes nothing, names the first difference of a tampered
//! line and refuses bad input with exit code 2. The grid is run once and copied.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::{output, runner, tree, write_experiment};

const EXPERIMENT: &str = "\
name: t
seed: 3
grid:
  vocabularies: [V1, V2]
  heads: [original]
  grounds: [flat, up22]
search:
  depth: 1
  hold_s: 0.5
vocabularies: vocabularies.yaml
learning:
  seeds: 1
  episodes: 3
logging: none
";

/// The grid run once, then compacted: `<dir>/exp.yaml` and `<dir>/out`.
fn base() -> &'static Path {
    static BASE: OnceLock<tempfile::TempDir> = OnceLock::new();
    BASE.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        write_experiment(dir.path(), EXPERIMENT);
        let (code, stdout, stderr) = run(dir.path());
        assert_eq!(code, 0, "{stdout}{stderr}");
        assert!(stdout.contains("4 of 4 cells ok"), "{stdout}");
        let (code, stdout, stderr) = compact(dir.path());
        assert_eq!(code, 0, "{stdout}{stderr}");
        assert!(
            stdout.contains("2 vocabularies (V1 V2; K = 0 sampled), 4 cells")
                && stdout.contains("2 files written, 0 unchanged"),
            "{stdout}"
        );
        dir
    })
    .path()
}

/// A copy of the base folder (experiment file, vocabularies, results).
fn copy_of_base() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    copy_dir(base(), dir.path());
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), target).unwrap();
        }
    }
}

fn run(dir: &Path) -> (i32, String, String) {
    output(runner(
        dir,
        &["exp.yaml", "--out", "out", "--quiet", "--jobs", "2"],
        None,
    ))
}

fn compact(dir: &Path) -> (i32, String, String) {
    output(runner(dir, &["ensemble", "compact", "out"], None))
}

fn compact_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    tree(&dir.join("out/compact"))
}

fn cells(dir: &Path) -> Vec<String> {
    common::complete_records(&dir.join("out"))
}

fn remove(path: PathBuf) {
    if path.is_dir() {
        std::fs::remove_dir_all(path).unwrap();
    } else {
        std::fs::remove_file(path).unwrap();
    }
}

#[test]
fn runs_resume_from_compact_lines_and_recompute_only_what_they_lack() {
    let dir = copy_of_base();
    let d = dir.path();
    let committed = compact_files(d);
    assert_eq!(
        committed.keys().collect::<Vec<_>>(),
        ["V1.jsonl", "V2.jsonl"]
    );
    for (name, bytes) in &committed {
        let text = String::from_utf8(bytes.clone()).unwrap();
        let keys: Vec<String> = text
            .lines()
            .map(|l| {
                let v: serde_json::Value = serde_json::from_str(l).unwrap();
                let c = &v["cell"];
                format!("{}_{}_{}", c["vocabulary"], c["head"], c["ground"]).replace('"', "")
            })
            .collect();
        let v = name.trim_end_matches(".jsonl");
        assert_eq!(
            keys,
            [format!("{v}_original_flat"), format!("{v}_original_up22")]
        );
    }

    // Idempotent.
    let (code, stdout, _) = compact(d);
    assert_eq!(code, 0);
    assert!(stdout.contains("0 files written, 2 unchanged"), "{stdout}");
    assert_eq!(compact_files(d), committed);

    // A fresh clone: compact files only. Nothing is recomputed; the summary lists the cells.
    remove(d.join("out/cells"));
    let (code, stdout, stderr) = run(d);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("4 of 4 cells ok")
            && stdout
                .contains("4 kept from earlier runs (4 of them as compact lines), 0 computed now"),
        "{stdout}"
    );
    assert!(cells(d).is_empty());
    assert_eq!(compact_files(d), committed);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("out/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["counts"]["ok"], 4, "{summary}");
    assert_eq!(summary["counts"]["compact"], 4, "{summary}");
    assert_eq!(summary["cells"][0]["file"], "compact/V1.jsonl", "{summary}");
    let (code, stdout, _) = output(runner(d, &["check", "exp.yaml", "--out", "out"], None));
    assert_eq!(code, 0);
    assert!(stdout.contains("(4 of 4 cells complete"), "{stdout}");
    // Compacting again takes the lines from the compact files: the same bytes.
    let (code, stdout, _) = compact(d);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("0 files written, 2 unchanged"), "{stdout}");
    assert_eq!(compact_files(d), committed);

    // One vocabulary's file gone: only its cells are computed, and compact to the same bytes.
    remove(d.join("out/compact/V2.jsonl"));
    let (code, stdout, stderr) = run(d);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("2 kept from earlier runs (2 of them as compact lines), 2 computed now"),
        "{stdout}"
    );
    assert_eq!(cells(d), ["V2_original_flat.json", "V2_original_up22.json"]);
    let (code, stdout, _) = compact(d);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("1 files written, 1 unchanged"), "{stdout}");
    assert_eq!(compact_files(d), committed);

    // A slope cell's line gone: it is computed, and its flat cell, known only by its line, is
    // recomputed first (the slope cell replays the full record).
    remove(d.join("out/cells"));
    let v1 = d.join("out/compact/V1.jsonl");
    let text = std::fs::read_to_string(&v1).unwrap();
    let flat_only: String = text.lines().take(1).map(|l| format!("{l}\n")).collect();
    std::fs::write(&v1, flat_only).unwrap();
    let (code, stdout, stderr) = run(d);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("2 kept from earlier runs (2 of them as compact lines), 2 computed now"),
        "{stdout}"
    );
    assert_eq!(cells(d), ["V1_original_flat.json", "V1_original_up22.json"]);
    let (code, stdout, _) = compact(d);
    assert_eq!(code, 0, "{stdout}");
    assert_eq!(compact_files(d), committed);

    // The same in two stages: stage 1 recomputes the flat cell that stage 2's slope cell will
    // replay, though its own cells are all known by their lines.
    remove(d.join("out/cells"));
    std::fs::write(&v1, text.lines().next().unwrap().to_owned() + "\n").unwrap();
    for stage in ["1", "2"] {
        let (code, stdout, stderr) = output(runner(
            d,
            &["exp.yaml", "--out", "out", "--quiet", "--stage", stage],
            None,
        ));
        assert_eq!(code, 0, "stage {stage}: {stdout}{stderr}");
        assert!(
            stdout
                .contains("1 kept from earlier runs (1 of them as compact lines), 1 computed now"),
            "stage {stage}: {stdout}"
        );
    }
    assert_eq!(cells(d), ["V1_original_flat.json", "V1_original_up22.json"]);
    let (code, stdout, _) = compact(d);
    assert_eq!(code, 0, "{stdout}");
    assert_eq!(compact_files(d), committed);
}

#[test]
fn verify_resimulates_a_sample_byte_for_byte_and_writes_nothing() {
    let dir = copy_of_base();
    let d = dir.path();
    let verify = |args: &[&str]| {
        let mut all = vec!["ensemble", "verify"];
        all.extend_from_slice(args);
        output(runner(d, &all, None))
    };
    let before = tree(d);
    let (code, stdout, stderr) = verify(&[
        "out",
        "--sample",
        "1",
        "--key",
        "k",
        "--experiment",
        "exp.yaml",
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    // No sampled vocabulary: drawn from all; a flat cell, then its slope.
    assert!(
        stdout.contains("1 of 2 (vocabulary, head) pairs of the vocabularies with a compact file"),
        "{stdout}"
    );
    let checked: Vec<&str> = stdout
        .lines()
        .filter(|l| l.contains(": identical ("))
        .collect();
    assert_eq!(checked.len(), 2, "{stdout}");
    assert!(checked[0].contains("_original_flat") && checked[1].contains("_original_up22"));
    assert!(stdout.contains("2 cells identical, 0 differ"), "{stdout}");
    assert!(tree(d) == before, "verify wrote into the folder");

    // A committed flat line altered: the first differing path, both values, exit 1.
    for v in ["V1", "V2"] {
        let path = d.join(format!("out/compact/{v}.jsonl"));
        let text = std::fs::read_to_string(&path).unwrap();
        let at = text.find("\"tried\":").unwrap() + "\"tried\":".len();
        let end = at + text[at..].find(|c: char| !c.is_ascii_digit()).unwrap();
        let n: u64 = text[at..end].parse().unwrap();
        std::fs::write(
            &path,
            format!("{}{}{}", &text[..at], n + 1000, &text[end..]),
        )
        .unwrap();
    }
    let (code, stdout, stderr) = verify(&[
        "out",
        "--sample",
        "1",
        "--key",
        "k",
        "--experiment",
        "exp.yaml",
    ]);
    assert_eq!(code, 1, "{stdout}{stderr}");
    let line = stdout
        .lines()
        .find(|l| l.contains("_original_flat: differs at result.positions."))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.contains(".tried: committed "), "{line}");
    assert!(stdout.contains("1 cells identical, 1 differ"), "{stdout}");

    // Bad input: exit 2, naming what is wrong.
    let (code, _, stderr) = verify(&["nowhere", "--sample", "1", "--key", "k"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("nowhere: no such folder"), "{stderr}");
    let bare = d.join("bare");
    copy_dir(&d.join("out"), &bare);
    remove(bare.join("compact"));
    let (code, _, stderr) = verify(&[
        "bare",
        "--sample",
        "1",
        "--key",
        "k",
        "--experiment",
        "exp.yaml",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("compact: no compact files") && stderr.contains("runner ensemble compact"),
        "{stderr}"
    );
    std::fs::write(
        d.join("other.yaml"),
        EXPERIMENT.replace("seed: 3", "seed: 4"),
    )
    .unwrap();
    let (code, _, stderr) = verify(&[
        "out",
        "--sample",
        "1",
        "--key",
        "k",
        "--experiment",
        "other.yaml",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("other.yaml is not the experiment of out")
            && stderr.contains("config.seed"),
        "{stderr}"
    );
}
