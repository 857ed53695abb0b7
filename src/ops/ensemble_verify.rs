//! `runner ensemble verify DIR`: re-simulates a deterministic sample of a folder's committed
//! compact cells and compares the fresh compact lines with the committed ones byte for byte
//! (docs/ensemble-results.md, "Verification in CI").
//!
//! The sample is drawn from a key (CI passes the commit hash): SHA-256 of the key seeds a
//! ChaCha8 generator, which picks (vocabulary, head) pairs without repetition among those whose
//! vocabulary has a compact file (the sampled vocabularies' if any has one, else all), and for
//! each pair one of its slope grounds. Each pair's flat cell is recomputed, then the slope cell
//! with the fresh flat record as its prerequisite (read back as a run stores it). Nothing is
//! written: not into the folder, nor anywhere else.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};

use super::compare::json_differences;
use crate::experiment::results::compact;
use crate::experiment::results::{CellRecord, ExperimentRecord};
use crate::experiment::schedule::compute_record;
use crate::experiment::{CellComputer, CellId, Experiment, ModelCache, config_hash};
use crate::paper::compact::{CompactResult, compact_cell};
use crate::robot::{Ground, Head};

/// Where a fresh line first differs from the committed one.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// A JSON path into the line (as `runner compare` writes them), or `(layout)` when the
    /// values are equal but the bytes are not.
    pub path: String,
    pub committed: String,
    pub fresh: String,
}

impl Difference {
    fn between(committed: &str, fresh: &str) -> Option<Difference> {
        if committed == fresh {
            return None;
        }
        let parse = |t: &str| serde_json::from_str::<serde_json::Value>(t).ok();
        if let (Some(a), Some(b)) = (parse(committed), parse(fresh))
            && let Some((path, a, b)) = json_differences(&a, &b).into_iter().next()
        {
            return Some(Difference {
                path: if path.is_empty() {
                    "(line)".into()
                } else {
                    path
                },
                committed: a,
                fresh: b,
            });
        }
        let at = committed
            .bytes()
            .zip(fresh.bytes())
            .take_while(|(a, b)| a == b)
            .count();
        let around = |t: &str| {
            t.get(at.saturating_sub(20)..(at + 20).min(t.len()))
                .map(str::to_owned)
        };
        Some(Difference {
            path: format!("(layout, byte {at})"),
            committed: around(committed).unwrap_or_default(),
            fresh: around(fresh).unwrap_or_default(),
        })
    }
}

/// One cell re-simulated and compared.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked {
    pub cell: CellId,
    pub seconds: f64,
    /// `None`: identical.
    pub difference: Option<Difference>,
}

/// A cell chosen for verification with its committed line.
#[derive(Debug, Clone, PartialEq)]
pub struct Chosen {
    pub flat: CellId,
    pub flat_line: String,
    /// A slope cell of the same (vocabulary, head) and its line; `None` if the grid has none.
    pub slope: Option<(CellId, String)>,
}

/// What a verification will check, before anything is simulated.
#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    pub dir: PathBuf,
    pub record: ExperimentRecord,
    /// The config hash of the experiment here (with this build's computer and MuJoCo).
    pub hash: String,
    /// (vocabulary, head) pairs the sample was drawn from.
    pub candidates: usize,
    /// Whether they were the sampled vocabularies' (else every vocabulary with a file).
    pub sampled_only: bool,
    pub chosen: Vec<Chosen>,
}

impl Verification {
    /// When the folder's config hash is not this build's for the same configuration (another
    /// computer version, MuJoCo or MJCF): every line would differ, so nothing is simulated.
    pub fn hash_difference(&self) -> Option<Difference> {
        (self.hash != self.record.config_hash).then(|| Difference {
            path: "config_hash".into(),
            committed: format!(
                "{} ({}, MuJoCo {})",
                self.record.config_hash, self.record.computer, self.record.mujoco
            ),
            fresh: self.hash.clone(),
        })
    }

