//! Experiment files: every bad value is reported with file, line, column, the value and what is
//! valid; the shipped grids parse; the config hash ignores layout and worker count.

use std::path::Path;

use crate::common::{EXPERIMENT, VOCABULARIES, with_line, write_experiment};
use minidog::experiment::config::Experiment;
use minidog::experiment::plan;
use minidog::experiment::schedule::fake::FakeCells;
use minidog::experiment::{ModelCache, config_hash};

fn load(text: &str) -> Result<Experiment, String> {
    let dir = tempfile::tempdir().unwrap();
    let path = write_experiment(dir.path(), text);
    Experiment::load(&path).map_err(|e| e.to_string())
}

#[test]
fn the_test_experiment_is_valid() {
    let exp = load(EXPERIMENT).unwrap();
    assert_eq!(exp.grid.vocabularies, ["V1", "V2"]);
    assert_eq!(exp.jobs, 2);
    assert_eq!(exp.search.depth, 2);
    assert!(exp.learning.enabled);
    assert_eq!(exp.learning.epsilon, 0.3, "paper default");
    assert_eq!(exp.learning.grounds.len(), 1, "flat only by default");
    assert_eq!(plan::cells(&exp).len(), 12);
    assert!(exp.search.sensitivity, "half-dt replays by default");
    // `sensitivity: false` skips them, and it is a different configuration.
    let without = load(&with_line(9, "  hold_s: 0.5\n  sensitivity: false")).unwrap();
    assert!(!without.search.sensitivity);
    assert_ne!(exp.canonical_json(), without.canonical_json());
    let bad = load(&with_line(9, "  hold_s: 0.5\n  sensitivity: maybe")).unwrap_err();
    assert!(
        bad.contains("exp.yaml:10:") && bad.contains("true or false"),
        "{bad}"
    );
}

/// (line to replace or append, new text, expected `exp.yaml:L:` prefix, expected fragments).
const BAD: &[(usize, &str, &str, &[&str])] = &[
    (
        9,
        "  hold_s: -1",
        "exp.yaml:9:",
        &["-1", "positive", "seconds"],
    ),
    (9, "  hold_s: .inf", "exp.yaml:9:", &["inf", "finite"]),
    (
        9,
        "  hold_s: long",
        "exp.yaml:9:",
        &["long", "number of seconds"],
    ),
    (8, "  depth: 0", "exp.yaml:8:", &["0", "from 1 to 12"]),
    (
        5,
        "  heads: [original, square]",
        "exp.yaml:5:",
        &["square", "original", "vertical", "round"],
    ),
    (
        6,
        "  grounds: [flat, sideways]",
        "exp.yaml:6:",
        &["sideways", "valid grounds"],
    ),
    (
        6,
        "  grounds: [flat, up22, up22]",
        "exp.yaml:6:",
        &["up22", "listed twice"],
    ),
    (
        6,
        "  grounds: []",
        "exp.yaml:6:",
        &["grid.grounds is empty"],
    ),
    (
        4,
        "  vocabularies: [V1, V9]",
        "exp.yaml:4:",
        &["V9", "defined: V1, V2"],
    ),
    (
        4,
        "  vocabularies: [V1, ../V2]",
        "exp.yaml:4:",
        &["../V2", "letters, digits"],
    ),
    (
        14,
        "logging: verbose",
        "exp.yaml:14:",
        &["verbose", "none", "solutions", "all"],
    ),
    (14, "loging: none", "exp.yaml:14:", &["loging", "logging"]),
    (12, "  seeds: 0", "exp.yaml:12:", &["0", "from 1 to"]),
    (
        13,
        "  episodes: 10\n  epsilon: 1.5",
        "exp.yaml:14:",
        &["1.5", "[0, 1]"],
    ),
    (
        13,
        "  episodes: 10\n  grounds: [up30]",
        "exp.yaml:14:",
        &["up30", "not one of grid.grounds"],
    ),
    (
        12,
        "  enabled: true",
        "exp.yaml:12:",
        &["learning.seeds is missing", "enabled: false"],
    ),
    (
        10,
        "vocabularies: nothere.yaml",
        "exp.yaml:10:",
        &["nothere.yaml", "cannot read"],
    ),
    (
        10,
        "vocabularies: 12",
        "exp.yaml:10:",
        &["12", "neither a file name nor a list"],
    ),
    (
        15,
        "knockdown:\n  force_n: [80, 20]",
        "exp.yaml:16:",
        &["knockdown.force_n", "[80, 20]", "low <= high"],
    ),
    (
        15,
        "knockdown:\n  force: 3",
        "exp.yaml:16:",
        &[
            "unknown key 'force' in knockdown; did you mean 'force_n'?",
            "valid keys",
        ],
    ),
    (
        15,
        "servo:\n  speed_rad_s: fast",
        "exp.yaml:16:",
        &["servo.speed_rad_s", "fast"],
    ),
    (
        15,
        "criteria:\n  run_s: 0",
        "exp.yaml:16:",
        &["criteria.run_s", "0", "positive"],
    ),
    (15, "jobs: 0", "exp.yaml:15:", &["0", "worker threads"]),
    (5, "  heads: [original, round", "exp.yaml:", &[]),
    (1, "name: 3 4", "exp.yaml:1:", &["3 4", "not a usable name"]),
];

