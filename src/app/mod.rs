//! The app in plain Rust: a simulation, a renderer, the camera, gestures, the tool, the
//! settings and the scene builder, driven one frame at a time. The browser shell
//! (`crate::web`) only feeds it DOM events and a canvas texture; everything here is tested
//! natively on any wgpu adapter.
//!
//! `App` is declared here with its start-up; its methods live by concern: `frame` (resize,
//! step, draw), `allocations` (what the GPU may refuse), `adaptive` (tilt and adaptive
//! quality), `tool` (the pointer and the push/pull tool), `load` (presets, settings, links,
//! files), `builder` (the scene builder) and `stats`.

mod adaptive;
mod allocations;
pub mod benchmark;
pub mod budget;
mod builder;
mod error;
mod fallback;
mod frame;
pub mod input;
mod load;
pub mod quality;
pub mod recovery;
pub mod registry;
pub mod startup;
mod stats;
pub mod tilt;
mod tool;

pub use error::AppError;
pub use stats::Stats;

use crate::gpu::{scope, GpuContext};
use crate::render::camera::OrbitCamera;
use crate::render::method::RenderMode;
use crate::render::Renderer;
use crate::scene::edit::{Builder, Handle, List, NewItem};
use crate::scene::notices::summarise;
use crate::scene::{share, CameraSpec};
use crate::sim::{Aabb, PendingPick, Simulation};
use benchmark::Bench;
use budget::SubstepBudget;
use fallback::{Allocation, Pending};
use glam::{Vec2, Vec3};
use input::Gestures;
use quality::{Controller, Knobs};
use registry::{Limits, Settings};
use startup::{Device, Options};
use stats::FrameClock;
use tilt::Tilt;

/// What runs the solver and draws the frames.
enum Engine {
    /// A wgpu device: the GPU solver and every render method.
    Gpu(Box<OnGpu>),
    /// No WebGPU: the solver's CPU twin behind the backend the page gave (a worker), and the
    /// page draws [`App::sprites`] itself (WebGL2).
    Host {
        /// The largest drawing buffer side the page's context takes.
        max_texture: u32,
    },
}

struct OnGpu {
    ctx: GpuContext,
    renderer: Renderer,
    /// Render targets' bytes per drawing-buffer pixel, and the most they may take.
    target_bytes: u64,
    render_budget: u64,
}

/// What a page without WebGPU draws each frame: the particles as they stand, the camera,
/// the tank and obstacles.
pub struct Sprites<'a> {
    pub positions: &'a [Vec3],
    pub radius: f32,
    pub view: glam::Mat4,
    /// Clip space as WebGL has it (depth −1…1).
    pub projection: glam::Mat4,
    pub container: Aabb,
    pub obstacles: &'a [crate::sim::Obstacle],
}

/// Drawing-buffer bytes per pixel a page without WebGPU is assumed to hold (colour and
/// depth, double-buffered), and the most it may take.
const HOST_TARGET_BYTES: u64 = 16;
const HOST_RENDER_BUDGET: u64 = 256 << 20;

pub struct App {
    engine: Engine,
    sim: Simulation,
    camera: OrbitCamera,
    /// The camera is still the automatic framing (the user has not moved it), so it is
    /// re-framed when the canvas changes shape.
    auto_framed: bool,
    gestures: Gestures,
    pick: Option<PendingPick>,
    /// The tool's finger position (CSS px) and the point it holds at that depth.
    tool: Option<(Vec2, Vec3)>,
    /// Whether the press holding the tool pulls.
    press_pull: bool,
    settings: Settings,
    limits: Limits,
    pub paused: bool,
    steps_queued: u32,
    budget: SubstepBudget,
    /// Simulated seconds per wall second over the last frame.
    realtime: f64,
    clock: FrameClock,
    /// Animation frames run.
    frames: u64,
    /// The canvas's size in CSS pixels and the drawing buffer's in device pixels.
    viewport: Vec2,
    drawing: (u32, u32),
    /// Wall time gathered over frames that waited for a backend elsewhere, s.
    waited: f64,
    timings: Option<crate::gpu::PassTimings>,
    /// What PBF's iterations did over the latest frame that came back.
    solve: Option<crate::sim::Solve>,
    render_timings: Option<crate::gpu::PassTimings>,
    /// What was changed from the options the page asked for, in words.
    notices: Vec<String>,
    device: Device,
    /// The scene builder, while the user edits.
    builder: Option<Builder>,
    bench: Bench,
    /// Allocations the GPU has not yet said it accepted. Until a simulation's is accepted
    /// nothing steps or draws, so refused buffers are never used; render targets are drawn
    /// into meanwhile (see [`Self::settle`]).
    pending: Vec<Pending>,
    /// The drawing-buffer size and the resources of the last watched draw: a draw that
    /// differs may allocate, and is watched; a change of colour or filter allocates nothing.
    drawn: Option<((u32, u32), crate::render::style::Resources)>,
    /// Notices the page has been handed ([`Self::take_new_notices`]).
    delivered: usize,
    /// The GPU refused even the smallest simulation: nothing steps or draws.
    halted: bool,
    tilt: Tilt,
    /// The gravity the simulation runs with: the scene's, or tilt's.
    gravity: Vec3,
    quality: Controller,
}

