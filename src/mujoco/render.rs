//! Headless rendering with MuJoCo's own OpenGL renderer (the "classic" `mjr_` renderer).
//!
//! The OpenGL context comes from EGL on Mesa's surfaceless platform
//! (`EGL_PLATFORM_SURFACELESS_MESA`): no window, no X or Wayland display, no GPU needed (Mesa's
//! llvmpipe rasterises on the CPU). `libEGL.so.1` is loaded at run time (`khronos-egl` with
//! libloading), so building the crate and every test that does not render need no GL at all;
//! [`Renderer::new`] fails with [`RenderError::NoGl`], naming the packages to install, where it
//! is missing.
//!
//! MuJoCo draws into its own offscreen framebuffer (`mjFB_OFFSCREEN`), so the EGL context needs
//! no surface (`eglMakeCurrent` with `EGL_NO_SURFACE`). MuJoCo finds the GL functions itself: its
//! glad loader looks for an already loaded `libEGL.so*` and uses its `eglGetProcAddress`, once
//! per process. `khronos-egl` opens the library with `RTLD_NODELETE`, and we keep it for the
//! whole process, so the pointers glad keeps stay valid.
//!
//! Every `mjr_`/`mjv_` call runs under [`guard`](super::guard): a MuJoCo error is a
//! [`RenderError::Mujoco`], never an abort.
//!
//! A [`Renderer`] belongs to the thread that made it (it is neither `Send` nor `Sync`): an EGL
//! context is current on one thread at a time, and MuJoCo's GL state lives in it. Several
//! renderers on one thread are fine; each makes its own context current before drawing.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::marker::PhantomData;
use std::sync::OnceLock;

use khronos_egl as egl;

use super::{Data, Model, ffi, guard};

/// The Debian/Ubuntu packages that provide EGL with Mesa's software rasteriser.
pub const GL_PACKAGES: &str = "libegl1 libegl-mesa0 libgl1-mesa-dri";

/// The EGL library loaded at run time (libglvnd's dispatcher, or a vendor's EGL).
const EGL_LIBRARY: &str = "libEGL.so.1";

/// `EGL_PLATFORM_SURFACELESS_MESA` (extension `EGL_MESA_platform_surfaceless`).
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

/// Geoms the abstract scene can hold; far more than the robot and its ground need.
const MAX_SCENE_GEOMS: c_int = 2000;

/// Errors from headless rendering.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// No OpenGL context can be had: `libEGL.so.1` is missing, or it has no surfaceless
    /// platform, display or OpenGL context. `what` says which step failed and how (the dlopen
    /// error or the EGL error code).
    #[error(
        "no OpenGL for headless rendering: {what}. Rendering needs EGL and Mesa's software \
         rasteriser (llvmpipe; no display or GPU needed): on Debian/Ubuntu, \
         `apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri`"
    )]
    NoGl { what: String },
    /// An image size the renderer cannot make.
    #[error("cannot render {width}×{height} images: {reason}")]
    Size {
        width: u32,
        height: u32,
        reason: String,
    },
    /// A camera with a non-finite position or a non-positive distance.
    #[error("bad camera: {0}")]
    Camera(String),
    /// The data belongs to another model than the one the renderer was made for (its GL
    /// resources, meshes and textures, are that model's).
    #[error("the data's model is not the one this renderer was made for")]
    ModelMismatch,
    /// MuJoCo raised an error (`mju_error`) in a rendering call.
    #[error("MuJoCo's renderer failed: {0}")]
    Mujoco(String),
    /// An EGL call failed after the context was made.
    #[error("{call} failed: {error}")]
    Egl { call: &'static str, error: String },
    /// OpenGL reported errors while a frame was drawn (`glGetError` codes).
    #[error("OpenGL error(s) while rendering: {}", hex_list(.0))]
    Gl(Vec<u32>),
}

