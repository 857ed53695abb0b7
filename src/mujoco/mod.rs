//! The only home of `unsafe` FFI: safe, owning wrappers around MuJoCo's `mjModel` and `mjData`.
//!
//! * [`Model`] owns an `mjModel`, is immutable once shared (`Send + Sync`), and is loaded from a
//!   file or from in-memory XML buffers (a virtual file system, so `<include>` works in memory).
//! * [`Data`] owns an `mjData`, shares its model through an `Arc`, and belongs to one thread.
//! * Every call that can reach `mju_error` runs under [`guard`]: our log handler turns a MuJoCo
//!   error into a Rust unwind that is caught at the FFI boundary and returned as [`Error::Mujoco`].
//!   MuJoCo never prints, never writes `MUJOCO_LOG.TXT`, never calls `exit`.
//! * [`Data::step`] checks the warning counters and the state after every step, so a diverged
//!   simulation is an [`Error::Diverged`] with its reason; auto-reset is disabled on every model.

#[allow(
    non_camel_case_types,
    non_snake_case,
    non_upper_case_globals,
    dead_code,
    unused_imports,
    unsafe_op_in_unsafe_fn,
    clippy::all
)]
mod bindings;
pub mod render;

use std::ffi::{CStr, CString, c_char, c_int};
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::path::Path;
use std::ptr::NonNull;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Once};

use bindings as ffi;

use crate::interval::Interval;

/// The MuJoCo version the committed bindings were generated from (`mjVERSION_HEADER`).
pub const HEADER_VERSION: i32 = ffi::mjVERSION_HEADER as i32;

/// Errors from the physics layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// MuJoCo rejected a model; carries MuJoCo's own message.
    #[error("MuJoCo could not load {source_name}: {message}")]
    Load {
        source_name: String,
        message: String,
    },
    /// MuJoCo raised an error (`mju_error`) during a call; the `Data` was reset.
    #[error("MuJoCo error: {0}")]
    Mujoco(String),
    /// The simulation became unstable; never silently reset.
    #[error("simulation diverged at t = {time:.4} s: {reason}")]
    Diverged { time: f64, reason: String },
    /// MuJoCo warned that a step was computed from bad input (controls, arena, inertia): the
    /// result would be silently wrong, so it is an error, never a divergence to count.
    #[error("MuJoCo: {reason} at t = {time:.2} s")]
    Invalid { time: f64, reason: String },
    /// A tick would pass the step limit of a bounded measurement ([`Data`] users set it).
    #[error("stopped at the limit of {limit} mj_step calls")]
    StepLimit { limit: u64 },
    /// The caller asked the simulation to stop (the runner's Ctrl-C or SIGTERM); what it
    /// interrupted has no result.
    #[error("stopped on request")]
    Stopped,
    /// The library loaded at run time is not the one the bindings were made for.
    #[error("MuJoCo library version {library} does not match header version {header}")]
    Version { library: i32, header: i32 },
    /// A name looked up in the model does not exist.
    #[error("the model has no {kind} named '{name}'")]
    MissingName { kind: &'static str, name: String },
}

pub type Result<T> = std::result::Result<T, Error>;

/// The unwind payload our log handler raises for `mju_error`.
struct MujocoPanic(String);

static INIT: Once = Once::new();

/// mj_step calls made by this process (every `Data`, every thread): the simulated work, as
/// opposed to the work results count as if nothing were cached or shared.
static STEPS_SIMULATED: AtomicU64 = AtomicU64::new(0);

/// mj_step calls this process has made so far (a benchmark's figure; results never read it).
pub fn steps_simulated() -> u64 {
    STEPS_SIMULATED.load(Ordering::Relaxed)
}

/// Installs the log handler (once per process) and checks the library version.
pub fn init() -> Result<()> {
    INIT.call_once(|| unsafe {
        let mut config = ffi::mju_getLogConfig();
        config.logto_console = false;
        config.logto_file = false;
        ffi::mju_setLogConfig(config);
        ffi::mju_setLogHandler(Some(log_handler));
    });
    let library = unsafe { ffi::mj_version() };
    if library != HEADER_VERSION {
        return Err(Error::Version {
            library,
            header: HEADER_VERSION,
        });
    }
    Ok(())
}

/// Version string of the loaded library, e.g. "3.17.0".
pub fn version_string() -> String {
    unsafe { CStr::from_ptr(ffi::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}

/// Errors unwind back to the [`guard`] around the FFI call; warnings go to the `log` facade.
/// `resume_unwind` skips the panic hook, so a caught MuJoCo error prints nothing.
unsafe extern "C-unwind" fn log_handler(message: *const ffi::mjLogMessage) {
    let message = unsafe { &*message };
    let subject = unsafe { CStr::from_ptr(message.subject.as_ptr()) }
        .to_string_lossy()
        .into_owned();
    match message.level as u32 {
        ffi::mjLOG_ERROR => resume_unwind(Box::new(MujocoPanic(subject))),
        ffi::mjLOG_WARNING => {
            let held = HELD.with(|h| h.borrow_mut().as_mut().map(|w| w.push(subject.clone())));
            if held.is_none() {
                log::warn!(target: "mujoco", "{subject}");
            }
        }
        _ => log::debug!(target: "mujoco", "{subject}"),
    }
}

thread_local! {
    /// The warnings of the model this thread is compiling ([`compiling`]), held back.
    static HELD: std::cell::RefCell<Option<Vec<String>>> = const { std::cell::RefCell::new(None) };
}

/// Runs a compile with its warnings held back, then logs them unless the model's options are
/// out of range: its [`Model::check_options`] error then says what is wrong, and MuJoCo's
/// warnings about the same value ("XML contains a 'NaN'") would only be noise before it.
fn compiling(load: impl FnOnce() -> Result<Model>) -> Result<Model> {
    HELD.with(|h| *h.borrow_mut() = Some(Vec::new()));
    let result = load();
    let held = HELD.with(|h| h.borrow_mut().take()).unwrap_or_default();
    if !matches!(&result, Ok(model) if model.check_options().is_err()) {
        for warning in held {
            log::warn!(target: "mujoco", "{warning}");
        }
    }
    result
}

/// Runs an FFI call, turning a MuJoCo error raised inside it into `Err`. Real Rust panics pass.
fn guard<T>(call: impl FnOnce() -> T) -> Result<T> {
    match catch_unwind(AssertUnwindSafe(call)) {
        Ok(value) => Ok(value),
        Err(payload) => match payload.downcast::<MujocoPanic>() {
            Ok(error) => Err(Error::Mujoco(error.0)),
            Err(other) => resume_unwind(other),
        },
    }
}

/// MuJoCo object kinds we look up by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjType {
    Body,
    Joint,
    Geom,
    Actuator,
    Site,
}

impl ObjType {
    fn raw(self) -> c_int {
        (match self {
            ObjType::Body => ffi::mjOBJ_BODY,
            ObjType::Joint => ffi::mjOBJ_JOINT,
            ObjType::Geom => ffi::mjOBJ_GEOM,
            ObjType::Actuator => ffi::mjOBJ_ACTUATOR,
            ObjType::Site => ffi::mjOBJ_SITE,
        }) as c_int
    }

    fn label(self) -> &'static str {
        match self {
            ObjType::Body => "body",
            ObjType::Joint => "joint",
            ObjType::Geom => "geom",
            ObjType::Actuator => "actuator",
            ObjType::Site => "site",
        }
    }
}