#[test]
fn bad_values_are_located_and_explained() {
    for (line, new, prefix, fragments) in BAD {
        let err = load(&with_line(*line, new)).expect_err(new);
        if std::env::var_os("SHOW_ERRORS").is_some() {
            eprintln!("{new:?}\n    {err}");
        }
        // The path is absolute (a temp dir); the location follows the file name.
        let at = err
            .find("exp.yaml:")
            .unwrap_or_else(|| panic!("{new}: no location in: {err}"));
        assert!(
            err[at..].starts_with(prefix),
            "{new}: expected {prefix} in: {err}"
        );
        for f in *fragments {
            assert!(err.contains(f), "{new}: expected '{f}' in: {err}");
        }
    }
}

#[test]
fn errors_in_included_files_name_those_files() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("gait.yaml"),
        "front_left: { amplitude_deg: 1 }\n",
    )
    .unwrap();
    let path = write_experiment(dir.path(), &with_line(15, "gait: gait.yaml"));
    let err = Experiment::load(&path).unwrap_err().to_string();
    assert!(err.contains("gait.yaml:1:"), "{err}");
    std::fs::write(dir.path().join("vocabularies.yaml"), "vocabularies: [a, \n").unwrap();
    std::fs::write(&path, EXPERIMENT).unwrap();
    let err = Experiment::load(&path).unwrap_err().to_string();
    assert!(err.contains("vocabularies.yaml:"), "{err}");
}

#[test]
fn inline_vocabularies_are_accepted() {
    let inline = VOCABULARIES.lines().skip(1).collect::<Vec<_>>().join("\n");
    let text = EXPERIMENT.replace(
        "vocabularies: vocabularies.yaml",
        &format!("vocabularies:\n{inline}"),
    );
    let exp = load(&text).unwrap();
    assert!(exp.vocabularies.source.is_none());
    assert_eq!(
        exp.vocabularies.outline().unwrap(),
        [("V1".to_owned(), 4), ("V2".to_owned(), 5)]
    );
    assert!(exp.vocabularies.yaml.contains("vocabularies"));
    // Inline or included, the same document is the same configuration.
    assert_eq!(
        exp.canonical_json(),
        load(EXPERIMENT).unwrap().canonical_json()
    );
}

/// Loads a shipped experiment where it is (with the real gait and vocabularies).
fn shipped(name: &str) -> Experiment {
    let root = env!("CARGO_MANIFEST_DIR");
    Experiment::load(Path::new(&format!("{root}/experiments/{name}"))).unwrap()
}

#[test]
fn the_shipped_grids_parse() {
    let full = shipped("full_grid.yaml");
    let cells = plan::cells(&full);
    assert_eq!(cells.len(), 162);
    assert_eq!(cells[0].key(), "V1_original_flat");
    assert_eq!(cells[161].key(), "V6_round_right30");
    let grounds: Vec<String> = full.grid.grounds.iter().map(|g| g.name()).collect();
    assert_eq!(
        grounds.join(" "),
        "flat up22 down22 left22 right22 up30 down30 left30 right30"
    );
    assert_eq!(full.gait, minidog::robot::gait::GaitParams::builtin());
    let smoke = shipped("smoke.yaml");
    assert!(plan::cells(&smoke).len() <= 8);
    assert!(smoke.search.depth <= 2);
}

#[test]
fn the_hash_covers_content_not_layout_or_jobs() {
    let hash = |text: &str| {
        let exp = load(text).unwrap();
        config_hash(
            &exp,
            &ModelCache::for_experiment(&exp),
            &FakeCells::from_spec("").unwrap(),
        )
    };
    let base = hash(EXPERIMENT);
    let relaid = EXPERIMENT.replace("  hold_s: 0.5", "  hold_s: 0.50   # comment") + "jobs: 7\n";
    assert_eq!(hash(&relaid), base);
    assert_ne!(hash(&with_line(2, "seed: 4")), base);
    assert_ne!(hash(&with_line(9, "  hold_s: 0.6")), base);
    assert_ne!(hash(&with_line(15, "servo: { speed_rad_s: 5 }")), base);
}
