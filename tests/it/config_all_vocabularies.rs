//! `grid.vocabularies: all`: every vocabulary of the vocabularies document, in its order, is the
//! same experiment (and config hash) as listing them; other values are refused with their
//! location and what is valid, and listed names keep theirs.

use std::path::Path;

use crate::common::{EXPERIMENT, VOCABULARIES, with_line, write_experiment};
use minidog::experiment::config::Experiment;
use minidog::experiment::plan;
use minidog::experiment::schedule::fake::FakeCells;
use minidog::experiment::{ModelCache, config_hash};

/// Line 4 of `EXPERIMENT` is `  vocabularies: [V1, V2]`.
const GRID_VOCABULARIES: usize = 4;

fn with_vocabularies(value: &str) -> String {
    with_line(GRID_VOCABULARIES, &format!("  vocabularies: {value}"))
}

/// Loads each text as `exp.yaml` in one folder (so the resolved experiments can be compared
/// whole, paths included), with `vocabularies.yaml` holding `document`.
fn load_all(document: &str, texts: &[&str]) -> Vec<Result<Experiment, String>> {
    let dir = tempfile::tempdir().unwrap();
    texts
        .iter()
        .map(|text| {
            let path = write_experiment(dir.path(), text);
            std::fs::write(dir.path().join("vocabularies.yaml"), document).unwrap();
            Experiment::load(&path).map_err(|e| e.to_string())
        })
        .collect()
}

fn hash(exp: &Experiment) -> String {
    config_hash(
        exp,
        &ModelCache::for_experiment(exp),
        &FakeCells::from_spec("").unwrap(),
    )
}

#[test]
fn all_is_the_same_experiment_as_every_name_in_file_order() {
    let [all, quoted, listed]: [Experiment; 3] = load_all(
        VOCABULARIES,
        &[
            &with_vocabularies("all"),
            &with_vocabularies("\"all\""),
            EXPERIMENT,
        ],
    )
    .into_iter()
    .map(Result::unwrap)
    .collect::<Vec<_>>()
    .try_into()
    .unwrap();
    assert_eq!(all.grid.vocabularies, ["V1", "V2"]);
    assert_eq!(all, listed);
    assert_eq!(quoted, listed);
    assert_eq!(all.canonical_json(), listed.canonical_json());
    assert_eq!(hash(&all), hash(&listed));
    let keys = |e: &Experiment| plan::cells(e).iter().map(|c| c.key()).collect::<Vec<_>>();
    assert_eq!(keys(&all), keys(&listed));
}

#[test]
fn all_follows_the_document_order() {
    // The same vocabularies, V2 first.
    let v2_first = {
        let at = VOCABULARIES.find("  - name: V2").unwrap();
        format!(
            "vocabularies:\n{}{}",
            &VOCABULARIES[at..],
            &VOCABULARIES["vocabularies:\n".len()..at]
        )
    };
    let loaded = load_all(
        &v2_first,
        &[
            &with_vocabularies("all"),
            &with_vocabularies("[V2, V1]"),
            EXPERIMENT,
        ],
    );
    let [all, v2_v1, v1_v2] = [0, 1, 2].map(|i| loaded[i].clone().unwrap());
    assert_eq!(all.grid.vocabularies, ["V2", "V1"]);
    assert_eq!(all, v2_v1);
    assert_eq!(hash(&all), hash(&v2_v1));
    assert_ne!(hash(&all), hash(&v1_v2), "the grid's order is part of it");
}

#[test]
fn all_takes_inline_vocabularies() {
    let inline = VOCABULARIES.lines().skip(1).collect::<Vec<_>>().join("\n");
    let inline_text = |grid: &str| {
        with_vocabularies(grid).replace(
            "vocabularies: vocabularies.yaml",
            &format!("vocabularies:\n{inline}"),
        )
    };
    let loaded = load_all(
        VOCABULARIES,
        &[&inline_text("all"), &inline_text("[V1, V2]")],
    );
    let [all, listed] = [0, 1].map(|i| loaded[i].clone().unwrap());
    assert!(all.vocabularies.source.is_none());
    assert_eq!(all.grid.vocabularies, ["V1", "V2"]);
    assert_eq!(all, listed);
    assert_eq!(all.canonical_json(), listed.canonical_json());
}