fn hex_list(codes: &[u32]) -> String {
    codes
        .iter()
        .map(|c| format!("0x{c:04x}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn no_gl(what: impl Into<String>) -> RenderError {
    RenderError::NoGl { what: what.into() }
}

/// An EGL error as its name and code, e.g. `BadMatch (EGL error 0x3009)`.
fn egl_error(error: egl::Error) -> String {
    format!("{error:?} (EGL error 0x{:04x})", error.native())
}

fn mujoco_error(error: super::Error) -> RenderError {
    match error {
        super::Error::Mujoco(message) => RenderError::Mujoco(message),
        other => RenderError::Mujoco(other.to_string()),
    }
}

/// A free camera (`mjCAMERA_FREE`): it looks at `lookat` from `distance` metres, turned
/// `azimuth_deg` about the vertical axis and tilted `elevation_deg` (negative: from above).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub lookat: [f64; 3],
    pub distance: f64,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
}

impl Camera {
    /// A three-quarter view from slightly above, `distance` metres from `lookat` (for example the
    /// robot's centre of mass, each frame).
    pub fn following(lookat: [f64; 3], distance: f64) -> Camera {
        Camera {
            lookat,
            distance,
            azimuth_deg: 135.0,
            elevation_deg: -28.0,
        }
    }

    /// MuJoCo's default free camera for a model: its centre, its extent, its `<visual>` angles.
    pub fn overview(model: &Model) -> Camera {
        let mut camera = std::mem::MaybeUninit::<ffi::mjvCamera>::uninit();
        // SAFETY: the model is valid; mjv_defaultFreeCamera only reads it and fills every field
        // of the camera.
        let camera = unsafe {
            ffi::mjv_defaultFreeCamera(model.ptr.as_ptr(), camera.as_mut_ptr());
            camera.assume_init()
        };
        Camera {
            lookat: camera.lookat,
            distance: camera.distance,
            azimuth_deg: camera.azimuth,
            elevation_deg: camera.elevation,
        }
    }

    fn check(&self) -> Result<(), RenderError> {
        let finite = self.lookat.iter().all(|v| v.is_finite())
            && self.azimuth_deg.is_finite()
            && self.elevation_deg.is_finite();
        if !(finite && self.distance.is_finite() && self.distance > 0.0) {
            return Err(RenderError::Camera(format!("{self:?}")));
        }
        Ok(())
    }

    fn raw(&self) -> ffi::mjvCamera {
        ffi::mjvCamera {
            type_: ffi::mjCAMERA_FREE as c_int,
            fixedcamid: -1,
            trackbodyid: -1,
            lookat: self.lookat,
            distance: self.distance,
            azimuth: self.azimuth_deg,
            elevation: self.elevation_deg,
            orthographic: 0,
        }
    }
}

/// An RGB image, 8 bits a channel, rows top first.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    /// `3 * width * height` bytes: row 0 is the top row.
    pub rgb: Vec<u8>,
}

impl Image {
    /// The pixel in column `x` of row `y` (row 0 at the top).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// The pixels in row order.
    pub fn pixels(&self) -> impl Iterator<Item = [u8; 3]> + '_ {
        self.rgb.chunks_exact(3).map(|p| [p[0], p[1], p[2]])
    }
}

/// The process's EGL: the library, the surfaceless display and the config every context uses.
/// Made once and kept to the end of the process (never terminated: other threads' renderers
/// share the display, and MuJoCo's glad keeps function pointers into the library).
struct Egl {
    api: egl::DynamicInstance<egl::EGL1_4>,
    display: egl::Display,
    config: egl::Config,
    /// "EGL 1.5, Mesa Project".
    description: String,
}

// SAFETY: EGL display and config handles are process-wide and EGL 1.4+ functions are
// thread-safe; what is per thread (the bound API, the current context) is set up by each
// renderer on its own thread.
unsafe impl Send for Egl {}
unsafe impl Sync for Egl {}

static EGL: OnceLock<Result<Egl, RenderError>> = OnceLock::new();

fn shared_egl() -> Result<&'static Egl, RenderError> {
    EGL.get_or_init(|| Egl::open(EGL_LIBRARY))
        .as_ref()
        .map_err(Clone::clone)
}

