//! Exported initial states (`runner initial`, docs/search.md "Exported initial states"): the
//! export holds the canonical states bit for bit, its digest is the documented recipe, a
//! damaged export is refused, and `runner search --from` equals `runner search`.
//!
//! One (head, ground), original on flat ground, whose seed-1 scan completes the four fallen
//! classes early; the library export and the binary's are each made once and shared.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::Command;
use std::sync::{Arc, OnceLock};

use minidog::cell::{self, CellSettings};
use minidog::ops::initial_export::{self, FORMAT, FORMAT_VERSION, InitialExport};
use minidog::robot::gait::GaitParams;
use minidog::robot::initial::InitialState;
use minidog::robot::knockdown::{KnockdownParams, trial_seed};
use minidog::robot::model::MjcfSource;
use minidog::robot::servo::ServoParams;
use minidog::robot::sim::RobotSnapshot;
use minidog::robot::{Ground, Head, Posture, RobotModel};
use sha2::{Digest, Sha256};

/// `runner search`'s default seed, which `runner initial` shares.
const SEED: u64 = 1;
/// The cheapest search: V1 at depth 1 (no solution at that depth from these states, but every
/// node's step count depends on the state it starts from).
const VOCABULARY: &str = "V1";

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

struct Library {
    model: Arc<RobotModel>,
    export: InitialExport,
    /// The canonical states as the search computes them.
    canonical: BTreeMap<Posture, InitialState>,
}

/// The export through the library, and the canonical states computed on their own.
fn library() -> &'static Library {
    static LIBRARY: OnceLock<Library> = OnceLock::new();
    LIBRARY.get_or_init(|| {
        let (model, _) =
            cell::load_models(&MjcfSource::builtin(), Head::Original, Ground::FLAT, false).unwrap();
        let gait = GaitParams::builtin();
        let settings = CellSettings::default();
        // What `runner search` computes (one scan for both: the export is compared with it).
        let prepared =
            cell::initial_states_and_bank(&model, &gait, &settings, SEED, false).unwrap();
        let export =
            initial_export::export_prepared(&model, &gait, &settings, SEED, &prepared).unwrap();
        let canonical = prepared.states;
        Library {
            model,
            export,
            canonical,
        }
    })
}

struct Binary {
    _dir: tempfile::TempDir,
    /// Written by `runner initial --out`.
    file: PathBuf,
    /// stdout of `runner initial --json`.
    json: String,
    /// stdout of `runner initial --out`: the table.
    table: String,
}

/// The export through the binary, once to stdout and once to a file (at the same time).
fn binary() -> &'static Binary {
    static BINARY: OnceLock<Binary> = OnceLock::new();
    BINARY.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("initial.json");
        let file_arg = file.to_str().unwrap().to_owned();
        let (json, table) = std::thread::scope(|s| {
            let json = s.spawn(|| runner(&["initial", "--head", "original", "--json"]));
            let table = s.spawn(|| runner(&["initial", "--head", "original", "--out", &file_arg]));
            (json.join().unwrap(), table.join().unwrap())
        });
        assert_eq!(json.0, 0, "{}", json.2);
        assert_eq!(table.0, 0, "{}", table.2);
        // The work it is doing, on stderr (a spinner on a terminal; here, not one, a line);
        // nothing beside the JSON on stdout.
        assert_eq!(table.2, "  knockdown trials (initial states) ...\n");
        assert_eq!(json.2, "");
        Binary {
            _dir: dir,
            file,
            json: json.1,
            table: table.1,
        }
    })
}

fn hex_word(v: &serde_json::Value) -> u64 {
    let s = v.as_str().expect("a hex string");
    assert_eq!(s.len(), 16, "{s}");
    u64::from_str_radix(s, 16).unwrap()
}

fn hex_words(v: &serde_json::Value) -> Vec<u64> {
    v.as_array().unwrap().iter().map(hex_word).collect()
}

