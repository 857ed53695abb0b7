//! Shards (`--shard I/N`, Slurm array and Kubernetes indexed-job variables) and `runner merge`:
//! the partition is disjoint, covers the grid, keeps each flat cell with its slope cells, is
//! deterministic and balanced; shards run into separate folders and merged, or run concurrently
//! into one folder, give byte for byte the files of a single-machine run (docs/cluster.md).
//! Two stages (`--stage 1|2`): each stage's partition by shared work covers the stage once and
//! keeps each key on its chunks' shards; stage 2 without its prerequisites stops at once with a
//! message; stage-1 and stage-2 shards give byte for byte the single-machine run.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::common::{EXPERIMENT, assert_same_tree, tree, with_line, write_experiment};
use minidog::experiment::Experiment;
use minidog::experiment::plan::Plan;
use minidog::experiment::plan::shard::{self, Shard, Stage};
use minidog::experiment::schedule;
use minidog::experiment::schedule::fake::FakeCells;
use minidog::paper::PaperCells;

/// The fake computer: a short sleep so concurrent shards overlap, and a logged gait run so logs
/// are merged too.
const FAKE: &str = "sleep_ms=20,log_ticks=10";

fn runner(dir: &Path, args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_runner"));
    cmd.current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .env("RUNNER_FAKE_CELLS", FAKE);
    for var in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
        "RUNNER_SHARD_COUNT",
    ] {
        cmd.env_remove(var);
    }
    cmd
}

fn output(mut cmd: Command) -> (i32, String, String) {
    let Output {
        status,
        stdout,
        stderr,
    } = cmd.output().unwrap();
    (
        status.code().unwrap_or(-1),
        String::from_utf8_lossy(&stdout).into(),
        String::from_utf8_lossy(&stderr).into(),
    )
}

/// The test experiment (12 cells, 4 groups of a flat cell and two slopes) with logs on.
fn experiment(dir: &Path) -> PathBuf {
    write_experiment(
        dir,
        &EXPERIMENT.replace("logging: none", "logging: solutions"),
    )
}

fn run_ok(dir: &Path, args: &[&str]) -> String {
    let (code, stdout, stderr) = output(runner(dir, args));
    assert_eq!(code, 0, "{args:?}\n{stdout}\n{stderr}");
    stdout
}

/// The single-machine run the shards must reproduce.
fn single(dir: &Path) -> PathBuf {
    run_ok(dir, &["exp.yaml", "--quiet", "--out", "single"]);
    dir.join("single")
}

/// Runs `args` as all `tasks` tasks of a Slurm array (numbered from 1) at once, the way the
/// array selects its shard; returns each task's stdout, in task order, after checking it
/// succeeded.
fn slurm_array(dir: &Path, args: &[&str], tasks: usize) -> Vec<String> {
    let children: Vec<_> = (1..=tasks)
        .map(|i| {
            let mut cmd = runner(dir, args);
            cmd.env("SLURM_ARRAY_TASK_ID", i.to_string())
                .env("SLURM_ARRAY_TASK_MIN", "1")
                .env("SLURM_ARRAY_TASK_COUNT", tasks.to_string())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped());
            cmd.spawn().unwrap()
        })
        .collect();
    children
        .into_iter()
        .map(|child| {
            let o = child.wait_with_output().unwrap();
            let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
            assert!(
                o.status.success(),
                "{stdout}{}",
                String::from_utf8_lossy(&o.stderr)
            );
            stdout
        })
        .collect()
}

fn cell_files(dir: &Path) -> BTreeSet<String> {
    tree(dir)
        .into_keys()
        .filter(|k| k.starts_with("cells/"))
        .collect()
}

fn fake_plan(exp: &Experiment, spec: &str) -> Plan {
    schedule::plan(exp, &FakeCells::from_spec(spec).unwrap()).unwrap()
}

