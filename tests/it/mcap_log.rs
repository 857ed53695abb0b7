//! MCAP logs read back with the mcap crate: schemas, channels, counts, log times, CRCs, the
//! scene's primitives and the metadata, from a short gait run of the real robot.

use std::collections::BTreeMap;
use std::sync::Arc;

use foxglove::Decode;
use foxglove::schemas::{FrameTransforms, SceneUpdate};
use minidog::experiment::log::{
    CellLog, FrameScalars, KEYFRAME_EVERY, LOG_EPOCH_NS, LogAttachment, PROFILE, SEQUENCE_GAP_S,
    partial_path,
};
use minidog::mujoco::GeomShape;
use minidog::robot::gait::GaitParams;
use minidog::robot::model::{MjcfSource, PhysicsOverrides};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Head, Robot, RobotModel};

const TICKS: [u64; 2] = [150, 60];

struct Logged {
    bytes: Vec<u8>,
    model: Arc<RobotModel>,
    sim_seconds: f64,
}

fn log_gait(dir: &std::path::Path) -> Logged {
    let model = Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            Head::Vertical,
            "left22".parse().unwrap(),
            PhysicsOverrides::default(),
        )
        .unwrap(),
    );
    let path = dir.join("cell.mcap");
    let metadata: BTreeMap<String, String> =
        [("cell", "V1_vertical_left22"), ("config", "{\"seed\":1}")]
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v.to_owned()))
            .collect();
    let attachment = LogAttachment {
        name: "note.txt".into(),
        media_type: "text/plain".into(),
        data: b"attached".to_vec(),
    };
    let mut log = CellLog::create(&path, &metadata, vec![attachment]).unwrap();
    let mut robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
    let start = robot.snapshot();
    let gait = GaitParams::builtin();
    let mut sim_seconds = 0.0;
    for (id, ticks) in TICKS.into_iter().enumerate() {
        // The second sequence restarts from the same state: simulated time goes back, log
        // time must not.
        robot.restore(&start).unwrap();
        let details = serde_json::json!({ "what": "gait" });
        log.begin_sequence(id as u64, &format!("run {id}"), details)
            .unwrap();
        for t in 0..ticks {
            robot.set_targets(gait.targets(robot.time()));
            robot.tick().unwrap();
            let scalars = FrameScalars {
                primitive: Some(t as usize % 4),
                episode: Some(id as u64),
                reward: -1.0,
                push: None,
            };
            log.frame(&robot, &scalars).unwrap();
        }
        sim_seconds += ticks as f64 * robot.tick_seconds();
        log.end_sequence();
    }
    assert!(
        partial_path(&path).exists() && !path.exists(),
        "unfinished logs keep their temp name"
    );
    let (final_path, counts) = log.finish().unwrap();
    assert_eq!(final_path, path);
    assert!(!partial_path(&path).exists());
    assert_eq!((counts.sequences, counts.frames), (2, TICKS.iter().sum()));
    Logged {
        bytes: std::fs::read(&path).unwrap(),
        model,
        sim_seconds,
    }
}

