//! The scheduler, store and resume, with the fake cell computer: bitwise-identical results for
//! any worker count, completion order and interruption; failures isolated; configs guarded.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use crate::common::{EXPERIMENT, assert_same_tree, with_line, write_experiment};
use minidog::experiment::config::Experiment;
use minidog::experiment::plan;
use minidog::experiment::schedule::fake::FakeCells;
use minidog::experiment::schedule::{self, RunOptions, RunReport};
use minidog::experiment::{CellId, CellRecord, Status, cell_seed};
use minidog::robot::{Ground, Head};

fn experiment(dir: &Path, text: &str) -> Experiment {
    Experiment::load(&write_experiment(dir, text)).unwrap()
}

fn fake(spec: &str) -> FakeCells {
    FakeCells::from_spec(spec).unwrap()
}

fn run(exp: &Experiment, cells: &FakeCells, out: &Path, jobs: usize) -> RunReport {
    schedule::run(exp, cells, &RunOptions::new(out, jobs)).unwrap()
}

fn record(out: &Path, key: &str) -> CellRecord {
    serde_json::from_slice(&std::fs::read(out.join(format!("cells/{key}.json"))).unwrap()).unwrap()
}

#[test]
fn results_are_identical_for_any_jobs_and_completion_order() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    let outs: Vec<_> = ["j1", "j2", "j2rev", "j3"]
        .iter()
        .map(|n| dir.path().join(n))
        .collect();
    for (out, (spec, jobs)) in outs.iter().zip([
        ("sleep_ms=3", 1),
        ("sleep_ms=3", 2),
        ("sleep_ms=3,reverse=1", 2),
        ("sleep_ms=1", 3),
    ]) {
        let report = run(&exp, &fake(spec), out, jobs);
        assert_eq!((report.ok, report.computed, report.missing), (12, 12, 0));
    }
    for out in &outs[1..] {
        assert_same_tree(&outs[0], out);
    }
    // Slope cells received their flat cell's stored record.
    for v in ["V1", "V2"] {
        for h in ["original", "round"] {
            let flat = record(&outs[0], &format!("{v}_{h}_flat"));
            for g in ["up22", "left30"] {
                let slope = record(&outs[0], &format!("{v}_{h}_{g}"));
                let want = flat.result["a"].as_f64().unwrap() + slope.result["a"].as_f64().unwrap();
                assert_eq!(slope.result["from_flat"].as_f64().unwrap(), want);
            }
            assert!(flat.result["from_flat"].is_null());
        }
    }
}

#[test]
fn in_blocks_a_later_block_waits_while_an_earlier_cell_is_ready_and_results_do_not_change() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    let plain = dir.path().join("plain");
    run(&exp, &fake("sleep_ms=2"), &plain, 2);
    for jobs in [1, 2] {
        let cells = fake("sleep_ms=2,reverse=1");
        let out = dir.path().join(format!("blocks{jobs}"));
        let mut opts = RunOptions::new(&out, jobs);
        opts.blocks = Some(1);
        let report = schedule::run(&exp, &cells, &opts).unwrap();
        assert_eq!(report.ok, 12);
        let started = cells.started.lock().unwrap().clone();
        if jobs == 1 {
            // One worker: V1's slope cells are ready once its flat cells are done, so every V1
            // cell goes before any of V2 (without blocks, V2's flat cells, of higher priority
            // than any slope cell, would go before V1's slopes).
            let first_v2 = started.iter().position(|k| k.starts_with("V2_")).unwrap();
            let last_v1 = started.iter().rposition(|k| k.starts_with("V1_")).unwrap();
            assert!(last_v1 < first_v2, "{started:?}");
        }
        // With more workers a V2 cell may start while V1's slopes wait for their flat cell;
        // the results are the same either way.
        assert_same_tree(&plain, &out);
    }
}

