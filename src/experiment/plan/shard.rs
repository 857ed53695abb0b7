//! Shards: the grid cut into N disjoint parts, one per machine of a cluster job (docs/cluster.md).
//!
//! Two modes. By default a cell and the cells that need its record (a flat cell and its slope
//! cells) form a *group*; a shard is made of whole groups, so every prerequisite a shard's cell
//! needs is computed by the same shard. Groups are dealt out longest first (their summed
//! estimates, ties in grid order), each to the shard with the least work so far (ties: the lower
//! shard): the greedy longest-processing-time rule.
//!
//! With a [`Stage`] (`--stage 1|2`), the grid runs in two stages instead: stage 1 the cells with
//! no prerequisite, stage 2 those with one, whose prerequisites stage 1 has stored in the shared
//! results folder. Within a stage, cells are grouped by their shared work
//! ([`PlannedCell::shared_work`]: the paper's cells share a (head, ground)'s knockdown trials),
//! and the keys are dealt out so that each key's cells stay on as few shards as possible
//! ([`deal`]). Either partition depends on the plan alone, so every machine of a job computes
//! the same one without talking to the others.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::fmt;
use std::str::FromStr;

use super::{Plan, PlannedCell};

/// Shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// The most shards a grid may be cut into (a guard against typos such as `1/30000`).
pub const MAX_SHARDS: usize = 10_000;

impl Shard {
    pub fn new(index: usize, count: usize) -> Result<Shard, String> {
        if count == 0 || count > MAX_SHARDS {
            return Err(format!(
                "{count} shards: the count must be a whole number from 1 to {MAX_SHARDS}"
            ));
        }
        if index == 0 || index > count {
            return Err(format!(
                "shard {index} of {count} does not exist; valid: 1 to {count}"
            ));
        }
        Ok(Shard { index, count })
    }

    /// The whole grid (what a run without sharding computes).
    pub fn whole() -> Shard {
        Shard { index: 1, count: 1 }
    }

    pub fn is_whole(&self) -> bool {
        self.count == 1
    }

    /// The shard a cluster job's environment selects, if any: Slurm's job arrays
    /// (`SLURM_ARRAY_TASK_ID` with `SLURM_ARRAY_TASK_COUNT`, offset by `SLURM_ARRAY_TASK_MIN`
    /// and divided by `SLURM_ARRAY_TASK_STEP`), else a Kubernetes indexed job
    /// (`JOB_COMPLETION_INDEX`, 0-based, with [`SHARD_COUNT_VAR`] = the job's completions).
    /// `var` looks a variable up (`std::env::var` in the binary; a map in tests).
    pub fn from_env(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, String> {
        let number = |name: &str| -> Result<Option<u64>, String> {
            match var(name) {
                None => Ok(None),
                Some(text) => text.trim().parse::<u64>().map(Some).map_err(|_| {
                    format!("{name}={text:?} is not a whole number (selecting the shard to run)")
                }),
            }
        };
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let count = number("SLURM_ARRAY_TASK_COUNT")?.ok_or(
                "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; pass --shard I/N",
            )?;
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            if id < min || (id - min) % step != 0 {
                return Err(format!(
                    "SLURM_ARRAY_TASK_ID={id} is not in the array {min}, {}, ...; submit the \
                     array as one range (e.g. --array=1-{count}) or pass --shard I/N",
                    min + step
                ));
            }
            let index = (id - min) / step + 1;
            return Shard::new(index as usize, count as usize)
                .map(Some)
                .map_err(|e| {
                    format!(
                        "SLURM_ARRAY_TASK_ID={id} (array from {min}, step {step}, \
                         {count} tasks): {e}; submit the array as one range or pass --shard I/N"
                    )
                });
        }
        if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = number(SHARD_COUNT_VAR)?.ok_or_else(|| {
                format!(
                    "JOB_COMPLETION_INDEX is set but {SHARD_COUNT_VAR} is not; set it to the \
                     indexed job's completions, or pass --shard I/N"
                )
            })?;
            return Shard::new(index as usize + 1, count as usize)
                .map(Some)
                .map_err(|e| {
                    format!("JOB_COMPLETION_INDEX={index}, {SHARD_COUNT_VAR}={count}: {e}")
                });
        }
        Ok(None)
    }
}

