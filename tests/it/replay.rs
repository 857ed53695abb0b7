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

/// Every frame's /tf is the kinematics of that frame's /state: the logged model (its MJB), the
/// logged qpos, MuJoCo's `mj_kinematics`, every body's translation and rotation bit for bit.
#[test]
fn every_frames_poses_are_the_kinematics_of_its_logged_state() {
    for cell in CELLS {
        let logged = LoggedCell::parse(&log_bytes(cell)).unwrap();
        let model = logged.model().unwrap();
        let mut data = minidog::mujoco::Data::new(model.model.clone()).unwrap();
        let mut frames = 0;
        for sequence in &logged.sequences {
            let poses = sequence.messages.iter().filter(|m| m.topic == "/tf");
            let mut n = 0;
            for (message, frame) in poses.zip(&sequence.frames) {
                data.qpos_mut().copy_from_slice(&frame.qpos);
                data.kinematics().unwrap();
                let tf = FrameTransforms::decode(&message.data[..]).unwrap();
                assert_eq!(tf.transforms.len(), model.model.nbody() - 1);
                for (i, t) in tf.transforms.iter().enumerate() {
                    let (p, q) = (data.xpos()[i + 1], data.xquat()[i + 1]);
                    let (tr, ro) = (
                        t.translation.as_ref().unwrap(),
                        t.rotation.as_ref().unwrap(),
                    );
                    let logged = [tr.x, tr.y, tr.z, ro.w, ro.x, ro.y, ro.z].map(f64::to_bits);
                    let derived = [p[0], p[1], p[2], q[0], q[1], q[2], q[3]].map(f64::to_bits);
                    assert_eq!(
                        logged,
                        derived,
                        "{cell} sequence {} body {}",
                        sequence.id,
                        i + 1
                    );
                }
                n += 1;
            }
            assert_eq!(n, sequence.frames.len(), "{cell}: one /tf per frame");
            frames += n;
        }
        assert!(frames > 100, "{cell}: {frames} frames");
    }
}

/// `/physics`, one message per frame, says what MuJoCo computes at the frame's state: at the
/// end of a knockdown story (the robot at rest) the contacts carry its weight; a saturated
/// motor's torque is at its limit, an unsaturated one's within it; the push shows as an applied
/// force on the head during the knockdown story.
#[test]
fn physics_frames_carry_contacts_forces_and_saturation() {
    let logged = LoggedCell::parse(&log_bytes(CELLS[0])).unwrap();
    let model = logged.model().unwrap();
    let weight: f64 = model.model.body_mass().iter().sum::<f64>() * 9.81;
    let limit = |motor: &str| {
        let m = minidog::robot::MOTORS
            .iter()
            .find(|m| m.joint_name() == motor)
            .unwrap();
        model.model.force_range(model.actuator[m.index()]).unwrap()
    };
    let (mut frames, mut pushed, mut saturated, mut rests) = (0, 0, 0, 0);
    for sequence in &logged.sequences {
        let messages: Vec<serde_json::Value> = sequence
            .messages
            .iter()
            .filter(|m| m.topic == "/physics")
            .map(|m| serde_json::from_slice(&m.data).unwrap())
            .collect();
        assert_eq!(messages.len(), sequence.frames.len(), "{}", sequence.id);
        for p in &messages {
            for m in minidog::robot::MOTORS {
                let name = m.joint_name();
                let f = p[format!("actuator_force_{name}")].as_f64().unwrap();
                let [lo, hi] = limit(name);
                assert!(lo <= f && f <= hi, "{name}: {f} outside [{lo}, {hi}]");
                let at_limit = f <= lo + 1e-9 * lo.abs() || f >= hi - 1e-9 * hi.abs();
                assert_eq!(p[format!("saturated_{name}")].as_u64() == Some(1), at_limit);
                saturated += usize::from(at_limit);
            }
            let applied = p["applied"].as_array().unwrap();
            if applied.iter().any(|a| a["body"] == "head") {
                pushed += 1;
            }
        }
        frames += messages.len();
        // A knockdown story ends with the robot at rest: the ground carries its weight (flat
        // ground: the normals are vertical).
        if sequence.id >= minidog::paper::STORY_SEQUENCE_IDS {
            let last = messages.last().unwrap();
            let normal = last["contact_normal_force_n"].as_f64().unwrap();
            assert!(
                (normal - weight).abs() < 0.02 * weight,
                "sequence {}: contacts carry {normal} N of {weight} N",
                sequence.id
            );
            rests += 1;
        }
    }
    assert!(
        frames > 100 && pushed > 0 && rests > 0,
        "{frames} frames, {pushed} pushed, {rests} rests"
    );
    eprintln!(
        "{frames} frames, {pushed} with the push applied, {saturated} saturated motor-frames"
    );
}

