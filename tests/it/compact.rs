//! The compact committed form (docs/ensemble-results.md) with the real cell computer on a tiny
//! grid (V1, V2 × original × flat, up22; depth 1, one learning seed of 3 episodes): `runner
//! ensemble compact` writes one file per complete vocabulary and is idempotent; a run resumes
//! from compact lines, recomputing only cells no line holds and the flat cells those need as
//! prerequisites (in a two-stage run too), and the recomputed cells compact to the same bytes; `runner ensemble verify`
//! re-simulates a sample byte for byte, writes nothing, names the first difference of a tampered
//! line and refuses bad input with exit code 2. The grid is run once and copied.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::common::{self, output, runner, tree, write_experiment};
use minidog::experiment::results::compact::seal;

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

/// Seals `<dir>/out/compact` as it now is (a new manifest): what `runner ensemble compact`
/// does after writing, here to set up a folder whose files the test changed on purpose.
fn reseal(dir: &Path) {
    let out = dir.join("out");
    let (record, _, _) = minidog::experiment::results::compact::folder_grid(&out).unwrap();
    minidog::experiment::results::compact::write_manifest(&out, &record).unwrap();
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
        ["V1.jsonl", "V2.jsonl", "manifest.json"]
    );
    for (name, bytes) in committed.iter().filter(|(n, _)| n.ends_with(".jsonl")) {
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

    // One vocabulary's file gone: refused, since the manifest seals it (docs/ensemble-results.md,
    // "The seal"); resealed without it, only its cells are computed, and compact to the same
    // bytes.
    remove(d.join("out/compact/V2.jsonl"));
    let (code, _, stderr) = run(d);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("V2.jsonl: missing"), "{stderr}");
    reseal(d);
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
    reseal(d);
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
    reseal(d);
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
        // Resealed line by line and file by file: a changed computation, not a damaged file.
        let tampered = format!("{}{}{}", &text[..at], n + 1000, &text[end..]);
        let resealed: String = tampered
            .lines()
            .map(|l| {
                let body = l[..l.rfind(",\"sha256\":").unwrap()].to_owned() + "}";
                seal::seal(&body) + "\n"
            })
            .collect();
        std::fs::write(&path, resealed).unwrap();
    }
    reseal(d);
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

/// A damage done to a copy of the sealed folder, and what the refusal must name.
struct Damage {
    what: &'static str,
    apply: fn(&Path),
    names: &'static [&'static str],
}

fn edit(path: &Path, f: impl FnOnce(String) -> String) {
    let text = std::fs::read_to_string(path).unwrap();
    std::fs::write(path, f(text)).unwrap();
}

const DAMAGES: &[Damage] = &[
    Damage {
        what: "a deleted line",
        apply: |out| {
            edit(&out.join("compact/V1.jsonl"), |t| {
                t.lines().skip(1).map(|l| format!("{l}\n")).collect()
            })
        },
        names: &[
            "V1.jsonl: 1 lines, sealed with 2",
            "line 1 holds V1_original_up22 where grid order puts V1_original_flat",
        ],
    },
    Damage {
        what: "an emptied file",
        apply: |out| std::fs::write(out.join("compact/V2.jsonl"), "").unwrap(),
        names: &["V2.jsonl: empty, sealed with 2 lines"],
    },
    Damage {
        what: "an edited value",
        apply: |out| {
            edit(&out.join("compact/V1.jsonl"), |t| {
                t.replacen("\"reachable\":true", "\"reachable\":false", 1)
            })
        },
        names: &["V1.jsonl:1: its sha256 does not match its content"],
    },
    Damage {
        what: "an edited config hash",
        apply: |out| {
            edit(&out.join("compact/V2.jsonl"), |t| {
                let at = t.rfind("\"config_hash\":\"").unwrap() + "\"config_hash\":\"".len();
                let flipped = if &t[at..at + 1] == "0" { "1" } else { "0" };
                format!("{}{flipped}{}", &t[..at], &t[at + 1..])
            })
        },
        names: &["V2.jsonl:2: its sha256 does not match its content"],
    },
    Damage {
        what: "a deleted file",
        apply: |out| std::fs::remove_file(out.join("compact/V1.jsonl")).unwrap(),
        names: &["V1.jsonl: missing (", "manifest.json lists it with 2 lines"],
    },
    Damage {
        what: "a file the seal does not cover",
        apply: |out| {
            std::fs::copy(out.join("compact/V1.jsonl"), out.join("compact/V3.jsonl")).unwrap();
        },
        names: &["V3.jsonl: not in", "manifest.json"],
    },
    Damage {
        what: "an edited manifest",
        apply: |out| {
            edit(&out.join("compact/manifest.json"), |t| {
                t.replacen("\"lines\": 2", "\"lines\": 1", 1)
            })
        },
        names: &["manifest.json: its sha256 does not match its content"],
    },
    Damage {
        what: "a deleted manifest",
        apply: |out| std::fs::remove_file(out.join("compact/manifest.json")).unwrap(),
        names: &["manifest.json: missing"],
    },
];