/// With `JOB_COMPLETION_INDEX` (Kubernetes indexed jobs), the number of shards: the job's
/// `completions`, which Kubernetes does not export itself.
pub const SHARD_COUNT_VAR: &str = "RUNNER_SHARD_COUNT";

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `I/N`, e.g. `2/8`.
    fn from_str(text: &str) -> Result<Shard, String> {
        let bad = || format!("'{text}' is not a shard; valid: I/N with 1 <= I <= N, e.g. 2/8");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let i: usize = i.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n)
    }
}

/// The groups of the plan: each cell joins the group of the cell at the root of its
/// prerequisite chain. Groups are listed in grid order of their first cell, cells in grid order.
pub fn groups(plan: &Plan) -> Vec<Vec<usize>> {
    let n = plan.cells.len();
    let root = |mut i: usize| {
        // Chains are acyclic (the plan refuses cycles) and shorter than the grid.
        for _ in 0..n {
            match plan.cells[i].prerequisite {
                Some(p) => i = p,
                None => break,
            }
        }
        i
    };
    let mut group_of_root = vec![None; n];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        let r = root(i);
        let g = *group_of_root[r].get_or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    groups
}

/// What a cell costs for the partition: its estimated simulated time, or 1 for every cell when
/// the computer estimates nothing (as the scheduler counts).
pub fn costs(plan: &Plan) -> Vec<f64> {
    let known = plan.cells.iter().any(|c| c.estimate.sim_seconds > 0.0);
    plan.cells
        .iter()
        .map(|c| {
            if known {
                c.estimate.sim_seconds.max(0.0)
            } else {
                1.0
            }
        })
        .collect()
}

/// The cells of every shard (indices into [`Plan::cells`], in grid order): `count` disjoint
/// lists that together hold every cell. A shard gets no cells when there are fewer groups than
/// shards.
pub fn partition(plan: &Plan, count: usize) -> Vec<Vec<usize>> {
    let count = count.max(1);
    let cost = costs(plan);
    let groups = groups(plan);
    let group_cost: Vec<f64> = groups
        .iter()
        .map(|g| g.iter().map(|&i| cost[i]).sum())
        .collect();
    let mut order: Vec<usize> = (0..groups.len()).collect();
    // Costliest first; equal costs in grid order (groups are in grid order already).
    order.sort_by(|&a, &b| group_cost[b].total_cmp(&group_cost[a]).then(a.cmp(&b)));
    let mut load = vec![0.0f64; count];
    let mut shards: Vec<Vec<usize>> = vec![Vec::new(); count];
    for g in order {
        let lightest = (0..count)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
            .expect("at least one shard");
        load[lightest] += group_cost[g];
        shards[lightest].extend_from_slice(&groups[g]);
    }
    for s in &mut shards {
        s.sort_unstable();
    }
    shards
}

/// The cells of one shard, in grid order.
pub fn select(plan: &Plan, shard: Shard) -> Vec<usize> {
    if shard.is_whole() {
        return (0..plan.cells.len()).collect();
    }
    partition(plan, shard.count).swap_remove(shard.index - 1)
}

/// A stage of a two-stage run (docs/cluster.md, "Two stages"): stage 1 computes the cells with
/// no prerequisite (the flat cells), stage 2 the cells with one (the slope cells), reading their
/// prerequisites' records from the results folder, where stage 1 stored them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    One,
    Two,
}

impl Stage {
    pub const BOTH: [Stage; 2] = [Stage::One, Stage::Two];

    /// 1 or 2, as `--stage` takes it.
    pub fn number(self) -> u8 {
        match self {
            Stage::One => 1,
            Stage::Two => 2,
        }
    }

    pub fn from_number(n: u8) -> Option<Stage> {
        match n {
            1 => Some(Stage::One),
            2 => Some(Stage::Two),
            _ => None,
        }
    }

    /// Whether `cell` belongs to this stage.
    pub fn contains(self, cell: &PlannedCell) -> bool {
        cell.prerequisite.is_some() == (self == Stage::Two)
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.number())
    }
}