#[test]
fn a_logged_gait_run_reads_back_complete_and_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let Logged {
        bytes,
        model,
        sim_seconds,
    } = log_gait(dir.path());
    let frames: u64 = TICKS.iter().sum();

    // Summary: schemas, channels, message counts; chunks are zstd.
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    let mut schemas: Vec<(String, String)> = summary
        .schemas
        .values()
        .map(|s| (s.name.clone(), s.encoding.clone()))
        .collect();
    schemas.sort();
    assert_eq!(
        schemas,
        [
            ("foxglove.FrameTransforms", "protobuf"),
            ("foxglove.Log", "protobuf"),
            ("foxglove.SceneUpdate", "protobuf"),
            ("minidog.Physics", "jsonschema"),
            ("minidog.RobotState", "jsonschema"),
            ("minidog.Sequence", "jsonschema"),
            ("minidog.State", "jsonschema"),
        ]
        .map(|(a, b)| (a.to_owned(), b.to_owned()))
    );
    let topic_of: BTreeMap<u16, String> = summary
        .channels
        .iter()
        .map(|(id, c)| (*id, c.topic.clone()))
        .collect();
    let stats = summary.stats.as_ref().unwrap();
    let count = |topic: &str| {
        let id = topic_of.iter().find(|(_, t)| *t == topic).unwrap().0;
        stats.channel_message_counts[id]
    };
    assert_eq!(count("/tf"), frames);
    assert_eq!(count("/robot"), frames);
    assert_eq!(count("/scene"), 2, "one scene per sequence");
    assert_eq!(count("/sequence"), 2);
    assert_eq!(count("/state"), frames);
    assert_eq!(count("/physics"), frames);
    assert_eq!(count("/log"), 2, "one note per sequence start");
    assert!(
        summary
            .chunk_indexes
            .iter()
            .all(|c| c.compression == "zstd")
    );
    assert!(!summary.chunk_indexes.is_empty());
    assert!(
        summary
            .chunk_indexes
            .iter()
            .all(|c| c.uncompressed_size > 0 && !c.message_index_offsets.is_empty()),
        "no empty chunk"
    );
    let header = mcap::read::LinearReader::new(&bytes)
        .unwrap()
        .find_map(|r| match r.unwrap() {
            mcap::records::Record::Header(h) => Some(h),
            _ => None,
        })
        .unwrap();
    assert_eq!(header.profile, PROFILE);
    // The attachment, with its media type, after the messages.
    assert_eq!(summary.attachment_indexes.len(), 1);
    let a = mcap::read::attachment(&bytes, &summary.attachment_indexes[0]).unwrap();
    assert_eq!(
        (a.name.as_str(), a.media_type.as_str(), &a.data[..]),
        ("note.txt", "text/plain", &b"attached"[..])
    );

    // CRCs: chunks (validated while streaming), data section, summary section.
    let options = enumset::EnumSet::only(mcap::read::Options::ValidateChunkCrcs);
    let messages: Vec<mcap::Message> = mcap::read::MessageStream::new_with_options(&bytes, options)
        .unwrap()
        .map(Result::unwrap)
        .collect();
    let footer = mcap::read::footer(&bytes).unwrap();
    let summary_start = footer.summary_start as usize;
    // DataEnd (opcode, length, crc) sits just before the summary.
    let data_end = summary_start - 13;
    assert_eq!(bytes[data_end], 0x0f, "DataEnd opcode");
    let stored = u32::from_le_bytes(bytes[summary_start - 4..summary_start].try_into().unwrap());
    assert_eq!(
        stored,
        crc32fast::hash(&bytes[..data_end]),
        "data section CRC"
    );
    let footer_crc_at = bytes.len() - 8 - 4;
    let stored = u32::from_le_bytes(bytes[footer_crc_at..footer_crc_at + 4].try_into().unwrap());
    assert_eq!(
        stored,
        crc32fast::hash(&bytes[summary_start..footer_crc_at]),
        "summary CRC"
    );

    // Log times never decrease; sequences are apart by the gap; the first starts at the epoch.
    // Per frame /tf, /robot, /state and /physics; per sequence /scene, /sequence and /log.
    assert_eq!(messages.len() as u64, 4 * frames + 2 + 2 + 2);
    assert!(messages.windows(2).all(|w| w[0].log_time <= w[1].log_time));
    assert_eq!(messages[0].log_time, LOG_EPOCH_NS);
    let seq_times: Vec<u64> = messages
        .iter()
        .filter(|m| m.channel.topic == "/sequence")
        .map(|m| m.log_time)
        .collect();
    let last_tf_of_first = messages
        .iter()
        .filter(|m| m.channel.topic == "/tf" && m.log_time < seq_times[1])
        .map(|m| m.log_time)
        .max()
        .unwrap();
    assert_eq!(
        seq_times[1],
        last_tf_of_first + (SEQUENCE_GAP_S * 1e9) as u64
    );
    let span = (messages.last().unwrap().log_time - seq_times[1]) as f64 * 1e-9;
    let tick = sim_seconds / frames as f64;
    assert!((span - (TICKS[1] - 1) as f64 * tick).abs() < 1e-6, "{span}");

    // The scene: each geom becomes its primitives in its body's frame; the ground a tilted box.
    let scene_msg = messages
        .iter()
        .find(|m| m.channel.topic == "/scene")
        .unwrap();
    let scene = SceneUpdate::decode(&scene_msg.data[..]).unwrap();
    let m = &model.model;
    let (mut cubes, mut spheres, mut cylinders) = (0, 0, 0);
    for g in (0..m.ngeom()).filter(|&g| g != model.geom_ground) {
        match m.geom_shape(g) {
            GeomShape::Box => cubes += 1,
            GeomShape::Sphere | GeomShape::Ellipsoid => spheres += 1,
            GeomShape::Cylinder => cylinders += 1,
            GeomShape::Capsule => {
                cylinders += 1;
                spheres += 2;
            }
            _ => {}
        }
    }
    let ground = scene.entities.iter().find(|e| e.id == "ground").unwrap();
    assert_eq!(ground.frame_id, "world");
    let q = ground.cubes[0]
        .pose
        .as_ref()
        .unwrap()
        .orientation
        .as_ref()
        .unwrap();
    let tilt = model.ground.tilt();
    assert!((q.w - tilt.w).abs() < 1e-12 && (q.x - tilt.i).abs() < 1e-12);
    let robot_entities: Vec<_> = scene.entities.iter().filter(|e| e.id != "ground").collect();
    let sum = |f: &dyn Fn(&foxglove::schemas::SceneEntity) -> usize| -> usize {
        robot_entities.iter().map(|e| f(e)).sum()
    };
    assert_eq!(sum(&|e| e.cubes.len()), cubes);
    assert_eq!(sum(&|e| e.spheres.len()), spheres);
    assert_eq!(sum(&|e| e.cylinders.len()), cylinders);
    let head = robot_entities
        .iter()
        .find(|e| e.frame_id == "head")
        .unwrap();
    // One primitive per head geom, three for a capsule (a cylinder and two end spheres).
    let expected: usize = model
        .geom_head
        .iter()
        .map(|&g| {
            if m.geom_shape(g) == minidog::mujoco::GeomShape::Capsule {
                3
            } else {
                1
            }
        })
        .sum();
    assert_eq!(
        head.cubes.len() + head.spheres.len() + head.cylinders.len(),
        expected
    );

    // Transforms: every body but the world, parented to world, named as in the MJCF.
    let tf_msg = messages.iter().find(|m| m.channel.topic == "/tf").unwrap();
    let tf = FrameTransforms::decode(&tf_msg.data[..]).unwrap();
    assert_eq!(tf.transforms.len(), m.nbody() - 1);
    assert!(tf.transforms.iter().all(|t| t.parent_frame_id == "world"));
    for body in ["hind", "front", "head"] {
        assert!(
            tf.transforms.iter().any(|t| t.child_frame_id == body),
            "{body}"
        );
    }
    // Every body frame a scene entity uses is one the transforms provide.
    for e in &robot_entities {
        assert!(
            tf.transforms.iter().any(|t| t.child_frame_id == e.frame_id),
            "{}",
            e.frame_id
        );
    }

    // The plot channel: flat numbers only, exactly the schema's fields.
    let robot_schema = summary
        .schemas
        .values()
        .find(|s| s.name == "minidog.RobotState")
        .unwrap();
    let schema: serde_json::Value = serde_json::from_slice(&robot_schema.data).unwrap();
    let fields: Vec<&String> = schema["properties"].as_object().unwrap().keys().collect();
    assert_eq!(fields.len(), 1 + 12 + 4);
    // time_s is simulator time: the second sequence restarted from the first's start.
    let robot_times: Vec<f64> = messages
        .iter()
        .filter(|m| m.channel.topic == "/robot")
        .map(|m| {
            serde_json::from_slice::<serde_json::Value>(&m.data).unwrap()["time_s"]
                .as_f64()
                .unwrap()
        })
        .collect();
    assert_eq!(robot_times[0], robot_times[TICKS[0] as usize]);

    // The state channel: exact numbers, the complete state on key frames.
    let states: Vec<serde_json::Value> = messages
        .iter()
        .filter(|m| m.channel.topic == "/state")
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    for (i, st) in states.iter().take(TICKS[0] as usize).enumerate() {
        assert_eq!(st["frame"].as_u64(), Some(i as u64));
        assert_eq!(st["qpos"].as_array().unwrap().len(), m.nq());
        assert_eq!(st["sha256"].as_str().unwrap().len(), 64);
        assert_eq!(
            st.get("state").is_some(),
            (i as u64).is_multiple_of(KEYFRAME_EVERY),
            "frame {i}"
        );
    }
    for msg in messages.iter().filter(|m| m.channel.topic == "/robot") {
        let v: serde_json::Value = serde_json::from_slice(&msg.data).unwrap();
        let obj = v.as_object().unwrap();
        assert_eq!(obj.keys().collect::<Vec<_>>(), fields);
        assert!(obj.values().all(serde_json::Value::is_number), "{v}");
    }
    let last: serde_json::Value = serde_json::from_slice(
        &messages
            .iter()
            .rev()
            .find(|m| m.channel.topic == "/robot")
            .unwrap()
            .data,
    )
    .unwrap();
    assert_eq!(
        (last["sequence"].as_i64(), last["episode"].as_i64()),
        (Some(1), Some(1))
    );
    assert_eq!(
        last["primitive"].as_i64(),
        Some(((TICKS[1] - 1) % 4) as i64)
    );

    // Metadata: the cell and the configuration, then the contents: every sequence and its
    // frames, in log order.
    assert_eq!(summary.metadata_indexes.len(), 2);
    let meta = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(meta.name, "cell");
    assert_eq!(meta.metadata["cell"], "V1_vertical_left22");
    assert_eq!(meta.metadata["config"], "{\"seed\":1}");
    let contents = mcap::read::metadata(&bytes, &summary.metadata_indexes[1]).unwrap();
    assert_eq!(contents.name, "contents");
    assert_eq!(
        contents.metadata["format"],
        minidog::experiment::log::CONTENTS_FORMAT
    );
    let listed: Vec<(u64, u64)> = serde_json::from_str(&contents.metadata["sequences"]).unwrap();
    assert_eq!(listed, [(0, TICKS[0]), (1, TICKS[1])]);

    let per_s = bytes.len() as f64 / sim_seconds;
    eprintln!(
        "MCAP: {} bytes for {sim_seconds:.2} s simulated at {:.0} frames/s = {:.1} kB per simulated second",
        bytes.len(),
        frames as f64 / sim_seconds,
        per_s / 1000.0
    );
    assert!(per_s < 200_000.0, "{per_s} bytes per simulated second");
}

#[test]
fn an_abandoned_log_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.mcap");
    let log = CellLog::create(&path, &BTreeMap::new(), Vec::new()).unwrap();
    assert!(partial_path(&path).exists());
    log.abandon();
    assert!(!partial_path(&path).exists() && !path.exists());
    // Dropped without finish (a panic) is the same.
    drop(CellLog::create(&path, &BTreeMap::new(), Vec::new()).unwrap());
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
}

#[test]
fn frames_outside_a_sequence_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let model = Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            Head::Round,
            minidog::robot::Ground::FLAT,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    );
    let robot = Robot::new(model, ServoParams::default()).unwrap();
    let mut log =
        CellLog::create(&dir.path().join("y.mcap"), &BTreeMap::new(), Vec::new()).unwrap();
    let err = log
        .frame(&robot, &FrameScalars::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("begin_sequence"), "{err}");
}