/// docs/logs.md's recipe for re-simulating frames outside the project, followed with MuJoCo
/// alone (no `Robot`): from a key frame's integration state, each tick's ctrl from the next
/// frame's setpoints and its applied forces from `/physics`, then the tick's `mj_step` calls;
/// every following frame's qpos, qvel and act are the log's bit for bit (the knockdown stories,
/// push included, and the stand-ups of the flat log).
#[test]
fn frames_re_simulate_outside_the_project_as_docs_logs_says() {
    let logged = LoggedCell::parse(&log_bytes(CELLS[0])).unwrap();
    let model = logged.model().unwrap();
    let steps = (0.01 / model.model.timestep()).round() as usize;
    let mut data = minidog::mujoco::Data::new(model.model.clone()).unwrap();
    let head = model
        .model
        .id(minidog::mujoco::ObjType::Body, "head")
        .unwrap();
    let mut ticks = 0;
    for sequence in &logged.sequences {
        let applied: Vec<[f64; 6]> = sequence
            .messages
            .iter()
            .filter(|m| m.topic == "/physics")
            .map(|m| {
                let p: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
                let mut w = [0.0; 6];
                for a in p["applied"].as_array().unwrap() {
                    assert_eq!(a["body"], "head", "only the head is pushed");
                    for (i, x) in a["force"].as_array().unwrap().iter().enumerate() {
                        w[i] = x.as_f64().unwrap();
                    }
                }
                w
            })
            .collect();
        let key = sequence.frames[0]
            .state
            .as_ref()
            .expect("frame 0 is a key frame");
        let snapshot = minidog::mujoco::Snapshot::from_values(key.integration.clone());
        data.restore(&snapshot).unwrap();
        data.forward().unwrap();
        let frames = sequence.frames.iter().zip(&applied).enumerate().skip(1);
        for (k, (next, applied)) in frames {
            for m in minidog::robot::MOTORS {
                data.ctrl_mut()[model.actuator[m.index()]] = next.servo_setpoint[m.index()];
            }
            for (b, w) in data.xfrc_applied_mut().iter_mut().enumerate() {
                *w = if b == head { *applied } else { [0.0; 6] };
            }
            for _ in 0..steps {
                data.step().unwrap();
            }
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(data.qpos()),
                bits(&next.qpos),
                "sequence {} frame {k}",
                sequence.id
            );
            assert_eq!(
                bits(data.qvel()),
                bits(&next.qvel),
                "sequence {} frame {k}",
                sequence.id
            );
            assert_eq!(
                bits(data.act()),
                bits(&next.act),
                "sequence {} frame {k}",
                sequence.id
            );
            ticks += 1;
        }
    }
    assert!(ticks > 1000, "{ticks} ticks");
}