/// Geometric primitive types, as far as our models and logs use them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeomShape {
    Plane,
    Sphere,
    Capsule,
    Ellipsoid,
    Cylinder,
    Box,
    Other,
}

/// A compiled `<option>` (or `<size>`) attribute out of the range the runner simulates with.
#[derive(Debug, Clone, PartialEq)]
pub struct OptionProblem {
    /// The MJCF element, `option` or `size`.
    pub element: &'static str,
    pub attribute: &'static str,
    /// The value as compiled, written as in MJCF (`0 0 NaN`).
    pub value: String,
    /// What would be valid.
    pub valid: &'static str,
}

impl std::fmt::Display for OptionProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "<{} {}=\"{}\">: must be {}",
            self.element, self.attribute, self.value, self.valid
        )
    }
}

/// Most solver iterations of any kind: each step may run them all (with a zero tolerance,
/// always), so a billion would make every step take minutes.
const MAX_ITERATIONS: c_int = 10_000;
/// Largest arena (`<size memory>`, and an experiment's `physics.memory_bytes`) a model may ask
/// each of its simulations to allocate.
pub const MAX_ARENA_BYTES: u64 = 1 << 30;

/// The range rules of `<option>`'s real-valued attributes, in the order they are checked:
/// (attribute, its values, their range, what is valid). A single value is a slice of one,
/// borrowed from `o`.
fn real_option_rules(o: &ffi::mjOption) -> [(&'static str, &[f64], Interval, &'static str); 16] {
    [
        (
            "timestep",
            std::slice::from_ref(&o.timestep),
            TIMESTEP_RANGE,
            "a positive, finite number of seconds, at most 1",
        ),
        (
            "impratio",
            std::slice::from_ref(&o.impratio),
            Interval::positive(1e6),
            "a positive, finite ratio (MuJoCo's default: 1)",
        ),
        (
            "tolerance",
            std::slice::from_ref(&o.tolerance),
            Interval::non_negative(1.0),
            "from 0 to 1 (MuJoCo's default: 1e-8)",
        ),
        (
            "ls_tolerance",
            std::slice::from_ref(&o.ls_tolerance),
            Interval::non_negative(1.0),
            "from 0 to 1 (MuJoCo's default: 0.01)",
        ),
        (
            "noslip_tolerance",
            std::slice::from_ref(&o.noslip_tolerance),
            Interval::non_negative(1.0),
            "from 0 to 1 (MuJoCo's default: 1e-6)",
        ),
        (
            "ccd_tolerance",
            std::slice::from_ref(&o.ccd_tolerance),
            Interval::non_negative(1.0),
            "from 0 to 1 (MuJoCo's default: 1e-6)",
        ),
        (
            "sleep_tolerance",
            std::slice::from_ref(&o.sleep_tolerance),
            Interval::non_negative(1e6),
            "a finite number, 0 or more",
        ),
        (
            "gravity",
            &o.gravity,
            Interval::magnitude(1000.0),
            "three finite numbers, m/s², each at most 1000 in size",
        ),
        (
            "wind",
            &o.wind,
            Interval::magnitude(1000.0),
            "three finite numbers, m/s, each at most 1000 in size",
        ),
        (
            "magnetic",
            &o.magnetic,
            Interval::magnitude(1e6),
            "three finite numbers",
        ),
        (
            "density",
            std::slice::from_ref(&o.density),
            Interval::non_negative(1e5),
            "from 0 to 1e5 kg/m³ (air: 1.2, water: 1000)",
        ),
        (
            "viscosity",
            std::slice::from_ref(&o.viscosity),
            Interval::non_negative(1e4),
            "from 0 to 1e4 Pa·s (air: 1.8e-5, water: 0.0009)",
        ),
        (
            "o_margin",
            std::slice::from_ref(&o.o_margin),
            Interval::non_negative(1e3),
            "a finite distance, 0 or more, m",
        ),
        (
            "o_solref",
            &o.o_solref,
            Interval::magnitude(1e10),
            "two finite numbers",
        ),
        (
            "o_solimp",
            &o.o_solimp,
            Interval::magnitude(1e10),
            "five finite numbers",
        ),
        (
            "o_friction",
            &o.o_friction,
            Interval::non_negative(1e10),
            "five finite numbers, 0 or more",
        ),
    ]
}

/// The first real-valued `<option>` attribute out of its range ([`real_option_rules`]).
fn check_real_options(o: &ffi::mjOption) -> std::result::Result<(), OptionProblem> {
    for (attribute, values, range, valid) in real_option_rules(o) {
        if !values.iter().all(|&v| range.admits(v)) {
            let value: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
            return Err(OptionProblem {
                element: "option",
                attribute,
                value: value.join(" "),
                valid,
            });
        }
    }
    Ok(())
}

/// The rules of `<option>`'s iteration counts, in the order they are checked: (attribute,
/// value, least valid value, what is valid); each is at most [`MAX_ITERATIONS`].
fn count_option_rules(o: &ffi::mjOption) -> [(&'static str, c_int, c_int, &'static str); 6] {
    [
        (
            "iterations",
            o.iterations,
            1,
            "a whole number from 1 to 10000 (MuJoCo's default: 100)",
        ),
        (
            "ls_iterations",
            o.ls_iterations,
            0,
            "a whole number from 0 to 10000 (MuJoCo's default: 50)",
        ),
        (
            "noslip_iterations",
            o.noslip_iterations,
            0,
            "a whole number from 0 to 10000 (MuJoCo's default: 0)",
        ),
        (
            "ccd_iterations",
            o.ccd_iterations,
            1,
            "a whole number from 1 to 10000 (MuJoCo's default: 35)",
        ),
        (
            "sdf_iterations",
            o.sdf_iterations,
            1,
            "a whole number from 1 to 10000 (MuJoCo's default: 10)",
        ),
        (
            "sdf_initpoints",
            o.sdf_initpoints,
            1,
            "a whole number from 1 to 10000 (MuJoCo's default: 40)",
        ),
    ]
}

/// The first `<option>` iteration count out of its range ([`count_option_rules`]).
fn check_count_options(o: &ffi::mjOption) -> std::result::Result<(), OptionProblem> {
    for (attribute, value, least, valid) in count_option_rules(o) {
        if !(least..=MAX_ITERATIONS).contains(&value) {
            return Err(OptionProblem {
                element: "option",
                attribute,
                value: value.to_string(),
                valid,
            });
        }
    }
    Ok(())
}

/// The largest integration timestep the runner accepts, in `<option timestep>` and in an
/// experiment's `physics.timestep` alike: one second, far above any stable step of MiniDog6M
/// (0.002 s), and small enough that a step never runs unbounded.
pub const MAX_TIMESTEP_S: f64 = 1.0;
/// The timesteps the runner accepts: above 0, at most [`MAX_TIMESTEP_S`].
pub const TIMESTEP_RANGE: Interval = Interval::positive(MAX_TIMESTEP_S);

