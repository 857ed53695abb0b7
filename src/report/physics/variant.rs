//! One variant of the physics multiverse as its results folder gives it: Table 2's ranks, the
//! Section 5 claims, the validity rule's measurements (docs/physics.md) and the knockdown class
//! shares. Everything comes from the cells (full records or sealed compact lines) except the
//! two things the cells do not record, which are simulated from the variant's configuration:
//! the 30 s gait and the flat knockdown trials of the learner's start bank.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use serde::Serialize;

use crate::cell::{BANK_TRIALS, initial_seed};
use crate::report::claims::{self, Outcome};
use crate::report::ensemble::null::{
    EMERGENT, EmergentValues, emergent_ranks, mean_rho, paper_column,
};
use crate::report::ensemble::{CompactCells, EnsembleData, Unit};
use crate::report::facts::GridFacts;
use crate::report::stats::{ranks_by, spearman};
use crate::report::{ReportError, read_error};
use crate::robot::gait::{GaitParams, run_gait};
use crate::robot::knockdown::{self, KnockdownParams};
use crate::robot::model::{BodyParams, MjcfSource, PhysicsOverrides, RobotModel};
use crate::robot::servo::ServoParams;
use crate::robot::{Ground, Head, Posture, Robot};

/// The validity rule's gait speed on flat ground, body lengths per second (docs/physics.md).
pub const MIN_GAIT_SPEED: f64 = 1.0;
/// How long the validity rule runs the gait, s (as `runner gait` does).
pub const GAIT_SECONDS: f64 = 30.0;
/// Table 2's vocabularies, in its row order.
const OURS: [&str; 6] = ["V1", "V2", "V3", "V4", "V5", "V6"];

/// The fallen classes each head must reach on flat ground (the paper's, docs/physics.md).
pub fn paper_classes(head: Head) -> &'static [Posture] {
    match head {
        Head::Original => &[Posture::Head, Posture::Left, Posture::Right, Posture::Back],
        Head::Vertical => &[Posture::Head, Posture::Left, Posture::Right],
        Head::Round => &[Posture::Left, Posture::Right],
    }
}

/// How one head's flat knockdowns came to rest: the trials of the learner's start bank (the
/// first [`BANK_TRIALS`] of the cells' own seed), re-simulated.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KnockdownShares {
    pub trials: u64,
    /// Per resting class (Upright included), its share of the trials that did not diverge.
    pub shares: BTreeMap<Posture, f64>,
    /// Trials that had not come to rest within the settling time (still classified).
    pub unsettled: u64,
    pub diverged: u64,
}

/// One results folder as the multiverse sees it (physics.json's `variants[]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariantResult {
    pub name: String,
    /// The parameter a one-factor variant moves (`<parameter>_low`, `_high`); `None` for a
    /// joint draw and the baseline.
    pub parameter: Option<String>,
    /// `low`, `high`, or `joint`; `None` for the baseline.
    pub level: Option<String>,
    pub valid: bool,
    /// Why the variant is not valid; empty when it is.
    pub invalid: Vec<String>,
    /// The gait's flat speed with the original head, body lengths/s, and whether it fell.
    pub gait_body_lengths_per_s: f64,
    pub gait_fell: bool,
    /// The fallen classes each head reached on flat ground.
    pub classes: BTreeMap<Head, Vec<Posture>>,
    /// Per head, how its flat knockdowns came to rest.
    pub knockdown_classes: BTreeMap<Head, KnockdownShares>,
    /// Table 2 per vocabulary: its 11 ranks in Table 2's column order (Co, Flx, LP_O, …).
    pub table2: BTreeMap<String, Vec<usize>>,
    /// The same ranks per emergent column, V1–V6 in order.
    #[serde(skip)]
    pub columns: BTreeMap<String, Vec<usize>>,
    pub rho_vs_paper: BTreeMap<String, Option<f64>>,
    /// Per column, ρ with the baseline's ranks (empty for the baseline itself).
    pub rho_vs_baseline: BTreeMap<String, Option<f64>>,
    pub mean_rho_vs_paper: Option<f64>,
    /// Emergent ranks equal to the paper's (of 54; chance 9.0).
    pub equal_ranks: usize,
    /// The Section 5 claims' verdicts (docs/report.md), by claim id.
    pub claims: BTreeMap<String, Outcome>,
}

