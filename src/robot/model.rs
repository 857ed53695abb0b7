//! Assembles a MiniDog6M variant (head × ground) from the shared MJCF and resolves the names the
//! rest of the code relies on, so a missing joint or actuator is a load error, not a panic later.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::{Ground, Head, MOTORS, Motor};
use crate::mujoco::{self, Model, ObjType};

/// Errors while building a robot model.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("{}:{line}: {what}", path.display())]
    Reference {
        path: PathBuf,
        line: usize,
        what: String,
    },
    #[error("cannot read MJCF file {path}: {source}")]
    Read {
        path: PathBuf,
        source: crate::files::ReadError,
    },
    #[error("{0}")]
    Mujoco(#[from] mujoco::Error),
    /// A compiled option the runner cannot simulate with, e.g. a zero timestep.
    #[error("{file}: {problem}{}", minidog_uses(problem.attribute))]
    Option {
        file: String,
        problem: mujoco::OptionProblem,
    },
    /// A motor's joint range the runner cannot drive between: its ends are the primitives'
    /// − and + positions, and the servos slew across it.
    #[error(
        "the MJCF ({origin}): joint '{joint}' has the range {} to {} degrees; a motor's range \
         must be two finite angles, the first below the second, within -360 to 360 degrees (its \
         ends are the motor's - and + positions)",
        degrees(range[0]), degrees(range[1])
    )]
    MotorRange {
        origin: String,
        joint: &'static str,
        range: [f64; 2],
    },
    #[error(
        "the MJCF ({origin}) is incomplete: it has no {kind} named '{name}', which MiniDog6M needs"
    )]
    Incomplete {
        origin: String,
        kind: &'static str,
        name: String,
    },
}

/// An angle in radians as degrees for messages: `-45`, `1.000e12`.
fn degrees(radians: f64) -> String {
    let d = radians.to_degrees();
    let rounded = (d * 1e6).round() / 1e6;
    if rounded.abs() < 1e6 {
        format!("{rounded}")
    } else {
        format!("{d:.3e}")
    }
}

/// MiniDog6M's own value of an option, where mjcf/minidog6m.xml sets one, for messages.
fn minidog_uses(attribute: &str) -> &'static str {
    match attribute {
        "timestep" => " (MiniDog6M uses 0.002)",
        "gravity" => " (MiniDog6M uses 0 0 -9.81)",
        "memory" => " (MiniDog6M uses 4M)",
        _ => "",
    }
}

/// The MJCF texts: the robot body file and one file per head.
#[derive(Debug, Clone, PartialEq)]
pub struct MjcfSource {
    origin: String,
    robot: String,
    heads: [String; 3],
}

impl MjcfSource {
    /// The models in this repository's `mjcf/`, compiled into the binary.
    pub fn builtin() -> MjcfSource {
        MjcfSource {
            origin: "built-in mjcf/".into(),
            robot: include_str!("../../mjcf/minidog6m.xml").into(),
            heads: [
                include_str!("../../mjcf/heads/original.xml").into(),
                include_str!("../../mjcf/heads/vertical.xml").into(),
                include_str!("../../mjcf/heads/round.xml").into(),
            ],
        }
    }

    /// Reads `minidog6m.xml` and `heads/<head>.xml` from a folder laid out like `mjcf/`.
    pub fn from_dir(dir: &Path) -> Result<MjcfSource, ModelError> {
        let read = |rel: &str| {
            let path = dir.join(rel);
            crate::files::read_text(&path, crate::files::TEXT_LIMIT)
                .map_err(|source| ModelError::Read { path, source })
        };
        let source = MjcfSource {
            origin: dir.display().to_string(),
            robot: read("minidog6m.xml")?,
            heads: [
                read("heads/original.xml")?,
                read("heads/vertical.xml")?,
                read("heads/round.xml")?,
            ],
        };
        // Only what the runner loads itself (and so hashes into the config hash) may be named.
        let robot_path = dir.join(MAIN_FILE);
        check_references(&robot_path, &source.robot, &["head.xml", "ground.xml"])?;
        for (head, text) in Head::ALL.iter().zip(&source.heads) {
            let path = dir.join(format!("heads/{}.xml", head.name()));
            check_references(&path, text, &[])?;
        }
        Ok(source)
    }

    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Every MJCF text, for fingerprints of what results were computed with.
    pub fn texts(&self) -> impl Iterator<Item = &str> {
        std::iter::once(self.robot.as_str()).chain(self.heads.iter().map(String::as_str))
    }