/// An owned, compiled MuJoCo model. Immutable once shared; auto-reset is always disabled.
pub struct Model {
    ptr: NonNull<ffi::mjModel>,
}

// SAFETY: an mjModel is plain data; MuJoCo only reads it during simulation, and our API only
// mutates it through `&mut self`.
unsafe impl Send for Model {}
unsafe impl Sync for Model {}

impl Drop for Model {
    fn drop(&mut self) {
        unsafe { ffi::mj_deleteModel(self.ptr.as_ptr()) }
    }
}

const ERROR_BUFFER: usize = 1024;

/// Runs `use_vfs` with a MuJoCo virtual file system holding `files`, deleted afterwards on
/// every path; `error` turns a message into the caller's error.
fn with_vfs<T>(
    files: &[(&str, &[u8])],
    error: impl Fn(String) -> Error,
    use_vfs: impl FnOnce(&ffi::mjVFS) -> Result<T>,
) -> Result<T> {
    let mut vfs = Box::new(std::mem::MaybeUninit::<ffi::mjVFS>::uninit());
    unsafe { ffi::mj_defaultVFS(vfs.as_mut_ptr()) };
    // SAFETY: initialised by mj_defaultVFS; freed by mj_deleteVFS below on every path.
    let vfs = unsafe { vfs.assume_init_mut() };
    let result = (|| {
        for (name, bytes) in files {
            let c_name =
                CString::new(*name).map_err(|_| error(format!("bad file name {name:?}")))?;
            let rc = guard(|| unsafe {
                ffi::mj_addBufferVFS(
                    vfs,
                    c_name.as_ptr(),
                    bytes.as_ptr().cast(),
                    bytes.len() as c_int,
                )
            })?;
            if rc != 0 {
                return Err(error(format!(
                    "could not add {name} to the virtual file system ({rc})"
                )));
            }
        }
        use_vfs(vfs)
    })();
    unsafe { ffi::mj_deleteVFS(vfs) };
    result
}

impl Model {
    /// Loads an MJCF (or URDF) file from disk.
    pub fn from_file(path: &Path) -> Result<Model> {
        init()?;
        let source_name = path.display().to_string();
        let c_path =
            CString::new(path.as_os_str().as_encoded_bytes()).map_err(|_| Error::Load {
                source_name: source_name.clone(),
                message: "path contains a NUL byte".into(),
            })?;
        let mut error = [0 as c_char; ERROR_BUFFER];
        compiling(|| {
            let raw = guard(|| unsafe {
                ffi::mj_loadXML(
                    c_path.as_ptr(),
                    std::ptr::null(),
                    error.as_mut_ptr(),
                    ERROR_BUFFER as c_int,
                )
            });
            Self::finish_load(raw, &error, source_name)
        })
    }

    /// Loads a model from in-memory files: `files[main]` is the top-level MJCF, the others are
    /// reachable from it by `<include file="name"/>`.
    pub fn from_buffers(main: &str, files: &[(&str, &[u8])]) -> Result<Model> {
        init()?;
        let load_error = |message: String| Error::Load {
            source_name: main.to_owned(),
            message,
        };
        let mut error = [0 as c_char; ERROR_BUFFER];
        compiling(|| {
            with_vfs(files, load_error, |vfs| {
                let c_main = CString::new(main).map_err(|_| load_error("bad file name".into()))?;
                let raw = guard(|| unsafe {
                    ffi::mj_loadXML(
                        c_main.as_ptr(),
                        vfs,
                        error.as_mut_ptr(),
                        ERROR_BUFFER as c_int,
                    )
                });
                Self::finish_load(raw, &error, main.to_owned())
            })
        })
    }

    /// The MJCF of in-memory files (as [`Model::from_buffers`] takes them) as MuJoCo saves it:
    /// one self-contained document, includes expanded. It is the source as parsed; changes made
    /// to a compiled [`Model`] afterwards (timestep, gravity) are not in it (see [`Model::to_mjb`]).
    pub fn saved_mjcf(main: &str, files: &[(&str, &[u8])]) -> Result<String> {
        init()?;
        let load_error = |message: String| Error::Load {
            source_name: main.to_owned(),
            message,
        };
        let main_text = files
            .iter()
            .find(|(name, _)| *name == main)
            .map(|(_, bytes)| *bytes)
            .ok_or_else(|| load_error("the main file is not among the files".into()))?;
        let c_main =
            CString::new(main_text).map_err(|_| load_error("contains a NUL byte".into()))?;
        let mut error = [0 as c_char; ERROR_BUFFER];
        with_vfs(files, load_error, |vfs| {
            let spec = guard(|| unsafe {
                ffi::mj_parseXMLString(
                    c_main.as_ptr(),
                    vfs,
                    error.as_mut_ptr(),
                    ERROR_BUFFER as c_int,
                )
            })?;
            if spec.is_null() {
                let message = unsafe { CStr::from_ptr(error.as_ptr()) };
                return Err(load_error(message.to_string_lossy().trim().to_owned()));
            }
            let saved = (|| {
                // MuJoCo writes only a compiled spec.
                let compiled = guard(|| unsafe { ffi::mj_compile(spec, vfs) })?;
                if compiled.is_null() {
                    return Err(load_error("MuJoCo could not compile it to save it".into()));
                }
                unsafe { ffi::mj_deleteModel(compiled) };
                let mut size = 1 << 16;
                loop {
                    let mut xml = vec![0 as c_char; size];
                    let rc = guard(|| unsafe {
                        // SAFETY: `xml` holds `size` bytes; MuJoCo writes at most that.
                        ffi::mj_saveXMLString(
                            spec,
                            xml.as_mut_ptr(),
                            size as c_int,
                            error.as_mut_ptr(),
                            ERROR_BUFFER as c_int,
                        )
                    })?;
                    match rc {
                        0 => {
                            let text = unsafe { CStr::from_ptr(xml.as_ptr()) };
                            return Ok(text.to_string_lossy().into_owned());
                        }
                        n if n > 0 && (n as usize) >= size => size = n as usize + 1,
                        _ => {
                            let message = unsafe { CStr::from_ptr(error.as_ptr()) };
                            return Err(load_error(format!(
                                "MuJoCo could not save it: {}",
                                message.to_string_lossy().trim()
                            )));
                        }
                    }
                }
            })();
            unsafe { ffi::mj_deleteSpec(spec) };
            saved
        })
    }

    /// Loads a model from a single XML string.
    pub fn from_xml_str(xml: &str) -> Result<Model> {
        Self::from_buffers("model.xml", &[("model.xml", xml.as_bytes())])
    }

    /// The compiled model as MuJoCo's binary MJB: loads back ([`Model::from_mjb`]) into a model
    /// that simulates bitwise like this one, post-compile changes (timestep, gravity) included.
    pub fn to_mjb(&self) -> Vec<u8> {
        // SAFETY: the model is valid; the buffer has the size MuJoCo asks for.
        let size = unsafe { ffi::mj_sizeModel(self.ptr.as_ptr()) };
        let mut buffer = vec![0u8; usize::try_from(size).unwrap_or(0)];
        unsafe {
            ffi::mj_saveModel(
                self.ptr.as_ptr(),
                std::ptr::null(),
                buffer.as_mut_ptr().cast(),
                size,
            )
        };
        buffer
    }

