//! MCAP logs for Foxglove: one file per cell, zstd chunks, self-contained and replayable.
//!
//! Channels (docs/logs.md describes every field):
//! - `/scene` (`foxglove.SceneUpdate`): every robot geom as a primitive attached to its body's
//!   frame, and the ground as a thin tilted box in `world`, sized to the cell's trajectories;
//!   sent at the start of each sequence. While the head is pushed, a `push` arrow entity shows
//!   the force (1 cm per N) at the head, deleted when the push ends.
//! - `/tf` (`foxglove.FrameTransforms`): every body's pose in `world`, once per frame: the
//!   kinematics of the frame's `qpos` as `/state` logs it (computed by `mj_forward` of the
//!   frame's state in a second data; `mujoco::Data::kinematics` of that `qpos` gives the same
//!   bits).
//! - `/robot` (JSON, flat numeric fields for the Plot panel): simulator time, motor angles and
//!   targets, active primitive, sequence and episode ids, reward.
//! - `/state` (JSON): per frame qpos, qvel, act, the servo targets and setpoints (exact) and the
//!   sha256 of the complete state; every [`KEYFRAME_EVERY`] frames the complete state a robot
//!   restores from bitwise ([`crate::robot::sim::SnapshotRecord`]).
//! - `/sequence` (JSON): at the start of each sequence its id, label and what it executed from
//!   which start state ([`super::replay::SequenceHeader`]), so `runner replay` can re-simulate it.
//! - `/log` (`foxglove.Log`): what happens, for Foxglove's Log panel (sequence starts, each
//!   primitive, pushes, the fall, the rest).
//! - `/physics` (JSON): per frame what MuJoCo computes at its state: the centre of mass, the
//!   contacts with their forces, each motor's torque and whether it is at its limit, the
//!   external forces applied (pushes, nudges).
//!
//! Attachments: the compiled model as MJB (exact, what replay loads), the variant's MJCF as
//! MuJoCo saves it, and the experiment's canonical `experiment.json`.
//!
//! Log time is a playback timeline from [`LOG_EPOCH_NS`] (2000-01-01T00:00:00Z): sequences are
//! laid one after another with [`SEQUENCE_GAP_S`] between them; within a sequence log time
//! advances exactly with simulator time, which every frame also carries (`time_s`). The file is
//! written under a `.partial` name and renamed only by [`CellLog::finish`], so an interrupted
//! log never looks complete.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub mod recipe;

use foxglove::Encode;
use foxglove::schemas::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, Log,
    Pose, Quaternion, SceneEntity, SceneEntityDeletion, SceneUpdate, SpherePrimitive, Timestamp,
    Vector3,
};
use mcap::records::{MessageHeader, Metadata};
use nalgebra::UnitQuaternion;

use crate::mujoco::{GeomShape, ObjType};
use crate::robot::{MOTORS, Robot, RobotModel};

/// Simulated seconds left empty between two sequences in the log.
pub const SEQUENCE_GAP_S: f64 = 1.0;

/// Where the log's timeline starts: 2000-01-01T00:00:00Z, in ns since the Unix epoch.
pub const LOG_EPOCH_NS: u64 = 946_684_800_000_000_000;

/// The MCAP header's profile: these channels and schemas, as docs/logs.md describes them.
pub const PROFILE: &str = "minidog";

/// Every this many frames of a sequence (its first included), `/state` carries the complete
/// state ([`crate::robot::sim::SnapshotRecord`]: warm start, applied forces and motion history
/// besides qpos, qvel, act and the servos), from which the robot restores bitwise; every frame
/// carries the sha256 of that complete state. Every frame in full would triple the log.
pub const KEYFRAME_EVERY: u64 = 10;

/// Length of the push arrow per newton of force, m.
pub const ARROW_M_PER_N: f64 = 0.01;

/// Attachment names and media types.
pub const MJB_ATTACHMENT: &str = "model.mjb";
pub const MJB_MEDIA_TYPE: &str = "application/vnd.mujoco.mjb";
pub const MJCF_ATTACHMENT: &str = "model.xml";
pub const MJCF_MEDIA_TYPE: &str = "application/xml";
pub const EXPERIMENT_ATTACHMENT: &str = "experiment.json";
pub const EXPERIMENT_MEDIA_TYPE: &str = "application/json";

/// A file carried inside the log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogAttachment {
    pub name: String,
    pub media_type: String,
    pub data: Vec<u8>,
}

/// Frame of the world and of the ground entity.
pub const WORLD_FRAME: &str = "world";

#[derive(Debug, thiserror::Error)]
pub enum LogError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{0}")]
    Mcap(#[from] mcap::McapError),
    #[error("protobuf encoding: {0}")]
    Encode(String),
    #[error("{0}")]
    Usage(&'static str),
    #[error("the logged frame's forward pass: {0}")]
    Forward(crate::mujoco::Error),
}

/// The numbers of one frame besides the robot's own state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrameScalars {
    /// Index of the primitive being executed (in its vocabulary), if any.
    pub primitive: Option<usize>,
    /// Learning episode, if any.
    pub episode: Option<u64>,
    pub reward: f64,
    /// Force pushing the head during this frame (world frame, N), drawn as an arrow.
    pub push: Option<[f64; 3]>,
}