    fn head(&self, head: Head) -> &str {
        &self.heads[head as usize]
    }

    /// The in-memory files one variant compiles from ([`MAIN_FILE`] includes the other two).
    fn files<'a>(&'a self, head: Head, ground_xml: &'a str) -> [(&'a str, &'a [u8]); 3] {
        [
            (MAIN_FILE, self.robot.as_bytes()),
            ("head.xml", self.head(head).as_bytes()),
            ("ground.xml", ground_xml.as_bytes()),
        ]
    }
}

/// Refuses an MJCF text that names a file the runner does not supply from memory: an
/// `<include file=…>` other than `allowed`, any other element's `file=` (meshes, textures,
/// height fields, skins) or a `<compiler>` asset folder. MuJoCo would read such a file from
/// disk, relative to the working directory, and its content would not be in the config hash,
/// so a run could change with the folder it starts in, or keep stale results after an edit.
/// Read with an XML parser (comments, spacing and quoting as XML allows them).
fn check_references(path: &Path, text: &str, allowed: &[&str]) -> Result<(), ModelError> {
    let refuse = |line: u32, what: String| ModelError::Reference {
        path: path.to_owned(),
        line: line as usize,
        what,
    };
    // XML that does not parse here is left to MuJoCo, whose own message (with its line)
    // refuses it, unless it names a file: MuJoCo's parser may be more lenient than this one.
    let doc = match roxmltree::Document::parse(text) {
        Ok(doc) => doc,
        Err(e) => {
            return match lenient_file_reference(text, allowed) {
                Some((line, attribute)) => Err(refuse(
                    line,
                    format!(
                        "{attribute} in XML the runner cannot read ({e}): MuJoCo might read \
                         that file from disk, outside the config hash; make the file \
                         well-formed XML (an <include> the runner supplies is fine) or describe \
                         the shape with MJCF geometry"
                    ),
                )),
                None => Ok(()),
            };
        }
    };
    for node in doc.descendants().filter(roxmltree::Node::is_element) {
        let line = doc.text_pos_at(node.range().start).row;
        let name = node.tag_name().name();
        if name == "include" {
            let file = node.attribute("file").unwrap_or_default();
            if !allowed.contains(&file) {
                return Err(refuse(
                    line,
                    format!(
                        "<include file=\"{file}\">: the runner loads MJCF from memory and hashes \
                         what it loads; {}; inline the included file's content",
                        if allowed.is_empty() {
                            "a head file may include nothing (the runner supplies head.xml and \
                             ground.xml to minidog6m.xml only)"
                                .to_owned()
                        } else {
                            format!("it supplies only {}", allowed.join(" and "))
                        }
                    ),
                ));
            }
        } else if name == "compiler" {
            for key in ["meshdir", "texturedir", "assetdir"] {
                if let Some(dir) = node.attribute(key) {
                    return Err(refuse(
                        line,
                        format!(
                            "<compiler {key}=\"{dir}\">: asset folders are read from disk and \
                             are not in the config hash; MiniDog6M's MJCF uses no asset files"
                        ),
                    ));
                }
            }
        } else if let Some(file) = node.attribute("file") {
            return Err(refuse(
                line,
                format!(
                    "<{name} file=\"{file}\">: the runner cannot vouch for files an MJCF names \
                     (MuJoCo reads them from disk; their content is not in the config hash); \
                     describe the shape with MJCF geometry instead"
                ),
            ));
        }
    }
    Ok(())
}