    /// Loads a model saved by [`Model::to_mjb`]; `source_name` names it in errors.
    pub fn from_mjb(bytes: &[u8], source_name: &str) -> Result<Model> {
        init()?;
        let error = [0 as c_char; ERROR_BUFFER];
        let raw = guard(|| unsafe {
            // SAFETY: MuJoCo reads `bytes.len()` bytes and copies them into a new model.
            ffi::mj_loadModelBuffer(bytes.as_ptr().cast(), bytes.len() as ffi::mjtSize)
        });
        let mut loaded = Self::finish_load(raw, &error, source_name.to_owned());
        if let Err(Error::Load { message, .. }) = &mut loaded
            && message.is_empty()
        {
            *message = "not a MuJoCo MJB model of this MuJoCo version".into();
        }
        loaded
    }

    fn finish_load(
        raw: Result<*mut ffi::mjModel>,
        error: &[c_char],
        source_name: String,
    ) -> Result<Model> {
        let raw = raw.map_err(|e| Error::Load {
            source_name: source_name.clone(),
            message: e.to_string(),
        })?;
        match NonNull::new(raw) {
            Some(ptr) => {
                let mut model = Model { ptr };
                model.raw_mut().opt.disableflags |= ffi::mjDSBL_AUTORESET as c_int;
                Ok(model)
            }
            None => {
                let message = unsafe { CStr::from_ptr(error.as_ptr()) }
                    .to_string_lossy()
                    .trim()
                    .to_owned();
                Err(Error::Load {
                    source_name,
                    message,
                })
            }
        }
    }

    fn raw(&self) -> &ffi::mjModel {
        unsafe { self.ptr.as_ref() }
    }

    fn raw_mut(&mut self) -> &mut ffi::mjModel {
        unsafe { self.ptr.as_mut() }
    }

    pub fn nq(&self) -> usize {
        self.raw().nq as usize
    }
    pub fn nv(&self) -> usize {
        self.raw().nv as usize
    }
    pub fn nu(&self) -> usize {
        self.raw().nu as usize
    }
    pub fn na(&self) -> usize {
        self.raw().na as usize
    }
    pub fn nbody(&self) -> usize {
        self.raw().nbody as usize
    }
    pub fn ngeom(&self) -> usize {
        self.raw().ngeom as usize
    }
    pub fn njnt(&self) -> usize {
        self.raw().njnt as usize
    }

    pub fn timestep(&self) -> f64 {
        self.raw().opt.timestep
    }
    /// Changes the integration timestep (only before the model is shared).
    pub fn set_timestep(&mut self, dt: f64) {
        self.raw_mut().opt.timestep = dt;
    }
    /// Bytes of the arena (MuJoCo's `<size memory>`: stack, contacts, constraints) that each
    /// `Data` made from this model gets. Too small an arena is a MuJoCo error in the first call
    /// that needs the space (fault-injection studies use it).
    pub fn arena_bytes(&self) -> u64 {
        self.raw().narena as u64
    }
    /// Changes the arena size of `Data` made from now on (only before the model is shared).
    pub fn set_arena_bytes(&mut self, bytes: u64) {
        self.raw_mut().narena = bytes.min(i64::MAX as u64) as ffi::mjtSize;
    }
    pub fn gravity(&self) -> [f64; 3] {
        self.raw().opt.gravity
    }
    pub fn set_gravity(&mut self, gravity: [f64; 3]) {
        self.raw_mut().opt.gravity = gravity;
    }
    /// The first `<option>` or `<size memory>` value of the compiled model the runner cannot
    /// simulate with: MuJoCo compiles a zero timestep, a NaN gravity or a billion solver
    /// iterations without complaint, and then a run loops forever or ends in a divergence
    /// that is really bad input.
    /// Options the runner can simulate with (the timestep's bound, [`MAX_TIMESTEP_S`], is
    /// shared with the experiment file's `physics.timestep`).
    pub fn check_options(&self) -> std::result::Result<(), OptionProblem> {
        let o = &self.raw().opt;
        check_real_options(o)?;
        check_count_options(o)?;
        self.check_arena()
    }

    /// `<size memory>` within [`MAX_ARENA_BYTES`].
    fn check_arena(&self) -> std::result::Result<(), OptionProblem> {
        if self.arena_bytes() > MAX_ARENA_BYTES {
            return Err(OptionProblem {
                element: "size",
                attribute: "memory",
                value: format!("{}M", self.arena_bytes() >> 20),
                valid: "at most 1G: every simulation (several per worker) allocates it",
            });
        }
        Ok(())
    }

    /// Scales every geom's sliding friction coefficient (sensitivity studies).
    pub fn scale_friction(&mut self, factor: f64) {
        let n = self.ngeom();
        let friction =
            unsafe { std::slice::from_raw_parts_mut(self.raw_mut().geom_friction, 3 * n) };
        for g in 0..n {
            friction[3 * g] *= factor;
        }
    }

    /// The mutable array of `len` values at `ptr` of this model (only before it is shared).
    fn slice_mut<T>(&mut self, ptr: *mut T, len: usize) -> &mut [T] {
        if len == 0 {
            &mut []
        } else {
            unsafe { std::slice::from_raw_parts_mut(ptr, len) }
        }
    }

    /// Sets every geom's sliding friction coefficient (a contact takes the larger of its two
    /// geoms').
    pub fn set_friction(&mut self, sliding: f64) {
        let n = self.ngeom();
        let ptr = self.raw_mut().geom_friction;
        for g in self.slice_mut(ptr, 3 * n).chunks_mut(3) {
            g[0] = sliding;
        }
    }

    /// Gives every geom the contact softness `solref = (timeconst, dampratio)`; a contact mixes
    /// its two geoms' values by their `solmix`, so with every geom alike it has exactly these.
    pub fn set_solref(&mut self, timeconst: f64, dampratio: f64) {
        let n = self.ngeom();
        let ptr = self.raw_mut().geom_solref;
        for g in self.slice_mut(ptr, 2 * n).chunks_mut(2) {
            g[0] = timeconst;
            g[1] = dampratio;
        }
    }

    /// Makes `actuator` a position servo with stiffness `kp` and damping `kv` (MuJoCo's
    /// `<position kp kv>`: gain kp, bias −kp·q − kv·q̇).
    pub fn set_position_gains(&mut self, actuator: usize, kp: f64, kv: f64) {
        let (nu, ngain, nbias) = (self.nu(), ffi::mjNGAIN as usize, ffi::mjNBIAS as usize);
        let gain = self.raw_mut().actuator_gainprm;
        self.slice_mut(gain, nu * ngain)[actuator * ngain] = kp;
        let bias = self.raw_mut().actuator_biasprm;
        let bias = &mut self.slice_mut(bias, nu * nbias)[actuator * nbias..];
        bias[1] = -kp;
        bias[2] = -kv;
    }