/// Two stages need every prerequisite to be a stage-1 cell: a cell whose prerequisite has a
/// prerequisite itself would need a record another stage-2 shard writes meanwhile.
pub fn check_two_stages(plan: &Plan) -> Result<(), String> {
    for c in &plan.cells {
        if let Some(p) = c.prerequisite
            && let Some(q) = plan.cells[p].prerequisite
        {
            return Err(format!(
                "cell {} needs cell {}, which needs cell {}: two stages (--stage) hold chains of \
                 one prerequisite only; run without --stage (whole groups)",
                c.id, plan.cells[p].id, plan.cells[q].id
            ));
        }
    }
    Ok(())
}

/// The cells of a stage grouped by shared-work key ([`PlannedCell::shared_work`]; a cell without
/// a key is a key of its own): keys in grid order of their first cell, cells in grid order.
pub fn work_keys(plan: &Plan, stage: Stage) -> Vec<Vec<usize>> {
    let mut index: HashMap<&str, usize> = HashMap::new();
    let mut keys: Vec<Vec<usize>> = Vec::new();
    for (i, c) in plan.cells.iter().enumerate() {
        if !stage.contains(c) {
            continue;
        }
        let k = match &c.shared_work {
            Some(key) => *index.entry(key.as_str()).or_insert_with(|| {
                keys.push(Vec::new());
                keys.len() - 1
            }),
            None => {
                keys.push(Vec::new());
                keys.len() - 1
            }
        };
        keys[k].push(i);
    }
    keys
}

/// A bin of the greedy rule, ordered so that a max-heap pops the one with the least cost so far,
/// then (when `items` counts) the fewest items, then the lowest index.
#[derive(PartialEq)]
struct Bin {
    load: f64,
    /// Items so far, or 0 throughout when the tie on items does not count.
    items: usize,
    index: usize,
}

impl Eq for Bin {}

impl PartialOrd for Bin {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Bin {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .load
            .total_cmp(&self.load)
            .then(other.items.cmp(&self.items))
            .then(other.index.cmp(&self.index))
    }
}

/// The greedy longest-processing-time rule: items costliest first (equal costs in the given
/// order), each to the bin with the least cost so far (ties: the lower bin, as [`partition`]
/// deals groups; with `open_all`, first the bin with fewer items, so that the first `bins` items
/// open one bin each even when some cost nothing). Returns each item's bin.
fn lpt(costs: &[f64], bins: usize, open_all: bool) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut heap: BinaryHeap<Bin> = (0..bins.max(1))
        .map(|index| Bin {
            load: 0.0,
            items: 0,
            index,
        })
        .collect();
    let mut bin = vec![0; costs.len()];
    for i in order {
        let mut b = heap.pop().expect("at least one bin");
        bin[i] = b.index;
        b.load += costs[i];
        b.items += usize::from(open_all);
        heap.push(b);
    }
    bin
}

/// How many chunks each key is cut into for `count` shards: one each when there are at least as
/// many keys as shards; else the `count` chunks are apportioned to the keys by the highest
/// averages (D'Hondt): each key starts with one, and each further chunk goes to the key whose
/// chunks would be the costliest (its cost ÷ its chunks; ties: the key first in grid order),
/// never more chunks than a key has cells.
pub fn chunk_counts(keys: &[Vec<f64>], count: usize) -> Vec<usize> {
    let cost: Vec<f64> = keys.iter().map(|k| k.iter().sum()).collect();
    let mut chunks: Vec<usize> = keys.iter().map(|k| k.len().min(1)).collect();
    let mut total: usize = chunks.iter().sum();
    while total < count {
        let best = (0..keys.len())
            .filter(|&k| chunks[k] < keys[k].len())
            .max_by(|&a, &b| {
                (cost[a] / chunks[a] as f64)
                    .total_cmp(&(cost[b] / chunks[b] as f64))
                    .then(b.cmp(&a))
            });
        let Some(k) = best else { break };
        chunks[k] += 1;
        total += 1;
    }
    chunks
}

