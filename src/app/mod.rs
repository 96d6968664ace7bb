//! The app in plain Rust: a simulation, a renderer, the camera, gestures, the tool, the
//! settings and the scene builder, driven one frame at a time. The browser shell
//! (`crate::web`) only feeds it DOM events and a canvas texture; everything here is tested
//! natively on any wgpu adapter.

pub mod benchmark;
pub mod budget;
mod error;
mod fallback;
pub mod input;
pub mod quality;
pub mod recovery;
pub mod settings;
pub mod startup;
mod stats;
pub mod tilt;

pub use error::AppError;
pub use stats::Stats;

use crate::gpu::{scope, GpuContext};
use crate::render::camera::{from_ndc, to_ndc, OrbitCamera};
use crate::render::method::RenderMode;
use crate::render::{Frame, Renderer};
use crate::scene::edit::{drag_change, Builder, Handle, Item, List, NewItem};
use crate::scene::notices::summarise;
use crate::scene::{share, CameraSpec, Scene, SceneError};
use crate::settings::{Effect, Value};
use crate::sim::{Aabb, PendingPick, Pointer, Simulation};
use benchmark::Bench;
use budget::SubstepBudget;
use fallback::{Allocation, Pending};
use glam::{Vec2, Vec3};
use input::{Action, Gestures, PointerInput, Press};
use quality::{Controller, Knob, Knobs};
use settings::{Limits, Settings, Tool};
use startup::MIN_PARTICLES;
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
    drawn: Option<((u32, u32), crate::render::settings::Resources)>,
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
        let render_scale = settings::default_render_scale(pixel_ratio);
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
        let Planned {
            mut notices,
            render_scale,
            camera: mut camera_spec,
            spacing,
            mut settings,
            particles,
        } = Planned::new(options, &device, pixel_ratio);
        let (built, check) = scope::checked(&ctx.device, || Self::build(&ctx, &settings, spacing));
        let mut pending = vec![Pending {
            what: Allocation::Simulation(settings.particles),
            check,
        }];
        let sim = match built {
            Ok(sim) => sim,
            Err(e) => {
                notices.push(format!(
                    "The scene could not be built ({e}); showing the dam break."
                ));
                settings = Settings::from_scene(share::fallback(), particles, render_scale)
                    .keeping(&settings);
                camera_spec = None;
                let (built, check) = scope::checked(&ctx.device, || {
                    Self::build(&ctx, &settings, share::fallback().spacing)
                });
                pending.push(Pending {
                    what: Allocation::Simulation(settings.particles),
                    check,
                });
                built?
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
        let start = Begin {
            sim,
            settings,
            camera: camera_spec,
            notices,
            pending,
        };
        Ok(Self::assemble(engine, start, device, render, css))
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
        let Planned {
            mut notices,
            render_scale,
            mut camera,
            spacing,
            mut settings,
            particles,
        } = Planned::new(options, &device, pixel_ratio);
        let setup = match settings.scene(spacing).setup() {
            Ok(setup) => setup,
            Err(e) => {
                notices.push(format!(
                    "The scene could not be built ({e}); showing the dam break."
                ));
                settings = Settings::from_scene(share::fallback(), particles, render_scale)
                    .keeping(&settings);
                camera = None;
                settings.scene(share::fallback().spacing).setup()?
            }
        };
        let mut sim = Simulation::on(backend, &setup)?;
        sim.set_profiling(true);
        let start = Begin {
            sim,
            settings,
            camera,
            notices,
            pending: Vec::new(),
        };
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

    /// Runs `f`, watching what it allocates on the GPU, if there is one.
    fn watched<T>(&mut self, what: Allocation, f: impl FnOnce(&mut Self) -> T) -> T {
        let Some(device) = self.context().map(|c| c.device.clone()) else {
            return f(self);
        };
        let (out, check) = scope::checked(&device, || f(self));
        self.pending.push(Pending { what, check });
        out
    }

    /// The drawing-buffer size for a canvas of `css` pixels at `pixel_ratio` device pixels
    /// per CSS pixel: the render scale applied, within the device's texture limit. Call once
    /// per frame before [`Self::frame`]; returns the new size when it changed.
    pub fn resize(&mut self, css: Vec2, pixel_ratio: f64) -> Option<(u32, u32)> {
        let css = if css.is_finite() {
            css.max(Vec2::ONE)
        } else {
            Vec2::ONE
        };
        let ratio = if pixel_ratio.is_finite() && pixel_ratio > 0.0 {
            pixel_ratio as f32
        } else {
            1.0
        } * self.settings.render_scale;
        let (max, target_bytes, render_budget) = match &self.engine {
            Engine::Gpu(g) => (
                g.ctx.device.limits().max_texture_dimension_2d,
                g.target_bytes,
                g.render_budget,
            ),
            Engine::Host { max_texture } => (*max_texture, HOST_TARGET_BYTES, HOST_RENDER_BUDGET),
        };
        let asked = (
            ((css.x * ratio).round() as u32).clamp(1, max),
            ((css.y * ratio).round() as u32).clamp(1, max),
        );
        let size = fallback::within_budget(asked, target_bytes, render_budget);
        if size != asked && size != self.drawing {
            self.notify(format!(
                "The canvas needs {}×{} pixels, more than this GPU's {} MiB for drawing holds; \
                 drawing {}×{} and stretching it.",
                asked.0,
                asked.1,
                render_budget >> 20,
                size.0,
                size.1
            ));
        }
        let reshaped = css != self.viewport;
        self.viewport = css;
        if reshaped && self.auto_framed {
            self.reset_view();
        }
        (size != self.drawing).then(|| {
            self.drawing = size;
            size
        })
    }

    fn aspect(&self) -> f32 {
        self.viewport.x / self.viewport.y
    }

    /// One animation frame at `now` ms: picks, the tool, and the simulation's step within
    /// the substep budget.
    pub fn frame(&mut self, now: f64) {
        let elapsed = self.clock.tick(now);
        if let Some(why) = self.sim.failure().filter(|_| !self.halted) {
            self.notify(format!(
                "The simulation stopped: {why}. Reloading the page starts it again."
            ));
            self.halted = true;
        }
        self.frames += 1;
        if let Some(notice) = self.sim.take_notice() {
            self.notify(notice);
        }
        if !self.settle() {
            return;
        }
        self.poll_pick();
        self.aim_tool();
        if let Some(t) = self.sim.timings() {
            self.timings = Some(t);
        }
        self.solve = self.sim.solve();
        if let Engine::Gpu(g) = &mut self.engine {
            self.render_timings = g.renderer.timings();
        }
        self.benchmark_frame(now);
        self.follow_tilt(elapsed);
        // A backend elsewhere still on the last frame: this frame's time goes to the next.
        if !self.sim.ready() {
            self.waited += elapsed;
            return;
        }
        let elapsed = std::mem::take(&mut self.waited) + elapsed;
        // A benchmark measures the simulation running; the user's pause comes back after it.
        let running = !self.paused || self.benchmarking();
        if running {
            let seconds = match self.engine {
                Engine::Gpu(_) => self.budget.allow(elapsed, self.sim.params()),
                Engine::Host { .. } => {
                    let cost = f64::from(self.sim.step_ms().unwrap_or(0.0)) / 1000.0;
                    let cap = budget::MAX_FRAME_BESIDE;
                    self.budget
                        .allow_beside(elapsed, cost, cap, self.sim.params())
                }
            };
            self.sim.step(seconds as f32);
            self.realtime = seconds * f64::from(self.sim.params().time_scale) / elapsed.max(1e-6);
        } else if self.steps_queued > 0 {
            self.steps_queued -= 1;
            self.sim.step(1.0 / 60.0);
        }
        if !self.benchmarking() {
            self.adapt_quality(elapsed, running);
        }
    }

    /// Gives the simulation the gravity of the moment: the scene's, or tilt's.
    fn follow_tilt(&mut self, elapsed: f64) {
        let scene = Vec3::from(self.settings.params.gravity);
        // A benchmark's runs all fall the same way.
        let g = if self.benchmarking() {
            scene
        } else {
            self.tilt.gravity(elapsed, &self.camera, scene)
        };
        if g == Vec3::from(self.sim.params().gravity) {
            self.gravity = g;
            return;
        }
        let mut params = self.settings.params.clone();
        params.gravity = g.to_array();
        // Within the scene's |g| every component stays within its range, so this is only
        // refused where the scene's own parameters are.
        if self.sim.set_params(&params).is_ok() {
            self.gravity = g;
        }
    }

    /// One frame for adaptive quality; a step it takes applies at once (the particles at the
    /// next reset), with a notice for the particles.
    fn adapt_quality(&mut self, elapsed: f64, running: bool) {
        let time_scale = f64::from(self.sim.params().time_scale);
        let realtime = if running && time_scale > 0.0 {
            self.realtime / time_scale
        } else {
            1.0
        };
        let gpu_ms = [&self.timings, &self.render_timings]
            .iter()
            .map(|t| {
                t.as_ref()
                    .map(|t| t.stages.iter().map(|(_, ms)| ms).sum::<f64>())
            })
            .sum::<Option<f64>>();
        let sample = quality::Sample {
            elapsed,
            gpu_ms,
            realtime,
        };
        self.budget.set_target_fps(self.quality.target_fps());
        let Some(change) = self.quality.observe(sample) else {
            return;
        };
        if let quality::Rung::Particles(_) = change.rung {
            let fps = self.quality.target_fps();
            let n = crate::settings::grouped(change.knobs.particles.into());
            self.notify(if change.lowered {
                format!("Lowered to {n} particles to keep {fps} fps; the next reset uses them.")
            } else {
                format!("Raised to {n} particles: there is room at {fps} fps; the next reset uses them.")
            });
        }
        change.knobs.write(&mut self.settings);
    }

    /// Writes adaptive quality's current values into the settings.
    fn apply_quality(&mut self) {
        self.quality.knobs().write(&mut self.settings);
    }

    /// An orientation reading: `DeviceOrientationEvent`'s beta and gamma, degrees, and the
    /// screen's angle (`screen.orientation.angle`). Nonsense is ignored; returns whether the
    /// reading was used (tilt gravity is on and it made sense).
    pub fn tilt_reading(
        &mut self,
        beta: Option<f64>,
        gamma: Option<f64>,
        screen_angle: f64,
    ) -> bool {
        self.tilt.reading(beta, gamma, screen_angle)
    }

    /// Turns tilt gravity on or off as the device starts: see [`Tilt::starts_on`].
    pub fn start_tilt(&mut self, on: bool) {
        self.settings.tilt = settings::Toggle::of(on);
        self.tilt.set_on(on);
    }

    /// Whether the browser waits for a tap before it sends orientation readings (iOS): the
    /// stats then say so, and the page offers the tap.
    pub fn tilt_asks(&mut self, asks: bool) {
        self.tilt.set_asks(asks);
    }

    /// The gravity the simulation runs with, m/s²: the scene's, or tilt's.
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }

    /// What the device says about its display and battery, for the target frame rate.
    pub fn set_power(&mut self, power: quality::Power) {
        self.quality.set_power(power);
    }

    pub fn quality(&self) -> &Controller {
        &self.quality
    }

    /// Puts back a controller captured from an app on a lost device, with its values.
    pub fn restore_quality(&mut self, quality: Controller) {
        self.quality = quality;
        self.apply_quality();
    }

    /// Animation frames stop until the next [`frame`](Self::frame) (the page is hidden): that
    /// frame then integrates one typical frame's time, not the time away.
    pub fn suspend(&mut self) {
        self.clock.suspend();
    }

    /// Whether [`Self::draw`] will draw this frame: a page that presents its canvas asks
    /// before taking a texture, so a frame that draws nothing never shows a blank one.
    pub fn drawable(&mut self) -> bool {
        self.settle()
    }

    /// Draws the current state into `target`, the drawing buffer's size, and submits it.
    pub fn draw(&mut self, target: &wgpu::TextureView) {
        if !self.settle() {
            return;
        }
        let now = (self.drawing, self.settings.style.resources());
        if self.drawn == Some(now) {
            self.encode_draw(target);
            return;
        }
        self.watched(Allocation::Render(self.drawing), |app| {
            app.encode_draw(target)
        });
        self.drawn = Some(now);
        self.settle();
    }

    /// What a page without WebGPU draws this frame; `None` on a GPU, where [`Self::draw`]
    /// does it, or while nothing may be drawn.
    pub fn sprites(&mut self) -> Option<Sprites<'_>> {
        if !matches!(self.engine, Engine::Host { .. }) || !self.settle() {
            return None;
        }
        let aspect = self.aspect();
        Some(Sprites {
            positions: self.sim.host_positions()?,
            radius: 0.5 * self.sim.spacing(),
            view: self.camera.view(),
            projection: self.camera.gl_projection(aspect),
            container: self.sim.container(),
            obstacles: self.sim.obstacles(),
        })
    }

    /// Whether the simulation may step and be drawn: its allocations were all accepted (each
    /// the GPU refused is replaced by a smaller one, with a notice). Render targets still on
    /// their way are drawn into: holding frames for them blanked the canvas at every resize
    /// until the GPU answered (a second on a software adapter), and a refused one only costs
    /// the frames before its fallback.
    fn settle(&mut self) -> bool {
        loop {
            let mut refused = Vec::new();
            self.pending.retain_mut(|p| match p.check.poll() {
                None => true,
                Some(Ok(())) => false,
                Some(Err(e)) => {
                    refused.push((p.what, e));
                    false
                }
            });
            if refused.is_empty() {
                let simulation = |p: &Pending| matches!(p.what, Allocation::Simulation(_));
                return !self.halted && !self.pending.iter().any(simulation);
            }
            // A fallback is watched too; natively its answer is already there.
            for (what, e) in refused {
                self.fall_back(what, &e);
            }
        }
    }

    fn fall_back(&mut self, what: Allocation, error: &str) {
        match what {
            Allocation::Simulation(particles) => {
                let Some(fewer) = fallback::fewer_particles(particles) else {
                    self.notify(format!(
                        "The GPU could not hold even {particles} particles ({error}); \
                         the simulation stopped."
                    ));
                    self.halted = true;
                    return;
                };
                self.notify(format!(
                    "The GPU could not hold {particles} particles ({error}); running {fewer}."
                ));
                self.settings.particles = fewer;
                self.quality
                    .cap(Knob::Particles, &Knobs::of(&self.settings));
                let spacing = self.sim.spacing();
                // Only a GPU refuses an allocation.
                let Engine::Gpu(g) = &self.engine else {
                    return;
                };
                let ctx = &g.ctx;
                let (built, check) =
                    scope::checked(&ctx.device, || Self::build(ctx, &self.settings, spacing));
                match built {
                    Ok(mut sim) => {
                        sim.set_profiling(true);
                        self.sim = sim;
                        self.settings.params = self.sim.params().clone();
                        self.limits.spacing = self.sim.spacing();
                        self.pending.push(Pending {
                            what: Allocation::Simulation(fewer),
                            check,
                        });
                    }
                    Err(e) => {
                        self.notify(format!("The simulation stopped: {e}."));
                        self.halted = true;
                    }
                }
            }
            Allocation::Render(size) => {
                let min = settings::render_scale_range().min as f32;
                let scale = self.settings.render_scale;
                if let Some(smaller) = fallback::smaller_scale(scale, min) {
                    self.notify(format!(
                        "The GPU could not draw at {}×{} ({error}); the render scale is now {smaller}.",
                        size.0, size.1
                    ));
                    self.settings.render_scale = smaller;
                    self.quality
                        .cap(Knob::RenderScale, &Knobs::of(&self.settings));
                } else if self.settings.style.mode
                    != RenderMode::first_supported(&self.limits.render)
                {
                    let fallback = RenderMode::first_supported(&self.limits.render);
                    self.notify(format!(
                        "The GPU could not draw the water as {} ({error}); showing {}.",
                        self.settings.style.mode.name(),
                        fallback.name()
                    ));
                    self.settings.style.mode = fallback;
                } else {
                    self.notify(format!("The GPU could not draw at all ({error})."));
                    self.halted = true;
                }
                self.drawn = None;
            }
        }
    }

    /// Adds a notice for the user; the page shows it ([`Self::take_new_notices`]).
    fn notify(&mut self, notice: String) {
        self.notices.push(notice);
    }

    /// Notices added since the last call, for the page to show as they happen.
    pub fn take_new_notices(&mut self) -> Vec<String> {
        let fresh = self
            .notices
            .get(self.delivered..)
            .unwrap_or_default()
            .to_vec();
        self.delivered = self.notices.len();
        fresh
    }

    fn encode_draw(&mut self, target: &wgpu::TextureView) {
        let Engine::Gpu(g) = &mut self.engine else {
            return;
        };
        let OnGpu { ctx, renderer, .. } = &mut **g;
        let Some(particles) = self.sim.gpu_buffers() else {
            return;
        };
        renderer.style = self.settings.style;
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        renderer.render(
            ctx,
            &mut encoder,
            target,
            self.drawing,
            &Frame {
                camera: &self.camera,
                container: self.sim.container(),
                particles,
                count: self.sim.particle_count(),
                particle_radius: 0.5 * self.sim.spacing(),
                field: crate::render::volume::FieldSource::of(&self.sim),
                obstacles: self.sim.obstacles(),
                time: self.sim.time(),
            },
        );
        ctx.queue.submit([encoder.finish()]);
        renderer.after_submit();
    }

    /// A pointer event on the canvas: a gesture for the camera, the picker or the tool. A
    /// press pulls when the pull tool is chosen.
    pub fn pointer(&mut self, input: PointerInput) {
        // A moved camera or a push would change what the benchmark measures.
        if self.benchmarking() {
            return;
        }
        let g = &mut self.gestures;
        let actions = match input {
            PointerInput::Down(p) => g.down(Press {
                pull: p.pull || self.settings.tool == Tool::Pull,
                ..p
            }),
            PointerInput::Move { id, at } => g.moved(id, at),
            PointerInput::Up { id, time } => g.up(id, time),
            PointerInput::Wheel(dy) => g.wheel(dy),
        };
        self.apply(actions);
    }

    /// Feeds gesture actions to the camera, the picker and the tool.
    fn apply(&mut self, actions: Vec<Action>) {
        let height = self.viewport.y;
        for a in actions {
            match a {
                Action::Orbit(d) => {
                    self.camera.orbit(d, height);
                    self.auto_framed &= d == Vec2::ZERO;
                }
                Action::Pan(d) => {
                    self.camera.pan(d, height);
                    self.auto_framed &= d == Vec2::ZERO;
                }
                Action::Zoom(f) => {
                    self.camera.zoom(f);
                    self.auto_framed = false;
                }
                Action::ResetView => self.reset_view(),
                Action::Probe { at, .. } => {
                    let ray = self.camera.ray(to_ndc(at, self.viewport), self.aspect());
                    self.pick = Some(self.sim.pick(ray, self.sim.spacing()));
                }
                Action::Interact { at, pull } => {
                    if let Some((_, held)) = self.tool {
                        self.tool = Some((at, held));
                    }
                    self.press_pull = pull;
                }
                Action::EndInteract => {
                    self.tool = None;
                    self.sim.set_pointer(None);
                }
            }
        }
    }

    fn poll_pick(&mut self) {
        let Some(pending) = self.pick.as_mut() else {
            return;
        };
        let Some(hit) = pending.try_take() else {
            return;
        };
        let ray = pending.ray;
        self.pick = None;
        if let Some(t) = hit {
            // The Interact action that follows puts the finger's position in.
            self.tool = Some((Vec2::ZERO, ray.at(t)));
        }
        let actions = self.gestures.resolve_probe(hit.is_some());
        self.apply(actions);
    }

    /// Moves the tool to the point under the finger, at the depth where it first touched.
    fn aim_tool(&mut self) {
        let Some((at, held)) = self.tool else {
            return;
        };
        let ray = self.camera.ray(to_ndc(at, self.viewport), self.aspect());
        let point = self.camera.on_depth_plane(ray, held);
        self.sim.set_pointer(Some(Pointer {
            point,
            pull: self.press_pull,
        }));
    }

    pub fn reset_view(&mut self) {
        self.camera = OrbitCamera::framing(self.sim.container(), self.aspect());
        self.auto_framed = true;
    }

    pub fn step_once(&mut self) {
        self.steps_queued += 1;
    }

    /// Starts the scene over from the current settings.
    pub fn reset(&mut self) -> Result<(), AppError> {
        self.idle()?;
        self.rebuild(self.sim.spacing(), 0)
    }

    /// The running simulation restarted from the current settings, in place, with buffers
    /// for at least `room` particles (the emitters still fill only to the scene's budget);
    /// `spacing` is what the smoothing radius in the settings is relative to.
    fn rebuild(&mut self, spacing: f32, room: usize) -> Result<(), AppError> {
        let mut setup = self.settings.scene(spacing).setup()?;
        setup.room = room;
        let restarted = self.watched(Allocation::Simulation(self.settings.particles), |app| {
            app.sim.restart(&setup)
        });
        restarted?;
        self.settle();
        self.settings.params = self.sim.params().clone();
        self.limits.spacing = self.sim.spacing();
        self.tool = None;
        self.pick = None;
        self.timings = None;
        Ok(())
    }

    /// An open builder edits a newly loaded scene from then on; its history was of the one
    /// before.
    fn rebase_builder(&mut self) {
        if self.builder.is_some() {
            self.builder = Some(Builder::new(self.scene()));
        }
    }

    /// The named preset's settings at the current particle count and render scale.
    fn preset_settings(&self) -> Result<Settings, AppError> {
        let name = &self.settings.scene;
        Settings::for_preset(name, self.settings.particles, self.settings.render_scale)
            .ok_or_else(|| AppError::Refused(format!("there is no scene called \"{name}\"")))
    }

    /// Starts the named preset afresh, with its own tank and parameters.
    fn load_preset(&mut self) -> Result<(), AppError> {
        let fresh = self.preset_settings()?;
        self.settings.container = fresh.container;
        self.settings.params = fresh.params;
        self.settings.layout = fresh.layout;
        self.start_preset()
    }

    /// Runs the settings' layout from its start, framed afresh.
    fn start_preset(&mut self) -> Result<(), AppError> {
        self.rebuild(self.settings.layout.spacing, 0)?;
        self.rebase_builder();
        self.reset_view();
        Ok(())
    }

    /// Sets one setting; on refusal nothing changes and the error says why.
    pub fn set(&mut self, name: &str, value: &Value) -> Result<(), AppError> {
        self.idle()?;
        self.apply_setting(name, value)?;
        if let Some(knob) = Knob::of_setting(name) {
            self.quality.user_set(knob, &Knobs::of(&self.settings));
            self.apply_quality();
        }
        match name {
            "render_mode" => {
                let uses = self.settings.style.mode.uses_volume();
                self.quality.set_uses_volume(uses);
                self.apply_quality();
            }
            "adaptive_quality" => {
                self.quality.set_adaptive(self.settings.adaptive.on());
                self.apply_quality();
            }
            "target_fps" => self.quality.set_target(self.settings.target_fps),
            "quality_window" => self
                .quality
                .set_window(f64::from(self.settings.quality_window)),
            "tilt_gravity" => self.tilt.set_on(self.settings.tilt.on()),
            _ => {}
        }
        Ok(())
    }

    /// Sets one setting as [`Self::set`] does, benchmark or not; returns what it took.
    fn apply_setting(&mut self, name: &str, value: &Value) -> Result<Effect, AppError> {
        let before = self.settings.clone();
        let effect = self.settings.set(&self.limits, name, value)?;
        let result = match effect {
            Effect::Params => self
                .sim
                .set_params(&self.settings.params)
                .map_err(AppError::from),
            Effect::Container => {
                let min = self.sim.container().min;
                let r = self
                    .sim
                    .set_container(Aabb::new(min, min + Vec3::from(self.settings.container)))
                    .map_err(AppError::from);
                if r.is_ok() && self.auto_framed {
                    self.reset_view();
                }
                r
            }
            Effect::Preset => self.load_preset(),
            Effect::Rebuild => self.rebuild(self.sim.spacing(), 0),
            Effect::Tool | Effect::Device | Effect::Style => Ok(()),
        };
        if result.is_err() {
            self.settings = before;
        }
        result.map(|()| effect)
    }

    /// Returns every setting to the running preset's defaults, keeping the particle count
    /// and render scale.
    pub fn reset_defaults(&mut self) -> Result<(), AppError> {
        self.idle()?;
        self.settings = self.preset_settings()?.keeping(&self.settings);
        self.start_preset()?;
        self.quality.rebase(&Knobs::of(&self.settings), false);
        self.apply_quality();
        Ok(())
    }

    /// The running scene as a description: what a share link or an export holds, camera
    /// included.
    pub fn scene(&self) -> Scene {
        // A link made while adaptive quality has lowered the detail carries the detail asked
        // for, not what this device could afford.
        let mut asked = self.settings.clone();
        let ceiling = self.quality.ceiling();
        asked.style.fluid.filter_iterations = ceiling.filter_passes;
        asked.style.fluid.thickness = ceiling.thickness;
        asked.style.volume.resolution = ceiling.volume;
        let mut scene = asked.scene(self.sim.spacing());
        let c = &self.camera;
        scene.camera = Some(CameraSpec {
            target: c.target.to_array(),
            yaw: c.yaw,
            pitch: c.pitch,
            distance: c.distance,
        });
        scene
    }

    /// The share string in `text`: `text` itself, or the `s` parameter of a URL; a URL
    /// without one is refused in words, so the running scene stays. Read it with
    /// `share::decode` and [`App::load`] it.
    pub fn link_in(text: &str) -> Result<String, AppError> {
        share::link_text(text).map_err(|why| SceneError::NoLink(format!("{why}.")).into())
    }

    /// Replaces the running scene with one from a link or a file; returns what was changed
    /// from what it asked for.
    pub fn load(&mut self, decoded: share::Decoded) -> Result<Vec<String>, AppError> {
        self.idle()?;
        let mut changes = decoded.changes;
        let scene = decoded.scene;
        let (particles, notice) =
            startup::scene_budget(scene.particles, self.settings.particles, &self.device);
        changes.extend(notice);
        let mut camera = scene.camera;
        if let Err(e) = self.adopt(scene, particles, 0) {
            changes.push(format!(
                "The scene could not be built ({e}); showing the dam break."
            ));
            camera = None;
            self.adopt(share::fallback(), particles, 0)?;
        }
        changes.extend(fit_mode(&mut self.settings, &self.limits.render));
        self.rebase_builder();
        self.quality.rebase(&Knobs::of(&self.settings), true);
        self.apply_quality();
        match camera {
            Some(c) => {
                self.camera = camera_from(c, self.sim.container(), self.aspect());
                self.auto_framed = false;
            }
            None => self.reset_view(),
        }
        Ok(summarise(changes))
    }

    /// Opens the scene builder on the running scene's starting layout, paused; returns its
    /// items.
    pub fn begin_edit(&mut self) -> Result<Vec<Item>, AppError> {
        self.idle()?;
        let builder = Builder::new(self.scene());
        // The scene's budget bounds a refill; the count can sit below it and grow to it.
        let most = self.sim.particle_count().max(self.settings.particles);
        self.show(
            builder.scene().clone(),
            (f64::from(most) * EDIT_HEADROOM) as usize,
        )?;
        self.paused = true;
        let items = builder.items();
        self.builder = Some(builder);
        Ok(items)
    }

    /// Whether the builder is open.
    pub fn editing(&self) -> bool {
        self.builder.is_some()
    }

    /// The builder's items, and whether undo and redo have anything to step to.
    pub fn edit_state(&self) -> Option<(Vec<Item>, bool, bool)> {
        let b = self.builder.as_ref()?;
        Some((b.items(), b.can_undo(), b.can_redo()))
    }

    /// Applies one builder request and shows the result at once, updating the running
    /// simulation in place; returns what the checks changed, in words.
    pub fn edit(&mut self, edit: Edit) -> Result<Vec<String>, AppError> {
        let aspect_viewport = self.viewport;
        let camera = self.camera;
        let now = self.scene();
        let b = self
            .builder
            .as_mut()
            .ok_or_else(|| AppError::Refused("the scene builder is not open".into()))?;
        // New items go in the tank as the panel has it now.
        b.follow(&now);
        let before = b.clone();
        let refused = |e: crate::scene::edit::EditError| AppError::Refused(e.to_string());
        let changes = match edit {
            Edit::Add(kind) => b.add(kind),
            Edit::Delete(list, index) => b.delete(list, index).map_err(refused)?,
            Edit::Set {
                list,
                index,
                key,
                axis,
                value,
            } => b
                .set_field(list, index, &key, axis, value)
                .map_err(refused)?,
            Edit::Drag {
                list,
                index,
                handle,
                delta,
            } => {
                let at = b
                    .origin(list, index)
                    .ok_or_else(|| {
                        AppError::Refused(format!("there is no item {index} in {list}"))
                    })?
                    .centre;
                let change = drag_change(&camera, aspect_viewport, Vec3::from(at), handle, delta);
                b.drag(list, index, change).map_err(refused)?
            }
            Edit::EndDrag => {
                b.end_drag();
                Vec::new()
            }
            Edit::Undo => {
                b.undo();
                Vec::new()
            }
            Edit::Redo => {
                b.redo();
                Vec::new()
            }
        };
        // The builder owns the items; the tank, parameters and look follow the panel, also
        // after an undo to a scene from before a panel change.
        b.follow(&now);
        if b.scene() == before.scene() {
            return Ok(changes);
        }
        let scene = b.scene().clone();
        let keep = self.sim.capacity() as usize;
        if let Err(e) = self.show(scene, keep) {
            // The simulation still shows the scene before: so must the builder.
            self.builder = Some(before);
            return Err(e);
        }
        Ok(changes)
    }

    /// Closes the builder, keeping the edited scene; `play` runs it.
    pub fn end_edit(&mut self, play: bool) {
        if let Some(mut b) = self.builder.take() {
            b.end_drag();
        }
        self.paused = !play;
    }

    /// Shows an edited `scene` from its start, in place, with room for at least `capacity`
    /// particles; the camera and the debug view stay as they are.
    fn show(&mut self, scene: Scene, capacity: usize) -> Result<(), AppError> {
        let particles = scene
            .particles
            .unwrap_or(self.settings.particles)
            .clamp(MIN_PARTICLES, self.device.budget_cap());
        let before = self.settings.clone();
        self.adopt(scene, particles, capacity)?;
        self.settings.style.fluid.debug = before.style.fluid.debug;
        self.quality.rebase(&Knobs::of(&self.settings), false);
        self.apply_quality();
        Ok(())
    }

    /// Runs `scene` at `particles` in place, with room for at least `capacity`, keeping what
    /// a scene does not hold (the tool, the render scale); on refusal nothing changes.
    fn adopt(&mut self, scene: Scene, particles: u32, capacity: usize) -> Result<(), AppError> {
        let before = self.settings.clone();
        let spacing = scene.spacing;
        self.settings =
            Settings::from_scene(scene, particles, before.render_scale).keeping(&before);
        let result = self.rebuild(spacing, capacity);
        if result.is_err() {
            self.settings = before;
        }
        result
    }

    /// Where a world point shows on the canvas, CSS pixels from its top left.
    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        self.camera
            .project(p, self.aspect())
            .map(|ndc| from_ndc(ndc, self.viewport))
    }

    pub fn stats(&self) -> Stats {
        let plan = self.sim.last_plan();
        let named = |t: &Option<crate::gpu::PassTimings>| {
            t.as_ref().map(|t| {
                t.stages
                    .iter()
                    .map(|(s, ms)| (s.to_string(), *ms))
                    .collect()
            })
        };
        Stats {
            fps: self.clock.fps(),
            frame_ms: self.clock.mean() * 1000.0,
            particles: self.sim.particle_count(),
            sim_time: self.sim.time(),
            solver: self.sim.params().solver.name(),
            iterations: self.solve.map(|s| s.mean_iterations()),
            iteration_cap: (self.sim.params().solver == crate::sim::Solver::Pbf)
                .then_some(self.sim.params().iterations),
            density_error: self.solve.map(|s| s.error),
            substeps: plan.substeps,
            dt: plan.dt,
            slowed: plan.slowed || self.realtime < 0.95 * f64::from(self.sim.params().time_scale),
            realtime: self.realtime,
            paused: self.paused,
            interacting: self.gestures.interacting(),
            tool: self.sim.pointer().map(|p| p.point.to_array()),
            canvas: [self.drawing.0, self.drawing.1],
            gpu_ms: named(&self.timings),
            render_gpu_ms: named(&self.render_timings),
            volume: match &self.engine {
                Engine::Gpu(g) => g.renderer.method().and_then(|m| m.volume_samples()),
                Engine::Host { .. } => None,
            },
            timestamps: self.sim.has_timestamps(),
            path: match self.engine {
                Engine::Gpu(_) => "webgpu",
                Engine::Host { .. } => "cpu",
            },
            backend: self.sim.describe(),
            cpu_step_ms: self.sim.step_ms(),
            adapter: self.device.adapter.clone(),
            gpu_buffers: crate::gpu::track::live().buffers,
            gpu_textures: crate::gpu::track::live().textures,
            first_frame_ms: self.clock.first(),
            quality: self.quality.status(),
            tilt: self.tilt.state(),
            gravity: self.gravity.to_array(),
            frames: self.frames,
        }
    }
}