#[test]
fn slope_cells_start_after_their_flat_cell_and_flat_cells_go_first() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    for jobs in [1, 2] {
        let cells = fake("sleep_ms=2");
        run(&exp, &cells, &dir.path().join(format!("o{jobs}")), jobs);
        let started = cells.started.lock().unwrap().clone();
        assert_eq!(started.len(), 12);
        for (i, key) in started.iter().enumerate() {
            if !key.ends_with("_flat") {
                let flat = key.rsplit_once('_').unwrap().0.to_owned() + "_flat";
                let f = started.iter().position(|k| *k == flat).unwrap();
                assert!(f < i, "{key} started before {flat}: {started:?}");
            }
        }
        if jobs == 1 {
            // One worker: each cell started is the ready cell of highest priority (own cost
            // plus its costliest dependent), ties in grid order.
            let plan = schedule::plan(&exp, &cells).unwrap();
            let index = |key: &str| plan.cells.iter().position(|c| c.id.key() == key).unwrap();
            for (n, key) in started.iter().enumerate() {
                let done: Vec<usize> = started[..n].iter().map(|k| index(k)).collect();
                let ready = (0..plan.cells.len()).filter(|i| {
                    !done.contains(i)
                        && plan.cells[*i]
                            .prerequisite
                            .is_none_or(|p| done.contains(&p))
                });
                let best = ready
                    .max_by(|&a, &b| {
                        let (pa, pb) = (plan.cells[a].priority, plan.cells[b].priority);
                        pa.total_cmp(&pb).then(b.cmp(&a))
                    })
                    .unwrap();
                assert_eq!(plan.cells[best].id.key(), *key, "start {n}: {started:?}");
            }
            assert!(started[0].ends_with("_flat"));
        }
    }
}

#[test]
fn costliest_cells_go_first_when_independent() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    let cells = fake("sleep_ms=1,deps=0");
    run(&exp, &cells, &dir.path().join("o"), 1);
    let started = cells.started.lock().unwrap().clone();
    let cost = |key: &String| {
        let id = plan::cells(&exp)
            .into_iter()
            .find(|c| c.key() == *key)
            .unwrap();
        cell_seed(0, &id) % 3
    };
    let costs: Vec<u64> = started.iter().map(cost).collect();
    assert!(
        costs.windows(2).all(|w| w[0] >= w[1]),
        "{started:?} {costs:?}"
    );
}

#[test]
fn failures_stay_in_their_cells_and_are_redone_on_resume() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    let reference = dir.path().join("reference");
    run(&exp, &fake(""), &reference, 2);
    let out = dir.path().join("out");
    let report = run(
        &exp,
        &fake("fail=V1_original_flat,diverge=V2_round_up22,panic=V2_original_left30"),
        &out,
        2,
    );
    let problems: Vec<(String, Status, String)> = report
        .problems
        .iter()
        .map(|p| (p.cell.key(), p.status, p.reason.clone()))
        .collect();
    let expected = [
        ("V1_original_flat", Status::Failed, "injected failure"),
        (
            "V1_original_up22",
            Status::Failed,
            "prerequisite V1_original_flat failed: injected failure",
        ),
        (
            "V1_original_left30",
            Status::Failed,
            "prerequisite V1_original_flat failed",
        ),
        (
            "V2_original_left30",
            Status::Failed,
            "panicked: injected panic in V2_original_left30",
        ),
        ("V2_round_up22", Status::Diverged, "injected divergence"),
    ];
    assert_eq!(problems.len(), expected.len(), "{problems:?}");
    for ((key, status, reason), (k, s, r)) in problems.iter().zip(expected) {
        assert_eq!((key.as_str(), *status), (k, s));
        assert!(reason.starts_with(r), "{key}: {reason}");
    }
    assert_eq!((report.ok, report.failed(), report.missing), (7, 4, 0));
    assert!(
        report.problems[0]
            .file
            .ends_with("cells/V1_original_flat.json")
    );
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(
        summary.contains("V1,original,flat,failed,injected failure,cells/V1_original_flat.json")
    );
    // Once the failures are gone, a re-run redoes exactly the four failed cells; the diverged
    // cell stands (divergence is a deterministic result).
    let again = run(&exp, &fake(""), &out, 2);
    assert_eq!((again.reused, again.computed), (8, 4));
    assert_eq!(record(&out, "V2_round_up22").status, Status::Diverged);
    std::fs::copy(
        reference.join("cells/V2_round_up22.json"),
        out.join("cells/V2_round_up22.json"),
    )
    .unwrap();
    run(&exp, &fake(""), &out, 1);
    assert_same_tree(&reference, &out);
}