    /// `actuator`'s position-servo stiffness and damping, (kp, kv).
    pub fn position_gains(&self, actuator: usize) -> (f64, f64) {
        let (nu, ngain, nbias) = (self.nu(), ffi::mjNGAIN as usize, ffi::mjNBIAS as usize);
        let gain = self.slice(self.raw().actuator_gainprm, nu * ngain)[actuator * ngain];
        let bias = &self.slice(self.raw().actuator_biasprm, nu * nbias)[actuator * nbias..];
        (gain, -bias[2])
    }

    /// `dof`'s armature and passive damping.
    pub fn dof_armature_damping(&self, dof: usize) -> (f64, f64) {
        let nv = self.nv();
        (
            self.slice(self.raw().dof_armature, nv)[dof],
            self.slice(self.raw().dof_damping, nv)[dof],
        )
    }

    /// `actuator`'s force (torque) range, where it is limited (`None` otherwise).
    pub fn force_range(&self, actuator: usize) -> Option<[f64; 2]> {
        let nu = self.nu();
        let limited = unsafe { std::slice::from_raw_parts(self.raw().actuator_forcelimited, nu) };
        let range = self.slice(self.raw().actuator_forcerange, 2 * nu);
        limited[actuator].then(|| [range[2 * actuator], range[2 * actuator + 1]])
    }

    /// Limits `actuator`'s force (torque) to ±`limit`.
    pub fn set_force_limit(&mut self, actuator: usize, limit: f64) {
        let nu = self.nu();
        let ptr = self.raw_mut().actuator_forcerange;
        let range = self.slice_mut(ptr, 2 * nu);
        range[2 * actuator] = -limit;
        range[2 * actuator + 1] = limit;
        let ptr = self.raw_mut().actuator_forcelimited;
        self.slice_mut(ptr, nu)[actuator] = true;
    }

    /// Sets the armature (reflected rotor inertia) and passive damping of degree of freedom
    /// `dof`; call [`Model::set_const`] after changing armatures.
    pub fn set_dof_armature_damping(&mut self, dof: usize, armature: f64, damping: f64) {
        let nv = self.nv();
        let ptr = self.raw_mut().dof_armature;
        self.slice_mut(ptr, nv)[dof] = armature;
        let ptr = self.raw_mut().dof_damping;
        self.slice_mut(ptr, nv)[dof] = damping;
    }

    /// Sets joint `joint`'s spring stiffness.
    pub fn set_joint_stiffness(&mut self, joint: usize, stiffness: f64) {
        let n = self.njnt();
        let ptr = self.raw_mut().jnt_stiffness;
        self.slice_mut(ptr, n)[joint] = stiffness;
    }

    /// Sets body `body`'s mass, scaling its inertia with it (same centre of mass and shape of
    /// the mass distribution); call [`Model::set_const`] after.
    pub fn set_body_mass(&mut self, body: usize, mass: f64) {
        let n = self.nbody();
        let ptr = self.raw_mut().body_mass;
        let old = std::mem::replace(&mut self.slice_mut(ptr, n)[body], mass);
        let ptr = self.raw_mut().body_inertia.cast::<f64>();
        let scale = if old > 0.0 { mass / old } else { 1.0 };
        for v in &mut self.slice_mut(ptr, 3 * n)[3 * body..3 * body + 3] {
            *v *= scale;
        }
    }

    /// Recomputes the constants MuJoCo derives from masses, inertias and armatures when it
    /// compiles (`mj_setConst`: subtree masses, the inverse weights, actuator accelerations),
    /// after [`Model::set_body_mass`] or [`Model::set_dof_armature_damping`].
    pub fn set_const(&mut self) -> Result<()> {
        let ptr = self.ptr.as_ptr();
        let data = guard(|| unsafe { ffi::mj_makeData(ptr) })?;
        if data.is_null() {
            return Err(Error::Mujoco("mj_makeData failed (out of memory?)".into()));
        }
        let done = guard(|| unsafe { ffi::mj_setConst(ptr, data) });
        unsafe { ffi::mj_deleteData(data) };
        done
    }

    /// Id of a named object, or `MissingName`.
    pub fn id(&self, kind: ObjType, name: &str) -> Result<usize> {
        let missing = || Error::MissingName {
            kind: kind.label(),
            name: name.to_owned(),
        };
        let c_name = CString::new(name).map_err(|_| missing())?;
        let id = unsafe { ffi::mj_name2id(self.ptr.as_ptr(), kind.raw(), c_name.as_ptr()) };
        usize::try_from(id).map_err(|_| missing())
    }

    /// Name of an object, empty if unnamed.
    pub fn name(&self, kind: ObjType, id: usize) -> String {
        let ptr = unsafe { ffi::mj_id2name(self.ptr.as_ptr(), kind.raw(), id as c_int) };
        if ptr.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(ptr) }
                .to_string_lossy()
                .into_owned()
        }
    }

    fn slice<T>(&self, ptr: *const T, len: usize) -> &[T] {
        if len == 0 {
            &[]
        } else {
            unsafe { std::slice::from_raw_parts(ptr, len) }
        }
    }

    pub fn body_mass(&self) -> &[f64] {
        self.slice(self.raw().body_mass, self.nbody())
    }
    /// Inertia diagonal per body, in the body's principal frame.
    pub fn body_inertia(&self) -> &[[f64; 3]] {
        self.slice(self.raw().body_inertia.cast(), self.nbody())
    }
    pub fn body_parent(&self) -> &[c_int] {
        self.slice(self.raw().body_parentid, self.nbody())
    }
    pub fn geom_shape(&self, geom: usize) -> GeomShape {
        match self.slice(self.raw().geom_type, self.ngeom())[geom] as u32 {
            ffi::mjGEOM_PLANE => GeomShape::Plane,
            ffi::mjGEOM_SPHERE => GeomShape::Sphere,
            ffi::mjGEOM_CAPSULE => GeomShape::Capsule,
            ffi::mjGEOM_ELLIPSOID => GeomShape::Ellipsoid,
            ffi::mjGEOM_CYLINDER => GeomShape::Cylinder,
            ffi::mjGEOM_BOX => GeomShape::Box,
            _ => GeomShape::Other,
        }
    }
    pub fn geom_size(&self) -> &[[f64; 3]] {
        self.slice(self.raw().geom_size.cast(), self.ngeom())
    }
    pub fn geom_body(&self) -> &[c_int] {
        self.slice(self.raw().geom_bodyid, self.ngeom())
    }
    pub fn geom_pos(&self) -> &[[f64; 3]] {
        self.slice(self.raw().geom_pos.cast(), self.ngeom())
    }
    pub fn geom_quat(&self) -> &[[f64; 4]] {
        self.slice(self.raw().geom_quat.cast(), self.ngeom())
    }
    pub fn geom_rgba(&self) -> &[[f32; 4]] {
        self.slice(self.raw().geom_rgba.cast(), self.ngeom())
    }
    /// Address in qpos of each joint's first coordinate.
    pub fn jnt_qposadr(&self) -> &[c_int] {
        self.slice(self.raw().jnt_qposadr, self.njnt())
    }
    pub fn jnt_dofadr(&self) -> &[c_int] {
        self.slice(self.raw().jnt_dofadr, self.njnt())
    }
    pub fn jnt_range(&self) -> &[[f64; 2]] {
        self.slice(self.raw().jnt_range.cast(), self.njnt())
    }
    /// The joint each actuator drives (our actuators are all joint transmissions).
    pub fn actuator_joint(&self, actuator: usize) -> usize {
        let trn: &[[c_int; 2]] = self.slice(self.raw().actuator_trnid.cast(), self.nu());
        trn[actuator][0] as usize
    }
    pub fn actuator_ctrlrange(&self) -> &[[f64; 2]] {
        self.slice(self.raw().actuator_ctrlrange.cast(), self.nu())
    }

    /// Number of values in a full integration-state snapshot.
    pub fn state_size(&self) -> usize {
        unsafe { ffi::mj_stateSize(self.ptr.as_ptr(), SNAPSHOT_SIG as c_int) as usize }
    }
}