/// What start-up decided from the page's options, before anything is built.
struct Planned {
    notices: Vec<String>,
    render_scale: f32,
    camera: Option<CameraSpec>,
    /// What the scene's smoothing radius is relative to.
    spacing: f32,
    settings: Settings,
    particles: u32,
}

impl Planned {
    fn new(options: &Options, device: &Device, pixel_ratio: f64) -> Self {
        let start = startup::plan(options, device);
        let render_scale = registry::default_render_scale(pixel_ratio);
        Self {
            notices: start.notices,
            render_scale,
            camera: start.scene.camera,
            spacing: start.scene.spacing,
            particles: start.particles,
            settings: Settings::from_scene(start.scene, start.particles, render_scale)
                .on_device(device),
        }
    }

    /// The dam break instead of the planned scene, which could not be built (`e`), keeping
    /// the settings that still apply.
    fn fall_back(&mut self, e: impl std::fmt::Display) {
        self.notices.push(format!(
            "The scene could not be built ({e}); showing the dam break."
        ));
        self.settings = Settings::from_scene(share::fallback(), self.particles, self.render_scale)
            .keeping(&self.settings);
        self.camera = None;
        self.spacing = share::fallback().spacing;
    }

    fn begin(self, sim: Simulation, pending: Vec<Pending>) -> Begin {
        Begin {
            sim,
            settings: self.settings,
            camera: self.camera,
            notices: self.notices,
            pending,
        }
    }
}

/// A simulation and what start-up decided around it, before the app is put together.
struct Begin {
    sim: Simulation,
    settings: Settings,
    camera: Option<CameraSpec>,
    notices: Vec<String>,
    pending: Vec<Pending>,
}

/// One request of the scene builder.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    Add(NewItem),
    Delete(List, usize),
    /// A field of an item; `axis` for a vector's component.
    Set {
        list: List,
        index: usize,
        key: String,
        axis: Option<usize>,
        value: f64,
    },
    /// A handle dragged `delta` CSS pixels from where the drag began.
    Drag {
        list: List,
        index: usize,
        handle: Handle,
        delta: Vec2,
    },
    EndDrag,
    Undo,
    Redo,
}

/// Room the builder keeps for the particle count to grow while an item is dragged, so a
/// drag never allocates: the count at the start times this.
const EDIT_HEADROOM: f64 = 1.25;

/// The camera a scene names, with the zoom limits of the framing for its tank.
fn camera_from(c: CameraSpec, tank: Aabb, aspect: f32) -> OrbitCamera {
    let framing = OrbitCamera::framing(tank, aspect);
    OrbitCamera {
        target: Vec3::from(c.target),
        yaw: c.yaw,
        pitch: c.pitch.clamp(
            -crate::render::camera::MAX_PITCH,
            crate::render::camera::MAX_PITCH,
        ),
        distance: c.distance.clamp(framing.min_distance, framing.max_distance),
        ..framing
    }
}

/// The settings' render mode where this device draws it, else its first that it does; says
/// so unless the mode was only the default (a page without WebGPU draws particles silently).
fn fit_mode(settings: &mut Settings, caps: &crate::render::method::RenderCaps) -> Option<String> {
    let why = settings.style.mode.unsupported(caps)?;
    let asked = settings.style.mode;
    settings.style.mode = RenderMode::first_supported(caps);
    (asked != RenderMode::default()).then(|| {
        format!(
            "This device cannot draw the water as {} ({why}); showing {} instead.",
            asked.name(),
            settings.style.mode.name()
        )
    })
}

/// Most particles a simulation on this device holds.
pub fn max_particles(ctx: &GpuContext) -> u32 {
    crate::sim::gpu::max_particles(&ctx.device.limits()).min(u32::MAX as usize) as u32
}

