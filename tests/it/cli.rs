//! The `runner` binary as a user meets it: help, JSON shapes, errors and exit codes.

use std::process::Command;

fn runner(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_runner"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn every_subcommand_has_help() {
    for args in [
        &["--help"][..],
        &["knockdown", "--help"],
        &["gait", "--help"],
        &["bench", "--help"],
        &["bench", "step", "--help"],
        &["bench", "all", "--help"],
        &["bench", "logging", "--help"],
        &["report", "--help"],
        &["compare", "--help"],
        &["replay", "--help"],
        &["search", "--help"],
        &["ensemble", "verify", "--help"],
        &["physics", "report", "--help"],
    ] {
        let (code, stdout, _) = runner(args);
        assert_eq!(code, 0, "{args:?}");
        assert!(stdout.contains("Usage"), "{args:?}: {stdout}");
        // Wrapped (to the terminal; to clap's 100 columns where there is none, as here).
        for line in stdout.lines() {
            assert!(line.chars().count() <= 100, "{args:?}: {line}");
        }
    }
}

#[test]
fn knockdown_json_has_the_documented_shape() {
    let (code, stdout, stderr) = runner(&[
        "knockdown",
        "--head",
        "vertical",
        "--trials",
        "4",
        "--seed",
        "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(v["head"], "vertical");
    assert_eq!(v["ground"], "flat");
    assert_eq!(v["trials"], 4);
    let total: u64 = ["Upright", "Head", "Left", "Right", "Back"]
        .iter()
        .map(|k| v["counts"][k].as_u64().unwrap())
        .sum();
    assert_eq!(total + v["diverged"].as_u64().unwrap(), 4);
    let t = &v["timings"];
    let (simulated, defined) = (
        t["simulated"]["knockdown"].as_u64().unwrap(),
        t["as_defined"]["knockdown"].as_u64().unwrap(),
    );
    assert!(
        0 < simulated && simulated < defined,
        "the run-up is shared: {t}"
    );
    // Three threads: the same counts.
    let (code, three, stderr) = runner(&[
        "knockdown",
        "--head",
        "vertical",
        "--trials",
        "4",
        "--seed",
        "3",
        "--jobs",
        "3",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let three: serde_json::Value = serde_json::from_str(three.trim()).unwrap();
    assert_eq!(three["counts"], v["counts"]);
    assert_eq!(three["timings"]["as_defined"], t["as_defined"]);
}

/// A diverged trial is a row of the histogram and the others go on (the grid tolerates them
/// too): with seed 1 the round head on the 30° uphill slope diverges in trial 5 (it rolls
/// downhill until the contacts blow up), so 6 trials hold at least one.
#[test]
fn knockdown_counts_diverged_trials_and_goes_on() {
    let args = [
        "knockdown",
        "--head",
        "round",
        "--ground",
        "up30",
        "--trials",
        "6",
        "--seed",
        "1",
    ];
    let (code, stdout, stderr) = runner(&[&args[..], &["--json"]].concat());
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let counts = v["counts"].as_object().unwrap();
    let diverged = counts["Diverged"].as_u64().unwrap();
    assert!(diverged >= 1, "{v}");
    assert_eq!(v["diverged"].as_u64(), Some(diverged), "{v}");
    let total: u64 = counts.values().map(|n| n.as_u64().unwrap()).sum();
    assert_eq!(total, 6, "every trial in one row: {v}");
    let (code, text, stderr) = runner(&args);
    assert_eq!(code, 0, "{stderr}");
    let row = text
        .lines()
        .find(|l| l.trim_start().starts_with("Diverged"))
        .unwrap_or_else(|| panic!("no Diverged row: {text}"));
    assert_eq!(
        row.split_whitespace().nth(1),
        Some(diverged.to_string().as_str()),
        "{text}"
    );
}

#[test]
fn gait_json_has_the_documented_shape() {
    let (code, stdout, stderr) = runner(&[
        "gait",
        "--head",
        "round",
        "--ground",
        "left22",
        "--seconds",
        "1",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    for key in ["distance_m", "speed_mps", "body_lengths_per_s"] {
        assert!(v[key].is_f64(), "{key}: {v}");
    }
    assert!(v["fell"].is_boolean());
}

#[test]
fn unknown_names_list_the_valid_ones() {
    let cases: [(&[&str], &str); 3] = [
        (
            &["knockdown", "--head", "square"],
            "original, vertical, round",
        ),
        (
            &["gait", "--ground", "cliff"],
            "flat, up22, down22, left22, right22, up30, down30, left30, right30",
        ),
        (&["gait", "--ground", "up75"], "valid grounds"),
    ];
    for (args, valid) in cases {
        let (code, stdout, stderr) = runner(args);
        assert_eq!(code, 2, "{args:?}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert!(stderr.contains(valid), "{args:?}: {stderr}");
    }
}

#[test]
fn bad_numbers_are_refused() {
    for seconds in ["0", "-1", "NaN", "inf"] {
        let (code, _, stderr) = runner(&["gait", "--seconds", seconds]);
        assert_eq!(code, 2, "--seconds {seconds}: {stderr}");
        assert!(stderr.contains("--seconds"), "{stderr}");
    }
}

#[test]
fn bench_step_json_reports_ratios() {
    let (code, stdout, stderr) =
        runner(&["bench", "step", "--blocks", "2", "--ticks", "100", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    for key in [
        "raw_steps_per_s",
        "wrapper_steps_per_s",
        "ratio",
        "snapshot_restore_over_step",
    ] {
        assert!(v[key].as_f64().unwrap() > 0.0, "{key}: {v}");
    }
    assert_eq!(v["identical_trajectories"], true);
}

#[test]
fn search_json_is_the_cell_document() {
    let search = |extra: &[&str]| {
        let mut args = vec![
            "search",
            "--vocabulary",
            "V4",
            "--head",
            "round",
            "--depth",
            "1",
            "--json",
        ];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = runner(&args);
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str::<serde_json::Value>(&stdout).unwrap()
    };
    let mut v = search(&[]);
    // Step accounting: per phase, simulated and as defined; the document's `steps` are the
    // latter. The knockdowns share their run-up; the search is simulated as defined.
    let t = v.as_object_mut().unwrap().remove("timings").unwrap();
    assert_eq!(v["steps"], t["as_defined"]);
    assert_eq!(t["jobs"], 2);
    for phase in ["run_up", "knockdown", "search"] {
        assert!(t["as_defined"][phase].as_u64().unwrap() > 0, "{phase}: {t}");
    }
    assert_eq!(t["simulated"]["search"], t["as_defined"]["search"]);
    assert!(t["simulated"]["run_up"].as_u64() < t["as_defined"]["run_up"].as_u64());
    // Any thread count: the same document.
    let mut one = search(&["--jobs", "1"]);
    one.as_object_mut().unwrap().remove("timings");
    assert_eq!(one, v, "--jobs 1 vs 2");
    // Without the half-timestep replays, no position carries a dt_stable tally.
    let without = search(&["--no-sensitivity"]);
    for p in without["initial_positions"].as_object().unwrap().values() {
        assert!(p.get("dt_stable").is_none(), "{p}");
    }
    assert!(without["dt_stable_share"].is_null());
    assert!(
        v["initial_positions"]["Left"]["dt_stable"].is_object(),
        "with them, reachable positions have one"
    );
    assert_eq!(v["vocabulary"], "V4");
    assert_eq!(v["head"], "round");
    assert_eq!(v["ground"], "flat");
    assert_eq!(v["flx"], 0.0);
    assert!(v["co"].as_f64().unwrap() > 0.0 && v["bdi"].as_f64().unwrap() >= 0.0);
    for class in ["Head", "Left", "Right", "Back"] {
        let p = &v["initial_positions"][class];
        let reachable = p["reachable"].as_bool().unwrap();
        let tried = p["tried"].as_u64().unwrap();
        // Depth 1 tries each of V4's six primitives once, and nothing from an unreachable class.
        assert_eq!(tried, if reachable { 6 } else { 0 }, "{class}: {p}");
        assert!(
            p["solutions"]
                .as_array()
                .unwrap()
                .iter()
                .all(|s| s.as_array().unwrap().len() == 1)
        );
    }
}

#[test]
fn indices_json_lists_every_vocabulary() {
    let (code, stdout, stderr) = runner(&["indices", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let text = v.to_string();
    for name in ["V1", "V2", "V3", "V4", "V5", "V6"] {
        assert!(text.contains(&format!("\"{name}\"")), "{name} missing");
    }
}

#[test]
fn unknown_vocabulary_lists_the_valid_ones() {
    let (code, _, stderr) = runner(&["search", "--vocabulary", "V9"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("V1, V2, V3, V4, V5, V6"), "{stderr}");
}

#[test]
fn learn_json_has_the_documented_keys() {
    let (code, stdout, stderr) = runner(&[
        "learn",
        "--vocabulary",
        "V4",
        "--seeds",
        "1",
        "--episodes",
        "2",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["vocabulary"], "V4");
    assert_eq!(v["head"], "original");
    assert_eq!(v["ground"], "flat");
    assert_eq!(v["episodes_to_full_success"].as_array().unwrap().len(), 1);
    assert_eq!(v["success_curve"].as_array().unwrap().len(), 2);
    let auc = v["auc"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&auc), "{auc}");
}

#[test]
fn bench_search_json_has_the_issue_keys() {
    let (code, stdout, stderr) = runner(&[
        "bench",
        "search",
        "--vocabulary",
        "V5",
        "--depth",
        "1",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in [
        "tree_steps",
        "naive_steps",
        "step_ratio",
        "wall_ratio",
        "identical",
    ] {
        assert!(!v[key].is_null(), "{key} missing: {stdout}");
    }
    // At depth 1 there are no prefixes to share: the tree replays exactly what naive does.
    assert_eq!(v["tree_steps"], v["naive_steps"], "{stdout}");
    assert_eq!(v["identical"], true);
    // Per phase, simulated and as defined: the initial states' knockdowns and the tree.
    let phases = &v["phases"];
    assert_eq!(phases["simulated"]["search"], v["tree_steps"], "{phases}");
    assert_eq!(phases["as_defined"]["search"], v["tree_steps"], "{phases}");
    for side in ["simulated", "as_defined"] {
        assert!(phases[side]["knockdown"].as_u64().unwrap() > 0, "{phases}");
    }
}

/// `runner … | head` closes the pipe early: the runner ends quietly with 141 (as a program
/// killed by SIGPIPE), not with a panic about a broken pipe. clap prints `--help` itself and
/// ignores the closed pipe (exit 0).
#[test]
fn a_closed_stdout_ends_the_runner_quietly() {
    let cases: [(&[&str], i32); 4] = [
        (&["indices"], 141),
        (&["indices", "--json"], 141),
        (&[], 141),
        (&["--help"], 0),
    ];
    for (args, expected) in cases {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_runner"))
            .args(args)
            .stdout(writer)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(expected), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}