impl Egl {
    fn open(library: &str) -> Result<Egl, RenderError> {
        // SAFETY: the library is the Khronos EGL ABI (libglvnd's dispatcher or a vendor's EGL);
        // khronos-egl resolves every EGL 1.4 entry point and checks the version. It opens the
        // library with RTLD_NODELETE, so it is never unmapped.
        let api =
            unsafe { egl::DynamicInstance::<egl::EGL1_4>::load_required_from_filename(library) }
                .map_err(|e| no_gl(format!("loading {library} failed ({e})")))?;
        // Client extensions (EGL_EXT_client_extensions): queried without a display.
        let extensions = api
            .query_string(None, egl::EXTENSIONS)
            .map(|s| s.to_string_lossy().into_owned())
            .map_err(|e| {
                no_gl(format!(
                    "{library} has no client extensions, so no surfaceless platform ({})",
                    egl_error(e)
                ))
            })?;
        let has = |name: &str| extensions.split_ascii_whitespace().any(|e| e == name);
        if !has("EGL_MESA_platform_surfaceless") {
            return Err(no_gl(format!(
                "{library} lacks EGL_MESA_platform_surfaceless (client extensions: {extensions})"
            )));
        }
        let display = Self::surfaceless_display(&api, has("EGL_EXT_platform_base"))?;
        let (major, minor) = api
            .initialize(display)
            .map_err(|e| no_gl(format!("eglInitialize failed: {}", egl_error(e))))?;
        let attributes = [
            egl::RENDERABLE_TYPE,
            egl::OPENGL_BIT,
            // No surface is ever made: MuJoCo draws into its own framebuffer object.
            egl::SURFACE_TYPE,
            0,
            egl::NONE,
        ];
        let config = api
            .choose_first_config(display, &attributes)
            .map_err(|e| no_gl(format!("eglChooseConfig failed: {}", egl_error(e))))?
            .ok_or_else(|| no_gl("the surfaceless EGL display has no OpenGL config"))?;
        let vendor = api
            .query_string(Some(display), egl::VENDOR)
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(Egl {
            api,
            display,
            config,
            description: format!("EGL {major}.{minor}, {vendor}"),
        })
    }

    /// `eglGetPlatformDisplay` (EGL 1.5), else `eglGetPlatformDisplayEXT`.
    fn surfaceless_display(
        api: &egl::DynamicInstance<egl::EGL1_4>,
        has_platform_base: bool,
    ) -> Result<egl::Display, RenderError> {
        let failed = |call: &str, e: egl::Error| {
            no_gl(format!("{call} (surfaceless) failed: {}", egl_error(e)))
        };
        if let Some(api) = api.upcast::<egl::EGL1_5>() {
            // SAFETY: the surfaceless platform takes no native display (EGL_DEFAULT_DISPLAY, a
            // null pointer); the attribute list is terminated.
            return unsafe {
                api.get_platform_display(
                    PLATFORM_SURFACELESS_MESA,
                    egl::DEFAULT_DISPLAY,
                    &[egl::ATTRIB_NONE],
                )
            }
            .map_err(|e| failed("eglGetPlatformDisplay", e));
        }
        if !has_platform_base {
            return Err(no_gl(
                "EGL is older than 1.5 and lacks EGL_EXT_platform_base: no platform displays",
            ));
        }
        type GetPlatformDisplayExt =
            unsafe extern "system" fn(egl::Enum, *mut c_void, *const egl::Int) -> egl::EGLDisplay;
        let function = api
            .get_proc_address("eglGetPlatformDisplayEXT")
            .ok_or_else(|| no_gl("EGL has no eglGetPlatformDisplayEXT"))?;
        // SAFETY: eglGetPlatformDisplayEXT has this signature (EGL_EXT_platform_base).
        let function: GetPlatformDisplayExt = unsafe { std::mem::transmute(function) };
        let attributes = [egl::NONE];
        // SAFETY: no native display for the surfaceless platform; the list is terminated.
        let raw = unsafe {
            function(
                PLATFORM_SURFACELESS_MESA,
                std::ptr::null_mut(),
                attributes.as_ptr(),
            )
        };
        if raw == egl::NO_DISPLAY {
            let error = api.get_error().unwrap_or(egl::Error::BadDisplay);
            return Err(failed("eglGetPlatformDisplayEXT", error));
        }
        // SAFETY: a display EGL just returned.
        Ok(unsafe { egl::Display::from_ptr(raw) })
    }