/// Everything `mj_step` depends on, warm-start included, so restore + replay is bitwise exact.
const SNAPSHOT_SIG: u32 = ffi::mjSTATE_INTEGRATION;

/// A snapshot of a simulation's integration state (`mj_getState`).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    values: Vec<f64>,
}

impl Snapshot {
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }
    /// A snapshot of these values; [`Data::restore`] checks their number against its model.
    pub fn from_values(values: Vec<f64>) -> Snapshot {
        Snapshot { values }
    }
}

/// What a MuJoCo warning means for the simulation that raised it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Warning {
    /// The state blew up (NaN, infinite or huge qpos, qvel or qacc): a result of the physics
    /// (a huge timestep, a violent fall), which the analyses count where they count
    /// divergence (a knockdown trial's own row, a replay that did not survive).
    Diverged,
    /// The step was computed from bad input and MuJoCo carried on regardless, so everything
    /// after it is silently wrong: it zeroed NaN, infinite or huge controls (BADCTRL: a gait or
    /// servo setting gone wrong, never physics), dropped contacts or constraints for want of
    /// arena memory (CONTACTFULL, CNSTRFULL: MiniDog6M makes at most about a hundred contacts,
    /// so only a `<size memory>` or `physics.memory_bytes` far too small does this), or found
    /// the mass matrix near singular (INERTIA: a model problem). These fail the cell.
    Invalid,
}

/// Every warning MuJoCo 3.17 raises (`mjtWarning`), what it means, and its text; the ones
/// that mean bad input first.
const WARNINGS: [(u32, Warning, &str); 7] = [
    (
        ffi::mjWARN_BADCTRL,
        Warning::Invalid,
        "Nan, Inf or huge value in CTRL",
    ),
    (
        ffi::mjWARN_CONTACTFULL,
        Warning::Invalid,
        "contact buffer full (the arena, <size memory> or physics.memory_bytes, is too small)",
    ),
    (
        ffi::mjWARN_CNSTRFULL,
        Warning::Invalid,
        "constraint buffer full (the arena, <size memory> or physics.memory_bytes, is too small)",
    ),
    (
        ffi::mjWARN_INERTIA,
        Warning::Invalid,
        "inertia matrix too close to singular",
    ),
    (ffi::mjWARN_BADQPOS, Warning::Diverged, "bad number in qpos"),
    (ffi::mjWARN_BADQVEL, Warning::Diverged, "bad number in qvel"),
    (ffi::mjWARN_BADQACC, Warning::Diverged, "bad number in qacc"),
];

/// One contact between two geoms.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    pub geom: [usize; 2],
    pub dist: f64,
    pub pos: [f64; 3],
    /// The contact frame, its rows the axes in world coordinates (the first is the normal,
    /// pointing from the first geom to the second).
    pub frame: [f64; 9],
}

/// An owned `mjData` for one thread, sharing its [`Model`].
pub struct Data {
    model: Arc<Model>,
    ptr: NonNull<ffi::mjData>,
    warnings_seen: [c_int; WARNINGS.len()],
}

// SAFETY: an mjData may move between threads; it is never used by two at once (`&mut self`).
unsafe impl Send for Data {}

impl Drop for Data {
    fn drop(&mut self) {
        unsafe { ffi::mj_deleteData(self.ptr.as_ptr()) }
    }
}

impl Data {
    /// Allocates simulation data for `model`, at the model's reference configuration.
    pub fn new(model: Arc<Model>) -> Result<Data> {
        init()?;
        let raw = guard(|| unsafe { ffi::mj_makeData(model.ptr.as_ptr()) })?;
        let ptr = NonNull::new(raw)
            .ok_or_else(|| Error::Mujoco("mj_makeData returned no data".into()))?;
        let mut data = Data {
            model,
            ptr,
            warnings_seen: [0; WARNINGS.len()],
        };
        data.forward()?;
        Ok(data)
    }

    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    fn raw(&self) -> &ffi::mjData {
        unsafe { self.ptr.as_ref() }
    }

    /// Resets to the reference configuration and clears warnings (also after a MuJoCo error,
    /// which leaves the data's stack in use).
    pub fn reset(&mut self) -> Result<()> {
        let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
        guard(|| unsafe { ffi::mj_resetData(m, d) })?;
        self.warnings_seen = [0; WARNINGS.len()];
        Ok(())
    }

    /// A MuJoCo error leaves the data unusable: reset it, then report the error.
    fn recover<T>(&mut self, result: Result<T>) -> Result<T> {
        if result.is_err() {
            let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
            let _ = guard(|| unsafe { ffi::mj_resetData(m, d) });
            self.warnings_seen = [0; WARNINGS.len()];
        }
        result
    }

    /// One physics step, then the divergence checks.
    pub fn step(&mut self) -> Result<()> {
        let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
        let result = guard(|| unsafe { ffi::mj_step(m, d) });
        STEPS_SIMULATED.fetch_add(1, Ordering::Relaxed);
        self.recover(result)?;
        self.check_divergence()
    }

    /// `n` bare `mj_step` calls in one loop: the raw baseline benchmarks compare against.
    pub fn step_raw_loop(&mut self, n: usize) -> Result<()> {
        let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
        let result = guard(|| {
            for _ in 0..n {
                unsafe { ffi::mj_step(m, d) }
            }
        });
        STEPS_SIMULATED.fetch_add(n as u64, Ordering::Relaxed);
        self.recover(result)
    }

    /// Recomputes the bodies' and geoms' poses (`xpos`, `xquat`, `xipos`, …) from `qpos`
    /// alone (MuJoCo's `mj_kinematics`): what the state's kinematics are, which after
    /// [`Data::step`] the stored poses are not (they are the ones before its integration).
    pub fn kinematics(&mut self) -> Result<()> {
        let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
        let result = guard(|| unsafe { ffi::mj_kinematics(m, d) });
        self.recover(result)
    }

    /// Recomputes derived quantities (positions, contacts, ...) without advancing time.
    pub fn forward(&mut self) -> Result<()> {
        let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
        let result = guard(|| unsafe { ffi::mj_forward(m, d) });
        self.recover(result)
    }

