//! `runner physics generate`: the physics multiverse's experiment files from its design
//! (docs/physics.md). The design is data (`experiments/physics_design.yaml`): a base experiment
//! and the parameters with their baseline, low and high levels. Each variant is the base's text
//! with its name, its relative paths and the variant's parameters changed, nothing else; every
//! file written is loaded back and compared with the base to prove it.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::experiment::Experiment;
use crate::experiment::results::atomic_write;
use crate::interval::num;

/// The design file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// The base experiment, relative to the design file.
    pub base: PathBuf,
    /// The variants' `logging:` (logs do not change results; a multiverse needs none).
    pub logging: String,
    pub joint_draws: usize,
    pub joint_seed: u64,
    pub parameters: Vec<Parameter>,
}

/// One parameter of the design: where an experiment file sets it, and its three levels.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    pub name: String,
    /// `section.field` in an experiment file: `physics.<field>` or `servo.<field>`.
    pub key: String,
    pub baseline: f64,
    pub low: f64,
    pub high: f64,
}

/// One variant: its name and the parameter values it sets (key → value), in design order.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub name: String,
    pub settings: Vec<(String, f64)>,
}

/// Sections a design's keys may set (the others belong to the protocol, which stays).
const SECTIONS: [&str; 2] = ["physics", "servo"];

impl Design {
    /// Reads and checks a design file.
    pub fn load(path: &Path) -> Result<Design, String> {
        let text = crate::files::read_text(path, crate::files::TEXT_LIMIT)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let design: Design =
            serde_saphyr::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        design
            .check()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(design)
    }

    fn check(&self) -> Result<(), String> {
        if self.parameters.is_empty() {
            return Err("the design varies no parameter".into());
        }
        for (i, p) in self.parameters.iter().enumerate() {
            let section = p.key.split_once('.').map(|(s, _)| s);
            if !section.is_some_and(|s| SECTIONS.contains(&s)) {
                return Err(format!(
                    "parameter {}: key {:?} is not physics.<field> or servo.<field>",
                    p.name, p.key
                ));
            }
            if !(p.low > 0.0 && p.low < p.baseline && p.baseline < p.high && p.high.is_finite()) {
                return Err(format!(
                    "parameter {}: levels must be 0 < low < baseline < high (finite), not {}, \
                     {}, {}",
                    p.name,
                    num(p.low),
                    num(p.baseline),
                    num(p.high)
                ));
            }
            if self.parameters[..i]
                .iter()
                .any(|q| q.name == p.name || q.key == p.key)
            {
                return Err(format!("parameter {} or its key appears twice", p.name));
            }
        }
        Ok(())
    }

    /// The variants in order: each parameter low then high, then the joint draws.
    pub fn variants(&self) -> Vec<Variant> {
        let mut out = Vec::new();
        for p in &self.parameters {
            for (level, value) in [("low", p.low), ("high", p.high)] {
                out.push(Variant {
                    name: format!("{}_{level}", p.name),
                    settings: vec![(p.key.clone(), value)],
                });
            }
        }
        let quarters = self.joint_orders();
        for draw in 0..self.joint_draws {
            let settings = self
                .parameters
                .iter()
                .zip(&quarters)
                .map(|(p, order)| {
                    let u = (order[draw] as f64 + 0.5) / self.joint_draws as f64;
                    (p.key.clone(), p.low * (p.high / p.low).powf(u))
                })
                .collect();
            out.push(Variant {
                name: format!("joint_{}", draw + 1),
                settings,
            });
        }
        out
    }

    /// For each parameter, the quarter (0 … draws − 1) each joint draw takes: a Fisher–Yates
    /// shuffle from ChaCha8 seeded `joint_seed`, parameter by parameter.
    fn joint_orders(&self) -> Vec<Vec<usize>> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.joint_seed);
        self.parameters
            .iter()
            .map(|_| {
                let mut order: Vec<usize> = (0..self.joint_draws).collect();
                order.shuffle(&mut rng);
                order
            })
            .collect()
    }
}

/// What `generate` did: every file with its variant, and whether it changed.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    pub path: PathBuf,
    pub variant: Variant,
    pub changed: bool,
}