/// Checks the partition's invariants; returns each shard's estimated cost.
fn check_partition(plan: &Plan, count: usize) -> Vec<f64> {
    let parts = shard::partition(plan, count);
    assert_eq!(parts.len(), count);
    assert_eq!(parts, shard::partition(plan, count), "deterministic");
    let mut seen = vec![0; plan.cells.len()];
    for (k, part) in parts.iter().enumerate() {
        assert!(part.windows(2).all(|w| w[0] < w[1]), "grid order");
        assert_eq!(
            *part,
            shard::select(plan, Shard::new(k + 1, count).unwrap())
        );
        for &i in part {
            seen[i] += 1;
            if let Some(p) = plan.cells[i].prerequisite {
                assert!(
                    part.contains(&p),
                    "{} without its prerequisite",
                    plan.cells[i].id
                );
            }
        }
    }
    assert!(
        seen.iter().all(|&n| n == 1),
        "disjoint and complete: {seen:?}"
    );
    let cost = shard::costs(plan);
    parts
        .iter()
        .map(|p| p.iter().map(|&i| cost[i]).sum())
        .collect()
}

#[test]
fn the_full_grid_partition_is_disjoint_complete_and_balanced() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let exp = Experiment::load(&root.join("experiments/full_grid.yaml")).unwrap();
    let computer = PaperCells::new(&exp).unwrap();
    let plan = schedule::plan(&exp, &computer).unwrap();
    assert_eq!(plan.cells.len(), 162);
    let groups = shard::groups(&plan);
    assert_eq!(groups.len(), 18, "one group per (vocabulary, head)");
    assert!(groups.iter().all(|g| g.len() == 9));
    let cost = shard::costs(&plan);
    let total: f64 = cost.iter().sum();
    let mut group_costs: Vec<f64> = groups
        .iter()
        .map(|g| g.iter().map(|&i| cost[i]).sum())
        .collect();
    group_costs.sort_by(|a, b| b.total_cmp(a));
    for count in [1, 2, 3, 4, 5, 6, 8, 12, 16, 18, 30] {
        let loads = check_partition(&plan, count);
        let max = loads.iter().copied().fold(0.0, f64::max);
        // No partition into whole groups beats the mean, the costliest group or, with more
        // groups than shards, the two groups that must share a shard among the count + 1
        // costliest. Greedy LPT stays within 4/3 of the best partition; check it against this
        // lower bound of the best.
        let mean = total / count as f64;
        let pair = group_costs
            .get(count)
            .map_or(0.0, |&next| group_costs[count - 1] + next);
        let bound = mean.max(group_costs[0]).max(pair);
        let what = if bound == mean {
            "the mean"
        } else if bound == group_costs[0] {
            "the costliest group"
        } else {
            "two groups sharing a shard"
        };
        eprintln!(
            "{count:>2} shards: costliest shard {:.3} of the lower bound ({what}), {} empty",
            max / bound,
            loads.iter().filter(|&&l| l == 0.0).count()
        );
        assert!(max <= bound * 4.0 / 3.0 + 1e-9, "{count}: {loads:?}");
        if count <= 18 {
            assert!(loads.iter().all(|&l| l > 0.0), "{count}: an idle shard");
        }
    }
    // The balance is not an accident of the grid's order: cutting it into runs of whole groups
    // in grid order (the obvious alternative) is worse for 4 shards.
    let loads = check_partition(&plan, 4);
    let lpt = loads.iter().copied().fold(0.0, f64::max);
    let in_grid_order: Vec<f64> = groups
        .iter()
        .map(|g| g.iter().map(|&i| cost[i]).sum())
        .collect();
    let contiguous = in_grid_order
        .chunks(in_grid_order.len().div_ceil(4))
        .map(|c| c.iter().sum::<f64>())
        .fold(0.0, f64::max);
    assert!(lpt < contiguous, "LPT {lpt} vs contiguous {contiguous}");
}

#[test]
fn groups_follow_the_computers_prerequisites() {
    let dir = tempfile::tempdir().unwrap();
    let exp = Experiment::load(&write_experiment(dir.path(), EXPERIMENT)).unwrap();
    let with = fake_plan(&exp, "");
    assert_eq!(shard::groups(&with).len(), 4);
    check_partition(&with, 3);
    // Without prerequisites every cell is a group of its own, so 12 shards get one cell each.
    let without = fake_plan(&exp, "deps=0");
    assert_eq!(shard::groups(&without).len(), 12);
    let parts = shard::partition(&without, 12);
    assert!(parts.iter().all(|p| p.len() == 1), "{parts:?}");
    // More shards than groups: the extra shards are empty, the rest still cover the grid.
    let loads = check_partition(&with, 6);
    assert_eq!(loads.iter().filter(|&&l| l == 0.0).count(), 2);
}