/// The first `file=` (or asset folder) attribute in `text` read as plain text, with its line,
/// other than a `file` naming one of `allowed`: the check of XML too malformed to parse.
fn lenient_file_reference(text: &str, allowed: &[&str]) -> Option<(u32, String)> {
    for key in ["file", "meshdir", "texturedir", "assetdir"] {
        for (at, _) in text.match_indices(key) {
            let before = text[..at].chars().next_back();
            if !before.is_some_and(char::is_whitespace) {
                continue;
            }
            let rest = text[at + key.len()..].trim_start();
            let Some(value) = rest.strip_prefix('=') else {
                continue;
            };
            let value = value.trim_start();
            let quote = value.chars().next().filter(|c| *c == '"' || *c == '\'');
            let named = quote
                .and_then(|q| value[1..].split(q).next())
                .unwrap_or_default();
            if key == "file" && allowed.contains(&named) {
                continue;
            }
            let line = text[..at].matches('\n').count() as u32 + 1;
            return Some((line, format!("{key}=\"{named}\"")));
        }
    }
    None
}

/// Name of the robot's top-level MJCF file among a variant's files.
const MAIN_FILE: &str = "minidog6m.xml";

/// Physics settings a study may change (sensitivity, fault injection).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsOverrides {
    pub timestep: Option<f64>,
    pub friction_scale: f64,
    /// Replaces gravity (m/s²); zero gravity lets tests swing the motors freely.
    pub gravity: Option<[f64; 3]>,
    /// Replaces the arena size of the model's `Data` (MuJoCo's `<size memory>`), bytes.
    pub memory_bytes: Option<u64>,
    /// Replaces the robot's unpublished physical parameters (the physics multiverse).
    pub body: BodyParams,
}

impl Default for PhysicsOverrides {
    fn default() -> Self {
        PhysicsOverrides {
            timestep: None,
            friction_scale: 1.0,
            gravity: None,
            memory_bytes: None,
            body: BodyParams::default(),
        }
    }
}

/// The robot's physical parameters a study may replace (docs/physics.md); `None` keeps the
/// MJCF's value. Each applies to the compiled model, so the log's MJB carries it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyParams {
    /// Sliding friction of every geom, robot and ground.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Position gain of the six servos, N·m/rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_kp: Option<f64>,
    /// Velocity gain (damping) of the six servos, N·m·s/rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_kv: Option<f64>,
    /// Torque limit ± of the six servos, N·m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_torque: Option<f64>,
    /// Armature (reflected rotor inertia) of the six motor joints, kg·m².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub armature: Option<f64>,
    /// Passive damping of the six motor joints, N·m·s/rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_damping: Option<f64>,
    /// Stiffness of the four leg springs, N/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leg_spring: Option<f64>,
    /// Mass of the head (its inertia scaled with it; every head shape alike), kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub head_mass: Option<f64>,
    /// Time constant of every contact (every geom's `solref`, damping ratio 1), s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_timeconst: Option<f64>,
}

/// The four leg springs' joints.
const SPRING_JOINTS: [&str; 4] = ["fl_spring", "fr_spring", "hl_spring", "hr_spring"];

impl BodyParams {
    /// The parameters as an experiment file's `physics:` names them, in field order.
    pub const NAMES: [&'static str; 9] = [
        "friction",
        "servo_kp",
        "servo_kv",
        "servo_torque",
        "armature",
        "joint_damping",
        "leg_spring",
        "head_mass",
        "contact_timeconst",
    ];

    /// The fields in [`BodyParams::NAMES`]' order.
    pub fn fields_mut(&mut self) -> [&mut Option<f64>; 9] {
        [
            &mut self.friction,
            &mut self.servo_kp,
            &mut self.servo_kv,
            &mut self.servo_torque,
            &mut self.armature,
            &mut self.joint_damping,
            &mut self.leg_spring,
            &mut self.head_mass,
            &mut self.contact_timeconst,
        ]
    }

    pub fn is_default(&self) -> bool {
        *self == BodyParams::default()
    }