#[test]
fn resume_redoes_only_missing_damaged_or_foreign_cells() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    let reference = dir.path().join("reference");
    run(&exp, &fake(""), &reference, 2);
    let out = dir.path().join("out");
    run(&exp, &fake(""), &out, 2);
    let cells = out.join("cells");
    std::fs::remove_file(cells.join("V1_round_flat.json")).unwrap();
    let damaged = cells.join("V2_original_up22.json");
    let bytes = std::fs::read(&damaged).unwrap();
    std::fs::write(&damaged, &bytes[..bytes.len() / 2]).unwrap();
    let foreign = cells.join("V2_round_left30.json");
    let text = std::fs::read_to_string(&foreign).unwrap();
    let hash = record(&out, "V2_round_left30").config_hash;
    std::fs::write(&foreign, text.replace(&hash, &"0".repeat(64))).unwrap();
    // Leftovers of a killed run: a temp record and an unfinished log.
    std::fs::write(cells.join(".V1_original_flat.json.tmp-1-1"), "{").unwrap();
    std::fs::create_dir_all(out.join("logs")).unwrap();
    std::fs::write(out.join("logs/V1_original_flat.mcap.partial"), "x").unwrap();
    std::fs::remove_file(out.join("summary.csv")).unwrap();
    let report = run(&exp, &fake(""), &out, 2);
    // The deleted flat cell's slope cells stand: their stored input is the same record.
    assert_eq!((report.reused, report.computed), (9, 3));
    assert_same_tree(&reference, &out);
}

#[test]
fn another_configuration_is_refused_unless_fresh() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    let out = dir.path().join("out");
    run(&exp, &fake(""), &out, 2);
    let other = experiment(dir.path(), &with_line(2, "seed: 4"));
    let err = schedule::run(&other, &fake(""), &RunOptions::new(&out, 2))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("another configuration") && err.contains("--fresh") && err.contains("--out"),
        "{err}"
    );
    let mut opts = RunOptions::new(&out, 2);
    opts.fresh = true;
    let report = schedule::run(&other, &fake(""), &opts).unwrap();
    assert_eq!((report.reused, report.computed), (0, 12));
    // A folder that is not a results folder is never written into.
    let foreign = dir.path().join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    let err = schedule::run(&exp, &fake(""), &RunOptions::new(&foreign, 1))
        .unwrap_err()
        .to_string();
    assert!(err.contains("not a results folder"), "{err}");
}

#[test]
fn a_cancelled_run_keeps_only_complete_cells_and_resumes_to_the_same_results() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), &with_line(14, "logging: solutions"));
    let spec = "sleep_ms=20,log_ticks=5";
    let reference = dir.path().join("reference");
    run(&exp, &fake(spec), &reference, 2);
    let out = dir.path().join("out");
    let mut opts = RunOptions::new(&out, 2);
    let cancel = Arc::new(AtomicBool::new(false));
    opts.cancel = cancel.clone();
    // Ctrl-C once three cells are stored.
    let cells_dir = out.join("cells");
    let setter = std::thread::spawn(move || {
        let stored = || {
            std::fs::read_dir(&cells_dir).map_or(0, |d| {
                d.filter(|e| {
                    e.as_ref()
                        .unwrap()
                        .file_name()
                        .to_string_lossy()
                        .ends_with(".json")
                })
                .count()
            })
        };
        while stored() < 3 {
            std::thread::sleep(Duration::from_millis(2));
        }
        cancel.store(true, Ordering::Relaxed);
    });
    let report = schedule::run(&exp, &fake(spec), &opts).unwrap();
    setter.join().unwrap();
    assert!(
        report.interrupted && report.missing > 0 && report.missing < 12,
        "{report:?}"
    );
    let logs: Vec<String> = std::fs::read_dir(out.join("logs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(logs.iter().all(|n| n.ends_with(".mcap")), "{logs:?}");
    assert_eq!(logs.len(), 12 - report.missing);
    let rest = run(&exp, &fake(spec), &out, 1);
    assert_eq!(rest.computed, report.missing);
    assert_same_tree(&reference, &out);
}

#[test]
fn logging_levels_decide_which_logs_exist() {
    let dir = tempfile::tempdir().unwrap();
    for (level, expected) in [("none", 0), ("solutions", 12), ("all", 12)] {
        let exp = experiment(dir.path(), &with_line(14, &format!("logging: {level}")));
        let out = dir.path().join(level);
        run(&exp, &fake("log_ticks=3"), &out, 2);
        let n = std::fs::read_dir(out.join("logs")).map_or(0, |d| d.count());
        assert_eq!(n, expected, "{level}");
    }
}

#[test]
fn summaries_list_every_cell_with_flattened_values() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), EXPERIMENT);
    let out = dir.path().join("out");
    run(&exp, &fake("fail=V2_round_flat"), &out, 2);
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 13);
    assert_eq!(
        lines[0],
        "vocabulary,head,ground,status,reason,file,cell_seed,a,frames,from_flat,n,nested.twice_a"
    );
    assert_unique_header(&csv);
    // The seed as decimal text: exact for every u64.
    let seed = record(&out, "V1_original_flat").seed;
    assert!(seed > 1 << 53, "{seed}");
    let row = format!("V1,original,flat,ok,,cells/V1_original_flat.json,{seed},0.");
    assert!(lines[1].starts_with(&row), "{}", lines[1]);
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["counts"]["cells"], 12);
    assert_eq!(json["counts"]["failed"], 3);
    // A series (the fake's `nested.list`, numbers) has no length column: the config gives it.
    assert!(json["cells"][0]["values"].get("nested.list.len").is_none());
    assert_eq!(json["cells"][0]["cell_seed"], seed.to_string());
    // The learning tables are the paper's computer's summary files: the generic runner with
    // the fake computer writes only its own two.
    for file in ["learning_curves.csv", "learning_evaluations.csv"] {
        assert!(
            !out.join(file).exists(),
            "{file} written for the fake computer"
        );
    }
}