#[test]
fn the_export_lists_every_class_with_its_trial_pushes_and_layout() {
    let Library {
        model,
        export,
        canonical,
    } = library();
    assert_eq!(export.format, FORMAT);
    assert_eq!(export.format_version, FORMAT_VERSION);
    assert_eq!(export.mujoco_version, minidog::mujoco::version_string());
    assert_eq!(
        (export.head, export.ground.name()),
        (Head::Original, "flat".into())
    );
    assert_eq!(export.seed, SEED);
    assert_eq!(
        export.initial_seed,
        cell::initial_seed(SEED, Head::Original, Ground::FLAT)
    );
    assert_eq!(export.parameters.knockdown, KnockdownParams::default());
    assert_eq!(export.parameters.servo, ServoParams::default());
    assert_eq!(export.parameters.gait, GaitParams::builtin());
    assert!(export.experiment.is_none());
    // The original head reaches all four fallen classes on flat ground.
    let classes: Vec<Posture> = export.classes.keys().copied().collect();
    assert_eq!(classes, Posture::FALLEN.to_vec());
    assert!(export.unreached.is_empty());
    let last_trial = canonical.values().map(|s| s.trial).max().unwrap();
    assert_eq!(export.trials_scanned, last_trial + 1);
    for (class, c) in &export.classes {
        let state = &canonical[class];
        assert_eq!(c.trial, state.trial, "{class:?}");
        assert_eq!(c.trial_seed, trial_seed(export.initial_seed, c.trial));
        assert_eq!(c.outcome.posture, *class);
        assert!(c.outcome.settled);
        assert_eq!(c.pushes.len(), state.outcome.pushes as usize, "{class:?}");
        let last = state.outcome.push.expect("a toppling push");
        let exported = c.pushes.last().unwrap();
        assert_eq!(exported.at_s.0.to_bits(), last.at_s.to_bits());
        assert_eq!(exported.azimuth_deg.0.to_bits(), last.azimuth_deg.to_bits());
        assert_eq!(
            exported.force.map(|f| f.0.to_bits()),
            last.force.map(f64::to_bits)
        );
        for p in &c.pushes {
            let magnitude = p.force.iter().map(|f| f.0 * f.0).sum::<f64>().sqrt();
            assert!((magnitude - p.magnitude_n.0).abs() < 1e-9, "{p:?}");
            let [lo, hi] = export.parameters.knockdown.force_n;
            assert!((lo..hi).contains(&p.magnitude_n.0), "{p:?}");
        }
        // Pushes in order of time, each at least the least running time after the last.
        for pair in c.pushes.windows(2) {
            assert!(pair[1].at_s.0 - pair[0].at_s.0 >= 1.0, "{pair:?}");
        }
    }
    // The layout covers the integration state, in MuJoCo's order, and reads sensibly.
    let m = &model.model;
    let layout = &export.integration_layout;
    assert_eq!(layout.iter().map(|s| s.size).sum::<usize>(), m.state_size());
    assert_eq!(export.model.state_size, m.state_size());
    let mut offset = 0;
    for s in layout {
        assert_eq!(s.offset, offset, "{s:?}");
        offset += s.size;
    }
    let names: Vec<&str> = layout.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "time",
            "qpos",
            "qvel",
            "act",
            "history",
            "warmstart",
            "ctrl",
            "qfrc_applied",
            "xfrc_applied",
            "eq_active",
            "mocap_pos",
            "mocap_quat",
            "userdata",
            "plugin"
        ]
    );
    let segment = |name: &str| layout.iter().find(|s| s.name == name).unwrap();
    for c in export.classes.values() {
        let x: Vec<f64> = c.state.integration.iter().map(|h| h.0).collect();
        let time = x[0];
        let ticks = c.state.ticks as f64;
        let tick_s = export.model.steps_per_tick as f64 * export.model.timestep.0;
        assert!(
            (time - ticks * tick_s).abs() < 1e-9,
            "{time} vs {ticks} ticks"
        );
        // The free joint's orientation quaternion, the robot at rest, no force applied.
        let qpos = segment("qpos").offset;
        let q = &x[qpos + 3..qpos + 7];
        assert!(
            (q.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-9,
            "{q:?}"
        );
        let qvel = segment("qvel");
        assert!(
            x[qvel.offset..qvel.offset + qvel.size]
                .iter()
                .all(|v| v.abs() < 0.2)
        );
        let xfrc = segment("xfrc_applied");
        assert!(
            x[xfrc.offset..xfrc.offset + xfrc.size]
                .iter()
                .all(|&v| v == 0.0)
        );
    }
}