#[test]
fn shards_in_separate_folders_merge_into_the_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    let single = single(d);
    let mut inputs = Vec::new();
    let mut seen = BTreeSet::new();
    for i in 1..=3 {
        let out = format!("part{i}");
        let shard = format!("{i}/3");
        let stdout = run_ok(
            d,
            &["exp.yaml", "--quiet", "--shard", &shard, "--out", &out],
        );
        assert!(stdout.contains(&format!("t, shard {i}/3: ")), "{stdout}");
        let files = cell_files(&d.join(&out));
        assert!(!files.is_empty(), "shard {i} has cells");
        assert!(files.is_disjoint(&seen), "shard {i} overlaps: {files:?}");
        seen.extend(files);
        // Its summary covers the grid; the other shards' cells are missing.
        let summary = std::fs::read_to_string(d.join(&out).join("summary.csv")).unwrap();
        assert_eq!(summary.lines().count(), 13, "{summary}");
        assert!(summary.contains(",missing,"), "{summary}");
        inputs.push(out);
    }
    assert_eq!(seen, cell_files(&single));

    let mut args = vec!["merge"];
    args.extend(inputs.iter().map(String::as_str));
    args.extend(["--out", "merged"]);
    let stdout = run_ok(d, &args);
    assert!(
        stdout.contains("t: 12 of 12 cells ok, 0 failed, 0 diverged, 0 missing"),
        "{stdout}"
    );
    assert!(
        tree(&single).keys().any(|k| k.starts_with("logs/")),
        "the comparison covers logs"
    );
    assert_same_tree(&single, &d.join("merged"));

    // Merging again, into one of the inputs, changes nothing and completes that input.
    run_ok(d, &args);
    assert_same_tree(&single, &d.join("merged"));
    let mut into_first = vec!["merge"];
    into_first.extend(inputs.iter().map(String::as_str));
    into_first.extend(["--out", "part1"]);
    run_ok(d, &into_first);
    assert_same_tree(&single, &d.join("part1"));
}

#[test]
fn concurrent_shards_in_one_folder_give_the_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    let single = single(d);
    // All three at once, selected the way a Slurm array (numbered from 1) selects them.
    let outputs = slurm_array(d, &["exp.yaml", "--quiet", "--out", "shared"], 3);
    for (i, stdout) in outputs.iter().enumerate() {
        assert!(stdout.contains(&format!("shard {}/3", i + 1)), "{stdout}");
    }
    // No merge needed: the last shard to finish wrote the summaries of the whole grid.
    assert_same_tree(&single, &d.join("shared"));
    // The report step of the Slurm job: merging the folder into itself changes nothing.
    let stdout = run_ok(d, &["merge", "shared", "--out", "shared"]);
    assert!(stdout.contains("0 missing (0 records copied"), "{stdout}");
    assert_same_tree(&single, &d.join("shared"));
}

#[test]
fn kubernetes_indexed_jobs_and_slurm_arrays_pick_the_same_shards_as_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    let by_flag = |i: usize| {
        let out = format!("flag{i}");
        run_ok(
            d,
            &[
                "exp.yaml",
                "--quiet",
                "--shard",
                &format!("{i}/2"),
                "--out",
                &out,
            ],
        );
        cell_files(&d.join(out))
    };
    let by_env = |i: usize, vars: &[(&str, String)]| {
        let out = format!("env{i}");
        let mut cmd = runner(d, &["exp.yaml", "--quiet", "--out", &out]);
        for (k, v) in vars {
            cmd.env(k, v);
        }
        let (code, stdout, stderr) = output(cmd);
        assert_eq!(code, 0, "{stdout}{stderr}");
        assert!(stdout.contains(&format!("shard {i}/2")), "{stdout}");
        let files = cell_files(&d.join(&out));
        std::fs::remove_dir_all(d.join(out)).unwrap();
        files
    };
    for i in 1..=2 {
        let expected = by_flag(i);
        let k8s = [
            ("JOB_COMPLETION_INDEX", (i - 1).to_string()),
            ("RUNNER_SHARD_COUNT", "2".to_owned()),
        ];
        assert_eq!(by_env(i, &k8s), expected);
        // A zero-based array with a step: --array=0-2:2.
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", (2 * (i - 1)).to_string()),
            ("SLURM_ARRAY_TASK_MIN", "0".to_owned()),
            ("SLURM_ARRAY_TASK_STEP", "2".to_owned()),
            ("SLURM_ARRAY_TASK_COUNT", "2".to_owned()),
        ];
        assert_eq!(by_env(i, &slurm), expected);
    }
    // The flag wins over the environment.
    let mut cmd = runner(
        d,
        &["exp.yaml", "--quiet", "--shard", "1/2", "--out", "both"],
    );
    cmd.env("SLURM_ARRAY_TASK_ID", "2")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .env("SLURM_ARRAY_TASK_MIN", "1");
    let (code, stdout, _) = output(cmd);
    assert_eq!(code, 0);
    assert!(stdout.contains("shard 1/2"), "{stdout}");
    assert_eq!(cell_files(&d.join("both")), by_flag(1));
}