/// Levels of `/log` messages (foxglove.Log's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoteLevel {
    Info,
    Warning,
}

/// Message counts of a finished log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LogCounts {
    pub sequences: u64,
    pub frames: u64,
    pub scenes: u64,
}

struct Channels {
    scene: u16,
    transforms: u16,
    robot: u16,
    state: u16,
    sequence: u16,
    log: u16,
    physics: u16,
}

/// Where a log's messages go: an MCAP file, or memory (to re-derive a logged sequence's
/// messages and compare them with the file's).
enum Sink {
    File(Box<mcap::Writer<BufWriter<File>>>),
    Memory(Vec<LoggedMessage>),
}

/// One message as written: its topic, log time and bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LoggedMessage {
    pub topic: String,
    pub log_time: u64,
    pub data: Vec<u8>,
}

/// The topics in the order of their channel ids (1 to 6 in memory; MCAP's own ids in a file).
const TOPICS: [&str; 7] = [
    "/scene",
    "/tf",
    "/robot",
    "/state",
    "/sequence",
    "/log",
    "/physics",
];

/// The metadata record, written when the log is finished, that lists its sequences: `format`
/// ([`CONTENTS_FORMAT`]) and `sequences`, a JSON array of `[id, frames]` in log order, so a
/// reader can tell a removed or cut sequence from a complete log.
pub const CONTENTS_METADATA: &str = "contents";
/// Version of the log layout that [`CONTENTS_METADATA`] announces: 2 added it, the
/// `ground_m` of every `/sequence` message, and sequences whose every channel is re-derived
/// from the `/sequence` message and the physics ([`recipe::log_sequence`]); 3: `/tf` (and the
/// push arrow) are the kinematics of the frame's own state, no longer the poses from before
/// its last physics step; the `/physics` channel; the ground plate measured along the slope and
/// grown when the robot nears its edge.
pub const CONTENTS_FORMAT: &str = "3";

/// One cell's MCAP log being written.
pub struct CellLog {
    writer: Option<Sink>,
    partial: PathBuf,
    path: PathBuf,
    channels: Channels,
    /// Each logged sequence's id and frames, in log order (the contents record).
    contents: Vec<(u64, u64)>,
    /// Side of the ground plate the open sequence's scenes show, m.
    sequence_ground_m: f64,
    sequence_numbers: BTreeMap<u16, u32>,
    /// Model the last scene was sent for (pointer identity), and its body names.
    scene_model: Option<usize>,
    body_names: Vec<String>,
    /// A data of that model into which each frame's state is restored and run forward: its
    /// poses, contacts and forces (the simulation's own data holds the poses from before its
    /// last step, and is never touched).
    poses: Option<crate::mujoco::Data>,
    /// The frame's integration state, copied into `poses` (reused, allocation-free).
    state_buffer: crate::mujoco::Snapshot,
    /// Open sequence: id, log time of its first frame, simulation time of its first frame.
    current: Option<(u64, u64, Option<f64>)>,
    /// Frames of the open sequence so far.
    frame_in_sequence: u64,
    /// The push arrow is in the scene.
    arrow_shown: bool,
    next_start_ns: u64,
    last_ns: Option<u64>,
    counts: LogCounts,
    scratch: Vec<u8>,
    /// Half the side of the ground plate, m.
    ground_half_m: f64,
    /// Written when the log is finished (outside the chunks, after the messages).
    metadata: BTreeMap<String, String>,
    attachments: Vec<LogAttachment>,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> LogError + '_ {
    move |source| LogError::Io {
        path: path.to_owned(),
        source,
    }
}

/// JSON schema of the `/robot` channel: flat numeric fields, one per plotted quantity.
fn robot_schema() -> String {
    let mut props = serde_json::Map::new();
    let number = serde_json::json!({ "type": "number" });
    let integer = serde_json::json!({ "type": "integer" });
    props.insert("time_s".into(), number.clone());
    for m in MOTORS {
        props.insert(format!("angle_{}", m.joint_name()), number.clone());
        props.insert(format!("target_{}", m.joint_name()), number.clone());
    }
    props.insert("primitive".into(), integer.clone());
    props.insert("sequence".into(), integer.clone());
    props.insert("episode".into(), integer);
    props.insert("reward".into(), number);
    serde_json::json!({
        "title": "minidog.RobotState",
        "description": "Motor angles and targets (rad), active primitive (-1: none), sequence \
                        and episode ids (-1: none), reward.",
        "type": "object",
        "properties": props,
    })
    .to_string()
}