    /// The step's new warnings, bad input before a blown-up state (the first is often the
    /// cause of the second), then the state's finiteness.
    fn check_divergence(&mut self) -> Result<()> {
        let time = self.time();
        let mut found: Option<Error> = None;
        for (i, (kind, meaning, text)) in WARNINGS.iter().enumerate() {
            let stat = self.raw().warning[*kind as usize];
            if stat.number == self.warnings_seen[i] {
                continue;
            }
            self.warnings_seen[i] = stat.number;
            let error = match meaning {
                Warning::Invalid => Error::Invalid {
                    time,
                    reason: self.warning_reason(*kind, text, stat.lastinfo),
                },
                Warning::Diverged => Error::Diverged {
                    time,
                    reason: (*text).to_owned(),
                },
            };
            // Every counter is updated; the first in `WARNINGS` order is reported.
            found.get_or_insert(error);
        }
        if let Some(error) = found {
            return Err(error);
        }
        let finite = self.qpos().iter().chain(self.qvel()).all(|v| v.is_finite());
        if !finite {
            return Err(Error::Diverged {
                time: self.time(),
                reason: "non-finite state".into(),
            });
        }
        Ok(())
    }

    /// A warning's text with the object it names (MuJoCo's `lastinfo`), e.g. the actuator.
    fn warning_reason(&self, kind: u32, text: &str, info: c_int) -> String {
        let index = usize::try_from(info).ok();
        match (kind, index) {
            (ffi::mjWARN_BADCTRL, Some(a)) if a < self.model.nu() => {
                let name = self.model.name(ObjType::Actuator, a);
                format!("{text} (actuator '{name}'; MuJoCo zeroed the controls)")
            }
            (ffi::mjWARN_INERTIA, Some(dof)) if dof < self.model.nv() => {
                format!("{text} (degree of freedom {dof})")
            }
            _ => text.to_owned(),
        }
    }

    /// Writes the integration state into `snapshot` (allocation-free after the first call).
    pub fn snapshot_into(&self, snapshot: &mut Snapshot) {
        snapshot.values.resize(self.model.state_size(), 0.0);
        unsafe {
            ffi::mj_getState(
                self.model.ptr.as_ptr(),
                self.ptr.as_ptr(),
                snapshot.values.as_mut_ptr(),
                SNAPSHOT_SIG as c_int,
            )
        }
    }

    pub fn snapshot(&self) -> Snapshot {
        let mut snapshot = Snapshot { values: Vec::new() };
        self.snapshot_into(&mut snapshot);
        snapshot
    }

    /// Restores a snapshot taken from data of the same model.
    pub fn restore(&mut self, snapshot: &Snapshot) -> Result<()> {
        assert_eq!(
            snapshot.values.len(),
            self.model.state_size(),
            "snapshot from another model"
        );
        let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
        let result = guard(|| unsafe {
            ffi::mj_setState(m, d, snapshot.values.as_ptr(), SNAPSHOT_SIG as c_int)
        });
        self.recover(result)
    }

    fn slice(&self, ptr: *const f64, len: usize) -> &[f64] {
        if len == 0 {
            &[]
        } else {
            unsafe { std::slice::from_raw_parts(ptr, len) }
        }
    }

    fn slice_mut(&mut self, ptr: *mut f64, len: usize) -> &mut [f64] {
        if len == 0 {
            &mut []
        } else {
            unsafe { std::slice::from_raw_parts_mut(ptr, len) }
        }
    }

    pub fn time(&self) -> f64 {
        self.raw().time
    }
    pub fn qpos(&self) -> &[f64] {
        self.slice(self.raw().qpos, self.model.nq())
    }
    pub fn qpos_mut(&mut self) -> &mut [f64] {
        let (p, n) = (self.raw().qpos, self.model.nq());
        self.slice_mut(p, n)
    }
    pub fn qvel(&self) -> &[f64] {
        self.slice(self.raw().qvel, self.model.nv())
    }
    /// Actuator activations (empty for the robot's position servos, which have no state).
    pub fn act(&self) -> &[f64] {
        self.slice(self.raw().act, self.model.na())
    }
    pub fn qvel_mut(&mut self) -> &mut [f64] {
        let (p, n) = (self.raw().qvel, self.model.nv());
        self.slice_mut(p, n)
    }
    pub fn ctrl(&self) -> &[f64] {
        self.slice(self.raw().ctrl, self.model.nu())
    }
    pub fn ctrl_mut(&mut self) -> &mut [f64] {
        let (p, n) = (self.raw().ctrl, self.model.nu());
        self.slice_mut(p, n)
    }
    /// Cartesian force and torque applied to each body's COM, 6 values per body.
    pub fn xfrc_applied_mut(&mut self) -> &mut [[f64; 6]] {
        let (p, n) = (self.raw().xfrc_applied, self.model.nbody());
        let flat = self.slice_mut(p, 6 * n);
        unsafe { std::slice::from_raw_parts_mut(flat.as_mut_ptr().cast(), n) }
    }
    pub fn xpos(&self) -> &[[f64; 3]] {
        self.vec3(self.raw().xpos, self.model.nbody())
    }
    /// Body orientations as unit quaternions (w, x, y, z).
    pub fn xquat(&self) -> &[[f64; 4]] {
        let n = self.model.nbody();
        let flat = self.slice(self.raw().xquat, 4 * n);
        unsafe { std::slice::from_raw_parts(flat.as_ptr().cast(), n) }
    }
    /// Body orientations as row-major 3×3 matrices.
    pub fn xmat(&self) -> &[[f64; 9]] {
        let n = self.model.nbody();
        let flat = self.slice(self.raw().xmat, 9 * n);
        unsafe { std::slice::from_raw_parts(flat.as_ptr().cast(), n) }
    }
    /// Centre of mass of each body's subtree (entry 0: the whole model).
    pub fn subtree_com(&self) -> &[[f64; 3]] {
        self.vec3(self.raw().subtree_com, self.model.nbody())
    }
    pub fn xipos(&self) -> &[[f64; 3]] {
        self.vec3(self.raw().xipos, self.model.nbody())
    }
    pub fn geom_xpos(&self) -> &[[f64; 3]] {
        self.vec3(self.raw().geom_xpos, self.model.ngeom())
    }

    fn vec3(&self, ptr: *const f64, n: usize) -> &[[f64; 3]] {
        let flat = self.slice(ptr, 3 * n);
        unsafe { std::slice::from_raw_parts(flat.as_ptr().cast(), n) }
    }