/// A CSV's header names each column once (pandas would rename a repeated one `name.1`).
fn assert_unique_header(csv: &str) {
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let unique: std::collections::BTreeSet<&str> = header.iter().copied().collect();
    assert_eq!(unique.len(), header.len(), "{header:?}");
}

/// Records shaped like the paper's: the result repeats the cell's identity and has learning
/// runs. The summaries name each column once, seeds as text; the learning tables are long.
#[test]
fn summaries_name_each_column_once_and_tabulate_learning_runs() {
    use minidog::experiment::results::{ExperimentRecord, FORMAT, ResultsFolder};
    let dir = tempfile::tempdir().unwrap();
    let meta = ExperimentRecord {
        format: FORMAT,
        experiment: "x".into(),
        config_hash: "ab".repeat(32),
        mujoco: String::new(),
        computer: String::new(),
        config: serde_json::Value::Null,
        digest: None,
    };
    let store = ResultsFolder::open(dir.path(), &meta, false).unwrap();
    let flat = CellId::new("V1", Head::Original, Ground::FLAT);
    let slope = CellId::new("V1", Head::Original, "up22".parse().unwrap());
    let missing = CellId::new("V2", Head::Original, Ground::FLAT);
    let run = |seed_index: u64, success: &[bool], evals: &[(u64, f64)]| {
        let evaluations: Vec<_> = evals
            .iter()
            .map(|&(after, share)| {
                serde_json::json!({ "after_episodes": after, "runs": [], "success": share })
            })
            .collect();
        serde_json::json!({
            "seed_index": seed_index, "success": success, "evaluations": evaluations,
        })
    };
    let record = |cell: &CellId, seed: u64, result: serde_json::Value| {
        CellRecord::unsealed("x", &meta.config_hash, cell, seed, Status::Ok, None, result)
    };
    let flat_result = serde_json::json!({
        "vocabulary": "V1", "head": "original", "ground": "flat", "bdi": 1.5,
        "learning": {
            "vocabulary": "V1", "head": "original", "ground": "flat", "seeds": 2,
            "runs": [
                run(0, &[false, true, true], &[(0, 0.0), (3, 1.0)]),
                run(1, &[true, false, true], &[(0, 0.25), (3, 1.0 / 3.0)]),
            ],
        },
    });
    // A result whose identity disagrees with its cell keeps it, renamed.
    let slope_result =
        serde_json::json!({ "vocabulary": "V1", "head": "round", "ground": "up22", "bdi": 2 });
    let big = u64::MAX - 1;
    let records = [
        Some(record(&flat, big, flat_result)),
        Some(record(&slope, 7, slope_result)),
        None,
    ];
    let cells = [flat, slope, missing];
    let learning = minidog::paper::summaries::learning_summaries(&cells, &records);
    store.write_summary(&cells, &records, &learning).unwrap();
    let read = |file: &str| std::fs::read_to_string(dir.path().join(file)).unwrap();

    let csv = read("summary.csv");
    assert_unique_header(&csv);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "vocabulary,head,ground,status,reason,file,cell_seed,bdi,learning.runs.len,\
         learning.seeds,result.head"
    );
    // The nested `learning.vocabulary`, `.head` and `.ground` repeat the cell: left out.
    assert_eq!(
        lines[1],
        format!("V1,original,flat,ok,,cells/V1_original_flat.json,{big},1.5,2,2,")
    );
    assert_eq!(
        lines[2],
        "V1,original,up22,ok,,cells/V1_original_up22.json,7,2,,,round"
    );
    assert_eq!(
        lines[3],
        "V2,original,flat,missing,,cells/V2_original_flat.json,,,,,"
    );
    let json: serde_json::Value = serde_json::from_str(&read("summary.json")).unwrap();
    assert_eq!(json["cells"][0]["cell_seed"], big.to_string());
    assert!(json["cells"][0]["values"].get("vocabulary").is_none());
    assert_eq!(json["cells"][1]["values"]["result.head"], "round");
    assert!(json["cells"][2]["cell_seed"].is_null());

    assert_eq!(
        read("learning_curves.csv"),
        "vocabulary,head,ground,learning_seed,episode,success\n\
         V1,original,flat,0,1,0\nV1,original,flat,0,2,1\nV1,original,flat,0,3,1\n\
         V1,original,flat,1,1,1\nV1,original,flat,1,2,0\nV1,original,flat,1,3,1\n"
    );
    assert_eq!(
        read("learning_evaluations.csv"),
        "vocabulary,head,ground,learning_seed,episode,greedy_success_share\n\
         V1,original,flat,0,0,0\nV1,original,flat,0,3,1\n\
         V1,original,flat,1,0,0.25\nV1,original,flat,1,3,0.3333333333333333\n"
    );
}