/// JSON schema of the `/physics` channel: what MuJoCo computes at the frame's state.
fn physics_schema() -> String {
    let mut props = serde_json::Map::new();
    let number = serde_json::json!({ "type": "number" });
    let integer = serde_json::json!({ "type": "integer" });
    let vector = serde_json::json!({ "type": "array", "items": { "type": "number" } });
    for key in ["time_s", "contact_normal_force_n", "applied_force_n"] {
        props.insert(key.into(), number.clone());
    }
    props.insert("sequence".into(), integer.clone());
    props.insert("frame".into(), integer.clone());
    props.insert("contact_count".into(), integer.clone());
    props.insert("saturated_count".into(), integer.clone());
    props.insert("com".into(), vector.clone());
    for m in MOTORS {
        props.insert(format!("actuator_force_{}", m.joint_name()), number.clone());
        props.insert(format!("saturated_{}", m.joint_name()), integer.clone());
    }
    props.insert(
        "contacts".into(),
        serde_json::json!({ "type": "array", "items": { "type": "object", "properties": {
            "geoms": { "type": "array", "items": { "type": "string" } },
            "pos": vector, "normal": vector, "force": vector, "dist": number,
        } } }),
    );
    props.insert(
        "applied".into(),
        serde_json::json!({ "type": "array", "items": { "type": "object", "properties": {
            "body": { "type": "string" }, "force": vector, "torque": vector,
        } } }),
    );
    serde_json::json!({
        "title": "minidog.Physics",
        "description": "What MuJoCo computes at the frame's state (mj_forward of the logged \
                        state with the tick's controls): the centre of mass (m), every contact \
                        with its position, normal and force in world coordinates (N), the sum \
                        of the normal forces, each motor's actuator torque (N·m) and whether \
                        it is at its force limit (1) or not (0), and the external forces \
                        applied to bodies (pushes, nudges). See docs/logs.md.",
        "type": "object",
        "properties": props,
    })
    .to_string()
}

fn sequence_schema() -> String {
    serde_json::json!({
        "title": "minidog.Sequence",
        "description": "A sequence's id and label, what it executed (recipe) and its start \
                        state (exact), for runner replay. See docs/logs.md.",
        "type": "object",
        "properties": {
            "id": { "type": "integer" },
            "label": { "type": "string" },
            "recipe": { "type": "object" },
            "servo": { "type": "object" },
            "start": { "type": "object" },
            "start_sha256": { "type": "string" },
        },
    })
    .to_string()
}

fn state_schema() -> String {
    let numbers = serde_json::json!({ "type": "array", "items": { "type": "number" } });
    serde_json::json!({
        "title": "minidog.State",
        "description": "The robot's state after a control tick, exact: qpos, qvel, act, servo \
                        targets and setpoints, and the sha256 of the complete state; every \
                        tenth frame also `state`, the complete state a robot restores from \
                        bitwise (integration state of mj_getState(mjSTATE_INTEGRATION), servo \
                        state, tick count, motion history). See docs/logs.md.",
        "type": "object",
        "properties": {
            "sequence": { "type": "integer" },
            "frame": { "type": "integer" },
            "time_s": { "type": "number" },
            "qpos": numbers.clone(),
            "qvel": numbers.clone(),
            "act": numbers.clone(),
            "servo_target": numbers.clone(),
            "servo_setpoint": numbers,
            "sha256": { "type": "string" },
            "state": { "type": "object" },
        },
    })
    .to_string()
}

fn timestamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn vec3(v: [f64; 3]) -> Vector3 {
    Vector3 {
        x: v[0],
        y: v[1],
        z: v[2],
    }
}

/// MuJoCo quaternions are (w, x, y, z).
fn quat(q: [f64; 4]) -> Quaternion {
    Quaternion {
        x: q[1],
        y: q[2],
        z: q[3],
        w: q[0],
    }
}

fn pose(pos: [f64; 3], q: [f64; 4]) -> Option<Pose> {
    Some(Pose {
        position: Some(vec3(pos)),
        orientation: Some(quat(q)),
    })
}

fn color(rgba: [f32; 4]) -> Option<Color> {
    Some(Color {
        r: rgba[0] as f64,
        g: rgba[1] as f64,
        b: rgba[2] as f64,
        a: rgba[3] as f64,
    })
}

/// Name of a body's frame: its MJCF name, or `body<id>` if it has none.
pub fn body_frame(model: &RobotModel, body: usize) -> String {
    let name = model.model.name(ObjType::Body, body);
    if name.is_empty() {
        format!("body{body}")
    } else {
        name
    }
}

/// Least side of the square box that stands for the ground plane, m; a cell whose robot goes
/// further gets a larger plate ([`CellLog::cover`]).
pub const GROUND_SIZE_M: f64 = 6.0;
/// Ground left beyond the furthest point a trajectory reaches, m.
pub const GROUND_MARGIN_M: f64 = 1.0;
/// Thickness of that box, m (its top face is the plane).
pub const GROUND_THICKNESS_M: f64 = 0.01;