    /// "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Compatibility Profile) Mesa 22.3.6": the current
    /// context's `GL_RENDERER` and `GL_VERSION`.
    fn gl_description(&self) -> String {
        type GetString = unsafe extern "system" fn(u32) -> *const u8;
        const GL_RENDERER: u32 = 0x1F01;
        const GL_VERSION: u32 = 0x1F02;
        let Some(function) = self.api.get_proc_address("glGetString") else {
            return String::new();
        };
        // SAFETY: glGetString has this signature (OpenGL 1.0).
        let get_string: GetString = unsafe { std::mem::transmute(function) };
        let read = |name| {
            // SAFETY: called with a current context; the result is null or a static C string.
            let ptr = unsafe { get_string(name) };
            if ptr.is_null() {
                String::new()
            } else {
                // SAFETY: a NUL-terminated string owned by the GL implementation.
                unsafe { CStr::from_ptr(ptr.cast::<c_char>()) }
                    .to_string_lossy()
                    .into_owned()
            }
        };
        format!("{}, OpenGL {}", read(GL_RENDERER), read(GL_VERSION))
    }
}

/// The counts that size a renderer's GL resources and scene; data of a model with other counts
/// could index past them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct ModelShape([ffi::mjtSize; 10]);

impl ModelShape {
    fn of(model: &Model) -> ModelShape {
        let m = model.raw();
        ModelShape([
            m.nq, m.nbody, m.ngeom, m.nmesh, m.nskin, m.nflex, m.nhfield, m.ntex, m.nmat, m.nlight,
        ])
    }
}

/// A headless MuJoCo renderer of fixed image size for one model. Owns an EGL context, the
/// abstract scene (`mjvScene`), the GL resources (`mjrContext`), the visual options and the
/// (unused) perturbation. Not `Send`: it stays on the thread that made it.
pub struct Renderer {
    egl: &'static Egl,
    context: egl::Context,
    scene: Box<ffi::mjvScene>,
    con: Box<ffi::mjrContext>,
    option: Box<ffi::mjvOption>,
    perturb: Box<ffi::mjvPerturb>,
    shape: ModelShape,
    width: u32,
    height: u32,
    gl: String,
    /// Raw EGL and GL state belong to this thread.
    _not_send: PhantomData<*const ()>,
}

/// A boxed MuJoCo struct filled by its `mjv_default*`/`mjr_default*` function.
fn boxed_default<T>(default: unsafe extern "C-unwind" fn(*mut T)) -> Box<T> {
    let mut value = Box::<T>::new_uninit();
    // SAFETY: MuJoCo's default functions set every field of the struct they are given.
    unsafe {
        default(value.as_mut_ptr());
        value.assume_init()
    }
}

/// The shadow map's side for images of `width` × `height`: about twice the image's longer side
/// (a power of two, at least 1024), never more than the model asks for. MuJoCo's default, 4096,
/// costs a 16-megapixel depth pass each frame, most of the frame time on a CPU rasteriser.
fn shadow_size(width: u32, height: u32, model_size: c_int) -> c_int {
    let wanted = (2 * width.max(height)).next_power_of_two().max(1024);
    (wanted.min(16384) as c_int).min(model_size)
}