/// Reads a variant's results folder (`name` is how the report calls it).
pub fn variant(name: &str, dir: &Path) -> Result<VariantResult, ReportError> {
    let loaded = CompactCells::load(dir)?;
    let data = EnsembleData::of(&loaded, dir)?;
    let mut invalid: Vec<String> = data
        .incomplete
        .iter()
        .map(|(v, why)| format!("{v} incomplete: {why}"))
        .collect();
    let ours = table2_vocabularies(&data, &invalid).map_err(|why| read_error(dir, why))?;
    let (table2, columns, rho_vs_paper, equal_ranks) = ranks(&ours);
    let facts = GridFacts::from_compact(
        &loaded.axes,
        &loaded.definitions,
        &loaded.experiment.config_hash,
        loaded.lines(),
    );
    // The initial positions of a (head, flat ground) are the same for every vocabulary.
    let classes: BTreeMap<Head, Vec<Posture>> = Head::ALL
        .iter()
        .map(|&h| (h, facts.reachable(h).into_iter().flatten().collect()))
        .collect();
    invalid.extend(missing_classes(&classes));
    let physics = VariantPhysics::of(&data.experiment.config).map_err(|e| read_error(dir, e))?;
    let (speed, fell) = physics.gait().map_err(|e| read_error(dir, e))?;
    if fell || speed < MIN_GAIT_SPEED {
        invalid.push(format!(
            "the gait runs {speed:.2} body lengths/s{} (valid: at least {MIN_GAIT_SPEED} \
             without falling)",
            if fell { " and falls" } else { "" }
        ));
    }
    let knockdown_classes = Head::ALL
        .iter()
        .map(|&h| Ok((h, physics.knockdowns(h)?)))
        .collect::<Result<_, String>>()
        .map_err(|e| read_error(dir, e))?;
    let claims = claims::check(&facts, &crate::report::table2::table2(&facts))
        .into_iter()
        .map(|c| (c.id, c.outcome))
        .collect();
    let mean = mean_rho(&rho_vs_paper.values().copied().collect::<Vec<_>>());
    let (parameter, level) = parameter_and_level(name);
    Ok(VariantResult {
        name: name.to_owned(),
        parameter,
        level,
        valid: invalid.is_empty(),
        invalid,
        gait_body_lengths_per_s: speed,
        gait_fell: fell,
        classes,
        knockdown_classes,
        table2,
        columns,
        rho_vs_paper,
        rho_vs_baseline: BTreeMap::new(),
        mean_rho_vs_paper: mean,
        equal_ranks,
        claims,
    })
}

/// V1–V6 complete, or why not.
fn table2_vocabularies<'a>(
    data: &'a EnsembleData,
    invalid: &[String],
) -> Result<[&'a Unit; 6], String> {
    let ours: Vec<&Unit> = OURS
        .iter()
        .filter_map(|n| data.vocabularies.iter().find(|u| u.name == *n))
        .collect();
    <[_; 6]>::try_from(ours).map_err(|_| {
        let have: Vec<&str> = data.vocabularies.iter().map(|u| u.name.as_str()).collect();
        let missing: Vec<&str> = OURS.into_iter().filter(|n| !have.contains(n)).collect();
        format!(
            "Table 2 needs V1–V6 complete; {} {} not{}",
            missing.join(", "),
            if missing.len() == 1 { "is" } else { "are" },
            if invalid.is_empty() {
                String::new()
            } else {
                format!(" ({})", invalid.join("; "))
            }
        )
    })
}

type Ranks = (
    BTreeMap<String, Vec<usize>>,
    BTreeMap<String, Vec<usize>>,
    BTreeMap<String, Option<f64>>,
    usize,
);

/// Table 2's rows, its emergent columns, each column's ρ with the paper and the equal ranks.
fn ranks(ours: &[&Unit; 6]) -> Ranks {
    let values = ours.map(EmergentValues::of);
    let set = std::array::from_fn(|i| &values[i]);
    let ranks = emergent_ranks(&set);
    let mut columns = BTreeMap::new();
    let mut rho_vs_paper = BTreeMap::new();
    let mut equal_ranks = 0;
    for (c, column) in EMERGENT.iter().enumerate() {
        let paper = paper_column(column);
        let ours: Vec<f64> = ranks[c].iter().map(|&r| r as f64).collect();
        equal_ranks += ours.iter().zip(&paper).filter(|(o, p)| o == p).count();
        rho_vs_paper.insert(column.to_string(), spearman(&ours, &paper));
        columns.insert(column.to_string(), ranks[c].clone());
    }
    let co = ranks_by(&ours.map(|u| Some(u.co)), |a, b| a < b);
    let flx = ranks_by(&ours.map(|u| Some(u.flx)), |a, b| a < b);
    let table2 = ours
        .iter()
        .enumerate()
        .map(|(i, u)| {
            let row = [co[i], flx[i]]
                .into_iter()
                .chain(ranks.iter().map(|r| r[i]))
                .collect();
            (u.name.clone(), row)
        })
        .collect();
    (table2, columns, rho_vs_paper, equal_ranks)
}