#[test]
fn the_export_round_trips_bit_for_bit() {
    let Library {
        model,
        export,
        canonical,
    } = library();
    let text = export.to_json();
    let read = InitialExport::from_json(&text).unwrap();
    assert_eq!(&read, export);
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    for (class, c) in &read.classes {
        let state = &canonical[class].state;
        let record = state.record();
        // Every hex string decodes to the state's bits.
        let s = &value["classes"][class.name()]["state"];
        let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(hex_words(&s["integration"]), bits(&record.integration));
        assert_eq!(hex_words(&s["servo_target"]), bits(&record.servo_target));
        assert_eq!(
            hex_words(&s["servo_setpoint"]),
            bits(&record.servo_setpoint)
        );
        let speeds: Vec<u64> = s["recent_speeds"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(hex_words)
            .collect();
        let flat: Vec<f64> = record.recent_speeds.iter().flatten().copied().collect();
        assert_eq!(speeds, bits(&flat));
        assert_eq!(c.state.record(), record);
        // The record restores to the canonical state: its digest is the exported one.
        let restored = RobotSnapshot::from_record(model, &c.state.record()).unwrap();
        assert_eq!(restored.digest(), c.sha256, "{class:?}");
        assert_eq!(restored.bits(), state.bits(), "{class:?}");
    }
    // As a search takes them: the same states and outcomes as the canonical ones.
    let states = read.initial_states(model).unwrap();
    assert_eq!(states.len(), canonical.len());
    for (class, s) in &states {
        let c = &canonical[class];
        assert_eq!(s.trial, c.trial);
        assert_eq!(s.outcome, c.outcome, "{class:?}");
        assert_eq!(s.outcome.run_up_ticks, c.outcome.run_up_ticks);
        assert_eq!(s.state.bits(), c.state.bits());
    }
}

/// The recipe of docs/search.md, from the JSON's hex strings alone:
/// `hashlib.sha256(b''.join(w.to_bytes(8, 'little') for w in words)).hexdigest()`.
#[test]
fn the_documented_digest_recipe_is_the_digest() {
    let Library {
        export, canonical, ..
    } = library();
    let sha256 = |words: &[u64]| -> String {
        let mut h = Sha256::new();
        for w in words {
            h.update(w.to_le_bytes());
        }
        h.finalize().iter().map(|b| format!("{b:02x}")).collect()
    };
    // The docs' tiny case: the words 1.0 and 2.
    assert_eq!(
        sha256(&[1f64.to_bits(), 2]),
        "5f5442aca5dde228f391744ae287e35ef3c8a946e65683782e7039185e66a5eb"
    );
    let value: serde_json::Value = serde_json::from_str(&export.to_json()).unwrap();
    for (name, c) in value["classes"].as_object().unwrap() {
        let s = &c["state"];
        let mut words = hex_words(&s["integration"]);
        words.extend(hex_words(&s["servo_target"]));
        words.extend(hex_words(&s["servo_setpoint"]));
        words.push(s["ticks"].as_u64().unwrap());
        for pair in s["recent_speeds"].as_array().unwrap() {
            words.extend(hex_words(pair));
        }
        words.push(s["recent_next"].as_u64().unwrap());
        words.push(s["recent_len"].as_u64().unwrap());
        let digest = sha256(&words);
        assert_eq!(c["sha256"], digest.as_str(), "{name}");
        let class: Posture = name.parse().unwrap();
        assert_eq!(digest, canonical[&class].state.digest(), "{name}");
        assert_eq!(words, canonical[&class].state.bits(), "{name}");
    }
}

/// One hex digit of `class`'s integration state changed.
fn damaged(json: &str, class: &str) -> String {
    let mut value: serde_json::Value = serde_json::from_str(json).unwrap();
    let digit = &mut value["classes"][class]["state"]["integration"][5];
    let mut s = digit.as_str().unwrap().to_owned();
    let last = s.pop().unwrap();
    s.push(if last == '0' { '1' } else { '0' });
    *digit = s.into();
    serde_json::to_string_pretty(&value).unwrap()
}

#[test]
fn a_damaged_export_is_refused_naming_the_class() {
    let Library { model, export, .. } = library();
    let text = damaged(&export.to_json(), "Left");
    let read = InitialExport::from_json(&text).unwrap();
    let err = read.initial_states(model).unwrap_err().to_string();
    assert!(
        err.contains("class Left") && err.contains("sha256"),
        "{err}"
    );
    // Another version is refused as such.
    let mut value: serde_json::Value = serde_json::from_str(&export.to_json()).unwrap();
    value["format_version"] = 2.into();
    let err = InitialExport::from_json(&value.to_string())
        .unwrap_err()
        .to_string();
    assert!(err.contains("version 2;"), "{err}");
    // Classes removed, or contradicting the unreached list: refused before any state is read.
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit); 4] = [
        ("Head is neither exported", |v| {
            v["classes"] = serde_json::json!({})
        }),
        ("Back is neither exported", |v| {
            v["classes"].as_object_mut().unwrap().remove("Back");
        }),
        ("Left is both exported", |v| {
            v["unreached"] = serde_json::json!(["Left"])
        }),
        ("only a scan of every trial", |v| {
            let cut = v["classes"].as_object_mut().unwrap().remove("Back");
            assert!(cut.is_some());
            v["unreached"] = serde_json::json!(["Back"]);
            v["trials_scanned"] = 1.into();
        }),
    ];
    // Other servo parameters: the differing field named as files write it.
    let settings = CellSettings::default();
    let mut servo = settings.servo;
    servo.speed_rad_s *= 2.0;
    let err = export
        .check_for(model, &servo, &GaitParams::builtin())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("servo.speed_rad_s 6.98")
            && err.contains("there, 13.9")
            && !err.contains("ServoParams"),
        "{err}"
    );
    for (says, edit) in edits {
        let mut value: serde_json::Value = serde_json::from_str(&export.to_json()).unwrap();
        edit(&mut value);
        let err = InitialExport::from_json(&value.to_string())
            .unwrap_err()
            .to_string();
        assert!(err.contains(says), "{says}: {err}");
    }
    // Through the binary: refused before any search, naming the file and the class.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("damaged.json");
    std::fs::write(&path, &text).unwrap();
    let (code, _, stderr) = runner(&[
        "search",
        "--vocabulary",
        VOCABULARY,
        "--depth",
        "1",
        "--from",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains(path.to_str().unwrap()) && stderr.contains("class Left"),
        "{stderr}"
    );
}