/// Writes (or, with `check`, compares) `out/<variant>.yaml` for every variant of the design at
/// `design_path`. Refuses an `out` holding other YAML files (stale variants of another
/// design), and any file that does not load back as the base with just its parameters.
pub fn generate(design_path: &Path, out: &Path, check: bool) -> Result<Vec<Generated>, String> {
    let design = Design::load(design_path)?;
    let design_dir = design_path.parent().unwrap_or(Path::new("."));
    let base_path = design_dir.join(&design.base);
    let base_text = crate::files::read_text(&base_path, crate::files::TEXT_LIMIT)
        .map_err(|e| format!("{}: {e}", base_path.display()))?;
    let base = Experiment::load(&base_path).map_err(|e| e.to_string())?;
    let variants = design.variants();
    refuse_strangers(out, &variants)?;
    let rel = relative_path(base_path.parent().unwrap_or(Path::new(".")), out)?;
    let to_design = relative_path(design_dir, out)?;
    let mut done = Vec::new();
    for variant in variants {
        let text = variant_text(
            &base_text,
            &design.logging,
            (&base_path, &rel),
            (design_path, &to_design),
            &variant,
        )?;
        let path = out.join(format!("{}.yaml", variant.name));
        let old = std::fs::read(&path).ok();
        let changed = old.as_deref() != Some(text.as_bytes());
        if check {
            if changed {
                return Err(format!(
                    "{} is not what {} generates; run `runner physics generate {} --out {}`",
                    path.display(),
                    design_path.display(),
                    design_path.display(),
                    out.display()
                ));
            }
        } else if changed {
            std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
            atomic_write(&path, text.as_bytes()).map_err(|e| e.to_string())?;
        }
        if !check || !changed {
            proves_the_base(&path, &base, &variant)?;
        }
        done.push(Generated {
            path,
            variant,
            changed,
        });
    }
    Ok(done)
}

/// An `out` folder may hold only this design's variant files.
fn refuse_strangers(out: &Path, variants: &[Variant]) -> Result<(), String> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(());
    };
    let mut strangers: Vec<String> = entries
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| {
            n.ends_with(".yaml") && !variants.iter().any(|v| *n == format!("{}.yaml", v.name))
        })
        .collect();
    strangers.sort();
    if strangers.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} holds YAML files this design does not generate ({}): variants of another design? \
             Remove them, or generate into another --out",
            out.display(),
            strangers.join(", ")
        ))
    }
}

/// `from` seen from `to` (both folders): the path that leads from `to` to `from`, through their
/// common ancestor.
fn relative_path(from: &Path, to: &Path) -> Result<PathBuf, String> {
    // Absolute and without `.` and `..`: the names from the root down.
    let names = |p: &Path| -> Result<Vec<std::ffi::OsString>, String> {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        let absolute = std::path::absolute(p).map_err(|e| format!("{}: {e}", p.display()))?;
        let mut out = Vec::new();
        for c in absolute.components() {
            match c {
                Component::Normal(n) => out.push(n.to_owned()),
                Component::ParentDir => {
                    out.pop();
                }
                _ => {}
            }
        }
        Ok(out)
    };
    let (from, to) = (names(from)?, names(to)?);
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    let mut rel = PathBuf::new();
    for _ in common..to.len() {
        rel.push("..");
    }
    for name in &from[common..] {
        rel.push(name);
    }
    Ok(rel)
}