/// The validity rule's second item: each head's paper classes it did not reach.
fn missing_classes(classes: &BTreeMap<Head, Vec<Posture>>) -> Vec<String> {
    classes
        .iter()
        .filter_map(|(head, reached)| {
            let missing: Vec<String> = paper_classes(*head)
                .iter()
                .filter(|p| !reached.contains(p))
                .map(|p| p.to_string())
                .collect();
            (!missing.is_empty())
                .then(|| format!("the {head} head reaches no {}", missing.join(", ")))
        })
        .collect()
}

/// A variant's parameter and level from its name (`servo_kp_low` → (servo_kp, low),
/// `joint_3` → (None, joint)); neither for another name (the baseline).
fn parameter_and_level(name: &str) -> (Option<String>, Option<String>) {
    if let Some(p) = name.strip_suffix("_low") {
        (Some(p.to_owned()), Some("low".into()))
    } else if let Some(p) = name.strip_suffix("_high") {
        (Some(p.to_owned()), Some("high".into()))
    } else if name.starts_with("joint_") {
        (None, Some("joint".into()))
    } else {
        (None, None)
    }
}

/// What the simulations of a variant need of its experiment's canonical configuration.
struct VariantPhysics {
    /// Each head's model on flat ground, compiled once for the gait and the knockdowns.
    models: BTreeMap<Head, Arc<RobotModel>>,
    servo: ServoParams,
    gait: GaitParams,
    knockdown: KnockdownParams,
    seed: u64,
}

impl VariantPhysics {
    fn of(config: &serde_json::Value) -> Result<VariantPhysics, String> {
        if config.get("mjcf").is_some_and(|m| !m.is_null()) {
            return Err("the multiverse's validity rule knows the built-in MJCF only".into());
        }
        let physics = config.get("physics").cloned().unwrap_or_default();
        let body: BodyParams = match physics.as_object() {
            Some(fields) => {
                let picked: serde_json::Map<_, _> = fields
                    .iter()
                    .filter(|(k, _)| !matches!(k.as_str(), "timestep" | "memory_bytes" | "heads"))
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect();
                serde_json::from_value(serde_json::Value::Object(picked))
                    .map_err(|e| format!("physics: {e}"))?
            }
            None => BodyParams::default(),
        };
        let field = |key: &str| {
            config
                .get(key)
                .cloned()
                .ok_or(format!("no {key} in experiment.json"))
        };
        let overrides = PhysicsOverrides {
            timestep: physics.get("timestep").and_then(|t| t.as_f64()),
            body,
            ..PhysicsOverrides::default()
        };
        let models = Head::ALL
            .iter()
            .map(|&head| {
                let model = RobotModel::load(&MjcfSource::builtin(), head, Ground::FLAT, overrides)
                    .map_err(|e| e.to_string())?;
                Ok((head, Arc::new(model)))
            })
            .collect::<Result<_, String>>()?;
        Ok(VariantPhysics {
            models,
            servo: serde_json::from_value(field("servo")?).map_err(|e| format!("servo: {e}"))?,
            gait: serde_json::from_value(field("gait")?).map_err(|e| format!("gait: {e}"))?,
            knockdown: serde_json::from_value(field("knockdown")?)
                .map_err(|e| format!("knockdown: {e}"))?,
            seed: field("seed")?
                .as_u64()
                .ok_or("seed in experiment.json is not a whole number")?,
        })
    }

    /// The gait's speed (body lengths/s) and whether it fell: the original head on flat
    /// ground, as `runner gait` measures it.
    fn gait(&self) -> Result<(f64, bool), String> {
        let mut robot = Robot::new(self.models[&Head::Original].clone(), self.servo)
            .map_err(|e| e.to_string())?;
        let report = run_gait(&mut robot, &self.gait, GAIT_SECONDS).map_err(|e| e.to_string())?;
        Ok((report.body_lengths_per_s, report.fell))
    }

    /// The flat knockdown trials of `head`'s start bank: the cells' seed, the first
    /// [`BANK_TRIALS`].
    fn knockdowns(&self, head: Head) -> Result<KnockdownShares, String> {
        let seed = initial_seed(self.seed, head, Ground::FLAT);
        let h = knockdown::histogram(
            &self.models[&head],
            self.servo,
            &self.gait,
            &self.knockdown,
            BANK_TRIALS,
            seed,
        )
        .map_err(|e| e.to_string())?;
        let rested = (h.trials - h.diverged).max(1) as f64;
        Ok(KnockdownShares {
            trials: h.trials,
            shares: h
                .counts
                .iter()
                .map(|(p, n)| (*p, *n as f64 / rested))
                .collect(),
            unsettled: h.unsettled,
            diverged: h.diverged,
        })
    }
}