/// Every body of every frame lies on the ground plate the scene shows at that time, measured
/// along the plate (on up22, along the slope): the plate grows when the robot goes further.
#[test]
fn every_pose_lies_on_the_ground_plate() {
    use minidog::experiment::log::plate_reach;
    for cell in CELLS {
        let logged = LoggedCell::parse(&log_bytes(cell)).unwrap();
        let model = logged.model().unwrap();
        let mut checked = 0;
        for sequence in &logged.sequences {
            let mut half = None;
            for message in &sequence.messages {
                match message.topic.as_str() {
                    "/scene" => {
                        let update = SceneUpdate::decode(&message.data[..]).unwrap();
                        if let Some(g) = update.entities.iter().find(|e| e.id == "ground") {
                            half = Some(g.cubes[0].size.as_ref().unwrap().x / 2.0);
                        }
                    }
                    "/tf" => {
                        let half = half.expect("a ground before the first pose");
                        let tf = FrameTransforms::decode(&message.data[..]).unwrap();
                        for t in &tf.transforms {
                            let p = t.translation.as_ref().unwrap();
                            let reach = plate_reach(&model.ground, [p.x, p.y, p.z]);
                            assert!(reach <= half, "{cell} {}: {reach} > {half}", sequence.id);
                            checked += 1;
                        }
                    }
                    _ => {}
                }
            }
        }
        assert!(checked > 1000, "{cell}: {checked}");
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
        // Every channel is re-derived: a changed byte in the first message of each topic (the
        // knockdown's scene, transforms, plotted numbers, notes, its own header and a state
        // whose values parse as before) is found at that message.
        let story = &logged.sequences[0];
        assert!(matches!(story.header.recipe, Recipe::Knockdown { .. }));
        for topic in ["/sequence", "/log", "/scene", "/tf", "/robot", "/state"] {
            let index = story
                .messages
                .iter()
                .position(|m| m.topic == topic)
                .unwrap_or_else(|| panic!("{cell}: no {topic} message"));
            let mut damaged = story.clone();
            let data = &mut damaged.messages[index].data;
            let at = data.len() / 2;
            data[at] ^= 0x01;
            match recipe::verify(&model, &damaged).unwrap() {
                Verdict::Message { index: found, what } => {
                    assert_eq!(found, index, "{cell} {topic}: {what}");
                    assert!(what.starts_with(topic), "{cell} {topic}: {what}");
                }
                other => panic!("{cell} {topic}: {other:?}"),
            }
        }
        // A message removed from the middle of a sequence, or one too many at its end.
        let mut damaged = story.clone();
        let tf = damaged
            .messages
            .iter()
            .rposition(|m| m.topic == "/tf")
            .unwrap();
        damaged.messages.remove(tf);
        assert!(matches!(
            recipe::verify(&model, &damaged).unwrap(),
            Verdict::Message { index, .. } if index == tf
        ));
        let mut damaged = story.clone();
        damaged.messages.push(damaged.messages[1].clone());
        match recipe::verify(&model, &damaged).unwrap() {
            Verdict::Message { what, .. } => assert!(what.contains("re-derived"), "{what}"),
            other => panic!("{cell}: {other:?}"),
        }
    }
}