/// A copy of `model` with the offscreen buffer at least `width` × `height` and the shadow map
/// sized for such images: what `mjr_makeContext` reads them from (`<visual>` of the MJCF).
fn context_model(model: &Model, width: u32, height: u32) -> Result<Model, RenderError> {
    // SAFETY: copies a valid model into a new one (NULL destination), which the returned Model
    // owns and deletes.
    let raw = guard(|| unsafe { ffi::mj_copyModel(std::ptr::null_mut(), model.ptr.as_ptr()) })
        .map_err(mujoco_error)?;
    let ptr = std::ptr::NonNull::new(raw)
        .ok_or_else(|| RenderError::Mujoco("mj_copyModel returned no model".into()))?;
    let mut copy = Model { ptr };
    let visual = &mut copy.raw_mut().vis;
    visual.global.offwidth = visual.global.offwidth.max(width as c_int);
    visual.global.offheight = visual.global.offheight.max(height as c_int);
    visual.quality.shadowsize = shadow_size(width, height, visual.quality.shadowsize);
    Ok(copy)
}

impl Renderer {
    /// A renderer of `width` × `height` images of `model`'s scenes, with a new EGL context
    /// current on this thread. The GL resources are made from a copy of the model whose
    /// offscreen buffer is enlarged where `<visual><global offwidth offheight>` (640×480 by
    /// default) is smaller than the images, and whose shadow map is sized for them.
    pub fn new(model: &Model, width: u32, height: u32) -> Result<Renderer, RenderError> {
        let size_error = |reason: &str| RenderError::Size {
            width,
            height,
            reason: reason.to_owned(),
        };
        if width == 0 || height == 0 {
            return Err(size_error("both sides must be at least one pixel"));
        }
        if width > 16384 || height > 16384 {
            return Err(size_error("sides are limited to 16384 pixels"));
        }
        super::init().map_err(mujoco_error)?;
        let egl = shared_egl()?;
        // The bound API is per thread.
        egl.api.bind_api(egl::OPENGL_API).map_err(|e| {
            no_gl(format!(
                "eglBindAPI(EGL_OPENGL_API) failed: {}",
                egl_error(e)
            ))
        })?;
        let context = egl
            .api
            .create_context(egl.display, egl.config, None, &[egl::NONE])
            .map_err(|e| no_gl(format!("eglCreateContext failed: {}", egl_error(e))))?;
        if let Err(e) = egl.api.make_current(egl.display, None, None, Some(context)) {
            let _ = egl.api.destroy_context(egl.display, context);
            return Err(no_gl(format!(
                "eglMakeCurrent without a surface failed: {}",
                egl_error(e)
            )));
        }
        // From here on Drop frees whatever has been made.
        let mut renderer = Renderer {
            egl,
            context,
            scene: boxed_default(ffi::mjv_defaultScene),
            con: boxed_default(ffi::mjr_defaultContext),
            option: boxed_default(ffi::mjv_defaultOption),
            perturb: boxed_default(ffi::mjv_defaultPerturb),
            shape: ModelShape::of(model),
            width,
            height,
            gl: egl.gl_description(),
            _not_send: PhantomData,
        };
        let scene: *mut ffi::mjvScene = &mut *renderer.scene;
        // SAFETY: the model is valid; the scene was set to its defaults and is freed in Drop.
        guard(|| unsafe { ffi::mjv_makeScene(model.ptr.as_ptr(), scene, MAX_SCENE_GEOMS) })
            .map_err(mujoco_error)?;
        let for_context = context_model(model, width, height)?;
        let m = for_context.ptr.as_ptr();
        let con: *mut ffi::mjrContext = &mut *renderer.con;
        // SAFETY: our context is current on this thread; the mjrContext was set to its defaults
        // and is freed in Drop (with the context current). It keeps no pointer to the model.
        guard(|| unsafe { ffi::mjr_makeContext(m, con, ffi::mjFONTSCALE_100 as c_int) })
            .map_err(mujoco_error)?;
        drop(for_context);
        if renderer.con.offWidth < width as c_int || renderer.con.offHeight < height as c_int {
            return Err(size_error(&format!(
                "MuJoCo made a {}×{} offscreen buffer",
                renderer.con.offWidth, renderer.con.offHeight
            )));
        }
        let con: *mut ffi::mjrContext = &mut *renderer.con;
        // SAFETY: context current, mjrContext made.
        guard(|| unsafe { ffi::mjr_setBuffer(ffi::mjFB_OFFSCREEN as c_int, con) })
            .map_err(mujoco_error)?;
        if renderer.con.currentBuffer != ffi::mjFB_OFFSCREEN as c_int {
            return Err(RenderError::Mujoco(
                "MuJoCo's offscreen framebuffer is not available".into(),
            ));
        }
        let errors = gl_errors();
        if !errors.is_empty() {
            return Err(RenderError::Gl(errors));
        }
        log::debug!(target: "mujoco", "renderer: {}", renderer.description());
        Ok(renderer)
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// What renders: the EGL vendor, the GL renderer and version, e.g.
    /// "EGL 1.5, Mesa Project; llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Compatibility
    /// Profile) Mesa 22.3.6".
    pub fn description(&self) -> String {
        format!("{}; {}", self.egl.description, self.gl)
    }

    fn make_current(&self) -> Result<(), RenderError> {
        if self.egl.api.get_current_context() == Some(self.context) {
            return Ok(());
        }
        self.egl
            .api
            .make_current(self.egl.display, None, None, Some(self.context))
            .map_err(|e| RenderError::Egl {
                call: "eglMakeCurrent",
                error: egl_error(e),
            })
    }

    /// Draws `data`'s current state (as of its last step or forward) seen from `camera`.
    pub fn render(&mut self, data: &Data, camera: &Camera) -> Result<Image, RenderError> {
        camera.check()?;
        if ModelShape::of(data.model()) != self.shape {
            return Err(RenderError::ModelMismatch);
        }
        self.make_current()?;
        let m = data.model().ptr.as_ptr();
        let d = data.ptr.as_ptr();
        let mut camera = camera.raw();
        let (option, perturb): (*const ffi::mjvOption, *const ffi::mjvPerturb) =
            (&*self.option, &*self.perturb);
        let scene: *mut ffi::mjvScene = &mut *self.scene;
        let con: *const ffi::mjrContext = &*self.con;
        // mjv_updateScene may use the data's stack (flexes); a MuJoCo error inside would leave
        // it marked, so it is put back as it was.
        let stack = (data.raw().pstack, data.raw().pbase);
        // SAFETY: model and data are valid and belong together (same shape as the renderer's
        // model); the scene was made for that shape. Of the data, MuJoCo writes at most the
        // stack bookkeeping and the warning counters in its struct, which no Rust reference
        // borrows (`Data` hands out references to its arrays only), and `Data` is not `Sync`.
        let updated = guard(|| unsafe {
            ffi::mjv_updateScene(
                m,
                d,
                option,
                perturb,
                &mut camera,
                ffi::mjCAT_ALL as c_int,
                scene,
            )
        });
        if let Err(e) = updated {
            // SAFETY: restores the two stack fields of the data's own struct (see above).
            unsafe {
                (*d).pstack = stack.0;
                (*d).pbase = stack.1;
            }
            return Err(mujoco_error(e));
        }
        let viewport = ffi::mjrRect {
            left: 0,
            bottom: 0,
            width: self.width as c_int,
            height: self.height as c_int,
        };
        let (w, h) = (self.width as usize, self.height as usize);
        let mut bottom_up = vec![0u8; 3 * w * h];
        let rgb = bottom_up.as_mut_ptr();
        // SAFETY: our context is current; scene and context are made; the viewport lies inside
        // the offscreen buffer (at least width × height, see `new`); `rgb` holds 3·w·h bytes,
        // what mjr_readPixels writes for the viewport (pack alignment 1, set by mjr_makeContext).
        guard(|| unsafe {
            ffi::mjr_render(viewport, scene, con);
            ffi::mjr_readPixels(rgb, std::ptr::null_mut(), viewport, con);
        })
        .map_err(mujoco_error)?;
        let errors = gl_errors();
        if !errors.is_empty() {
            return Err(RenderError::Gl(errors));
        }
        // GL rows run bottom-up.
        let mut rgb = Vec::with_capacity(bottom_up.len());
        for row in bottom_up.chunks_exact(3 * w).rev() {
            rgb.extend_from_slice(row);
        }
        Ok(Image {
            width: self.width,
            height: self.height,
            rgb,
        })
    }
}

/// Drains `glGetError` (current context).
fn gl_errors() -> Vec<u32> {
    let mut errors = Vec::new();
    for _ in 0..16 {
        // SAFETY: a context is current (callers make it so); glGetError has no preconditions.
        match guard(|| unsafe { ffi::mjr_getError() }) {
            Ok(0) | Err(_) => break,
            Ok(code) => errors.push(code as u32),
        }
    }
    errors
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // GL resources are freed with their context current; should that fail, destroying the
        // context below frees them anyway.
        if self.make_current().is_ok() {
            let con: *mut ffi::mjrContext = &mut *self.con;
            // SAFETY: our context is current; frees only what mjr_makeContext made (nothing, for
            // a context left at its defaults).
            let _ = guard(|| unsafe { ffi::mjr_freeContext(con) });
        }
        let scene: *mut ffi::mjvScene = &mut *self.scene;
        // SAFETY: the scene was made by mjv_makeScene or left at its defaults (frees nothing).
        let _ = guard(|| unsafe { ffi::mjv_freeScene(scene) });
        let _ = self
            .egl
            .api
            .make_current(self.egl.display, None, None, None);
        let _ = self.egl.api.destroy_context(self.egl.display, self.context);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_gl_names_the_packages_and_the_failure() {
        let error = no_gl("loading libEGL.so.1 failed (libEGL.so.1: cannot open shared object)");
        let message = error.to_string();
        assert!(message.contains(GL_PACKAGES), "{message}");
        assert!(message.contains("apt-get install"), "{message}");
        assert!(message.contains("cannot open shared object"), "{message}");
    }

    #[test]
    fn a_missing_library_is_no_gl_with_the_dlopen_error() {
        let Err(error) = Egl::open("libEGL-not-installed.so.1") else {
            panic!("a library that does not exist loaded");
        };
        let RenderError::NoGl { what } = &error else {
            panic!("{error:?}");
        };
        assert!(what.contains("libEGL-not-installed.so.1"), "{what}");
        assert!(error.to_string().contains(GL_PACKAGES));
    }

    #[test]
    fn egl_errors_carry_their_code() {
        assert_eq!(
            egl_error(egl::Error::BadMatch),
            "BadMatch (EGL error 0x3009)"
        );
        assert_eq!(
            RenderError::Gl(vec![0x502, 0x505]).to_string(),
            "OpenGL error(s) while rendering: 0x0502, 0x0505"
        );
    }

    #[test]
    fn shadow_maps_fit_the_image() {
        assert_eq!(shadow_size(160, 120, 4096), 1024);
        assert_eq!(shadow_size(320, 240, 4096), 1024);
        assert_eq!(shadow_size(800, 600, 4096), 2048);
        assert_eq!(shadow_size(1920, 1080, 4096), 4096);
        assert_eq!(shadow_size(320, 240, 512), 512);
    }

    #[test]
    fn cameras_are_checked() {
        let good = Camera::following([0.0, 0.0, 0.1], 0.8);
        assert!(good.check().is_ok());
        for bad in [
            Camera {
                distance: 0.0,
                ..good
            },
            Camera {
                lookat: [f64::NAN, 0.0, 0.0],
                ..good
            },
            Camera {
                azimuth_deg: f64::INFINITY,
                ..good
            },
        ] {
            assert!(
                matches!(bad.check(), Err(RenderError::Camera(_))),
                "{bad:?}"
            );
        }
        let raw = good.raw();
        assert_eq!(raw.type_, ffi::mjCAMERA_FREE as c_int);
        assert_eq!(raw.lookat, good.lookat);
    }
}