#[test]
fn bad_shards_exit_2_and_say_why() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    // (arguments, environment, what the error says)
    type Case<'a> = (Vec<&'a str>, Vec<(&'a str, &'a str)>, &'a str);
    let cases: Vec<Case> = vec![
        (vec!["--shard", "4/3"], vec![], "does not exist"),
        (vec!["--shard", "0/3"], vec![], "does not exist"),
        (vec!["--shard", "two"], vec![], "not a shard"),
        (
            vec![],
            vec![("SLURM_ARRAY_TASK_ID", "3")],
            "SLURM_ARRAY_TASK_COUNT is not",
        ),
        (
            vec![],
            vec![
                ("SLURM_ARRAY_TASK_ID", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
            ],
            "not in the array",
        ),
        (
            vec![],
            vec![("JOB_COMPLETION_INDEX", "0")],
            "RUNNER_SHARD_COUNT",
        ),
        // Set but empty (a job script's unset variable): refused, not the whole grid.
        (
            vec![],
            vec![("SLURM_ARRAY_TASK_ID", "")],
            "is not a whole number",
        ),
        (
            vec![],
            vec![("JOB_COMPLETION_INDEX", ""), ("RUNNER_SHARD_COUNT", "3")],
            "is not a whole number",
        ),
        (
            vec![],
            vec![("JOB_COMPLETION_INDEX", "1"), ("RUNNER_SHARD_COUNT", "x")],
            "not a whole number",
        ),
        (vec!["--shard", "1/2", "--fresh"], vec![], "--fresh"),
    ];
    for (args, vars, expect) in cases {
        let mut all = vec!["exp.yaml", "--quiet", "--out", "bad"];
        all.extend(&args);
        let mut cmd = runner(d, &all);
        for (k, v) in &vars {
            cmd.env(k, v);
        }
        let (code, stdout, stderr) = output(cmd);
        assert_eq!(code, 2, "{args:?} {vars:?}: {stdout}{stderr}");
        assert!(stderr.contains(expect), "{args:?} {vars:?}: {stderr}");
        assert!(
            !d.join("bad").join("cells").exists() || cell_files(&d.join("bad")).is_empty(),
            "nothing computed"
        );
    }
}

/// An edited record with the digest a run that computed it would have given it (merge refuses
/// a record whose digest does not match).
fn sealed(record: &serde_json::Value) -> String {
    let record: minidog::experiment::CellRecord = serde_json::from_value(record.clone()).unwrap();
    serde_json::to_string_pretty(&record.sealed()).unwrap()
}