    /// Writes the parameters that are set into `model` (MiniDog6M's names), then lets MuJoCo
    /// recompute what it derives from masses and armatures.
    fn apply(&self, model: &mut Model) -> mujoco::Result<()> {
        if self.is_default() {
            return Ok(());
        }
        if let Some(f) = self.friction {
            model.set_friction(f);
        }
        if let Some(t) = self.contact_timeconst {
            model.set_solref(t, 1.0);
        }
        for motor in MOTORS {
            let actuator = model.id(ObjType::Actuator, motor.joint_name())?;
            let joint = model.id(ObjType::Joint, motor.joint_name())?;
            let dof = model.jnt_dofadr()[joint] as usize;
            let (kp, kv) = model.position_gains(actuator);
            model.set_position_gains(
                actuator,
                self.servo_kp.unwrap_or(kp),
                self.servo_kv.unwrap_or(kv),
            );
            if let Some(t) = self.servo_torque {
                model.set_force_limit(actuator, t);
            }
            let (armature, damping) = model.dof_armature_damping(dof);
            model.set_dof_armature_damping(
                dof,
                self.armature.unwrap_or(armature),
                self.joint_damping.unwrap_or(damping),
            );
        }
        if let Some(k) = self.leg_spring {
            for name in SPRING_JOINTS {
                let joint = model.id(ObjType::Joint, name)?;
                model.set_joint_stiffness(joint, k);
            }
        }
        if let Some(m) = self.head_mass {
            let head = model.id(ObjType::Body, "head")?;
            model.set_body_mass(head, m);
        }
        model.set_const()
    }
}

/// Height of the hind body's origin above the ground when spawned standing.
pub const SPAWN_HEIGHT: f64 = 0.135;

/// A compiled MiniDog6M variant with the indices of everything we read or drive.
pub struct RobotModel {
    pub model: Arc<Model>,
    pub head: Head,
    pub ground: Ground,
    /// Joint range of each motor, radians: its − and + positions.
    pub range: [[f64; 2]; 6],
    pub motor_qpos: [usize; 6],
    pub motor_dof: [usize; 6],
    pub actuator: [usize; 6],
    pub body_hind: usize,
    pub body_front: usize,
    pub body_head: usize,
    pub geom_ground: usize,
    pub geom_feet: [usize; 4],
    /// Every geom attached to the head body.
    pub geom_head: Vec<usize>,
    /// Length of the robot from hind body to the tip of the head along x, for speeds in
    /// body lengths per second.
    pub body_length: f64,
}

impl RobotModel {
    pub fn load(
        source: &MjcfSource,
        head: Head,
        ground: Ground,
        overrides: PhysicsOverrides,
    ) -> Result<RobotModel, ModelError> {
        let ground_xml = ground.mjcf();
        let mut model = Model::from_buffers(MAIN_FILE, &source.files(head, &ground_xml)).map_err(
            |e| match e {
                mujoco::Error::Load { message, .. } => mujoco::Error::Load {
                    source_name: format!(
                        "{}: minidog6m.xml with heads/{head}.xml, ground {ground}",
                        source.origin
                    ),
                    message,
                },
                other => other,
            },
        )?;
        // The MJCF's own options; the overrides are the experiment file's, checked at load.
        model
            .check_options()
            .map_err(|problem| ModelError::Option {
                file: Path::new(&source.origin)
                    .join(MAIN_FILE)
                    .display()
                    .to_string(),
                problem,
            })?;
        if let Some(dt) = overrides.timestep {
            model.set_timestep(dt);
        }
        if let Some(g) = overrides.gravity {
            model.set_gravity(g);
        }
        if let Some(bytes) = overrides.memory_bytes {
            model.set_arena_bytes(bytes);
        }
        if overrides.friction_scale != 1.0 {
            model.scale_friction(overrides.friction_scale);
        }
        overrides.body.apply(&mut model)?;
        // The overrides within the same ranges as the MJCF's own options (checked at load
        // too, with the file's line; this holds for every way of setting them).
        model
            .check_options()
            .map_err(|problem| ModelError::Option {
                file: format!("{} with the experiment's physics overrides", source.origin),
                problem,
            })?;
        Self::from_compiled(model, head, ground, &source.origin)
    }

    /// The variant's MJCF as MuJoCo saves it: one document, the head and ground included. The
    /// physics overrides are applied after compiling and are not in it; the exact compiled
    /// model is [`Model::to_mjb`] of [`RobotModel::model`].
    pub fn saved_mjcf(source: &MjcfSource, head: Head, ground: Ground) -> mujoco::Result<String> {
        let ground_xml = ground.mjcf();
        Model::saved_mjcf(MAIN_FILE, &source.files(head, &ground_xml))
    }