/// The scene of a model: one entity per body with geoms (primitives in the body's frame) and
/// the ground as a tilted thin box in `world`. Capsules become a cylinder and two spheres,
/// ellipsoids scaled spheres; planes other than the ground are left out.
pub fn scene_update(model: &RobotModel, ns: u64, ground_size_m: f64) -> SceneUpdate {
    let m = &model.model;
    let mut entities: BTreeMap<usize, SceneEntity> = BTreeMap::new();
    for g in 0..m.ngeom() {
        if g == model.geom_ground {
            continue;
        }
        let body = m.geom_body()[g] as usize;
        let entity = entities.entry(body).or_insert_with(|| SceneEntity {
            timestamp: Some(timestamp(ns)),
            frame_id: body_frame(model, body),
            id: format!("body/{}", body_frame(model, body)),
            frame_locked: true,
            ..Default::default()
        });
        let (pos, q) = (m.geom_pos()[g], m.geom_quat()[g]);
        let s = m.geom_size()[g];
        let rgba = color(m.geom_rgba()[g]);
        match m.geom_shape(g) {
            GeomShape::Box => entity.cubes.push(CubePrimitive {
                pose: pose(pos, q),
                size: Some(vec3([2.0 * s[0], 2.0 * s[1], 2.0 * s[2]])),
                color: rgba,
            }),
            GeomShape::Sphere => entity.spheres.push(SpherePrimitive {
                pose: pose(pos, q),
                size: Some(vec3([2.0 * s[0]; 3])),
                color: rgba,
            }),
            GeomShape::Ellipsoid => entity.spheres.push(SpherePrimitive {
                pose: pose(pos, q),
                size: Some(vec3([2.0 * s[0], 2.0 * s[1], 2.0 * s[2]])),
                color: rgba,
            }),
            GeomShape::Cylinder | GeomShape::Capsule => {
                // MuJoCo: radius, half-length along the geom's z; Foxglove cylinders are along z.
                entity.cylinders.push(CylinderPrimitive {
                    pose: pose(pos, q),
                    size: Some(vec3([2.0 * s[0], 2.0 * s[0], 2.0 * s[1]])),
                    bottom_scale: 1.0,
                    top_scale: 1.0,
                    color: rgba,
                });
                if m.geom_shape(g) == GeomShape::Capsule {
                    let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                        q[0], q[1], q[2], q[3],
                    ));
                    for sign in [-1.0, 1.0] {
                        let end = nalgebra::Vector3::from(pos)
                            + rot * nalgebra::Vector3::new(0.0, 0.0, sign * s[1]);
                        entity.spheres.push(SpherePrimitive {
                            pose: pose([end.x, end.y, end.z], q),
                            size: Some(vec3([2.0 * s[0]; 3])),
                            color: rgba,
                        });
                    }
                }
            }
            GeomShape::Plane | GeomShape::Other => {}
        }
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities: std::iter::once(ground_entity(model, ns, ground_size_m))
            .chain(entities.into_values())
            .collect(),
    }
}

/// The ground plate: a square box of side `size_m` in the ground's plane, its top face the
/// plane, centred on the origin.
fn ground_entity(model: &RobotModel, ns: u64, size_m: f64) -> SceneEntity {
    let tilt = model.ground.tilt();
    let centre = model.ground.normal() * (-0.5 * GROUND_THICKNESS_M);
    let ground_rgba = model.model.geom_rgba()[model.geom_ground];
    SceneEntity {
        timestamp: Some(timestamp(ns)),
        frame_id: WORLD_FRAME.into(),
        id: "ground".into(),
        frame_locked: true,
        cubes: vec![CubePrimitive {
            pose: pose(
                [centre.x, centre.y, centre.z],
                [tilt.w, tilt.i, tilt.j, tilt.k],
            ),
            size: Some(vec3([size_m, size_m, GROUND_THICKNESS_M])),
            color: color(ground_rgba),
        }],
        ..Default::default()
    }
}

/// How far from the plate's centre, along the plate (its own x or y, not the world's), a
/// point is: the half side a plate needs to hold it.
pub fn plate_reach(ground: &crate::robot::Ground, point: [f64; 3]) -> f64 {
    let in_plane = ground.tilt().inverse() * nalgebra::Vector3::from(point);
    in_plane.x.abs().max(in_plane.y.abs())
}

/// The half side a plate needs so that every body at `xpos` (the world body first, skipped)
/// is at least [`GROUND_MARGIN_M`] inside its edge.
fn plate_need(ground: &crate::robot::Ground, xpos: &[[f64; 3]]) -> f64 {
    xpos[1..]
        .iter()
        .map(|p| plate_reach(ground, *p) + GROUND_MARGIN_M)
        .filter(|r| r.is_finite())
        .fold(0.0, f64::max)
}

/// A geom's or body's name, or its kind and index where it has none.
fn object_name(model: &RobotModel, kind: ObjType, id: usize, fallback: &str) -> String {
    let name = model.model.name(kind, id);
    if name.is_empty() {
        format!("{fallback}{id}")
    } else {
        name
    }
}

