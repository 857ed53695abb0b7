//! Self-contained, replayable logs: a real grid (one vocabulary, one head, flat and a slope,
//! depth 2) logs each cell; every log carries its model, MJCF and experiment.json, tells the
//! knockdown story of each initial state (push arrow, fall, rest in the Log channel) before the
//! stand-ups, and `runner replay` re-simulates every sequence bit for bit from the log alone.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use foxglove::Decode;
use foxglove::schemas::{FrameTransforms, Log, SceneUpdate};
use minidog::experiment::log::recipe::{self, LoggedCell, Recipe, Verdict};
use minidog::experiment::log::{
    EXPERIMENT_ATTACHMENT, MJB_ATTACHMENT, MJB_MEDIA_TYPE, MJCF_ATTACHMENT, MJCF_MEDIA_TYPE,
};
use minidog::experiment::{Experiment, RunOptions};
use minidog::mujoco::Model;
use minidog::paper::{PaperCells, STORY_SEQUENCE_IDS};

const CELLS: [&str; 2] = ["V1_original_flat", "V1_original_up22"];

/// The grid's results folder, computed once for every test of this file.
fn results() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    &DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let vocabularies =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/vocabularies.yaml");
        let yaml = format!(
            "name: replay\nseed: 7\ngrid:\n  vocabularies: [V1]\n  heads: [original]\n  \
             grounds: [flat, up22]\nsearch:\n  depth: 2\n  hold_s: 0.75\nvocabularies: {}\n\
             learning:\n  enabled: false\nlogging: solutions\n",
            vocabularies.display()
        );
        let file = dir.path().join("replay.yaml");
        std::fs::write(&file, yaml).unwrap();
        let exp = Experiment::load(&file).unwrap();
        let out = dir.path().join("out");
        let computer = PaperCells::new(&exp).unwrap();
        let report = minidog::experiment::run(&exp, &computer, &RunOptions::new(&out, 2)).unwrap();
        assert_eq!(report.ok, 2);
        (dir, out)
    })
    .1
}

fn log_bytes(cell: &str) -> Vec<u8> {
    std::fs::read(results().join("logs").join(format!("{cell}.mcap"))).unwrap()
}

#[test]
fn logs_carry_their_model_mjcf_and_experiment() {
    let out = results();
    let experiment_json = std::fs::read(out.join("experiment.json")).unwrap();
    for cell in CELLS {
        let bytes = log_bytes(cell);
        let logged = LoggedCell::parse(&bytes).unwrap();
        assert!(logged.missing_attachments().is_empty(), "{cell}");
        let (media, mjb) = &logged.attachments[MJB_ATTACHMENT];
        assert_eq!(media, MJB_MEDIA_TYPE);
        let model = Model::from_mjb(mjb, "test").unwrap();
        let (media, mjcf) = &logged.attachments[MJCF_ATTACHMENT];
        assert_eq!(media, MJCF_MEDIA_TYPE);
        let from_xml = Model::from_xml_str(std::str::from_utf8(mjcf).unwrap()).unwrap();
        assert_eq!(
            (model.nq(), model.nv(), model.nbody(), model.ngeom()),
            (
                from_xml.nq(),
                from_xml.nv(),
                from_xml.nbody(),
                from_xml.ngeom()
            ),
            "{cell}: the MJCF compiles to the model the MJB holds"
        );
        assert!(std::str::from_utf8(mjcf).unwrap().contains("<mujoco"));
        assert_eq!(
            logged.attachments[EXPERIMENT_ATTACHMENT],
            ("application/json".to_owned(), experiment_json.clone()),
            "{cell}: experiment.json as the results folder has it"
        );
        assert_eq!(logged.metadata["cell"], cell);
        assert_eq!(
            logged.model().unwrap().model.nq(),
            model.nq(),
            "{cell}: the replay model"
        );
    }
}