/// The partition by shared work on its data alone. `keys[k]` holds the costs of key k's cells
/// (keys in grid order of their first cell, cells in grid order); returns, in the same shape,
/// each cell's shard (0-based, of `count`).
///
/// Each key is cut into [`chunk_counts`] chunks (one, i.e. the whole key, when there are at
/// least as many keys as shards): its costliest cells open the chunks, every further cell goes to
/// the chunk with the least cost so far (ties: the chunk with fewer cells, then the first). The
/// chunks (keys in grid order, a key's chunks in order) are then dealt to the shards by the
/// greedy longest-processing-time rule of [`partition`]: costliest first, equal costs in that
/// order, each to the shard with the least cost so far (ties: the lower shard).
pub fn deal(keys: &[Vec<f64>], count: usize) -> Vec<Vec<usize>> {
    let count = count.max(1);
    let chunks = chunk_counts(keys, count);
    let mut chunk_cost: Vec<f64> = Vec::new();
    let mut chunk_of: Vec<Vec<usize>> = Vec::with_capacity(keys.len());
    for (cells, &c) in keys.iter().zip(&chunks) {
        let base = chunk_cost.len();
        let local = if c <= 1 {
            vec![0; cells.len()]
        } else {
            lpt(cells, c, true)
        };
        chunk_cost.resize(base + c.max(1), 0.0);
        for (&l, &x) in local.iter().zip(cells) {
            chunk_cost[base + l] += x;
        }
        chunk_of.push(local.into_iter().map(|l| base + l).collect());
    }
    let shard_of = lpt(&chunk_cost, count, false);
    chunk_of
        .into_iter()
        .map(|v| v.into_iter().map(|c| shard_of[c]).collect())
        .collect()
}

/// The cells of every shard of one stage (indices into [`Plan::cells`], in grid order): `count`
/// disjoint lists that together hold every cell of the stage ([`deal`] over [`work_keys`]).
pub fn partition_stage(plan: &Plan, stage: Stage, count: usize) -> Vec<Vec<usize>> {
    let count = count.max(1);
    let cost = costs(plan);
    let keys = work_keys(plan, stage);
    let key_costs: Vec<Vec<f64>> = keys
        .iter()
        .map(|k| k.iter().map(|&i| cost[i]).collect())
        .collect();
    let mut shards: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (cells, shard_of) in keys.iter().zip(deal(&key_costs, count)) {
        for (&i, s) in cells.iter().zip(shard_of) {
            shards[s].push(i);
        }
    }
    for s in &mut shards {
        s.sort_unstable();
    }
    shards
}

/// The cells a run computes, in grid order: without a stage [`select`] (whole groups), with one
/// the shard's part of that stage ([`partition_stage`]; the whole stage for [`Shard::whole`]).
pub fn select_stage(plan: &Plan, shard: Shard, stage: Option<Stage>) -> Result<Vec<usize>, String> {
    match stage {
        None => Ok(select(plan, shard)),
        Some(stage) => {
            check_two_stages(plan)?;
            Ok(partition_stage(plan, stage, shard.count).swap_remove(shard.index - 1))
        }
    }
}

/// The phases of a cell's estimate that are its shared-work key's work spread over the key's
/// cells (the paper's step model: a (head, ground)'s knockdown trials and their run-up, divided
/// by the grid's vocabularies). A shard simulates them whole, once for each key it has a cell of.
pub const SHARED_PHASES: [&str; 2] = ["run_up", "knockdown"];

/// mj_step calls a shard of `cells` is expected to simulate: its cells' own phases, plus, for
/// every shared-work key it has a cell of, the [`SHARED_PHASES`] of all the key's cells in the
/// plan (the key's whole knockdown, simulated once by this shard). The cells of one machine
/// (the whole plan) thus cost the plan's steps.
pub fn shard_steps(plan: &Plan, cells: &[usize]) -> u64 {
    let shared = |c: &PlannedCell| -> u64 {
        c.estimate
            .phases
            .iter()
            .filter(|(p, _)| SHARED_PHASES.contains(p))
            .fold(0, |sum, (_, n)| sum.saturating_add(*n))
    };
    let mut key_shared: HashMap<&str, u64> = HashMap::new();
    for c in &plan.cells {
        if let Some(k) = &c.shared_work {
            let sum = key_shared.entry(k.as_str()).or_default();
            *sum = sum.saturating_add(shared(c));
        }
    }
    let mut touched: HashSet<&str> = HashSet::new();
    // Saturating: each phase is capped (at 2^50 steps), but thousands of cells of capped
    // phases would still overflow a plain sum.
    let mut steps: u64 = 0;
    for &i in cells {
        let c = &plan.cells[i];
        let own = match &c.shared_work {
            Some(k) => {
                let first = touched.insert(k.as_str());
                (c.estimate.steps().saturating_sub(shared(c))).saturating_add(if first {
                    key_shared[k.as_str()]
                } else {
                    0
                })
            }
            None => c.estimate.steps(),
        };
        steps = steps.saturating_add(own);
    }
    steps
}

