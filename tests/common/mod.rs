//! Shared helpers for the runner's tests: experiment folders and folder comparison.

#![allow(dead_code)]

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
/// `.lock-*` files of shard runs: empty, only their locks matter).
pub fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            if p.is_dir() {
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
