//! Shards: the grid cut into N disjoint parts, one per machine of a cluster job (docs/cluster.md).
//!
//! A cell and the cells that need its record (a flat cell and its slope cells) form a *group*;
//! a shard is made of whole groups, so every prerequisite a shard's cell needs is computed by the
//! same shard. Groups are dealt out longest first (their summed estimates, ties in grid order),
//! each to the shard with the least work so far (ties: the lower shard): the greedy
//! longest-processing-time rule. The partition depends on the plan alone, so every machine of a
//! job computes the same one without talking to the others.

use std::fmt;
use std::str::FromStr;

use super::grid::Plan;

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
}