/// A cluster of `cores` one-core shards, estimated from the plan (`runner check --cores`).
#[derive(Debug, Clone, PartialEq)]
pub struct ClusterEstimate {
    pub cores: usize,
    /// Two stages: [`shard_steps`] of each stage's costliest shard (stage 1, stage 2); the run
    /// takes their sum, stage 2 starting when stage 1 has finished.
    pub stage_steps: [u64; 2],
    /// Whole groups (the default mode): the costliest shard's [`shard_steps`].
    pub group_steps: u64,
    /// Every shard's [`shard_steps`] summed: what the cluster simulates in all, two stages and
    /// whole groups (against [`shard_steps`] of the whole plan on one machine).
    pub stage_total_steps: u64,
    pub group_total_steps: u64,
    /// The same with cells' simulated seconds (for computers without a step model): the
    /// costliest shards' sums.
    pub stage_sim_seconds: [f64; 2],
    pub group_sim_seconds: f64,
}

impl ClusterEstimate {
    pub fn new(plan: &Plan, cores: usize) -> ClusterEstimate {
        let cores = cores.max(1);
        let sim = |cells: &[usize]| -> f64 {
            cells
                .iter()
                .map(|&i| plan.cells[i].estimate.sim_seconds)
                .sum()
        };
        let max_u = |v: &[u64]| v.iter().copied().max().unwrap_or(0);
        let max_f = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        let mut stage_steps = [0; 2];
        let mut stage_sim_seconds = [0.0; 2];
        let mut stage_total_steps: u64 = 0;
        for (k, stage) in Stage::BOTH.into_iter().enumerate() {
            let parts = partition_stage(plan, stage, cores);
            let steps: Vec<u64> = parts.iter().map(|p| shard_steps(plan, p)).collect();
            stage_total_steps = steps
                .iter()
                .fold(stage_total_steps, |a, &n| a.saturating_add(n));
            stage_steps[k] = max_u(&steps);
            stage_sim_seconds[k] = max_f(&parts.iter().map(|p| sim(p)).collect::<Vec<_>>());
        }
        let parts = partition(plan, cores);
        let steps: Vec<u64> = parts.iter().map(|p| shard_steps(plan, p)).collect();
        ClusterEstimate {
            cores,
            stage_steps,
            group_steps: max_u(&steps),
            stage_total_steps,
            group_total_steps: steps.iter().fold(0, |a, &n| a.saturating_add(n)),
            stage_sim_seconds,
            group_sim_seconds: max_f(&parts.iter().map(|p| sim(p)).collect::<Vec<_>>()),
        }
    }