#[test]
fn cell_seeds_depend_on_the_experiment_seed_and_the_cell_only() {
    let a = CellId::new("V1", Head::Original, Ground::FLAT);
    let b = CellId::new("V1", Head::Original, "up22".parse().unwrap());
    let c = CellId::new("V1", Head::Round, Ground::FLAT);
    assert_eq!(cell_seed(1, &a), cell_seed(1, &a.clone()));
    let seeds = [
        cell_seed(1, &a),
        cell_seed(1, &b),
        cell_seed(1, &c),
        cell_seed(2, &a),
    ];
    for i in 0..seeds.len() {
        for j in 0..i {
            assert_ne!(seeds[i], seeds[j]);
        }
    }
    // Pinned: changing the derivation silently changes every published result.
    assert_eq!(cell_seed(1, &a), PINNED_SEED);
}

const PINNED_SEED: u64 = 822_037_362_816_651_590;

#[test]
fn models_are_shared_and_one_cell_can_be_computed_alone() {
    let dir = tempfile::tempdir().unwrap();
    let exp = experiment(dir.path(), &with_line(14, "logging: all"));
    let models = minidog::experiment::ModelCache::for_experiment(&exp);
    let a = models.get(Head::Round, Ground::FLAT).unwrap();
    let b = models.get(Head::Round, Ground::FLAT).unwrap();
    assert!(Arc::ptr_eq(&a, &b), "one compiled model per (head, ground)");
    assert!(
        models.get(Head::Vertical, Ground::FLAT).is_err(),
        "not in the grid"
    );
    // Outside the scheduler: same result as inside it.
    let out = dir.path().join("out");
    run(&exp, &fake("log_ticks=2"), &out, 2);
    let cell = CellId::new("V2", Head::Round, "up22".parse().unwrap());
    let flat = record(&out, "V2_round_flat");
    let alone = schedule::compute_cell(
        &exp,
        &fake("log_ticks=2"),
        &cell,
        Some(&flat),
        Some(dir.path()),
    )
    .unwrap();
    assert_eq!(alone.result, record(&out, "V2_round_up22").result);
    assert!(dir.path().join("V2_round_up22.mcap").exists());
}