/// `bytes` written again as an MCAP file with the same schemas, channels, metadata and
/// attachments, keeping the messages `keep` accepts (given the id of the sequence each belongs
/// to) and the metadata records `keep_metadata` accepts.
fn rewritten(
    bytes: &[u8],
    keep: impl Fn(&mcap::Message, u64) -> bool,
    keep_metadata: impl Fn(&str) -> bool,
) -> Vec<u8> {
    let mut writer = mcap::Writer::new(std::io::Cursor::new(Vec::new())).unwrap();
    let mut sequence = None;
    for message in mcap::MessageStream::new(bytes).unwrap() {
        let message = message.unwrap();
        if message.channel.topic == "/sequence" {
            let v: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
            sequence = v["id"].as_u64();
        }
        if keep(&message, sequence.unwrap()) {
            writer.write(&message).unwrap();
        }
    }
    let summary = mcap::Summary::read(bytes).unwrap().unwrap();
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(bytes, index).unwrap();
        if keep_metadata(&m.name) {
            writer.write_metadata(&m).unwrap();
        }
    }
    for index in &summary.attachment_indexes {
        writer
            .attach(&mcap::read::attachment(bytes, index).unwrap())
            .unwrap();
    }
    writer.finish().unwrap();
    writer.into_inner().into_inner()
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

    let bytes = std::fs::read(&log).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let logged = LoggedCell::parse(&bytes).unwrap();
    assert_eq!(logged.contents.len(), logged.sequences.len());
    assert!(logged.against_contents().is_empty());
    // The same file rewritten whole replays as the original: the rewriting keeps everything.
    let path = dir.path().join("whole.mcap");
    std::fs::write(&path, rewritten(&bytes, |_, _| true, |_| true)).unwrap();
    let (code, text) = replay(&path, &[]);
    assert_eq!(code, Some(0), "{text}");
    // A whole sequence removed (each in turn, the others' messages intact): named, exit 1,
    // also when only another sequence is replayed.
    for (k, &(id, frames)) in logged.contents.iter().enumerate() {
        let path = dir.path().join(format!("without{k}.mcap"));
        std::fs::write(&path, rewritten(&bytes, |_, s| s != id, |_| true)).unwrap();
        let other = logged.contents[(k + 1) % logged.contents.len()]
            .0
            .to_string();
        for args in [vec![], vec!["--sequence", other.as_str()]] {
            let (code, text) = replay(&path, &args);
            assert_eq!(code, Some(1), "without {id}: {text}");
            assert!(
                text.contains(&format!(
                    "sequence {id} ({frames} frames) is listed in the log's contents but missing"
                )) && text.contains("DIFFERENT"),
                "without {id}: {text}"
            );
        }
    }
    // The last frame of a sequence removed (its /state with the rest of its tick): exit 1.
    let last = logged.sequences.last().unwrap();
    let total = last.frames.len() as u64;
    let is_last_frame = |m: &mcap::Message| {
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        v["frame"].as_u64() == Some(total - 1)
    };
    let cut = rewritten(
        &bytes,
        |m, s| !(s == last.id && m.channel.topic == "/state" && is_last_frame(m)),
        |_| true,
    );
    let path = dir.path().join("short.mcap");
    std::fs::write(&path, cut).unwrap();
    let (code, text) = replay(&path, &[]);
    assert_eq!(code, Some(1), "{text}");
    assert!(
        text.contains(&format!(
            "sequence {} has {} frames; the log's contents list {total}",
            last.id,
            total - 1
        )),
        "{text}"
    );
    // A log without the contents record (an older runner's, or damaged): refused, exit 2.
    let path = dir.path().join("old.mcap");
    std::fs::write(&path, rewritten(&bytes, |_, _| true, |n| n != "contents")).unwrap();
    let (code, text) = replay(&path, &[]);
    assert_eq!(code, Some(2), "{text}");
    assert!(
        text.contains("no \"contents\" metadata record") && text.contains("re-run its cell"),
        "{text}"
    );

    // A bit flipped in each chunk's stored CRC, in turn (the records themselves decompress
    // and replay as before): refused by the chunk's CRC (exit 2), never replayed as if whole.
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(!summary.chunk_indexes.is_empty());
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
    let fields_of = |name: &str| {
        let schema = summary.schemas.values().find(|s| s.name == name).unwrap();
        let schema: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        schema["properties"].as_object().unwrap().clone()
    };
    let (robot, physics) = (
        fields_of("minidog.RobotState"),
        fields_of("minidog.Physics"),
    );
    let mut paths = 0;
    for (id, config) in layout["configById"].as_object().unwrap() {
        for p in config["paths"].as_array().into_iter().flatten() {
            let value = p["value"].as_str().unwrap();
            let (topic, field) = value.split_once('.').unwrap();
            assert!(topics.contains(&topic), "{id}: {value}");
            let fields = if topic == "/physics" {
                &physics
            } else {
                &robot
            };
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
        12 + 2 + 2,
        "every motor's angle and target, primitive and reward, contact force and saturation"
    );
    // The 3D panel follows the robot.
    assert_eq!(layout["configById"]["3D!minidog"]["followTf"], "hind");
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

/// An MP4 is written atomically: a failing ffmpeg (here a stand-in on PATH that writes half a
/// file and fails) leaves neither the film nor a temporary file; a succeeding one leaves just
/// the film, with what ffmpeg wrote.
#[test]
fn runner_render_writes_an_mp4_atomically() {
    use std::os::unix::fs::PermissionsExt;
    let log = results().join("logs").join(format!("{}.mcap", CELLS[0]));
    let dir = results().join("mp4");
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let ffmpeg = bin.join("ffmpeg");
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let films = dir.join("films");
    for (succeeds, code) in [(false, 2), (true, 0)] {
        let exit = if succeeds { 0 } else { 1 };
        // The last argument is the output; stdin is the frames.
        let script = format!(
            "#!/bin/sh\n[ \"$1\" = -version ] && exit 0\nfor a; do out=$a; done\n\
             cat > /dev/null\nprintf 'half an mp4' > \"$out\"\nexit {exit}\n"
        );
        std::fs::write(&ffmpeg, script).unwrap();
        std::fs::set_permissions(&ffmpeg, std::fs::Permissions::from_mode(0o755)).unwrap();
        let _ = std::fs::remove_dir_all(&films);
        std::fs::create_dir_all(&films).unwrap();
        let out = films.join("film.mp4");
        let o = Command::new(env!("CARGO_BIN_EXE_runner"))
            .env("PATH", &path)
            .arg("render")
            .arg(&log)
            .args(["--sequence", "0", "--width", "32", "--height", "24"])
            .args(["--fps", "5", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(code), "{text}");
        let left: Vec<String> = std::fs::read_dir(&films)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        if succeeds {
            assert_eq!(left, ["film.mp4"], "{text}");
            assert_eq!(std::fs::read(&out).unwrap(), b"half an mp4");
        } else {
            assert!(left.is_empty(), "left behind: {left:?}; {text}");
            assert!(text.contains("ffmpeg failed"), "{text}");
            assert!(o.stdout.is_empty());
        }
    }
}
