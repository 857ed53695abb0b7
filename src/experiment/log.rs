//! MCAP logs for Foxglove: one file per cell, zstd chunks.
//!
//! Channels:
//! - `/scene` (`foxglove.SceneUpdate`): every robot geom as a primitive attached to its body's
//!   frame, and the ground as a thin tilted box in `world`; sent at the start of each sequence.
//! - `/tf` (`foxglove.FrameTransforms`): every body's pose in `world`, once per frame.
//! - `/robot` (JSON, flat numeric fields for the Plot panel): motor angles and targets, active
//!   primitive, sequence and episode ids, reward.
//! - `/sequence` (JSON): id and label at the start of each sequence.
//!
//! Log time is simulated time. Sequences are laid one after another with [`SEQUENCE_GAP_S`]
//! between them, whatever simulation time each started from. The file is written under a
//! `.partial` name and renamed only by [`CellLog::finish`], so an interrupted log never looks
//! complete.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use foxglove::Encode;
use foxglove::schemas::{
    Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, Pose, Quaternion,
    SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, Vector3,
};
use mcap::records::{MessageHeader, Metadata};
use nalgebra::UnitQuaternion;

use crate::mujoco::{GeomShape, ObjType};
use crate::robot::{MOTORS, Robot, RobotModel};

/// Simulated seconds left empty between two sequences in the log.
pub const SEQUENCE_GAP_S: f64 = 1.0;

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
}

/// The numbers of one frame besides the robot's own state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrameScalars {
    /// Index of the primitive being executed (in its vocabulary), if any.
    pub primitive: Option<usize>,
    /// Learning episode, if any.
    pub episode: Option<u64>,
    pub reward: f64,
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
    sequence: u16,
}