    /// The active contacts, as of the last step or forward.
    pub fn contacts(&self) -> impl Iterator<Item = Contact> + '_ {
        let raw = self.raw();
        let n = raw.ncon.max(0) as usize;
        let all: &[ffi::mjContact] = if n == 0 {
            &[]
        } else {
            unsafe { std::slice::from_raw_parts(raw.contact, n) }
        };
        all.iter().map(|c| Contact {
            geom: [c.geom[0] as usize, c.geom[1] as usize],
            dist: c.dist,
            pos: c.pos,
            frame: c.frame,
        })
    }

    /// Contact `i`'s force and torque in its contact frame (MuJoCo's `mj_contactForce`): the
    /// normal force first, then the two frictional ones, then the torques; as of the last
    /// step or forward.
    pub fn contact_force(&self, i: usize) -> [f64; 6] {
        let mut out = [0.0; 6];
        let n = self.raw().ncon.max(0) as usize;
        if i < n {
            let (m, d) = (self.model.ptr.as_ptr(), self.ptr.as_ptr());
            unsafe { ffi::mj_contactForce(m, d, i as c_int, out.as_mut_ptr()) }
        }
        out
    }

    /// Every actuator's force (torque), as of the last step or forward.
    pub fn actuator_force(&self) -> &[f64] {
        self.slice(self.raw().actuator_force, self.model.nu())
    }

    /// The force and torque applied to each body from outside (Cartesian, world frame).
    pub fn xfrc_applied(&self) -> &[[f64; 6]] {
        let flat = self.slice(self.raw().xfrc_applied, 6 * self.model.nbody());
        unsafe { std::slice::from_raw_parts(flat.as_ptr().cast(), self.model.nbody()) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_matches_headers() {
        init().unwrap();
        assert_eq!(version_string(), "3.17.0");
    }

    #[test]
    fn error_in_one_data_leaves_others_running() {
        // A tiny arena: the first forward inside Data::new overflows MuJoCo's stack, and
        // mju_error is raised.
        let boxes: String = (0..8)
            .map(|i| {
                format!(
                    r#"<body pos="{} 0 .12"><freejoint/><geom type="box" size=".1 .1 .1"/></body>"#,
                    0.21 * i as f64
                )
            })
            .collect();
        let xml = format!(
            r#"<mujoco><size memory="16K"/><worldbody><geom type="plane" size="5 5 .1"/>{boxes}</worldbody></mujoco>"#
        );
        let tiny = Arc::new(Model::from_xml_str(&xml).unwrap());
        let healthy = Arc::new(Model::from_xml_str(BALL).unwrap());
        let mut ok = Data::new(healthy).unwrap();
        for _ in 0..3 {
            let Err(Error::Mujoco(message)) = Data::new(tiny.clone()) else {
                panic!("tiny arena did not raise")
            };
            assert!(message.contains("out of memory"), "{message}");
            ok.step().unwrap();
        }
        assert!(ok.time() > 0.0);
        assert!(!Path::new("MUJOCO_LOG.TXT").exists());
    }

    const BALL: &str = r#"<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
        <body pos="0 0 .3"><freejoint/><geom type="sphere" size=".05"/></body></worldbody></mujoco>"#;

    #[test]
    fn huge_timestep_diverges() {
        let mut model = Model::from_xml_str(
            r#"<mujoco><worldbody><body><joint type="hinge" stiffness="1e6"/>
               <geom type="capsule" fromto="0 0 0 .1 0 0" size=".01"/></body></worldbody></mujoco>"#,
        )
        .unwrap();
        model.set_timestep(10.0);
        let mut data = Data::new(Arc::new(model)).unwrap();
        data.qpos_mut()[0] = 1.0;
        let result = (0..1000).try_for_each(|_| data.step());
        assert!(matches!(result, Err(Error::Diverged { .. })), "{result:?}");
    }

    const SERVO: &str = r#"<mujoco><worldbody><body><joint name="j" type="hinge"/>
        <geom type="capsule" fromto="0 0 0 .1 0 0" size=".01"/></body></worldbody>
        <actuator><position name="servo" joint="j" kp="1"/></actuator></mujoco>"#;

    /// MuJoCo zeroes a bad control and steps on; the step is an error naming the actuator,
    /// not a divergence (which the analyses would count as a result), each time it happens.
    #[test]
    fn bad_controls_are_an_error_not_a_divergence() {
        let mut data = Data::new(Arc::new(Model::from_xml_str(SERVO).unwrap())).unwrap();
        data.step().unwrap();
        for bad in [f64::NAN, f64::INFINITY, 1e11] {
            data.ctrl_mut()[0] = bad;
            let result = data.step();
            let Err(Error::Invalid { reason, time }) = &result else {
                panic!("{bad}: {result:?}")
            };
            assert!(
                reason.contains("CTRL") && reason.contains("'servo'"),
                "{reason}"
            );
            assert!(*time > 0.0);
            let text = result.unwrap_err().to_string();
            assert!(
                text.starts_with("MuJoCo: Nan, Inf or huge value in CTRL"),
                "{text}"
            );
            assert!(text.contains(" at t = "), "{text}");
        }
        data.ctrl_mut()[0] = 0.5;
        data.step().unwrap();
    }

    #[test]
    fn options_outside_their_range_are_named() {
        let option = |attrs: &str| {
            let xml = SERVO.replace("<mujoco>", &format!("<mujoco><option {attrs}/>"));
            Model::from_xml_str(&xml).unwrap().check_options()
        };
        assert_eq!(option(""), Ok(()));
        assert_eq!(option(r#"timestep="0.002" gravity="0 0 -9.81""#), Ok(()));
        for (attrs, attribute, value) in [
            (r#"timestep="0""#, "timestep", "0"),
            (r#"timestep="-0.001""#, "timestep", "-0.001"),
            (r#"gravity="0 0 nan""#, "gravity", "0 0 NaN"),
            (r#"gravity="0 0 1e9""#, "gravity", "0 0 1000000000"),
            (r#"density="-1""#, "density", "-1"),
            (r#"iterations="0""#, "iterations", "0"),
            (r#"iterations="100000""#, "iterations", "100000"),
            (r#"impratio="0""#, "impratio", "0"),
        ] {
            let problem = option(attrs).expect_err(attrs);
            assert_eq!(
                (problem.attribute, problem.value.as_str()),
                (attribute, value)
            );
            assert!(
                problem
                    .to_string()
                    .starts_with(&format!("<option {attribute}=\"{value}\">: must be ")),
                "{problem}"
            );
        }
    }

    #[test]
    fn malformed_xml_carries_mujoco_message() {
        let Err(Error::Load { message, .. }) = Model::from_xml_str("<mujoco><worldbody><body>")
        else {
            panic!("malformed XML loaded");
        };
        assert!(!message.is_empty());
        let Err(Error::Load { message, .. }) =
            Model::from_file(Path::new("/nonexistent/robot.xml"))
        else {
            panic!("missing file loaded");
        };
        assert!(
            message.to_lowercase().contains("file") || message.contains("nonexistent"),
            "{message}"
        );
    }

    #[test]
    fn snapshot_restore_replays_bitwise() {
        let model = Arc::new(Model::from_xml_str(BALL).unwrap());
        let mut data = Data::new(model).unwrap();
        data.qvel_mut()[0] = 0.7;
        for _ in 0..50 {
            data.step().unwrap();
        }
        let snap = data.snapshot();
        let run = |d: &mut Data| -> Vec<f64> {
            (0..300)
                .flat_map(|_| {
                    d.step().unwrap();
                    d.qpos().to_vec()
                })
                .collect()
        };
        let first = run(&mut data);
        data.restore(&snap).unwrap();
        let second = run(&mut data);
        assert_eq!(
            first.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            second.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
}