/// The `/physics` message of a frame from `data` after its forward pass at the frame's state.
fn physics_message(
    model: &RobotModel,
    data: &crate::mujoco::Data,
    sequence: u64,
    frame: u64,
    time_s: f64,
) -> serde_json::Value {
    let mut normal_total = 0.0;
    let contacts: Vec<serde_json::Value> = data
        .contacts()
        .enumerate()
        .map(|(i, c)| {
            let f = data.contact_force(i);
            let axis = |k: usize| {
                nalgebra::Vector3::new(c.frame[3 * k], c.frame[3 * k + 1], c.frame[3 * k + 2])
            };
            let world = axis(0) * f[0] + axis(1) * f[1] + axis(2) * f[2];
            normal_total += f[0];
            serde_json::json!({
                "geoms": c.geom.map(|g| object_name(model, ObjType::Geom, g, "geom")),
                "pos": c.pos,
                "normal": [c.frame[0], c.frame[1], c.frame[2]],
                "force": [world.x, world.y, world.z],
                "dist": c.dist,
            })
        })
        .collect();
    // Bodies without an external force are left out (they add 0 to the sum).
    let mut applied_force = 0.0;
    let applied: Vec<serde_json::Value> = data
        .xfrc_applied()
        .iter()
        .enumerate()
        .filter(|(_, w)| w.iter().any(|x| *x != 0.0))
        .map(|(b, w)| {
            applied_force += nalgebra::Vector3::new(w[0], w[1], w[2]).norm();
            serde_json::json!({
                "body": object_name(model, ObjType::Body, b, "body"),
                "force": [w[0], w[1], w[2]],
                "torque": [w[3], w[4], w[5]],
            })
        })
        .collect();
    let mut fields = serde_json::Map::new();
    fields.insert("sequence".into(), sequence.into());
    fields.insert("frame".into(), frame.into());
    fields.insert("time_s".into(), time_s.into());
    fields.insert("com".into(), data.subtree_com()[0].to_vec().into());
    fields.insert("contact_count".into(), contacts.len().into());
    fields.insert("contact_normal_force_n".into(), normal_total.into());
    let forces = data.actuator_force();
    let mut saturated_count = 0;
    for m in MOTORS {
        let a = model.actuator[m.index()];
        let force = forces[a];
        // At the limit, within a relative 1e-9 (the actuator clamps to it exactly).
        let saturated = model
            .model
            .force_range(a)
            .is_some_and(|[lo, hi]| force <= lo + 1e-9 * lo.abs() || force >= hi - 1e-9 * hi.abs());
        saturated_count += usize::from(saturated);
        fields.insert(format!("actuator_force_{}", m.joint_name()), force.into());
        fields.insert(
            format!("saturated_{}", m.joint_name()),
            u8::from(saturated).into(),
        );
    }
    fields.insert("saturated_count".into(), saturated_count.into());
    fields.insert("contacts".into(), contacts.into());
    fields.insert("applied_force_n".into(), applied_force.into());
    fields.insert("applied".into(), applied.into());
    serde_json::Value::Object(fields)
}