/// The variant's experiment file: a generated-file header, the base's text from its first key
/// with `name:`, `logging:` and the top-level file paths (`gait`, `vocabularies`, `mjcf`) rewritten for the
/// new folder (`to_base`: the base's folder seen from it; `to_design` the design's), then the
/// variant's sections.
fn variant_text(
    base_text: &str,
    logging: &str,
    (base_path, to_base): (&Path, &Path),
    (design_path, to_design): (&Path, &Path),
    variant: &Variant,
) -> Result<String, String> {
    let mut sections: BTreeMap<&str, Vec<(&str, f64)>> = BTreeMap::new();
    for (key, value) in &variant.settings {
        let (section, field) = key.split_once('.').expect("checked");
        sections.entry(section).or_default().push((field, *value));
    }
    // Paths as seen from the variant's folder, so the bytes do not depend on where the
    // generator was started.
    let design_name = design_path.file_name().unwrap_or_default();
    let base_name = base_path.file_name().unwrap_or_default();
    let mut out = format!(
        "# Generated from {} by `runner physics generate`; do not edit.\n\
         # The physics multiverse's variant {} (docs/physics.md): {} with\n",
        to_design.join(design_name).display(),
        variant.name,
        to_base.join(base_name).display()
    );
    for (key, value) in &variant.settings {
        out.push_str(&format!("#   {key} = {value}\n"));
    }
    out.push_str(&format!(
        "# Run it with: runner <this file> --out results/physics/{}\n",
        variant.name
    ));
    let body = base_text
        .lines()
        .skip_while(|l| l.starts_with('#') || l.trim().is_empty());
    for line in body {
        let top = |key: &str| line.starts_with(&format!("{key}:"));
        if SECTIONS.iter().any(|s| top(s)) {
            return Err(format!(
                "{}: the base sets `{}` itself; a variant's parameters would clash with it",
                base_path.display(),
                line
            ));
        }
        if top("name") {
            out.push_str(&format!("name: physics_{}\n", variant.name));
        } else if top("logging") {
            out.push_str(&format!("logging: {logging}\n"));
        } else if let Some(key) = ["gait", "vocabularies", "mjcf"]
            .into_iter()
            .find(|k| top(k))
        {
            let value = line[key.len() + 1..].trim();
            let value = value.split(" #").next().unwrap_or(value).trim();
            if value.starts_with(['[', '{', '"', '\'']) || value.is_empty() {
                return Err(format!(
                    "{}: `{line}`: the generator moves only plain relative paths",
                    base_path.display()
                ));
            }
            let moved = to_base.join(value);
            out.push_str(&format!("{key}: {}\n", moved.display()));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    for (section, fields) in sections {
        out.push_str(&format!("{section}:\n"));
        for (field, value) in fields {
            out.push_str(&format!("  {field}: {value}\n"));
        }
    }
    Ok(out)
}

/// The file at `path` loads as `base` with only its name and the variant's parameters changed.
fn proves_the_base(path: &Path, base: &Experiment, variant: &Variant) -> Result<(), String> {
    let loaded = Experiment::load(path).map_err(|e| e.to_string())?;
    let mut got = serde_json::to_value(&loaded).expect("an experiment serialises");
    let want = serde_json::to_value(base).expect("an experiment serialises");
    for (key, value) in &variant.settings {
        let (section, field) = key.split_once('.').expect("checked");
        let set = got
            .get(section)
            .and_then(|s| s.get(field))
            .and_then(|v| v.as_f64());
        if set != Some(*value) {
            return Err(format!(
                "{}: {key} is {set:?} once loaded, not {value}: a generator bug",
                path.display()
            ));
        }
        match want.get(section).and_then(|s| s.get(field)) {
            Some(v) => got[section][field] = v.clone(),
            None => {
                if let Some(s) = got.get_mut(section).and_then(|s| s.as_object_mut()) {
                    s.remove(field);
                }
            }
        }
    }
    if got
        .get("physics")
        .is_some_and(|p| p.as_object().is_some_and(|o| o.is_empty()))
    {
        got.as_object_mut().expect("an object").remove("physics");
    }
    got["name"] = want["name"].clone();
    got["logging"] = want["logging"].clone();
    if got != want {
        return Err(format!(
            "{}: loads as more than the base with the variant's parameters: a generator bug",
            path.display()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design() -> Design {
        let p = |name: &str, key: &str, baseline, low, high| Parameter {
            name: name.into(),
            key: key.into(),
            baseline,
            low,
            high,
        };
        Design {
            base: "full_grid.yaml".into(),
            logging: "none".into(),
            joint_draws: 4,
            joint_seed: 31,
            parameters: vec![
                p("a", "physics.friction", 1.0, 0.6, 1.4),
                p("b", "servo.speed_rad_s", 7.0, 5.0, 9.0),
            ],
        }
    }

    #[test]
    fn one_factor_variants_then_a_latin_hypercube() {
        let d = design();
        let v = d.variants();
        let names: Vec<&str> = v.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "a_low", "a_high", "b_low", "b_high", "joint_1", "joint_2", "joint_3", "joint_4"
            ]
        );
        assert_eq!(v[0].settings, [("physics.friction".to_owned(), 0.6)]);
        assert_eq!(v[3].settings, [("servo.speed_rad_s".to_owned(), 9.0)]);
        // Each parameter's four joint values are the centres of the four log-quarters, once
        // each.
        for (k, p) in d.parameters.iter().enumerate() {
            let mut us: Vec<f64> = v[4..]
                .iter()
                .map(|j| (j.settings[k].1 / p.low).ln() / (p.high / p.low).ln())
                .collect();
            us.sort_by(f64::total_cmp);
            for (u, want) in us.iter().zip([0.125, 0.375, 0.625, 0.875]) {
                assert!((u - want).abs() < 1e-12, "{}: {us:?}", p.name);
            }
        }
        // The same seed, the same draws; another seed, others.
        assert_eq!(d.variants(), v);
        let other = Design {
            joint_seed: 32,
            ..design()
        };
        assert_ne!(other.variants()[4..], v[4..]);
    }

    #[test]
    fn bad_designs_are_refused() {
        let mut d = design();
        d.parameters[0].low = 1.2;
        assert!(d.check().unwrap_err().contains("0 < low < baseline < high"));
        let mut d = design();
        d.parameters[1].key = "search.depth".into();
        assert!(d.check().unwrap_err().contains("not physics.<field>"));
        let mut d = design();
        d.parameters[1].name = "a".into();
        assert!(d.check().unwrap_err().contains("twice"));
    }

    #[test]
    fn relative_paths_go_through_the_common_folder() {
        let r = |from: &str, to: &str| relative_path(Path::new(from), Path::new(to)).unwrap();
        assert_eq!(
            r("/x/experiments", "/x/experiments/physics"),
            Path::new("..")
        );
        assert_eq!(
            r("/x/experiments", "/x/other/deep"),
            Path::new("../../experiments")
        );
        assert_eq!(r("/x/a", "/x/a"), Path::new(""));
    }
}