#[test]
fn the_full_grid_written_with_all_is_the_full_grid() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/full_grid.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let listed = "  vocabularies: [V1, V2, V3, V4, V5, V6]\n";
    assert!(text.contains(listed), "experiments/full_grid.yaml changed");
    let all = Experiment::from_yaml(&path, &text.replace(listed, "  vocabularies: all\n")).unwrap();
    let shipped = Experiment::load(&path).unwrap();
    assert_eq!(all, shipped);
    assert_eq!(all.canonical_json(), shipped.canonical_json());
    assert_eq!(plan::cells(&all).len(), 162);
}

/// Loads `text` with the test vocabularies; the error, from `exp.yaml:` on.
fn error(document: &str, text: &str) -> String {
    let err = load_all(document, &[text]).remove(0).expect_err(text);
    if std::env::var_os("SHOW_ERRORS").is_some() {
        eprintln!("{err}");
    }
    let at = err
        .find("exp.yaml:")
        .unwrap_or_else(|| panic!("no location in: {err}"));
    err[at..].to_owned()
}

#[test]
fn other_values_are_refused_where_they_are_with_what_is_valid() {
    for value in ["V1", "ALL", "every", "V1 V2", "3", "true", "{ V1: x }", "~"] {
        let err = error(VOCABULARIES, &with_vocabularies(value));
        assert!(err.starts_with("exp.yaml:4:17:"), "{value}: {err}");
        for fragment in [
            "neither a list of vocabulary names nor all",
            "valid: a list of vocabulary names such as [V1, V2], or all",
        ] {
            assert!(
                err.contains(fragment),
                "{value}: expected '{fragment}' in: {err}"
            );
        }
    }
    let err = error(VOCABULARIES, &with_vocabularies("V1"));
    assert!(err.contains("'V1'"), "{err}");
}

#[test]
fn listed_names_keep_their_locations() {
    let err = error(VOCABULARIES, &with_vocabularies("[V1, V2, V1]"));
    assert!(
        err.starts_with("exp.yaml:4:26:") && err.contains("'V1' is listed twice"),
        "{err}"
    );
    let err = error(VOCABULARIES, &with_vocabularies("[V1, V9]"));
    assert!(
        err.starts_with("exp.yaml:4:22:")
            && err.contains("'V9' is not defined in")
            && err.contains("defined: V1, V2"),
        "{err}"
    );
    let err = error(VOCABULARIES, &with_vocabularies("[V1, ../V2]"));
    assert!(
        err.starts_with("exp.yaml:4:22:") && err.contains("letters, digits"),
        "{err}"
    );
    let err = error(VOCABULARIES, &with_vocabularies("[]"));
    assert!(
        err.starts_with("exp.yaml:4:") && err.contains("grid.vocabularies is empty"),
        "{err}"
    );
}

#[test]
fn all_checks_the_document_first_and_its_names() {
    // A broken vocabularies file is reported there, as with a list.
    let dir = tempfile::tempdir().unwrap();
    let path = write_experiment(dir.path(), &with_vocabularies("all"));
    std::fs::write(dir.path().join("vocabularies.yaml"), "vocabularies: [a, \n").unwrap();
    let err = Experiment::load(&path).unwrap_err().to_string();
    assert!(err.contains("vocabularies.yaml:"), "{err}");
    // A vocabulary whose name cannot name a cell is refused at `all`, naming it.
    let renamed = VOCABULARIES.replace("name: V2", "name: ../V2");
    let err = error(&renamed, &with_vocabularies("all"));
    assert!(
        err.starts_with("exp.yaml:4:17:")
            && err.contains("'../V2' is not a usable name")
            && err.contains("vocabularies.yaml"),
        "{err}"
    );
}