    /// Re-simulates the chosen cells in order (each flat cell, then its slope cell), calling
    /// `on_cell` after each.
    pub fn run(
        &self,
        exp: &Experiment,
        computer: &dyn CellComputer,
        on_cell: &mut dyn FnMut(&Checked),
    ) -> Vec<Checked> {
        let mut checked = Vec::new();
        let mut check = |cell: &CellId, committed: &str, prerequisite: Option<&CellRecord>| {
            let t0 = Instant::now();
            let record = compute_record(exp, computer, &self.hash, cell, prerequisite);
            let fresh = compact_cell(&record)
                .map(|c| c.to_line())
                .unwrap_or_else(|e| format!("(no compact line: {e})"));
            let c = Checked {
                cell: cell.clone(),
                seconds: t0.elapsed().as_secs_f64(),
                difference: Difference::between(committed, &fresh),
            };
            on_cell(&c);
            checked.push(c);
            record
        };
        for c in &self.chosen {
            let flat = check(&c.flat, &c.flat_line, None);
            if let Some((slope, line)) = &c.slope {
                check(slope, line, Some(&flat));
            }
        }
        checked
    }
}

/// A number below `n` (> 0) from the generator's next 64 bits: stable for any `rand` release
/// (multiply-shift; bias below n / 2^64).
fn below(rng: &mut ChaCha8Rng, n: usize) -> usize {
    ((rng.next_u64() as u128 * n as u128) >> 64) as usize
}

/// The generator a key seeds: ChaCha8 from the SHA-256 of the key's UTF-8 bytes.
pub fn key_rng(key: &str) -> ChaCha8Rng {
    ChaCha8Rng::from_seed(Sha256::digest(key.as_bytes()).into())
}

/// Draws up to `n` of `pairs` without repetition and, for each in turn, an index into its
/// `slopes` (`None` if it has none): pair, slope, pair, slope, … from [`key_rng`], so the first
/// picks are the same for any `n`.
pub fn draw(key: &str, n: usize, slopes: &[usize]) -> Vec<(usize, Option<usize>)> {
    let mut rng = key_rng(key);
    let mut order: Vec<usize> = (0..slopes.len()).collect();
    let mut out = Vec::new();
    for k in 0..n.min(order.len()) {
        let j = k + below(&mut rng, order.len() - k);
        order.swap(k, j);
        let pair = order[k];
        let slope = (slopes[pair] > 0).then(|| below(&mut rng, slopes[pair]));
        out.push((pair, slope));
    }
    out
}

/// A (vocabulary, head) that may be drawn: its flat cell and line, and its slope cells (those
/// replaying the flat cell) with their lines.
type Candidate = (CellId, String, Vec<(CellId, String)>);

/// A compact file's lines by cell key, as written (for a byte comparison).
fn raw_lines(file: &compact::seal::CheckedFile<CompactResult>) -> BTreeMap<String, String> {
    file.cells
        .iter()
        .zip(&file.lines)
        .map(|(c, l)| (c.cell.key(), l.clone()))
        .collect()
}