    /// The two-stage run's steps on its critical path: stage 1's costliest shard, then stage 2's.
    pub fn two_stage_steps(&self) -> u64 {
        self.stage_steps[0].saturating_add(self.stage_steps[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let map: BTreeMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| map.get(k).cloned()
    }

    /// 3,000 cells of eight capped phases (2^50 steps each) sum past u64::MAX: the estimates
    /// saturate instead of wrapping (release) or panicking (debug).
    #[test]
    fn step_sums_saturate_instead_of_overflowing() {
        use crate::experiment::{CellEstimate, CellId};
        use crate::robot::{Ground, Head};
        let capped = CellEstimate {
            phases: [("search", 1 << 50); 8],
            ..CellEstimate::default()
        };
        let cells = (0..3000)
            .map(|i| PlannedCell {
                id: CellId::new(format!("V{i}"), Head::Original, Ground::FLAT),
                seed: 0,
                prerequisite: None,
                estimate: capped,
                priority: 0.0,
                shared_work: (i % 2 == 0).then(|| format!("k{}", i % 10)),
            })
            .collect();
        let plan = Plan { cells };
        let all: Vec<usize> = (0..3000).collect();
        assert_eq!(shard_steps(&plan, &all), u64::MAX);
        let estimate = ClusterEstimate::new(&plan, 1);
        assert_eq!(estimate.group_total_steps, u64::MAX);
        assert_eq!(estimate.group_steps, u64::MAX);
        assert_eq!(estimate.two_stage_steps(), u64::MAX);
        // Far from the cap, the sum is exact: 10 cells, of which 5 share work.
        let few = Plan {
            cells: plan.cells[..10].to_vec(),
        };
        assert_eq!(shard_steps(&few, &all[..10]), 10 * 8 * (1 << 50));
    }

    #[test]
    fn shards_parse_and_bad_ones_are_refused() {
        assert_eq!("2/8".parse::<Shard>(), Ok(Shard { index: 2, count: 8 }));
        assert_eq!("1/1".parse::<Shard>(), Ok(Shard::whole()));
        for bad in [
            "0/3", "4/3", "1/0", "3", "a/b", "1/3/4", "-1/3", "", "1/100000",
        ] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert_eq!(Shard { index: 2, count: 8 }.to_string(), "2/8");
    }

    #[test]
    fn slurm_arrays_select_the_shard_from_their_first_task() {
        let from = |pairs: &[(&str, &str)]| Shard::from_env(env(pairs));
        assert_eq!(from(&[]), Ok(None));
        let zero_based = [
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
        ];
        assert_eq!(from(&zero_based), Ok(Some(Shard { index: 1, count: 4 })));
        let one_based = [
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ];
        assert_eq!(from(&one_based), Ok(Some(Shard { index: 4, count: 4 })));
        let stepped = [
            ("SLURM_ARRAY_TASK_ID", "14"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ];
        assert_eq!(from(&stepped), Ok(Some(Shard { index: 3, count: 3 })));
        // Slurm wins over a Kubernetes index.
        let both = [
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("JOB_COMPLETION_INDEX", "0"),
            (SHARD_COUNT_VAR, "5"),
        ];
        assert_eq!(from(&both), Ok(Some(Shard { index: 2, count: 2 })));
        for bad in [
            &[("SLURM_ARRAY_TASK_ID", "1")][..],
            &[
                ("SLURM_ARRAY_TASK_ID", "x"),
                ("SLURM_ARRAY_TASK_COUNT", "2"),
            ],
            &[
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
            ],
            &[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "2"),
            ],
            &[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
            ],
        ] {
            let e = from(bad).unwrap_err();
            assert!(e.contains("SLURM_ARRAY_TASK"), "{bad:?}: {e}");
        }
    }

    #[test]
    fn kubernetes_indexed_jobs_need_the_shard_count() {
        let from = |pairs: &[(&str, &str)]| Shard::from_env(env(pairs));
        assert_eq!(
            from(&[("JOB_COMPLETION_INDEX", "2"), (SHARD_COUNT_VAR, "3")]),
            Ok(Some(Shard { index: 3, count: 3 }))
        );
        let e = from(&[("JOB_COMPLETION_INDEX", "0")]).unwrap_err();
        assert!(e.contains(SHARD_COUNT_VAR), "{e}");
        let e = from(&[("JOB_COMPLETION_INDEX", "3"), (SHARD_COUNT_VAR, "3")]).unwrap_err();
        assert!(e.contains("does not exist"), "{e}");
    }

    /// (cell costs per key, shards) → each cell's shard (0-based), and the chunks per key.
    #[test]
    fn keys_are_dealt_whole_or_in_chunks_by_the_greedy_rule() {
        type Case = (
            &'static [&'static [f64]],
            usize,
            &'static [&'static [usize]],
            &'static [usize],
        );
        let cases: &[Case] = &[
            // One shard: everything on it.
            (&[&[1.0, 2.0], &[3.0]], 1, &[&[0, 0], &[0]], &[1, 1]),
            // At least as many keys as shards: whole keys, costliest first (8, 4, 3, 1), each
            // to the lightest shard: 8 on shard 0; 4, 3 and 1 on shard 1.
            (
                &[&[4.0, 4.0], &[3.0], &[2.0, 2.0], &[1.0]],
                2,
                &[&[0, 0], &[1], &[1, 1], &[1]],
                &[1, 1, 1, 1],
            ),
            // Equal costs: grid order, and equal loads go to the lower shard.
            (
                &[&[1.0], &[1.0], &[1.0]],
                2,
                &[&[0], &[1], &[0]],
                &[1, 1, 1],
            ),
            (&[&[2.0], &[2.0]], 2, &[&[0], &[1]], &[1, 1]),
            // More shards than keys: 5 chunks apportioned to the key costs 12, 4, 1 by the
            // highest averages: 12 gets a second (12/1 > 4/1) and a third (12/2 = 6 > 4).
            // Its four cells of 3: three open a chunk each, the fourth joins the first
            // (chunks 6, 3, 3). Chunks 6, 3, 3, 4, 1 go one to a shard, costliest first.
            (
                &[&[3.0, 3.0, 3.0, 3.0], &[2.0, 2.0], &[1.0]],
                5,
                &[&[0, 2, 3, 0], &[1, 1], &[4]],
                &[3, 1, 1],
            ),
            // A key is never cut into more chunks than it has cells: 3 chunks for 4 shards,
            // one shard empty.
            (&[&[5.0], &[1.0, 1.0]], 4, &[&[0], &[1, 2]], &[1, 2]),
            // Costs 4 : 3 : 2 for 8 shards: 3, 3 and 2 chunks (averages 1.33, 1, 1).
            (
                &[&[1.0, 1.0, 1.0, 1.0], &[1.0, 1.0, 1.0], &[1.0, 1.0]],
                8,
                &[&[0, 1, 2, 0], &[3, 4, 5], &[6, 7]],
                &[3, 3, 2],
            ),
            // Zero costs still give every chunk a cell (three chunks), but equal loads go to
            // the lower shard, as with whole groups.
            (&[&[0.0, 0.0, 0.0]], 3, &[&[0, 0, 0]], &[3]),
            (&[&[1.0, 0.0, 0.0]], 3, &[&[0, 1, 1]], &[3]),
        ];
        for &(keys, count, expected, chunks) in cases {
            let keys: Vec<Vec<f64>> = keys.iter().map(|k| k.to_vec()).collect();
            let expected: Vec<Vec<usize>> = expected.iter().map(|k| k.to_vec()).collect();
            assert_eq!(chunk_counts(&keys, count), chunks, "{keys:?}, {count}");
            assert_eq!(deal(&keys, count), expected, "{keys:?}, {count}");
        }
    }

