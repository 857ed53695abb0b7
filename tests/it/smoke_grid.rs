//! The real cell computer on the smoke grid: it completes, and its results are byte-identical
//! for one and two worker threads.

use std::path::Path;
use std::process::Command;

use crate::common::assert_same_tree;

fn run(out: &Path, jobs: &str) -> (i32, String) {
    let smoke = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/smoke.yaml");
    let o = Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg(&smoke)
        .args(["--quiet", "--jobs", jobs, "--out"])
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr),
    )
}

#[test]
fn smoke_grid_is_identical_for_one_and_two_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    let (code, text) = run(&one, "1");
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("4 of 4 cells ok"), "{text}");
    let (code, text) = run(&two, "2");
    assert_eq!(code, 0, "{text}");
    assert_same_tree(&one, &two);
    // The summary names each column once; the learning tables are long: 2 flat cells, 1 seed,
    // 5 training episodes and greedy evaluations after 0 and 5 of them.
    let summary = std::fs::read_to_string(one.join("summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let unique: std::collections::BTreeSet<&str> = header.iter().copied().collect();
    assert_eq!(unique.len(), header.len(), "{header:?}");
    for (file, head, rows) in [
        ("learning_curves.csv", "learning_seed,episode,success", 10),
        (
            "learning_evaluations.csv",
            "learning_seed,episode,greedy_success_share",
            4,
        ),
    ] {
        let text = std::fs::read_to_string(one.join(file)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], format!("vocabulary,head,ground,{head}"), "{file}");
        assert_eq!(lines.len(), 1 + rows, "{file}: {text}");
        assert!(
            lines[1].starts_with("V1,original,flat,0,"),
            "{file}: {text}"
        );
    }
    // Any worker count and any order of handing out cells: the same cells, byte for byte
    // (more workers than cells, and a shuffled hand-out; each run costs about 30 s of CI).
    let smoke = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/smoke.yaml");
    let exp = minidog::experiment::Experiment::load(&smoke).unwrap();
    for (jobs, shuffle) in [(7, None), (3, Some(2))] {
        let out = dir.path().join(format!("jobs{jobs}-{shuffle:?}"));
        let mut opts = minidog::experiment::RunOptions::new(&out, jobs);
        opts.shuffle = shuffle;
        let computer = minidog::paper::PaperCells::new(&exp).unwrap();
        let report = minidog::experiment::run(&exp, &computer, &opts).unwrap();
        assert_eq!(report.ok, 4, "jobs {jobs}, shuffle {shuffle:?}");
        let a = report.accounting;
        assert!(a.simulated_steps > 0 && a.raw_steps_per_s > 0.0 && a.efficiency > 0.0);
        assert!(a.busy_share.is_some_and(|b| b > 0.0 && b <= 1.05), "{a:?}");
        assert_same_tree(&one.join("cells"), &out.join("cells"));
        assert_eq!(
            std::fs::read(one.join("summary.json")).unwrap(),
            std::fs::read(out.join("summary.json")).unwrap(),
            "jobs {jobs}, shuffle {shuffle:?}: summary.json"
        );
        // Timings beside the cells: per phase, simulated and as defined.
        let t: serde_json::Value = serde_json::from_slice(
            &std::fs::read(out.join("timings/V1_original_flat.json")).unwrap(),
        )
        .unwrap();
        for phase in ["run_up", "knockdown", "search", "learning", "evaluation"] {
            assert!(t["as_defined"][phase].as_u64().unwrap() > 0, "{phase}: {t}");
            assert!(t["simulated"][phase].is_u64(), "{phase}: {t}");
        }
    }
    // Every cell document has the search fields, and flat cells learned.
    for cell in [
        "V1_original_flat",
        "V4_original_flat",
        "V1_original_up22",
        "V4_original_up22",
    ] {
        let text = std::fs::read_to_string(one.join(format!("cells/{cell}.json"))).unwrap();
        let record: serde_json::Value = serde_json::from_str(&text).unwrap();
        let result = &record["result"];
        for key in [
            "vocabulary",
            "head",
            "ground",
            "flx",
            "co",
            "bdi",
            "initial_positions",
        ] {
            assert!(!result[key].is_null(), "{cell}: {key} missing");
        }
        assert_eq!(
            result["learning"].is_null(),
            cell.ends_with("up22"),
            "{cell}"
        );
        assert_eq!(
            result["robustness"].is_null(),
            cell.ends_with("flat"),
            "{cell}"
        );
    }

    // The report was written at the end of the run, and `runner report` rebuilds it exactly.
    for file in ["table2.json", "table2.md", "report.md"] {
        assert!(one.join(file).is_file(), "{file} missing");
    }
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("table2.json")).unwrap()).unwrap();
    for key in [
        "columns", "ours", "paper", "values", "spearman", "kendall", "claims", "readings",
    ] {
        assert!(!table[key].is_null(), "table2.json: {key} missing");
    }
    assert_eq!(table["columns"].as_array().unwrap().len(), 11);
    assert_eq!(table["claims"].as_array().unwrap().len(), 14);
    assert_eq!(table["readings"]["families"].as_array().unwrap().len(), 3);
    let before = std::fs::read(one.join("table2.json")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg("report")
        .arg(&one)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(one.join("table2.json")).unwrap(), before);

    // `--seed-runs`: a run under the same seed is refused; under another seed (here the same
    // results relabelled, so every rank is kept) it adds the BDI analysis; another search
    // configuration is refused, naming the section.
    let report_with = |seed_run: &Path| {
        let o = Command::new(env!("CARGO_BIN_EXE_runner"))
            .arg("report")
            .arg(&one)
            .arg("--seed-runs")
            .arg(seed_run)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, err) = report_with(&two);
    assert_ne!(code, Some(0));
    assert!(err.contains("seed 7 is already in the analysis"), "{err}");
    // The copy posing as a run of seed 99: its experiment.json rewritten (and resealed, as a
    // run writes it: an edit that kept the old digest would be refused).
    let meta = two.join("experiment.json");
    let mut record: minidog::experiment::results::ExperimentRecord =
        serde_json::from_str(&std::fs::read_to_string(&meta).unwrap()).unwrap();
    record.config["seed"] = 99.into();
    std::fs::write(&meta, record.file_bytes()).unwrap();
    let (code, err) = report_with(&two);
    assert_eq!(code, Some(0), "{err}");
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("table2.json")).unwrap()).unwrap();
    let k = &table["knockdown_seeds"];
    assert_eq!(k["seeds"], serde_json::json!([7, 99]));
    assert_eq!(k["same_rank_as_grid"]["BDI_O"], 1.0);
    assert!(
        std::fs::read_to_string(one.join("table2.md"))
            .unwrap()
            .contains("## BDI over knockdown seeds")
    );
    record.config["search"]["hold_s"] = 0.5.into();
    std::fs::write(&meta, record.file_bytes()).unwrap();
    let (code, err) = report_with(&two);
    assert_ne!(code, Some(0));
    assert!(err.contains("its `search` differs"), "{err}");

    // The flat cells' logs hold the solutions and a sample of the learner's greedy episodes.
    let bytes = std::fs::read(one.join("logs/V1_original_flat.mcap")).unwrap();
    let labels: Vec<String> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == "/sequence")
        .map(|m| String::from_utf8_lossy(&m.data).into_owned())
        .collect();
    let learning = labels
        .iter()
        .filter(|l| l.contains("learning seed 0"))
        .count();
    assert!(
        learning >= 4,
        "{learning} learning episodes logged: {labels:?}"
    );

    // The results themselves are held fixed: optimisations must not change them (regenerate
    // tests/reference/smoke_results.json only for a documented change of method).
    let mut results = serde_json::Map::new();
    for cell in [
        "V1_original_flat",
        "V1_original_up22",
        "V4_original_flat",
        "V4_original_up22",
    ] {
        let text = std::fs::read_to_string(one.join(format!("cells/{cell}.json"))).unwrap();
        let record: serde_json::Value = serde_json::from_str(&text).unwrap();
        results.insert(cell.to_owned(), record["result"].clone());
    }
    let ours = serde_json::Value::Object(results);
    let reference_path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/smoke_results.json");
    if std::env::var_os("MINIDOG_BLESS").is_some() {
        let mut text = serde_json::to_string_pretty(&ours).unwrap();
        text.push('\n');
        std::fs::write(&reference_path, text).unwrap();
    }
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&reference_path).unwrap()).unwrap();
    assert!(
        ours == reference,
        "the smoke grid's results differ from tests/reference/smoke_results.json"
    );
}