#[test]
fn merge_refuses_other_configurations_and_conflicts_and_lists_missing_cells() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    run_ok(d, &["exp.yaml", "--quiet", "--shard", "1/2", "--out", "a"]);
    run_ok(d, &["exp.yaml", "--quiet", "--shard", "2/2", "--out", "b"]);
    // Another seed is another configuration.
    std::fs::write(
        d.join("other.yaml"),
        with_line(2, "seed: 4").replace("logging: none", "logging: solutions"),
    )
    .unwrap();
    run_ok(
        d,
        &["other.yaml", "--quiet", "--shard", "2/2", "--out", "c"],
    );

    let (code, _, stderr) = output(runner(d, &["merge", "a", "c", "--out", "m1"]));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("different configurations"), "{stderr}");
    assert!(!d.join("m1").exists(), "nothing written");

    // Only one shard: the merge completes, lists what is missing and exits 1.
    let (code, stdout, stderr) = output(runner(d, &["merge", "a", "--out", "m2"]));
    assert_eq!(code, 1, "{stdout}{stderr}");
    let missing: Vec<String> = cell_files(&d.join("b"))
        .iter()
        .map(|f| {
            f.trim_start_matches("cells/")
                .trim_end_matches(".json")
                .to_owned()
        })
        .collect();
    assert!(!missing.is_empty());
    for key in &missing {
        assert!(stdout.contains(key.as_str()), "{key} not listed: {stdout}");
    }
    assert!(
        stdout.contains(&format!("{} missing", missing.len())),
        "{stdout}"
    );

    // The same cell with different contents in two folders is a conflict naming both files.
    let file = cell_files(&d.join("a")).into_iter().next().unwrap();
    std::fs::create_dir_all(d.join("x/cells")).unwrap();
    std::fs::copy(d.join("a/experiment.json"), d.join("x/experiment.json")).unwrap();
    let text = std::fs::read_to_string(d.join("a").join(&file)).unwrap();
    let mut record: serde_json::Value = serde_json::from_str(&text).unwrap();
    record["result"]["n"] = 100_000.into();
    std::fs::write(d.join("x").join(&file), sealed(&record)).unwrap();
    let before = tree(&d.join("m2"));
    let (code, _, stderr) = output(runner(d, &["merge", "a", "b", "x", "--out", "m2"]));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("conflicting results"), "{stderr}");
    assert!(
        // m2 holds a's copy already, so its copy stands for a's.
        stderr.contains(&format!("m2/{file}")) && stderr.contains(&format!("x/{file}")),
        "{stderr}"
    );
    assert_eq!(
        tree(&d.join("m2")),
        before,
        "a refused merge writes nothing"
    );

    // A failed record gives way to a final one of the same cell.
    record["status"] = "failed".into();
    record["reason"] = "injected".into();
    std::fs::write(d.join("x").join(&file), sealed(&record)).unwrap();
    let (code, stdout, stderr) = output(runner(d, &["merge", "x", "a", "b", "--out", "m3"]));
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert_eq!(
        std::fs::read(d.join("m3").join(&file)).unwrap(),
        std::fs::read(d.join("a").join(&file)).unwrap()
    );

    // Not a results folder.
    std::fs::create_dir_all(d.join("empty")).unwrap();
    let (code, _, stderr) = output(runner(d, &["merge", "empty", "--out", "m4"]));
    assert_eq!(code, 2);
    assert!(stderr.contains("not a results folder"), "{stderr}");
}

#[test]
fn a_folder_in_use_refuses_overlapping_runs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    // A slow run of shard 1/2 holds the folder while the others try.
    let mut cmd = runner(
        d,
        &["exp.yaml", "--quiet", "--shard", "1/2", "--out", "busy"],
    );
    cmd.env("RUNNER_FAKE_CELLS", "sleep_ms=400")
        .stdout(Stdio::null());
    let mut slow = cmd.spawn().unwrap();
    let started = std::time::Instant::now();
    while !d.join("busy/experiment.json").exists() {
        assert!(started.elapsed().as_secs() < 30, "the shard never started");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    for (args, expect) in [
        (vec!["--shard", "1/2"], "another run of shard 1/2"),
        (vec!["--shard", "1/3"], "2-way partition"),
        (vec![], "in use by another runner"),
    ] {
        let mut all = vec!["exp.yaml", "--quiet", "--out", "busy"];
        all.extend(&args);
        let (code, _, stderr) = output(runner(d, &all));
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
    }
    let (code, _, stderr) = output(runner(d, &["merge", "busy", "--out", "busy"]));
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("in use"), "{stderr}");
    assert!(slow.wait().unwrap().success());
}