/// One cell's MCAP log being written.
pub struct CellLog {
    writer: Option<mcap::Writer<BufWriter<File>>>,
    partial: PathBuf,
    path: PathBuf,
    channels: Channels,
    sequence_numbers: BTreeMap<u16, u32>,
    /// Model the last scene was sent for (pointer identity), and its body names.
    scene_model: Option<usize>,
    body_names: Vec<String>,
    /// Open sequence: id, log time of its first frame, simulation time of its first frame.
    current: Option<(u64, u64, Option<f64>)>,
    next_start_ns: u64,
    last_ns: Option<u64>,
    counts: LogCounts,
    scratch: Vec<u8>,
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

fn sequence_schema() -> String {
    serde_json::json!({
        "title": "minidog.Sequence",
        "type": "object",
        "properties": { "id": { "type": "integer" }, "label": { "type": "string" } },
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

/// Side of the square box that stands for the ground plane, m.
pub const GROUND_SIZE_M: f64 = 6.0;
/// Thickness of that box, m (its top face is the plane).
pub const GROUND_THICKNESS_M: f64 = 0.01;

/// The scene of a model: one entity per body with geoms (primitives in the body's frame) and
/// the ground as a tilted thin box in `world`. Capsules become a cylinder and two spheres,
/// ellipsoids scaled spheres; planes other than the ground are left out.
pub fn scene_update(model: &RobotModel, ns: u64) -> SceneUpdate {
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
    let tilt = model.ground.tilt();
    let centre = model.ground.normal() * (-0.5 * GROUND_THICKNESS_M);
    let ground_rgba = m.geom_rgba()[model.geom_ground];
    let ground = SceneEntity {
        timestamp: Some(timestamp(ns)),
        frame_id: WORLD_FRAME.into(),
        id: "ground".into(),
        frame_locked: true,
        cubes: vec![CubePrimitive {
            pose: pose(
                [centre.x, centre.y, centre.z],
                [tilt.w, tilt.i, tilt.j, tilt.k],
            ),
            size: Some(vec3([GROUND_SIZE_M, GROUND_SIZE_M, GROUND_THICKNESS_M])),
            color: color(ground_rgba),
        }],
        ..Default::default()
    };
    SceneUpdate {
        deletions: Vec::new(),
        entities: std::iter::once(ground)
            .chain(entities.into_values())
            .collect(),
    }
}

impl CellLog {
    /// Starts the log for `path` (written to `path` + `.partial` until finished), with a
    /// metadata record named `cell` holding `metadata`.
    pub fn create(path: &Path, metadata: &BTreeMap<String, String>) -> Result<CellLog, LogError> {
        let partial = partial_path(path);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(io(dir))?;
        }
        let file = File::create(&partial).map_err(io(&partial))?;
        // One compression thread: the workers already use the cores.
        let options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_threads(0)
            .profile("");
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
        let none = BTreeMap::new();
        let channels = Channels {
            scene: writer.add_channel(scene_schema, "/scene", "protobuf", &none)?,
            transforms: writer.add_channel(tf_schema, "/tf", "protobuf", &none)?,
            robot: writer.add_channel(robot_schema, "/robot", "json", &none)?,
            sequence: writer.add_channel(seq_schema, "/sequence", "json", &none)?,
        };
        writer.write_metadata(&Metadata {
            name: "cell".into(),
            metadata: metadata.clone(),
        })?;
        Ok(CellLog {
            writer: Some(writer),
            partial,
            path: path.to_owned(),
            channels,
            sequence_numbers: BTreeMap::new(),
            scene_model: None,
            body_names: Vec::new(),
            current: None,
            next_start_ns: 0,
            last_ns: None,
            counts: LogCounts::default(),
            scratch: Vec::new(),
        })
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
        let writer = self
            .writer
            .as_mut()
            .ok_or(LogError::Usage("log already finished"))?;
        writer.write_to_known_channel(&header, &self.scratch)?;
        self.last_ns = Some(self.last_ns.map_or(ns, |l| l.max(ns)));
        Ok(())
    }

    /// Starts a sequence (a stand-up attempt, an episode); ends an open one first.
    pub fn begin_sequence(&mut self, id: u64, label: &str) -> Result<(), LogError> {
        self.end_sequence();
        let start = self.next_start_ns;
        self.current = Some((id, start, None));
        self.counts.sequences += 1;
        // The scene is repeated per sequence so seeking anywhere in Foxglove finds one.
        self.scene_model = None;
        self.scratch = serde_json::to_vec(&serde_json::json!({ "id": id, "label": label }))
            .expect("JSON serialises");
        self.write(self.channels.sequence, start)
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
            let scene = scene_update(model, ns);
            self.scratch.clear();
            scene
                .encode(&mut self.scratch)
                .map_err(|e| LogError::Encode(e.to_string()))?;
            self.write(self.channels.scene, ns)?;
            self.counts.scenes += 1;
        }
        let data = robot.data();
        let stamp = timestamp(ns);
        let transforms = FrameTransforms {
            transforms: (1..model.model.nbody())
                .map(|b| FrameTransform {
                    timestamp: Some(stamp),
                    parent_frame_id: WORLD_FRAME.into(),
                    child_frame_id: self.body_names[b].clone(),
                    translation: Some(vec3(data.xpos()[b])),
                    rotation: Some(quat(data.xquat()[b])),
                })
                .collect(),
        };
        self.scratch.clear();
        transforms
            .encode(&mut self.scratch)
            .map_err(|e| LogError::Encode(e.to_string()))?;
        self.write(self.channels.transforms, ns)?;

        let mut fields = serde_json::Map::new();
        fields.insert("time_s".into(), (ns as f64 * 1e-9).into());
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
        self.counts.frames += 1;
        Ok(())
    }

    /// Ends the open sequence, if any; the next starts [`SEQUENCE_GAP_S`] after its last frame.
    pub fn end_sequence(&mut self) {
        if self.current.take().is_some() {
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
        let mut writer = self
            .writer
            .take()
            .ok_or(LogError::Usage("log already finished"))?;
        writer.finish()?;
        let file = writer.into_inner().into_inner().map_err(|e| LogError::Io {
            path: self.partial.clone(),
            source: e.into_error(),
        })?;
        file.sync_all().map_err(io(&self.partial))?;
        drop(file);
        std::fs::rename(&self.partial, &self.path).map_err(io(&self.path))?;
        super::store::sync_dir(self.path.parent().unwrap_or(Path::new(".")));
        Ok((self.path.clone(), self.counts))
    }

    /// Throws the unfinished log away (cancelled or failed cell).
    pub fn abandon(mut self) {
        self.discard();
    }

    fn discard(&mut self) {
        if let Some(writer) = self.writer.take() {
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

/// Where a log is written until it is finished.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    path.with_file_name(name)
}