/// Checks the folder and the experiment and chooses the cells (no simulation). Errors are bad
/// input (a missing folder or file, no compact files, an experiment file that is not the
/// folder's) and name the file.
pub fn prepare(
    dir: &Path,
    exp: &Experiment,
    computer: &dyn CellComputer,
    sample: usize,
    key: &str,
) -> Result<Verification, String> {
    if !dir.is_dir() {
        return Err(format!("{}: no such folder", dir.display()));
    }
    let (record, vocabularies, _) = compact::folder_grid(dir)?;
    let meta = dir.join("experiment.json");
    let ours: serde_json::Value =
        serde_json::from_str(&exp.canonical_json()).expect("canonical JSON parses");
    if let Some((path, theirs, here)) = json_differences(&record.config, &ours).into_iter().next() {
        return Err(format!(
            "{} is not the experiment of {}: its configuration differs from {}'s at config.{path} \
             ({} there, {here} in {}); pass the folder's experiment file with --experiment FILE",
            exp.file.display(),
            dir.display(),
            meta.display(),
            theirs,
            exp.file.display()
        ));
    }
    let models = ModelCache::for_experiment(exp);
    let hash = config_hash(exp, &models, computer);
    // Every compact file checked against its seal: a damaged one is refused, not sampled.
    let sealed = compact::seal::read_folder(dir)?.unwrap_or_default();
    let with_file: Vec<&String> = vocabularies
        .iter()
        .filter(|v| sealed.files.contains_key(*v))
        .collect();
    if with_file.is_empty() {
        return Err(format!(
            "{}: no compact files of the grid's vocabularies (<vocabulary>.jsonl); \
             `runner ensemble compact {}` writes them",
            compact::compact_dir(dir).display(),
            dir.display()
        ));
    }
    let sampled: Vec<&String> = with_file
        .iter()
        .copied()
        .filter(|v| compact::is_sampled_name(v))
        .collect();
    let sampled_only = !sampled.is_empty();
    let pool = if sampled_only { sampled } else { with_file };
    let grid = &record.config["grid"];
    let parse_list = |key: &str| -> Vec<String> {
        grid[key]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|v| v.as_str().map(str::to_owned))
            .collect()
    };
    let heads: Vec<Head> = parse_list("heads")
        .iter()
        .filter_map(|h| h.parse().ok())
        .collect();
    let grounds: Vec<Ground> = parse_list("grounds")
        .iter()
        .filter_map(|g| g.parse().ok())
        .collect();
    // Candidates: (vocabulary, head) with a flat line, and the slope cells replaying it.
    let mut candidates: Vec<Candidate> = Vec::new();
    for v in pool {
        let lines = raw_lines(&sealed.files[v.as_str()]);
        for &h in &heads {
            let Some(flat) = grounds
                .iter()
                .map(|&g| CellId::new(v.clone(), h, g))
                .find(|c| computer.prerequisite(c).is_none())
            else {
                continue;
            };
            let Some(flat_line) = lines.get(&flat.key()) else {
                continue;
            };
            let slopes = grounds
                .iter()
                .map(|&g| CellId::new(v.clone(), h, g))
                .filter(|c| computer.prerequisite(c).as_ref() == Some(&flat))
                .filter_map(|c| lines.get(&c.key()).map(|l| (c, l.clone())))
                .collect();
            candidates.push((flat, flat_line.clone(), slopes));
        }
    }
    if candidates.is_empty() {
        return Err(format!(
            "{}: the compact files hold no flat cell of the grid's heads",
            compact::compact_dir(dir).display()
        ));
    }
    let counts: Vec<usize> = candidates.iter().map(|c| c.2.len()).collect();
    let chosen = draw(key, sample, &counts)
        .into_iter()
        .map(|(pair, slope)| {
            let (flat, flat_line, slopes) = &candidates[pair];
            Chosen {
                flat: flat.clone(),
                flat_line: flat_line.clone(),
                slope: slope.map(|s| slopes[s].clone()),
            }
        })
        .collect();
    Ok(Verification {
        dir: dir.to_owned(),
        record,
        hash,
        candidates: candidates.len(),
        sampled_only,
        chosen,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_prefix_stable_and_without_repetition() {
        let slopes = [8, 8, 0, 8, 8, 8, 8];
        let five = draw("abc", 5, &slopes);
        let two = draw("abc", 2, &slopes);
        assert_eq!(two, five[..2]);
        let pairs: std::collections::BTreeSet<usize> = five.iter().map(|p| p.0).collect();
        assert_eq!(pairs.len(), 5);
        for (p, s) in &five {
            assert_eq!(s.is_some(), slopes[*p] > 0);
            assert!(s.is_none_or(|s| s < slopes[*p]));
        }
        assert_eq!(draw("abc", 100, &slopes).len(), slopes.len());
        assert_ne!(draw("abc", 7, &slopes), draw("abd", 7, &slopes));
    }

    #[test]
    fn differences_name_the_first_differing_path() {
        let d = Difference::between(r#"{"a":1,"b":{"c":[1,2]}}"#, r#"{"a":1,"b":{"c":[1,3]}}"#)
            .unwrap();
        assert_eq!(
            (d.path.as_str(), d.committed.as_str(), d.fresh.as_str()),
            ("b.c[1]", "2", "3")
        );
        assert_eq!(Difference::between("{}", "{}"), None);
        let d = Difference::between(r#"{"a":1,"b":2}"#, r#"{"b":2,"a":1}"#).unwrap();
        assert!(d.path.starts_with("(layout"), "{d:?}");
    }
}