/// Checks a two-stage partition's invariants for `count` shards: each stage's shards are
/// disjoint, in grid order, deterministic, what `select_stage` gives, and together hold exactly
/// the stage's cells; every shared-work key is on as many shards as [`shard::chunk_counts`]
/// cuts it into (one when there are at least as many keys as shards). Returns per stage the
/// costliest shard's cost over the mean.
fn check_two_stages(plan: &Plan, count: usize) -> [f64; 2] {
    let cost = shard::costs(plan);
    let mut imbalance = [0.0; 2];
    for (k, stage) in Stage::BOTH.into_iter().enumerate() {
        let parts = shard::partition_stage(plan, stage, count);
        assert_eq!(parts.len(), count);
        assert_eq!(parts, shard::partition_stage(plan, stage, count));
        let mut seen = vec![0; plan.cells.len()];
        for (s, part) in parts.iter().enumerate() {
            assert!(part.windows(2).all(|w| w[0] < w[1]), "grid order");
            let shard = Shard::new(s + 1, count).unwrap();
            assert_eq!(
                *part,
                shard::select_stage(plan, shard, Some(stage)).unwrap()
            );
            for &i in part {
                seen[i] += 1;
            }
        }
        for (i, c) in plan.cells.iter().enumerate() {
            let expected = usize::from(stage.contains(c));
            assert_eq!(seen[i], expected, "stage {stage}, {count} shards: {}", c.id);
        }
        let keys = shard::work_keys(plan, stage);
        let key_costs: Vec<Vec<f64>> = keys
            .iter()
            .map(|k| k.iter().map(|&i| cost[i]).collect())
            .collect();
        let chunks = shard::chunk_counts(&key_costs, count);
        for (key, &c) in keys.iter().zip(&chunks) {
            let on: BTreeSet<usize> = key
                .iter()
                .map(|i| parts.iter().position(|p| p.contains(i)).unwrap())
                .collect();
            assert_eq!(on.len(), c, "stage {stage}, {count} shards: {key:?}");
            if keys.len() >= count {
                assert_eq!(c, 1);
            }
        }
        let loads: Vec<f64> = parts
            .iter()
            .map(|p| p.iter().map(|&i| cost[i]).sum())
            .collect();
        let total: f64 = loads.iter().sum();
        if total > 0.0 {
            imbalance[k] = loads.iter().copied().fold(0.0, f64::max) / (total / count as f64);
        }
    }
    imbalance
}

#[test]
fn two_stage_partitions_cover_each_stage_once_and_keep_keys_together() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (file, cells, keys) in [
        ("experiments/full_grid.yaml", 162, [3, 24]),
        ("experiments/ensemble.yaml", 8262, [3, 24]),
    ] {
        let exp = Experiment::load(&root.join(file)).unwrap();
        let plan = schedule::plan(&exp, &PaperCells::new(&exp).unwrap()).unwrap();
        assert_eq!(plan.cells.len(), cells);
        shard::check_two_stages(&plan).unwrap();
        for (stage, n) in Stage::BOTH.into_iter().zip(keys) {
            assert_eq!(shard::work_keys(&plan, stage).len(), n, "{file}");
        }
        let cost = shard::costs(&plan);
        for stage in Stage::BOTH {
            let keys: Vec<Vec<f64>> = shard::work_keys(&plan, stage)
                .iter()
                .map(|k| k.iter().map(|&i| cost[i]).collect())
                .collect();
            eprintln!(
                "{file}: stage {stage}: chunks per key for 64 shards: {:?}",
                shard::chunk_counts(&keys, 64)
            );
        }
        eprintln!("{file}: costliest shard / mean load, stage 1 and stage 2:");
        for count in [1, 2, 3, 4, 6, 8, 16, 24, 32, 64, 100, 256] {
            let [one, two] = check_two_stages(&plan, count);
            eprintln!("  {count:>3} shards: {one:.3} {two:.3}");
            if count == 1 {
                assert_eq!([one, two], [1.0, 1.0]);
            }
        }
    }
    // The fake computer shares nothing: every cell is a key of its own.
    let dir = tempfile::tempdir().unwrap();
    let exp = Experiment::load(&write_experiment(dir.path(), EXPERIMENT)).unwrap();
    let plan = fake_plan(&exp, "");
    assert_eq!(shard::work_keys(&plan, Stage::One).len(), 4);
    assert_eq!(shard::work_keys(&plan, Stage::Two).len(), 8);
    for count in 1..=10 {
        check_two_stages(&plan, count);
    }
    // Without prerequisites, stage 1 is the whole grid and stage 2 empty.
    let plan = fake_plan(&exp, "deps=0");
    assert_eq!(shard::partition_stage(&plan, Stage::One, 1)[0].len(), 12);
    assert!(
        shard::partition_stage(&plan, Stage::Two, 3)
            .iter()
            .all(Vec::is_empty)
    );
}