impl CellLog {
    /// Starts the log for `path` (written to `path` + `.partial` until finished), with a
    /// metadata record named `cell` holding `metadata`.
    pub fn create(
        path: &Path,
        metadata: &BTreeMap<String, String>,
        attachments: Vec<LogAttachment>,
    ) -> Result<CellLog, LogError> {
        let partial = partial_path(path);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(io(dir))?;
        }
        let file = File::create(&partial).map_err(io(&partial))?;
        // One compression thread: the workers already use the cores.
        let options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_threads(0)
            .profile(PROFILE);
        let mut writer = options.create(BufWriter::new(file))?;
        let schema = |w: &mut mcap::Writer<_>, s: foxglove::Schema| {
            w.add_schema(&s.name, &s.encoding, &s.data)
        };
        let scene_schema = schema(&mut writer, SceneUpdate::get_schema().expect("well-known"))?;
        let tf_schema = schema(
            &mut writer,
            FrameTransforms::get_schema().expect("well-known"),
        )?;
        let robot_schema = writer.add_schema(
            "minidog.RobotState",
            "jsonschema",
            robot_schema().as_bytes(),
        )?;
        let seq_schema = writer.add_schema(
            "minidog.Sequence",
            "jsonschema",
            sequence_schema().as_bytes(),
        )?;
        let state_schema =
            writer.add_schema("minidog.State", "jsonschema", state_schema().as_bytes())?;
        let log_schema = schema(&mut writer, Log::get_schema().expect("well-known"))?;
        let physics_schema =
            writer.add_schema("minidog.Physics", "jsonschema", physics_schema().as_bytes())?;
        let none = BTreeMap::new();
        let channels = Channels {
            scene: writer.add_channel(scene_schema, "/scene", "protobuf", &none)?,
            transforms: writer.add_channel(tf_schema, "/tf", "protobuf", &none)?,
            robot: writer.add_channel(robot_schema, "/robot", "json", &none)?,
            state: writer.add_channel(state_schema, "/state", "json", &none)?,
            sequence: writer.add_channel(seq_schema, "/sequence", "json", &none)?,
            log: writer.add_channel(log_schema, "/log", "protobuf", &none)?,
            physics: writer.add_channel(physics_schema, "/physics", "json", &none)?,
        };
        Ok(CellLog::with_sink(
            Sink::File(Box::new(writer)),
            (partial, path.to_owned()),
            channels,
            LOG_EPOCH_NS,
            (metadata.clone(), attachments),
        ))
    }

    /// A log that keeps its messages in memory ([`CellLog::messages`]), for re-deriving a
    /// logged sequence: its next sequence starts at log time `start_ns`.
    pub fn in_memory(start_ns: u64) -> CellLog {
        let [scene, transforms, robot, state, sequence, log, physics] = [1, 2, 3, 4, 5, 6, 7];
        let channels = Channels {
            scene,
            transforms,
            robot,
            state,
            sequence,
            log,
            physics,
        };
        let nowhere = (PathBuf::new(), PathBuf::new());
        let nothing = (BTreeMap::new(), Vec::new());
        CellLog::with_sink(
            Sink::Memory(Vec::new()),
            nowhere,
            channels,
            start_ns,
            nothing,
        )
    }

    /// A log before its first message: writing to `sink` (the file at `partial` until it is
    /// renamed to `path`), its next sequence at log time `start_ns`, carrying the metadata
    /// and attachments written when it is finished.
    fn with_sink(
        sink: Sink,
        (partial, path): (PathBuf, PathBuf),
        channels: Channels,
        start_ns: u64,
        (metadata, attachments): (BTreeMap<String, String>, Vec<LogAttachment>),
    ) -> CellLog {
        CellLog {
            writer: Some(sink),
            partial,
            path,
            channels,
            contents: Vec::new(),
            sequence_ground_m: GROUND_SIZE_M,
            sequence_numbers: BTreeMap::new(),
            scene_model: None,
            poses: None,
            state_buffer: crate::mujoco::Snapshot::from_values(Vec::new()),
            body_names: Vec::new(),
            current: None,
            frame_in_sequence: 0,
            arrow_shown: false,
            next_start_ns: start_ns,
            last_ns: None,
            counts: LogCounts::default(),
            scratch: Vec::new(),
            ground_half_m: GROUND_SIZE_M / 2.0,
            metadata,
            attachments,
        }
    }

    /// The messages of an in-memory log, in the order written (empty for a file).
    pub fn messages(&self) -> &[LoggedMessage] {
        match &self.writer {
            Some(Sink::Memory(messages)) => messages,
            _ => &[],
        }
    }

    /// Makes the ground plate reach at least [`GROUND_MARGIN_M`] beyond `point` (world, m)
    /// along both of the plate's axes (on a slope, distances along the slope), for scenes sent
    /// from now on.
    pub fn cover(&mut self, ground: &crate::robot::Ground, point: [f64; 3]) {
        let reach = plate_reach(ground, point) + GROUND_MARGIN_M;
        if reach.is_finite() {
            self.ground_half_m = self.ground_half_m.max(reach);
        }
    }

    /// Keeps every body of this frame on the open sequence's plate: when one comes within
    /// [`GROUND_MARGIN_M`] of its edge (`need`, [`plate_need`]), the plate grows (to whole
    /// metres) and the ground is sent again.
    fn keep_on_plate(&mut self, model: &RobotModel, need: f64, ns: u64) -> Result<(), LogError> {
        if need <= self.sequence_ground_m / 2.0 {
            return Ok(());
        }
        self.sequence_ground_m = 2.0 * need.ceil();
        let update = SceneUpdate {
            deletions: Vec::new(),
            entities: vec![ground_entity(model, ns, self.sequence_ground_m)],
        };
        self.write_encoded(self.channels.scene, ns, &update)?;
        self.counts.scenes += 1;
        Ok(())
    }

    /// Writes a `/log` message at the latest log time of the open sequence (its start before
    /// its first frame).
    pub fn note(&mut self, level: NoteLevel, message: &str) -> Result<(), LogError> {
        let ns = match self.current {
            Some((_, start, _)) => self.last_ns.map_or(start, |l| l.max(start)),
            None => self.last_ns.unwrap_or(self.next_start_ns),
        };
        let log = Log {
            timestamp: Some(timestamp(ns)),
            level: match level {
                NoteLevel::Info => foxglove::schemas::log::Level::Info,
                NoteLevel::Warning => foxglove::schemas::log::Level::Warning,
            } as i32,
            message: message.to_owned(),
            name: "minidog".into(),
            file: String::new(),
            line: 0,
        };
        self.write_encoded(self.channels.log, ns, &log)
    }

    /// Encodes a well-known (protobuf) message into the scratch buffer and writes it.
    fn write_encoded(
        &mut self,
        channel: u16,
        ns: u64,
        message: &impl Encode,
    ) -> Result<(), LogError> {
        self.scratch.clear();
        message
            .encode(&mut self.scratch)
            .map_err(|e| LogError::Encode(e.to_string()))?;
        self.write(channel, ns)
    }

    fn write(&mut self, channel: u16, ns: u64) -> Result<(), LogError> {
        let seq = self.sequence_numbers.entry(channel).or_insert(0);
        *seq += 1;
        let header = MessageHeader {
            channel_id: channel,
            sequence: *seq,
            log_time: ns,
            publish_time: ns,
        };
        match self.writer.as_mut() {
            Some(Sink::File(writer)) => writer.write_to_known_channel(&header, &self.scratch)?,
            Some(Sink::Memory(messages)) => messages.push(LoggedMessage {
                topic: TOPICS[usize::from(channel) - 1].to_owned(),
                log_time: ns,
                data: self.scratch.clone(),
            }),
            None => return Err(LogError::Usage("log already finished")),
        }
        self.last_ns = Some(self.last_ns.map_or(ns, |l| l.max(ns)));
        Ok(())
    }

    /// Starts a sequence (a knockdown, a stand-up attempt, an episode); ends an open one first.
    /// `details` (a JSON object: what was executed from which state) joins `id`, `label` and
    /// `ground_m` (the side of the ground plate its scenes show) in the `/sequence` message; a
    /// `/log` message announces it.
    pub fn begin_sequence(
        &mut self,
        id: u64,
        label: &str,
        details: serde_json::Value,
    ) -> Result<(), LogError> {
        self.end_sequence();
        let start = self.next_start_ns;
        self.current = Some((id, start, None));
        self.frame_in_sequence = 0;
        self.counts.sequences += 1;
        self.contents.push((id, 0));
        // The scene is repeated per sequence so seeking anywhere in Foxglove finds one.
        self.scene_model = None;
        self.sequence_ground_m = 2.0 * self.ground_half_m;
        let mut message = serde_json::Map::new();
        message.insert("id".into(), id.into());
        message.insert("label".into(), label.into());
        message.insert("ground_m".into(), self.sequence_ground_m.into());
        if let serde_json::Value::Object(fields) = details {
            message.extend(fields);
        }
        self.scratch = serde_json::to_vec(&message).expect("JSON serialises");
        self.write(self.channels.sequence, start)?;
        self.note(NoteLevel::Info, &format!("sequence {id}: {label}"))
    }

    /// Logs the robot's state: every body's pose and the plotted numbers. Log time advances
    /// with the robot's simulated time since the sequence's first frame.
    pub fn frame(&mut self, robot: &Robot, scalars: &FrameScalars) -> Result<(), LogError> {
        let Some((id, start_ns, first_sim)) = self.current else {
            return Err(LogError::Usage(
                "frame() outside a sequence: call begin_sequence first",
            ));
        };
        let t = robot.time();
        let first = first_sim.unwrap_or(t);
        self.current = Some((id, start_ns, Some(first)));
        let mut ns = start_ns + ((t - first).max(0.0) * 1e9).round() as u64;
        // Log times never go back, even if the caller restored an earlier snapshot.
        if let Some(last) = self.last_ns {
            ns = ns.max(last);
        }
        let model: &Arc<RobotModel> = robot.model();
        let model_id = Arc::as_ptr(model) as usize;
        if self.scene_model != Some(model_id) {
            self.scene_model = Some(model_id);
            self.body_names = (0..model.model.nbody())
                .map(|b| body_frame(model, b))
                .collect();
            let scene = scene_update(model, ns, self.sequence_ground_m);
            self.write_encoded(self.channels.scene, ns, &scene)?;
            self.counts.scenes += 1;
        }
        // The data holds its model, so the same model at the same address is the same model.
        if self
            .poses
            .as_ref()
            .is_none_or(|d| !Arc::ptr_eq(d.model(), &model.model))
        {
            let data = crate::mujoco::Data::new(model.model.clone()).map_err(LogError::Forward)?;
            self.poses = Some(data);
        }
        let data = robot.data();
        let poses = self.poses.as_mut().expect("made above");
        // The frame's whole integration state (controls, applied forces and warm start
        // included), then MuJoCo's forward pass: the poses are the kinematics of its qpos, and
        // the contacts and forces those of this state.
        data.snapshot_into(&mut self.state_buffer);
        poses
            .restore(&self.state_buffer)
            .map_err(LogError::Forward)?;
        poses.forward().map_err(LogError::Forward)?;
        let stamp = timestamp(ns);
        let transforms = FrameTransforms {
            transforms: (1..model.model.nbody())
                .map(|b| FrameTransform {
                    timestamp: Some(stamp),
                    parent_frame_id: WORLD_FRAME.into(),
                    child_frame_id: self.body_names[b].clone(),
                    translation: Some(vec3(poses.xpos()[b])),
                    rotation: Some(quat(poses.xquat()[b])),
                })
                .collect(),
        };
        let head_at = poses.xipos()[model.body_head];
        let need = plate_need(&model.ground, poses.xpos());
        let physics = physics_message(model, poses, id, self.frame_in_sequence, t);
        self.write_encoded(self.channels.transforms, ns, &transforms)?;
        self.keep_on_plate(model, need, ns)?;
        self.scratch = serde_json::to_vec(&physics).expect("JSON serialises");
        self.write(self.channels.physics, ns)?;

        self.push_arrow(head_at, scalars.push, ns)?;

        let mut fields = serde_json::Map::new();
        fields.insert("time_s".into(), t.into());
        let (angles, targets) = (robot.motor_angles(), robot.targets());
        for m in MOTORS {
            let i = m.index();
            fields.insert(format!("angle_{}", m.joint_name()), angles[i].into());
            fields.insert(format!("target_{}", m.joint_name()), targets[i].into());
        }
        let id_or_none = |v: Option<u64>| v.map_or(-1, |v| v as i64);
        fields.insert(
            "primitive".into(),
            id_or_none(scalars.primitive.map(|p| p as u64)).into(),
        );
        fields.insert("sequence".into(), id.into());
        fields.insert("episode".into(), id_or_none(scalars.episode).into());
        fields.insert("reward".into(), scalars.reward.into());
        self.scratch = serde_json::to_vec(&fields).expect("JSON serialises");
        self.write(self.channels.robot, ns)?;

        let snapshot = robot.snapshot();
        let frame = self.frame_in_sequence;
        let state = StateMessage {
            sequence: id,
            frame,
            time_s: t,
            qpos: data.qpos(),
            qvel: data.qvel(),
            act: data.act(),
            servo_target: targets,
            servo_setpoint: robot.setpoints(),
            sha256: snapshot.digest(),
            state: frame
                .is_multiple_of(KEYFRAME_EVERY)
                .then(|| snapshot.record()),
        };
        self.scratch = serde_json::to_vec(&state).expect("JSON serialises");
        self.write(self.channels.state, ns)?;
        self.frame_in_sequence += 1;
        self.counts.frames += 1;
        if let Some((_, frames)) = self.contents.last_mut() {
            *frames += 1;
        }
        Ok(())
    }

    /// Shows the push arrow at the head (its centre of mass, `head_at`) while `push` is some,
    /// removes it when it ends.
    fn push_arrow(
        &mut self,
        head_at: [f64; 3],
        push: Option<[f64; 3]>,
        ns: u64,
    ) -> Result<(), LogError> {
        let update = match push {
            Some(force) => {
                let f = nalgebra::Vector3::from(force);
                let length = f.norm() * ARROW_M_PER_N;
                if length <= 0.0 {
                    return Ok(());
                }
                // Arrows point along +x of their pose: rotate +x onto the force; the head sits
                // at the tip, where the force acts.
                let rotation = UnitQuaternion::rotation_between(&nalgebra::Vector3::x(), &f)
                    .unwrap_or_else(|| {
                        UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), PI)
                    });
                let head = nalgebra::Vector3::from(head_at);
                let tail = head - f.normalize() * length;
                self.arrow_shown = true;
                SceneUpdate {
                    deletions: Vec::new(),
                    entities: vec![SceneEntity {
                        timestamp: Some(timestamp(ns)),
                        frame_id: WORLD_FRAME.into(),
                        id: "push".into(),
                        frame_locked: false,
                        arrows: vec![ArrowPrimitive {
                            pose: pose(
                                [tail.x, tail.y, tail.z],
                                [rotation.w, rotation.i, rotation.j, rotation.k],
                            ),
                            shaft_length: 0.8 * length,
                            shaft_diameter: 0.01,
                            head_length: 0.2 * length,
                            head_diameter: 0.03,
                            color: color([0.9, 0.1, 0.1, 1.0]),
                        }],
                        ..Default::default()
                    }],
                }
            }
            None if self.arrow_shown => {
                self.arrow_shown = false;
                SceneUpdate {
                    deletions: vec![SceneEntityDeletion {
                        timestamp: Some(timestamp(ns)),
                        r#type: foxglove::schemas::scene_entity_deletion::Type::MatchingId as i32,
                        id: "push".into(),
                    }],
                    entities: Vec::new(),
                }
            }
            None => return Ok(()),
        };
        self.write_encoded(self.channels.scene, ns, &update)
    }

    /// Ends the open sequence, if any; the next starts [`SEQUENCE_GAP_S`] after its last frame.
    pub fn end_sequence(&mut self) {
        if self.current.take().is_some() {
            self.arrow_shown = false;
            let end = self.last_ns.unwrap_or(0);
            self.next_start_ns = end + (SEQUENCE_GAP_S * 1e9) as u64;
        }
    }

    pub fn counts(&self) -> LogCounts {
        self.counts
    }

    /// Writes the summary, syncs, and renames the file to its final name.
    pub fn finish(mut self) -> Result<(PathBuf, LogCounts), LogError> {
        self.end_sequence();
        let mut writer = match self.writer.take() {
            Some(Sink::File(writer)) => *writer,
            Some(Sink::Memory(_)) => return Err(LogError::Usage("an in-memory log has no file")),
            None => return Err(LogError::Usage("log already finished")),
        };
        // Outside the chunks and after every message, so no chunk is cut short by them.
        writer.write_metadata(&Metadata {
            name: "cell".into(),
            metadata: std::mem::take(&mut self.metadata),
        })?;
        let sequences = serde_json::to_string(&self.contents).expect("JSON serialises");
        writer.write_metadata(&Metadata {
            name: CONTENTS_METADATA.into(),
            metadata: BTreeMap::from([
                ("format".to_owned(), CONTENTS_FORMAT.to_owned()),
                ("sequences".to_owned(), sequences),
            ]),
        })?;
        let created = self.last_ns.unwrap_or(LOG_EPOCH_NS);
        for a in std::mem::take(&mut self.attachments) {
            writer.attach(&mcap::Attachment {
                log_time: created,
                create_time: created,
                name: a.name,
                media_type: a.media_type,
                data: a.data.into(),
            })?;
        }
        writer.finish()?;
        let file = writer.into_inner().into_inner().map_err(|e| LogError::Io {
            path: self.partial.clone(),
            source: e.into_error(),
        })?;
        file.sync_all().map_err(io(&self.partial))?;
        drop(file);
        std::fs::rename(&self.partial, &self.path).map_err(io(&self.path))?;
        crate::files::sync_dir(self.path.parent().unwrap_or(Path::new(".")));
        Ok((self.path.clone(), self.counts))
    }

    /// Throws the unfinished log away (cancelled or failed cell).
    pub fn abandon(mut self) {
        self.discard();
    }

    fn discard(&mut self) {
        if let Some(Sink::File(writer)) = self.writer.take() {
            // into_inner skips the summary the writer would otherwise write on drop.
            drop(writer.into_inner());
            let _ = std::fs::remove_file(&self.partial);
        }
    }
}

impl Drop for CellLog {
    fn drop(&mut self) {
        self.discard();
    }
}

/// One `/state` message.
#[derive(serde::Serialize)]
struct StateMessage<'a> {
    sequence: u64,
    frame: u64,
    time_s: f64,
    qpos: &'a [f64],
    qvel: &'a [f64],
    act: &'a [f64],
    servo_target: crate::robot::MotorTargets,
    servo_setpoint: crate::robot::MotorTargets,
    sha256: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    state: Option<crate::robot::sim::SnapshotRecord>,
}

/// Where a log is written until it is finished.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    path.with_file_name(name)
}