#[test]
fn every_logged_sequence_replays_bit_for_bit() {
    for cell in CELLS {
        let logged = LoggedCell::parse(&log_bytes(cell)).unwrap();
        let model = logged.model().unwrap();
        assert!(!logged.sequences.is_empty(), "{cell}");
        let mut kinds = std::collections::BTreeSet::new();
        for s in &logged.sequences {
            kinds.insert(match &s.header.recipe {
                Recipe::Knockdown { .. } => "knockdown",
                Recipe::Primitives { .. } => "primitives",
            });
            let verdict = recipe::verify(&model, s).unwrap();
            assert_eq!(
                verdict,
                Verdict::Identical {
                    frames: s.frames.len()
                },
                "{cell}: sequence {} ({})",
                s.id,
                s.label
            );
        }
        assert!(kinds.contains("knockdown"), "{cell}: {kinds:?}");
        if cell.ends_with("flat") {
            assert!(kinds.contains("primitives"), "{cell}: {kinds:?}");
        }
        // A changed value anywhere is found at its frame.
        let mut damaged = logged.sequences[0].clone();
        let k = damaged.frames.len() / 2;
        damaged.frames[k].qvel[3] = f64::from_bits(damaged.frames[k].qvel[3].to_bits() ^ 1);
        match recipe::verify(&model, &damaged).unwrap() {
            Verdict::Differs { frame, what } => {
                assert_eq!(frame, k);
                assert!(what.starts_with("qvel[3]"), "{what}");
            }
            other => panic!("{cell}: {other:?}"),
        }
        let mut damaged = logged.sequences[0].clone();
        damaged.header.start.integration[2] += 1e-9;
        let err = recipe::verify(&model, &damaged).unwrap_err();
        assert!(err.contains("sha256"), "{err}");
    }
}

#[test]
fn a_flat_log_tells_the_knockdown_story_then_the_stand_ups() {
    let bytes = log_bytes(CELLS[0]);
    let messages: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .collect();
    let record: serde_json::Value = serde_json::from_slice(
        &std::fs::read(results().join("cells").join(format!("{}.json", CELLS[0]))).unwrap(),
    )
    .unwrap();
    let reachable = record["result"]["initial_positions"]
        .as_object()
        .unwrap()
        .values()
        .filter(|p| p["reachable"] == true)
        .count();
    let sequences: Vec<serde_json::Value> = messages
        .iter()
        .filter(|m| m.channel.topic == "/sequence")
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    let stories = sequences
        .iter()
        .filter(|s| s["id"].as_u64().unwrap() >= STORY_SEQUENCE_IDS)
        .count();
    assert_eq!(stories, reachable, "one knockdown per initial state");
    // The stories come first.
    assert!(
        sequences[..stories]
            .iter()
            .all(|s| s["recipe"]["kind"] == "knockdown")
    );

    let notes: Vec<String> = messages
        .iter()
        .filter(|m| m.channel.topic == "/log")
        .map(|m| Log::decode(&m.data[..]).unwrap().message)
        .collect();
    for needle in [
        "push on the head",
        "fall detected",
        "at rest: ",
        "primitive 1: ",
    ] {
        assert!(
            notes.iter().any(|n| n.contains(needle)),
            "{needle}: {notes:?}"
        );
    }

    // The push is drawn as an arrow, then removed; the plate covers every pose.
    let scenes: Vec<SceneUpdate> = messages
        .iter()
        .filter(|m| m.channel.topic == "/scene")
        .map(|m| SceneUpdate::decode(&m.data[..]).unwrap())
        .collect();
    let arrows = scenes
        .iter()
        .flat_map(|s| &s.entities)
        .filter(|e| e.id == "push" && !e.arrows.is_empty())
        .count();
    let deletions = scenes
        .iter()
        .flat_map(|s| &s.deletions)
        .filter(|d| d.id == "push")
        .count();
    assert!(arrows > 0 && deletions >= stories, "{arrows} {deletions}");
    let plate = scenes
        .iter()
        .flat_map(|s| &s.entities)
        .find(|e| e.id == "ground")
        .unwrap()
        .cubes[0]
        .size
        .unwrap()
        .x;
    let reach = messages
        .iter()
        .filter(|m| m.channel.topic == "/tf")
        .flat_map(|m| FrameTransforms::decode(&m.data[..]).unwrap().transforms)
        .map(|t| {
            let p = t.translation.unwrap();
            p.x.abs().max(p.y.abs())
        })
        .fold(0.0, f64::max);
    assert!(
        plate / 2.0 >= reach,
        "plate {plate} m, robot reaches {reach} m"
    );

    // Frames carry simulator time: a story starts at the spawn, so near 0 s.
    let first_robot: serde_json::Value = serde_json::from_slice(
        &messages
            .iter()
            .find(|m| m.channel.topic == "/robot")
            .unwrap()
            .data,
    )
    .unwrap();
    assert!(
        first_robot["time_s"].as_f64().unwrap() < 0.1,
        "{first_robot}"
    );
}