/// Runs `cmd` to the end, failing the test if it takes longer than a minute (a hang).
fn output_within_a_minute(mut cmd: Command) -> (i32, String, String) {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed().as_secs() > 60 {
            child.kill().unwrap();
            panic!("still running after 60 s: it waits for something that never comes");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let o = child.wait_with_output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

#[test]
fn stage_2_without_its_prerequisites_stops_at_once_and_says_what_to_do() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    let flat = [
        "V1_original_flat",
        "V1_round_flat",
        "V2_original_flat",
        "V2_round_flat",
    ];
    for args in [
        &["--stage", "2"][..],
        &["--stage", "2", "--shard", "1/2"],
        &["--stage", "2", "--shard", "3/3"],
    ] {
        let mut all = vec!["exp.yaml", "--quiet", "--out", "empty"];
        all.extend(args);
        let (code, stdout, stderr) = output_within_a_minute(runner(d, &all));
        assert_eq!(code, 2, "{args:?}: {stdout}{stderr}");
        assert!(
            stderr.contains("run stage 1 first (runner exp.yaml --stage 1 --out empty"),
            "{args:?}: {stderr}"
        );
        assert!(stderr.contains("missing"), "{stderr}");
        assert!(cell_files(&d.join("empty")).is_empty(), "nothing computed");
    }
    // Each prerequisite a shard needs is named (shard 1/1 needs all four flat cells).
    let (_, _, stderr) = output_within_a_minute(runner(
        d,
        &["exp.yaml", "--quiet", "--out", "empty", "--stage", "2"],
    ));
    for key in flat {
        assert!(
            stderr.contains(&format!("  {key}: missing")),
            "{key}: {stderr}"
        );
    }
    assert!(
        stderr.contains("stage 2 replays the records of 4 prerequisite cells"),
        "{stderr}"
    );

    // A failed flat cell is not a prerequisite either: stage 1 reports it (exit 1), stage 2
    // names it with its reason.
    let mut cmd = runner(
        d,
        &["exp.yaml", "--quiet", "--out", "failed", "--stage", "1"],
    );
    cmd.env("RUNNER_FAKE_CELLS", "fail=V2_round_flat");
    let (code, stdout, _) = output(cmd);
    assert_eq!(code, 1, "{stdout}");
    assert_eq!(
        cell_files(&d.join("failed")).len(),
        4,
        "stage 1: the flat cells only"
    );
    let (code, _, stderr) = output_within_a_minute(runner(
        d,
        &["exp.yaml", "--quiet", "--out", "failed", "--stage", "2"],
    ));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("V2_round_flat: failed (injected failure)"),
        "{stderr}"
    );
    assert!(
        !stderr.contains("V1_original_flat"),
        "only what is absent: {stderr}"
    );
    assert_eq!(cell_files(&d.join("failed")).len(), 4, "nothing computed");
    // Stage 1 again recomputes the failed cell; then stage 2 runs.
    run_ok(
        d,
        &["exp.yaml", "--quiet", "--out", "failed", "--stage", "1"],
    );
    let stdout = run_ok(
        d,
        &["exp.yaml", "--quiet", "--out", "failed", "--stage", "2"],
    );
    assert!(stdout.contains("t, stage 2: 8 of 8 cells ok"), "{stdout}");

    // Bad stages are refused by the argument parser, and --fresh would discard stage 1.
    for (args, expect) in [
        (
            &["--stage", "3"][..],
            "invalid value '3' for '--stage <1|2>'",
        ),
        (
            &["--stage", "0"],
            "valid: 1 (the cells with no prerequisite",
        ),
        (&["--stage", "x"], "invalid value 'x'"),
        (
            &["--stage", "2", "--fresh"],
            "--fresh cannot be combined with --stage 2",
        ),
    ] {
        let mut all = vec!["exp.yaml", "--quiet", "--out", "failed"];
        all.extend(args);
        let (code, _, stderr) = output(runner(d, &all));
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
    }
    let (code, _, stderr) = output(runner(d, &["check", "exp.yaml", "--stage", "5"]));
    assert_eq!(code, 2);
    assert!(
        stderr.contains("invalid value '5' for '--stage <1|2>'"),
        "{stderr}"
    );
}