    #[test]
    fn every_deal_keeps_a_key_on_as_many_shards_as_it_has_chunks() {
        // Key sizes 1 to 6 cells, costs varying by cell, for 1 to 30 shards.
        let keys: Vec<Vec<f64>> = (1..=6)
            .map(|n| (0..n).map(|j| 1.0 + ((n * 7 + j * 3) % 5) as f64).collect())
            .collect();
        let cells: usize = keys.iter().map(Vec::len).sum();
        for count in 1..=30 {
            let chunks = chunk_counts(&keys, count);
            assert_eq!(
                chunks.iter().sum::<usize>(),
                count.max(keys.len()).min(cells)
            );
            let shards = deal(&keys, count);
            for (k, s) in shards.iter().enumerate() {
                assert!(s.iter().all(|&x| x < count));
                let distinct: HashSet<usize> = s.iter().copied().collect();
                assert_eq!(distinct.len(), chunks[k], "key {k}, {count} shards: {s:?}");
            }
            if count >= keys.len() {
                // At most one chunk per shard: no shard holds cells of two keys.
                let used: HashSet<usize> = shards.iter().flatten().copied().collect();
                assert_eq!(used.len(), chunks.iter().sum::<usize>(), "{count}");
            }
        }
    }

    #[test]
    fn stages_number_one_and_two() {
        assert_eq!(Stage::from_number(1), Some(Stage::One));
        assert_eq!(Stage::from_number(2), Some(Stage::Two));
        assert_eq!(Stage::from_number(3), None);
        assert_eq!(Stage::Two.to_string(), "2");
    }
}