    /// A variant from an already compiled model (e.g. one loaded back from a log's MJB):
    /// finds the bodies, joints, actuators and geoms the robot is driven and read through.
    /// `origin` names the model's source in errors.
    pub fn from_compiled(
        model: Model,
        head: Head,
        ground: Ground,
        origin: &str,
    ) -> Result<RobotModel, ModelError> {
        let id = |kind: ObjType, name: &str| {
            model.id(kind, name).map_err(|_| ModelError::Incomplete {
                origin: origin.to_owned(),
                kind: match kind {
                    ObjType::Body => "body",
                    ObjType::Joint => "joint",
                    ObjType::Geom => "geom",
                    ObjType::Actuator => "actuator",
                    ObjType::Site => "site",
                },
                name: name.to_owned(),
            })
        };
        let mut range = [[0.0; 2]; 6];
        let mut motor_qpos = [0; 6];
        let mut motor_dof = [0; 6];
        let mut actuator = [0; 6];
        for motor in MOTORS {
            let i = motor.index();
            let joint = id(ObjType::Joint, motor.joint_name())?;
            actuator[i] = id(ObjType::Actuator, motor.joint_name())?;
            range[i] = model.jnt_range()[joint];
            let [lo, hi] = range[i];
            let turn = std::f64::consts::TAU * (1.0 + 1e-9);
            if !(lo < hi && lo >= -turn && hi <= turn) {
                return Err(ModelError::MotorRange {
                    origin: origin.to_owned(),
                    joint: motor.joint_name(),
                    range: range[i],
                });
            }
            motor_qpos[i] = model.jnt_qposadr()[joint] as usize;
            motor_dof[i] = model.jnt_dofadr()[joint] as usize;
        }
        let body_head = id(ObjType::Body, "head")?;
        let geom_head: Vec<usize> = (0..model.ngeom())
            .filter(|&g| model.geom_body()[g] as usize == body_head)
            .collect();
        if geom_head.is_empty() {
            return Err(ModelError::Incomplete {
                origin: origin.to_owned(),
                kind: "geom on body",
                name: "head".into(),
            });
        }
        let feet = ["fl_foot", "fr_foot", "hl_foot", "hr_foot"];
        let mut geom_feet = [0; 4];
        for (slot, name) in geom_feet.iter_mut().zip(feet) {
            *slot = id(ObjType::Geom, name)?;
        }
        let robot = RobotModel {
            body_hind: id(ObjType::Body, "hind")?,
            body_front: id(ObjType::Body, "front")?,
            geom_ground: id(ObjType::Geom, "ground")?,
            body_head,
            geom_head,
            geom_feet,
            range,
            motor_qpos,
            motor_dof,
            actuator,
            head,
            ground,
            body_length: 0.0,
            model: Arc::new(model),
        };
        let body_length = robot.measure_length()?;
        Ok(RobotModel {
            body_length,
            ..robot
        })
    }

    /// Angle of a motor's −, 0 or + position.
    pub fn position(&self, motor: Motor, level: i8) -> f64 {
        let [lo, hi] = self.range[motor.index()];
        match level.signum() {
            -1 => lo,
            1 => hi,
            _ => 0.5 * (lo + hi),
        }
    }

    /// Where the root body is placed when spawned standing: above the origin along the normal,
    /// aligned with the slope.
    pub fn spawn_pose(&self) -> (Vector3<f64>, UnitQuaternion<f64>) {
        (self.ground.normal() * SPAWN_HEIGHT, self.ground.tilt())
    }

    /// Torso length (hind box's back to front box's front) at the reference pose.
    fn measure_length(&self) -> Result<f64, ModelError> {
        let data = mujoco::Data::new(self.model.clone())?;
        let m = &self.model;
        let torso = |name: &str| -> Result<(f64, f64), ModelError> {
            let g = m
                .id(ObjType::Geom, name)
                .map_err(|_| ModelError::Incomplete {
                    origin: "MJCF".into(),
                    kind: "geom",
                    name: name.to_owned(),
                })?;
            Ok((data.geom_xpos()[g][0], m.geom_size()[g][0]))
        };
        let (hind_x, hind_half) = torso("hind_torso")?;
        let (front_x, front_half) = torso("front_torso")?;
        Ok(front_x + front_half - (hind_x - hind_half))
    }
}
