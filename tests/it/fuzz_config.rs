//! Fuzzing (proptest) of the experiment loader and the vocabulary parser: arbitrary bytes, and
//! mutations of valid files, never panic — they load or return an error.
//!
//! `cargo test --test it fuzz_config::` runs 4096 cases per property; set `PROPTEST_CASES` for
//! a longer run, e.g. `PROPTEST_CASES=1000000 cargo test --test it fuzz_config:: -- --nocapture`,
//! which prints the executions of each property (docs/reliability.md).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use crate::common::{EXPERIMENT, VOCABULARIES, write_experiment};
use minidog::experiment::Experiment;
use minidog::primitives::Vocabularies;
use proptest::prelude::*;

/// Keys, values and YAML punctuation that mutations splice in, so mutants go past the parser
/// into the checks.
const TOKENS: &[&str] = &[
    ":",
    ": ",
    "- ",
    "[",
    "]",
    "{",
    "}",
    ",",
    "\n",
    "  ",
    "\t",
    "#",
    "&a ",
    "*a",
    "!!str ",
    "'",
    "\"",
    "|\n",
    ">\n",
    "---\n",
    "...\n",
    "? ",
    "~",
    "null",
    "true",
    "no",
    "0",
    "-1",
    "1e400",
    ".nan",
    ".inf",
    "-.inf",
    "0x10",
    "18446744073709551616",
    "1.5",
    "name",
    "seed",
    "jobs",
    "grid",
    "vocabularies",
    "heads",
    "grounds",
    "search",
    "depth",
    "hold_s",
    "learning",
    "enabled",
    "epsilon",
    "alpha",
    "gamma",
    "lambda",
    "seeds",
    "episodes",
    "logging",
    "gait",
    "knockdown",
    "servo",
    "criteria",
    "physics",
    "timestep",
    "memory_bytes",
    "mjcf",
    "force_n",
    "speed_rad_s",
    "run_s",
    "original",
    "vertical",
    "round",
    "flat",
    "up22",
    "down30",
    "left22.5",
    "right59",
    "up60",
    "V1",
    "V2",
    "primitives",
    "motors",
    "\"000000\"",
    "++++xx",
    "x-+0x",
    "solutions",
    "all",
    "none",
    "gait.yaml",
    "vocabularies.yaml",
    "/dev/null",
    "..",
    "é",
    "\u{0}",
    "\u{feff}",
];

/// A mutation of `text`: a few deletions, insertions of tokens, and replaced spans.
fn mutant(text: &'static str) -> impl Strategy<Value = String> {
    let edit = (
        any::<prop::sample::Index>(),
        0..12usize,
        0..TOKENS.len(),
        0..3u8,
    );
    prop::collection::vec(edit, 1..8).prop_map(move |edits| {
        let mut s: Vec<char> = text.chars().collect();
        for (at, len, token, kind) in edits {
            let i = at.index(s.len() + 1);
            let end = (i + len).min(s.len());
            let token: Vec<char> = TOKENS[token].chars().collect();
            match kind {
                0 => {
                    s.drain(i..end);
                }
                1 => {
                    s.splice(i..i, token);
                }
                _ => {
                    s.splice(i..end, token);
                }
            }
        }
        s.into_iter().collect()
    })
}

/// A folder with the files an experiment includes, shared by every case of a property.
struct Folder {
    _dir: tempfile::TempDir,
    exp: PathBuf,
}

fn folder() -> Folder {
    let dir = tempfile::tempdir().unwrap();
    let exp = write_experiment(dir.path(), EXPERIMENT);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join("experiments/gait.yaml"),
        dir.path().join("gait.yaml"),
    )
    .unwrap();
    Folder { _dir: dir, exp }
}

/// Loads `text` as an experiment; errors are fine, panics are not (proptest reports a panic as
/// a failure). Counts executions and inputs that loaded.
fn load(folder: &Folder, text: &str, r: &Report) {
    let loaded = Experiment::from_yaml(&folder.exp, text).is_ok();
    r.count(loaded);
}

/// Cases per property when `PROPTEST_CASES` is not set (about a second in all).
const DEFAULT_CASES: u32 = 4096;

fn config() -> ProptestConfig {
    // PROPTEST_CASES wins (ProptestConfig::default reads it); no regression files are written
    // into the tree.
    let mut config = ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    if std::env::var_os("PROPTEST_CASES").is_none() {
        config.cases = DEFAULT_CASES;
    }
    config
}

/// Prints how many inputs a property ran (and how many were valid), for the closing note of a
/// long run.
struct Report {
    name: &'static str,
    runs: AtomicU64,
    valid: AtomicU64,
    start: Instant,
}

impl Report {
    fn count(&self, valid: bool) {
        self.runs.fetch_add(1, Ordering::Relaxed);
        self.valid.fetch_add(valid as u64, Ordering::Relaxed);
    }
}

impl Drop for Report {
    fn drop(&mut self) {
        eprintln!(
            "{}: {} executions ({} valid) in {:.1} s",
            self.name,
            self.runs.load(Ordering::Relaxed),
            self.valid.load(Ordering::Relaxed),
            self.start.elapsed().as_secs_f64()
        );
    }
}

fn report(name: &'static str) -> Report {
    Report {
        name,
        runs: AtomicU64::new(0),
        valid: AtomicU64::new(0),
        start: Instant::now(),
    }
}

#[test]
fn experiment_loader_never_panics_on_bytes() {
    let folder = folder();
    let r = report("experiment loader, arbitrary bytes");
    proptest!(config(), |(bytes in prop::collection::vec(any::<u8>(), 0..512))| {
        load(&folder, &String::from_utf8_lossy(&bytes), &r);
    });
}

#[test]
fn experiment_loader_never_panics_on_mutants() {
    let folder = folder();
    let r = report("experiment loader, mutants of a valid file");
    proptest!(config(), |(text in mutant(EXPERIMENT))| {
        load(&folder, &text, &r);
    });
}

#[test]
fn vocabulary_parser_never_panics() {
    let r = report("vocabulary parser, bytes and mutants");
    let input = prop_oneof![
        prop::collection::vec(any::<u8>(), 0..512)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        mutant(VOCABULARIES),
    ];
    proptest!(config(), |(text in input)| {
        r.count(Vocabularies::from_yaml(&text).is_ok());
    });
}

/// Inputs no random mutation reaches: deep nesting, aliases that expand, long scalars.
#[test]
fn pathological_inputs_are_errors() {
    let folder = folder();
    let deep = "[".repeat(100_000);
    let deep_map = "a: ".repeat(50_000);
    let aliases = {
        let mut s = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for i in 1..40 {
            let p = i - 1;
            s += &format!("a{i}: &a{i} [*a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}]\n");
        }
        s
    };
    let long = format!("name: {}\n", "x".repeat(1 << 20));
    for text in [&deep, &deep_map, &aliases, &long] {
        assert!(Experiment::from_yaml(&folder.exp, text).is_err());
        assert!(Vocabularies::from_yaml(text).is_err());
    }
}