impl App {
    /// Starts the app on `ctx`, drawing into targets of `format`. `adapter` and `software`
    /// describe the adapter as the browser sees it (wgpu's own name where it does not say),
    /// `phone` whether this is a small touch-first screen; `css` and `pixel_ratio` size the
    /// canvas.
    pub fn new(
        ctx: GpuContext,
        format: wgpu::TextureFormat,
        device: Device,
        options: &Options,
        pixel_ratio: f64,
        css: Vec2,
    ) -> Result<Self, AppError> {
        let mut plan = Planned::new(options, &device, pixel_ratio);
        let mut pending = Vec::new();
        let mut build = |plan: &Planned| {
            let (built, check) = scope::checked(&ctx.device, || {
                Self::build(&ctx, &plan.settings, plan.spacing)
            });
            pending.push(Pending {
                what: Allocation::Simulation(plan.settings.particles),
                check,
            });
            built
        };
        let sim = match build(&plan) {
            Ok(sim) => sim,
            Err(e) => {
                plan.fall_back(e);
                build(&plan)?
            }
        };
        let mut renderer = Renderer::new(&ctx, format);
        renderer.set_profiling(true);
        let render = crate::render::method::RenderCaps::of(&ctx.device.limits());
        let engine = Engine::Gpu(Box::new(OnGpu {
            target_bytes: crate::render::target_bytes_per_pixel(format),
            render_budget: fallback::render_budget(&ctx.device.limits()),
            ctx,
            renderer,
        }));
        Ok(Self::assemble(
            engine,
            plan.begin(sim, pending),
            device,
            render,
            css,
        ))
    }

    /// Starts the app without a GPU: the solver's CPU twin runs behind `backend` (a worker,
    /// or a thread natively) and the page draws [`Self::sprites`] into a drawing buffer of
    /// at most `max_texture` pixels a side.
    pub fn on_host(
        backend: Box<dyn crate::sim::Backend>,
        device: Device,
        options: &Options,
        pixel_ratio: f64,
        css: Vec2,
        max_texture: u32,
    ) -> Result<Self, AppError> {
        let mut plan = Planned::new(options, &device, pixel_ratio);
        let setup = match plan.settings.scene(plan.spacing).setup() {
            Ok(setup) => setup,
            Err(e) => {
                plan.fall_back(e);
                plan.settings.scene(plan.spacing).setup()?
            }
        };
        let mut sim = Simulation::on(backend, &setup)?;
        sim.set_profiling(true);
        let start = plan.begin(sim, Vec::new());
        let engine = Engine::Host {
            max_texture: max_texture.max(1),
        };
        Ok(Self::assemble(
            engine,
            start,
            device,
            crate::render::method::RenderCaps::HOST,
            css,
        ))
    }

    fn assemble(
        engine: Engine,
        start: Begin,
        device: Device,
        render: crate::render::method::RenderCaps,
        css: Vec2,
    ) -> Self {
        let Begin {
            sim,
            mut settings,
            camera: camera_spec,
            mut notices,
            pending,
        } = start;
        settings.params = sim.params().clone();
        let limits = Limits {
            spacing: sim.spacing(),
            max_particles: device.budget_cap(),
            render,
        };
        notices.extend(fit_mode(&mut settings, &limits.render));
        let viewport = css.max(Vec2::ONE);
        let aspect = viewport.x / viewport.y;
        let camera = camera_spec.map_or_else(
            || OrbitCamera::framing(sim.container(), aspect),
            |c| camera_from(c, sim.container(), aspect),
        );
        let notices = summarise(notices);
        let quality = Controller::new(Knobs::of(&settings), settings.style.mode.uses_volume());
        let gravity = Vec3::from(settings.params.gravity);
        let mut app = Self {
            engine,
            sim,
            camera,
            auto_framed: camera_spec.is_none(),
            gestures: Gestures::default(),
            pick: None,
            tool: None,
            press_pull: false,
            settings,
            limits,
            paused: false,
            steps_queued: 0,
            budget: SubstepBudget::default(),
            realtime: 1.0,
            clock: FrameClock::default(),
            frames: 0,
            viewport,
            drawing: (1, 1),
            waited: 0.0,
            timings: None,
            solve: None,
            render_timings: None,
            notices,
            device,
            builder: None,
            bench: Bench::Idle,
            pending,
            drawn: None,
            delivered: 0,
            halted: false,
            tilt: Tilt::default(),
            gravity,
            quality,
        };
        app.sim.set_profiling(true);
        app.settle();
        // The page shows start-up's notices itself.
        app.delivered = app.notices.len();
        app
    }

    /// A simulation for `settings`, whose smoothing radius is relative to `spacing`.
    fn build(ctx: &GpuContext, settings: &Settings, spacing: f32) -> Result<Simulation, AppError> {
        let setup = settings.scene(spacing).setup()?;
        Ok(Simulation::gpu(ctx, &setup)?)
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// Whether the simulation can take the next frame (a backend elsewhere may still be on
    /// the last).
    pub fn simulation_ready(&mut self) -> bool {
        self.sim.ready()
    }

    pub fn camera(&self) -> &OrbitCamera {
        &self.camera
    }

    pub fn notices(&self) -> &[String] {
        &self.notices
    }

    /// The GPU, where the app runs on one.
    pub fn context(&self) -> Option<&GpuContext> {
        match &self.engine {
            Engine::Gpu(g) => Some(&g.ctx),
            Engine::Host { .. } => None,
        }
    }

    /// Whether the solver reports per-pass GPU time.
    pub fn timestamps(&self) -> bool {
        self.context().is_some_and(|c| c.timestamps)
    }
}