#[test]
fn two_stage_shards_give_the_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    let single = single(d);
    // Stage 1 as two shards one after the other, stage 2 as three at once, selected the way a
    // Slurm array selects them, all into one folder.
    let mut seen = BTreeSet::new();
    for i in 1..=2 {
        let shard = format!("{i}/2");
        let stdout = run_ok(
            d,
            &[
                "exp.yaml", "--quiet", "--shard", &shard, "--stage", "1", "--out", "two",
            ],
        );
        assert!(
            stdout.contains(&format!("t, shard {i}/2, stage 1: 2 of 2")),
            "{stdout}"
        );
    }
    let files = cell_files(&d.join("two"));
    assert_eq!(files.len(), 4);
    assert!(files.iter().all(|f| f.ends_with("_flat.json")), "{files:?}");
    seen.extend(files);
    let outputs = slurm_array(
        d,
        &["exp.yaml", "--quiet", "--stage", "2", "--out", "two"],
        3,
    );
    for (i, stdout) in outputs.iter().enumerate() {
        assert!(
            stdout.contains(&format!("shard {}/3, stage 2", i + 1)),
            "{stdout}"
        );
    }
    assert_same_tree(&single, &d.join("two"));
    // Each run kept its own timings.
    for name in [
        "run_stage_1_shard_1_of_2.json",
        "run_stage_1_shard_2_of_2.json",
        "run_stage_2_shard_1_of_3.json",
    ] {
        assert!(d.join("two/timings").join(name).is_file(), "{name}");
    }

    // On one machine, stage 1 then stage 2 (no shard) gives the same files too; stage 1's
    // summary lists the slope cells as missing.
    let stdout = run_ok(
        d,
        &["exp.yaml", "--quiet", "--stage", "1", "--out", "staged"],
    );
    assert!(stdout.contains("t, stage 1: 4 of 4 cells ok"), "{stdout}");
    let summary = std::fs::read_to_string(d.join("staged/summary.csv")).unwrap();
    assert_eq!(summary.matches(",missing,").count(), 8, "{summary}");
    run_ok(
        d,
        &["exp.yaml", "--quiet", "--stage", "2", "--out", "staged"],
    );
    assert_same_tree(&single, &d.join("staged"));
    // Run again, each stage finds its cells done.
    let stdout = run_ok(
        d,
        &["exp.yaml", "--quiet", "--stage", "2", "--out", "staged"],
    );
    assert!(
        stdout.contains("8 kept from earlier runs, 0 computed now"),
        "{stdout}"
    );

    // `check` lists a stage shard's cells and estimates clusters.
    let stdout = run_ok(
        d,
        &[
            "check", "exp.yaml", "--shard", "2/3", "--stage", "2", "--cores", "2,4", "--cores", "8",
        ],
    );
    let parts = {
        let exp = Experiment::load(&d.join("exp.yaml")).unwrap();
        shard::partition_stage(&fake_plan(&exp, FAKE), Stage::Two, 3)
    };
    assert!(
        stdout.contains(&format!(
            "shard        2/3 of stage 2: {} cells",
            parts[1].len()
        )),
        "{stdout}"
    );
    for cores in [2, 4, 8] {
        assert!(
            stdout.contains(&format!("cluster      {cores} cores: about")),
            "{stdout}"
        );
    }
}

#[test]
fn an_interrupted_stage_2_shard_prints_a_resume_command_with_its_stage() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    experiment(d);
    run_ok(d, &["exp.yaml", "--quiet", "--stage", "1", "--out", "o"]);
    let mut cmd = runner(
        d,
        &[
            "exp.yaml", "--quiet", "--shard", "1/2", "--stage", "2", "--out", "o",
        ],
    );
    cmd.env("RUNNER_FAKE_CELLS", "sleep_ms=300")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let child = cmd.spawn().unwrap();
    let started = std::time::Instant::now();
    // Names only (temporary files start with a dot): a record being written is not read.
    let stored = || {
        std::fs::read_dir(d.join("o/cells"))
            .unwrap()
            .filter(|e| {
                let name = e.as_ref().unwrap().file_name();
                let name = name.to_string_lossy();
                !name.starts_with('.') && name.ends_with(".json")
            })
            .count()
    };
    while stored() < 5 {
        assert!(started.elapsed().as_secs() < 60, "no stage-2 cell finished");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("resume with: runner exp.yaml --shard 1/2 --stage 2 --out o"),
        "{stderr}"
    );
}