#[test]
fn runner_replay_checks_a_log_and_names_a_missing_sequence() {
    let log = results().join("logs").join(format!("{}.mcap", CELLS[1]));
    // `runner replay FILE ARGS`: exit code, stdout then stderr.
    let replay = |file: &Path, args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_runner"))
            .arg("replay")
            .arg(file)
            .args(args)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr),
        )
    };
    let run = |args: &[&str]| replay(&log, args);
    let (code, text) = run(&[]);
    assert_eq!(code, Some(0), "{text}");
    assert!(
        text.contains("every frame identical, bit for bit"),
        "{text}"
    );
    let (code, text) = run(&["--sequence", "2000000", "--json"]);
    assert_eq!(code, Some(0), "{text}");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["sequences"][0]["verdict"], "identical");
    let (code, text) = run(&["--sequence", "77"]);
    assert_eq!(code, Some(2), "{text}");
    assert!(text.contains("no sequence 77"), "{text}");

    // A bit flipped in each chunk's stored CRC, in turn (the records themselves decompress
    // and replay as before): refused by the chunk's CRC (exit 2), never replayed as if whole.
    let bytes = std::fs::read(&log).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(!summary.chunk_indexes.is_empty());
    let dir = tempfile::tempdir().unwrap();
    for (i, chunk) in summary.chunk_indexes.iter().enumerate() {
        // Opcode (1 byte), record length (8), start and end time, uncompressed size (8 each).
        let at = (chunk.chunk_start_offset + 1 + 8 + 24) as usize;
        let mut damaged = bytes.clone();
        damaged[at] ^= 0x10;
        let path = dir.path().join(format!("damaged{i}.mcap"));
        std::fs::write(&path, &damaged).unwrap();
        let (code, text) = replay(&path, &[]);
        assert_eq!(code, Some(2), "chunk {i}: {text}");
        assert!(
            text.contains(&format!("damaged{i}.mcap")) && text.contains("Chunk CRC failed"),
            "chunk {i}: {text}"
        );
    }
    // Cut in half: says where it ends and what began before the cut (not "Bad magic number").
    let half = bytes.len() / 2;
    let path = dir.path().join("cut.mcap");
    std::fs::write(&path, &bytes[..half]).unwrap();
    let (code, text) = replay(&path, &[]);
    assert_eq!(code, Some(2), "{text}");
    assert!(
        text.contains(&format!("the log is truncated: it ends at byte {half}"))
            && text.contains("began before the cut"),
        "{text}"
    );
}

#[test]
fn the_foxglove_layout_names_only_what_logs_have() {
    let layout: serde_json::Value = serde_json::from_slice(
        &std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/foxglove/minidog.json"))
            .unwrap(),
    )
    .unwrap();
    let bytes = log_bytes(CELLS[0]);
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let topics: Vec<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    let robot_schema = summary
        .schemas
        .values()
        .find(|s| s.name == "minidog.RobotState")
        .unwrap();
    let schema: serde_json::Value = serde_json::from_slice(&robot_schema.data).unwrap();
    let fields = schema["properties"].as_object().unwrap();
    let mut paths = 0;
    for (id, config) in layout["configById"].as_object().unwrap() {
        for p in config["paths"].as_array().into_iter().flatten() {
            let value = p["value"].as_str().unwrap();
            let (topic, field) = value.split_once('.').unwrap();
            assert!(topics.contains(&topic), "{id}: {value}");
            assert!(fields.contains_key(field), "{id}: {value}");
            paths += 1;
        }
        for key in ["topicToRender", "topicPath"] {
            if let Some(topic) = config[key].as_str() {
                assert!(topics.contains(&topic), "{id}: {topic}");
            }
        }
        if let Some(t) = config["topics"].as_object() {
            assert!(t.keys().all(|k| topics.contains(&k.as_str())), "{id}");
        }
    }
    assert_eq!(
        paths,
        12 + 2,
        "every motor's angle and target, primitive and reward"
    );
    assert_eq!(layout["configById"]["3D!minidog"]["followTf"], "world");
}

#[test]
fn runner_render_films_a_logged_sequence_as_a_gif() {
    let log = results().join("logs").join(format!("{}.mcap", CELLS[0]));
    let out = results().join("film.gif");
    let o = Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg("render")
        .arg(&log)
        .args([
            "--sequence",
            "0",
            "--width",
            "64",
            "--height",
            "48",
            "--fps",
            "5",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{text}");
    let gif = std::fs::read(&out).unwrap();
    assert_eq!(&gif[..6], b"GIF89a", "{text}");
    assert_eq!(u16::from_le_bytes([gif[6], gif[7]]), 64);
    assert!(text.contains("frames of 64×48"), "{text}");
    let o = Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg("render")
        .arg(&log)
        .args(["--out", "film.avi"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{text}");
    assert!(text.contains(".gif or .mp4"), "{text}");
}