#[test]
fn the_binary_prints_the_library_export_as_json() {
    let Binary {
        file, json, table, ..
    } = binary();
    let printed: serde_json::Value = serde_json::from_str(json).expect("stdout is JSON");
    let library = serde_json::to_value(&library().export).unwrap();
    assert_eq!(printed, library);
    // --out writes the same document; stdout then holds the table.
    assert_eq!(&std::fs::read_to_string(file).unwrap(), json);
    for class in Posture::FALLEN {
        let c = &library["classes"][class.name()];
        let row = table
            .lines()
            .find(|l| l.trim_start().starts_with(class.name()))
            .unwrap_or_else(|| panic!("no row for {class:?}: {table}"));
        let prefix = &c["sha256"].as_str().unwrap()[..16];
        assert!(row.contains(prefix), "{row}");
        assert!(row.contains(&c["trial"].to_string()), "{row}");
    }
    println!("export: {} bytes", json.len());
}

#[test]
fn search_from_the_export_equals_the_search() {
    let file = binary().file.to_str().unwrap().to_owned();
    let search = |extra: &[&str]| {
        let mut args = vec![
            "search",
            "--vocabulary",
            VOCABULARY,
            "--depth",
            "1",
            "--json",
        ];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = runner(&args);
        assert_eq!(code, 0, "{stderr}");
        let mut v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        let timings = v.as_object_mut().unwrap().remove("timings").unwrap();
        (v, timings)
    };
    let ((plain, _), (from, timings)) = std::thread::scope(|s| {
        let plain = s.spawn(|| search(&[]));
        let from = s.spawn(|| search(&["--from", &file]));
        (plain.join().unwrap(), from.join().unwrap())
    });
    assert_eq!(from, plain);
    assert!(plain["steps"]["search"].as_u64().unwrap() > 0, "{plain}");
    for (class, p) in plain["initial_positions"].as_object().unwrap() {
        assert_eq!(p["reachable"], true, "{class}");
    }
    // Nothing was knocked down: the knockdown's steps are the export's, as defined.
    assert_eq!(timings["simulated"]["knockdown"], 0);
    assert_eq!(timings["simulated"]["run_up"], 0);
    assert!(timings["as_defined"]["knockdown"].as_u64().unwrap() > 0);
}

#[test]
fn search_from_refuses_another_head_or_a_seed() {
    let file = binary().file.to_str().unwrap().to_owned();
    let (code, _, stderr) = runner(&[
        "search",
        "--vocabulary",
        VOCABULARY,
        "--depth",
        "1",
        "--head",
        "vertical",
        "--from",
        &file,
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains(&file) && stderr.contains("--head original"),
        "{stderr}"
    );
    // The states carry their seed: --seed with --from is a usage error.
    let (code, _, stderr) = runner(&[
        "search",
        "--vocabulary",
        VOCABULARY,
        "--from",
        &file,
        "--seed",
        "2",
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("cannot be used with"), "{stderr}");
}