/// Every reader of compact lines (the report, its check, compaction, verify, a resumed run and
/// `runner check`'s count of complete cells) refuses each damage with exit 2, naming the file
/// (and the line where there is one) and what to do, and writes nothing.
#[test]
fn damaged_compact_lines_are_refused_by_every_reader_and_nothing_is_written() {
    let verify = [
        "ensemble",
        "verify",
        "out",
        "--sample",
        "1",
        "--key",
        "k",
        "--experiment",
        "exp.yaml",
    ];
    let readers: [(&str, &[&str]); 6] = [
        ("report", &["ensemble", "report", "out"]),
        ("report --check", &["ensemble", "report", "out", "--check"]),
        ("compact", &["ensemble", "compact", "out"]),
        ("verify", &verify),
        ("resume", &["exp.yaml", "--out", "out", "--quiet"]),
        ("check", &["check", "exp.yaml", "--out", "out"]),
    ];
    // The sealed folder is read by each of them.
    let dir = copy_of_base();
    let (code, stdout, stderr) = output(runner(dir.path(), &["ensemble", "report", "out"], None));
    assert_eq!(code, 0, "{stdout}{stderr}");
    for damage in DAMAGES {
        let dir = copy_of_base();
        let d = dir.path();
        (damage.apply)(&d.join("out"));
        let before = tree(d);
        for (reader, args) in readers {
            let (code, stdout, stderr) = output(runner(d, args, None));
            let at = format!("{} / {reader}", damage.what);
            assert_eq!(code, 2, "{at}: {stdout}{stderr}");
            for name in damage.names {
                assert!(stderr.contains(name), "{at}: {name:?} not in {stderr}");
            }
            assert!(
                stderr.contains("git checkout -- out/compact")
                    || stderr.contains("runner upgrade out"),
                "{at}: no remedy in {stderr}"
            );
            assert!(tree(d) == before, "{at}: the folder changed");
        }
    }
}

/// `runner upgrade` seals compact/1 files (lines without seal, no manifest) into exactly the
/// bytes `runner ensemble compact` writes; every reader refuses the unsealed folder until then;
/// a second upgrade changes nothing, and the report rebuilt from the sealed lines is the same.
#[test]
fn upgrade_seals_compact_1_files_into_the_bytes_compact_writes() {
    let dir = copy_of_base();
    let d = dir.path();
    let (code, stdout, stderr) = output(runner(d, &["ensemble", "report", "out"], None));
    assert_eq!(code, 0, "{stdout}{stderr}");
    let sealed = tree(d);
    remove(d.join("out/cells"));
    remove(d.join("out/compact/manifest.json"));
    for v in ["V1", "V2"] {
        edit(&d.join(format!("out/compact/{v}.jsonl")), |t| {
            t.lines()
                .map(|l| {
                    let body = l[..l.rfind(",\"sha256\":").unwrap()].to_owned() + "}";
                    body.replace("\"format\":\"compact/2\"", "\"format\":\"compact/1\"") + "\n"
                })
                .collect()
        });
    }
    let (code, _, stderr) = output(runner(d, &["ensemble", "report", "out"], None));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("format compact/1, which carry no seal; `runner upgrade out`"),
        "{stderr}"
    );
    let (code, stdout, stderr) = output(runner(d, &["upgrade", "out"], None));
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(
        stdout.contains("compact lines: 4 lines in 2 files sealed"),
        "{stdout}"
    );
    let (code, stdout, _) = output(runner(d, &["upgrade", "out"], None));
    assert_eq!(code, 0);
    assert!(stdout.contains("sealed already (checked)"), "{stdout}");
    let (code, stdout, stderr) = output(runner(d, &["ensemble", "report", "out", "--check"], None));
    assert_eq!(code, 0, "{stdout}{stderr}");
    let now = tree(d);
    for (name, bytes) in &sealed {
        if name.starts_with("out/cells/") || name.starts_with("out/plots/") {
            continue;
        }
        assert!(
            now.get(name) == Some(bytes),
            "{name} differs after the upgrade"
        );
    }
}
