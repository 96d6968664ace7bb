//! The running app on one canvas: device, solver, renderer, camera and gestures, driven by
//! `requestAnimationFrame`. [`super::api`] exposes it to JS.

use super::controls::{self, Effect, Limits, Settings, Value};
use super::dom;
use super::input::{Action, Gestures};
use crate::gpu::GpuContext;
use crate::render::camera::{from_ndc, to_ndc, OrbitCamera};
use crate::render::{Renderer, Scene, Style};
use crate::scene::share;
use crate::sim::emitter::Nozzles;
use crate::sim::pick::PendingPick;
use crate::sim::{Aabb, PassTimings, Pointer, Solver, MAX_PARTICLES};
use glam::{Vec2, Vec3};
use std::collections::VecDeque;
use web_sys::HtmlCanvasElement;

/// Particles a scene starts with on each class of device.
const PARTICLES_CPU_ADAPTER: u32 = 3_000;
const PARTICLES_PHONE: u32 = 12_000;
const PARTICLES_DESKTOP: u32 = 40_000;
/// How many times its default particle count a device accepts from a scene.
const BUDGET_CAP_FACTOR: u32 = 4;
/// Frames the fps and frame-time figures average over.
const FRAME_WINDOW: usize = 60;
/// Frame times that grow or shrink the substep budget, s: above the first the device is
/// falling behind, below the second it has room.
const FRAME_TOO_SLOW: f64 = 0.045;
const FRAME_HAS_ROOM: f64 = 0.025;
/// Longest wall-clock frame the solver catches up on, s.
const MAX_FRAME: f64 = 1.0 / 30.0;

pub struct App {
    ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    canvas: HtmlCanvasElement,
    solver: Solver,
    renderer: Renderer,
    camera: OrbitCamera,
    /// The camera is still the automatic framing (the user has not moved it), so it is
    /// re-framed when the canvas changes shape.
    auto_framed: bool,
    pub gestures: Gestures,
    /// The scene's emitters while they run.
    nozzles: Nozzles,
    pick: Option<PendingPick>,
    /// The tool's finger position (CSS px) and the point it holds at that depth.
    tool: Option<(Vec2, Vec3)>,
    /// Whether the press holding the tool pulls.
    press_pull: bool,
    pub settings: Settings,
    limits: Limits,
    pub paused: bool,
    steps_queued: u32,
    /// Most substeps a frame may run: shrinks when frames run late, so a slow device shows
    /// slow motion instead of falling ever further behind.
    substep_budget: u32,
    /// Simulated seconds per wall second over the last frame.
    realtime: f64,
    last_frame: Option<f64>,
    /// When the first frame ran, ms since the page started loading.
    first_frame: Option<f64>,
    frame_times: VecDeque<f64>,
    timings: Option<PassTimings>,
    render_timings: Option<PassTimings>,
    /// What was changed from the options the page asked for, in words.
    pub notices: Vec<String>,
    adapter_name: String,
    /// Largest particle budget a loaded scene gets on this device: a few times the default,
    /// so a link asking for millions cannot stall a phone.
    budget_cap: u32,
}

/// Start-up choices a host page may pass; anything out of range is clamped with a notice.
#[derive(Clone, Debug, Default)]
pub struct Options {
    pub scene: Option<String>,
    pub particles: Option<f64>,
    /// A share string (or a whole share URL); it wins over `scene`.
    pub link: Option<String>,
}

/// A solver for `settings`, whose smoothing radius is relative to `spacing`, with the
/// scene's obstacles, moving wall and emitters in place.
fn build(
    ctx: &GpuContext,
    settings: &Settings,
    spacing: f32,
) -> Result<(Solver, crate::sim::Params, Nozzles), String> {
    let scene = settings.scene(spacing);
    let (state, params) = scene.build().map_err(|e| e.to_string())?;
    let capacity = scene.capacity(state.len());
    let mut solver =
        Solver::with_capacity(ctx, &state, &params, capacity).map_err(|e| e.to_string())?;
    solver
        .set_obstacles(&scene.obstacles)
        .map_err(|e| e.to_string())?;
    solver
        .set_moving_wall(scene.moving_wall)
        .map_err(|e| e.to_string())?;
    let nozzles = Nozzles::new(&scene.emitters, state.spacing);
    Ok((solver, params, nozzles))
}

/// The camera a scene names, with the zoom limits of the framing for its tank.
fn camera_from(c: crate::scene::CameraSpec, tank: Aabb, aspect: f32) -> OrbitCamera {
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

/// A software adapter (SwiftShader, llvmpipe): far slower than any GPU.
fn is_cpu_adapter(name: &str, fallback: bool) -> bool {
    let name = name.to_lowercase();
    fallback
        || ["swiftshader", "llvmpipe", "lavapipe", "software"]
            .iter()
            .any(|k| name.contains(k))
}

impl App {
    pub async fn new(canvas: HtmlCanvasElement, options: Options) -> Result<Self, String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::BROWSER_WEBGPU,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| format!("the canvas cannot show WebGPU output ({e})"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| format!("no WebGPU adapter: {e}"))?;
        let (adapter_name, fallback) = dom::adapter_info()
            .await
            .unwrap_or_else(|| (String::new(), false));
        let ctx = GpuContext::from_adapter(adapter.clone())
            .await
            .map_err(|e| e.to_string())?;
        ctx.device.on_uncaptured_error(std::sync::Arc::new(|e| {
            dom::console_error(&format!("GPU error: {e}"));
        }));
        ctx.device.set_device_lost_callback(|reason, message| {
            if reason == wgpu::DeviceLostReason::Destroyed {
                return;
            }
            dom::show_fatal(&format!(
                "The GPU device was lost ({message}). Reload the page to start again."
            ));
        });

        let mut notices = Vec::new();
        let device_limits = ctx.device.limits();
        let max_particles = (device_limits.max_storage_buffer_binding_size / 32)
            .min(MAX_PARTICLES as u64)
            .min(u64::from(u32::MAX)) as u32;
        let default_particles = if is_cpu_adapter(&adapter_name, fallback) {
            PARTICLES_CPU_ADAPTER
        } else if dom::is_phone() {
            PARTICLES_PHONE
        } else {
            PARTICLES_DESKTOP
        };
        let particles = match options.particles {
            None => default_particles,
            Some(n) if n.is_finite() => {
                let clamped = n
                    .round()
                    .clamp(f64::from(controls::MIN_PARTICLES), f64::from(max_particles));
                if clamped != n {
                    notices.push(format!(
                        "Asked for {n} particles; using {clamped}, the nearest this device allows."
                    ));
                }
                clamped as u32
            }
            Some(n) => {
                notices.push(format!(
                    "Ignored the particle count {n}: it is not a number."
                ));
                default_particles
            }
        };
        let scene = match (options.link.as_deref(), options.scene) {
            (Some(link), _) => {
                let decoded = share::decode(link);
                notices.extend(decoded.changes);
                decoded.scene
            }
            (None, Some(s)) => crate::scene::preset(&s).unwrap_or_else(|| {
                let shown: String = s.chars().filter(|c| !c.is_control()).take(40).collect();
                notices.push(format!(
                    "There is no scene called \"{shown}\"; showing the dam break."
                ));
                share::fallback()
            }),
            (None, None) => share::fallback(),
        };
        // A link's own budget, within what this device runs, unless the page asked for one.
        let cap = (default_particles * BUDGET_CAP_FACTOR).min(max_particles);
        let particles = match (options.particles, scene.particles) {
            (None, Some(n)) if n > cap => {
                notices.push(format!(
                    "The scene asks for {n} particles; this device runs at most {cap}, so it uses that many."
                ));
                cap
            }
            (None, Some(n)) => n.max(controls::MIN_PARTICLES),
            _ => particles,
        };
        let render_scale = controls::default_render_scale(dom::device_pixel_ratio());
        let camera_spec = scene.camera;
        let spacing = scene.spacing;
        let mut settings = Settings::from_scene(scene, particles, render_scale);
        let (mut solver, params, nozzles) = match build(&ctx, &settings, spacing) {
            Ok(built) => built,
            Err(e) => {
                notices.push(format!(
                    "The scene could not be built ({e}); showing the dam break."
                ));
                settings = Settings::from_scene(share::fallback(), particles, render_scale);
                build(&ctx, &settings, share::fallback().spacing)?
            }
        };
        settings.params = params;

        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or("the canvas offers no texture format")?;
        let mut config = surface
            .get_default_config(&adapter, 1, 1)
            .ok_or("the canvas cannot be configured for this adapter")?;
        config.format = format;
        config.present_mode = wgpu::PresentMode::Fifo;
        let mut renderer = Renderer::new(&ctx.device, &ctx.queue, format, ctx.timestamps);
        renderer.set_profiling(true);
        solver.set_profiling(true);
        let limits = Limits {
            spacing: solver.spacing(),
            max_particles,
        };
        let camera = camera_spec.map_or_else(
            || OrbitCamera::framing(solver.container(), dom::aspect(&canvas)),
            |c| camera_from(c, solver.container(), dom::aspect(&canvas)),
        );
        Ok(Self {
            ctx,
            surface,
            config,
            canvas,
            solver,
            renderer,
            camera,
            auto_framed: camera_spec.is_none(),
            gestures: Gestures::default(),
            nozzles,
            pick: None,
            tool: None,
            press_pull: false,
            settings,
            limits,
            paused: false,
            steps_queued: 0,
            // Starts low and grows while frames are quick, so a slow device never begins
            // with a run of multi-second frames.
            substep_budget: 1,
            realtime: 1.0,
            last_frame: None,
            first_frame: None,
            frame_times: VecDeque::with_capacity(FRAME_WINDOW + 1),
            timings: None,
            render_timings: None,
            notices,
            budget_cap: (default_particles * BUDGET_CAP_FACTOR).min(max_particles),
            adapter_name: if adapter_name.is_empty() {
                "WebGPU adapter".into()
            } else {
                adapter_name
            },
        })
    }

    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    pub fn solver(&self) -> &Solver {
        &self.solver
    }

    pub fn camera(&self) -> &OrbitCamera {
        &self.camera
    }

    pub fn adapter_name(&self) -> String {
        self.adapter_name.clone()
    }

    /// One animation frame at `now` ms.
    pub fn frame(&mut self, now: f64) {
        let elapsed = self.last_frame.map_or(1.0 / 60.0, |t| (now - t) / 1000.0);
        self.last_frame = Some(now);
        self.first_frame.get_or_insert(now);
        self.frame_times.push_back(elapsed);
        if self.frame_times.len() > FRAME_WINDOW {
            self.frame_times.pop_front();
        }
        self.resize();
        self.poll_pick();
        self.aim_tool();
        if let Some(t) = self.solver.timings() {
            self.timings = Some(t);
        }
        self.render_timings = self.renderer.timings();
        if !self.paused {
            let seconds = self.budgeted(elapsed);
            self.advance(seconds as f32);
            self.realtime =
                seconds * f64::from(self.solver.params().time_scale) / elapsed.max(1e-6);
        } else if self.steps_queued > 0 {
            self.steps_queued -= 1;
            self.advance(1.0 / 60.0);
        }
        self.draw();
    }

    /// One solver frame, then whatever the emitters add for the time it covered.
    fn advance(&mut self, seconds: f32) {
        let plan = self.solver.step(seconds);
        if !self.nozzles.is_empty() {
            let dt = f64::from(plan.dt) * f64::from(plan.substeps);
            let (p, v) = self.nozzles.spawn(dt, self.solver.spacing());
            self.solver.emit(&p, &v);
        }
    }

    /// Wall time this frame may integrate, within the substep budget; adapts the budget to
    /// how long the last frame took.
    fn budgeted(&mut self, elapsed: f64) -> f64 {
        let p = self.solver.params();
        let floor = p.substeps.max(1);
        if elapsed > FRAME_TOO_SLOW {
            self.substep_budget = (self.substep_budget * 3 / 4).max(floor);
        } else if elapsed < FRAME_HAS_ROOM {
            let grown = self.substep_budget + (self.substep_budget / 8).max(1);
            self.substep_budget = grown.min(crate::sim::params::MAX_SUBSTEPS);
        }
        let per_substep = f64::from(p.max_dt()) / f64::from(p.time_scale).max(1e-6);
        elapsed
            .min(MAX_FRAME)
            .min(f64::from(self.substep_budget.max(floor)) * per_substep)
    }

    fn css_size(&self) -> Vec2 {
        Vec2::new(
            self.canvas.client_width().max(1) as f32,
            self.canvas.client_height().max(1) as f32,
        )
    }

    fn aspect(&self) -> f32 {
        let s = self.css_size();
        s.x / s.y
    }

    /// Matches the drawing buffer to the canvas's CSS size times the pixel ratio and render
    /// scale; runs every frame, so resizes and rotations take effect on the next one.
    fn resize(&mut self) {
        let css = self.css_size();
        let ratio = dom::device_pixel_ratio() as f32 * self.settings.render_scale;
        let max = self.ctx.device.limits().max_texture_dimension_2d;
        let w = ((css.x * ratio).round() as u32).clamp(1, max);
        let h = ((css.y * ratio).round() as u32).clamp(1, max);
        if (w, h) != (self.config.width, self.config.height) {
            self.config.width = w;
            self.config.height = h;
            self.canvas.set_width(w);
            self.canvas.set_height(h);
            self.surface.configure(&self.ctx.device, &self.config);
            if self.auto_framed {
                self.reset_view();
            }
        }
    }

    fn draw(&mut self) {
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.ctx.device, &self.config);
                return;
            }
            _ => return,
        };
        let view = frame.texture.create_view(&Default::default());
        let (positions, velocities) = self.solver.current_buffers();
        self.renderer.style = Style {
            mode: self.settings.mode,
            colormap: self.settings.colormap,
            speed_range: self.settings.speed_range,
            fluid: self.settings.fluid,
        };
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        self.renderer.render(
            &self.ctx.device,
            &self.ctx.queue,
            &mut encoder,
            &view,
            (self.config.width, self.config.height),
            &Scene {
                camera: &self.camera,
                container: self.solver.container(),
                positions,
                velocities,
                count: self.solver.particle_count(),
                particle_radius: 0.5 * self.solver.spacing(),
                obstacles: self.solver.obstacles(),
            },
        );
        self.ctx.queue.submit([encoder.finish()]);
        self.renderer.after_submit();
        self.ctx.queue.present(frame);
    }

    /// Feeds gesture actions to the camera, the picker and the tool.
    pub fn apply(&mut self, actions: Vec<Action>) {
        let height = self.css_size().y;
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
                    let ray = self.camera.ray(to_ndc(at, self.css_size()), self.aspect());
                    self.pick = Some(self.solver.pick(ray, self.solver.spacing()));
                }
                Action::Interact { at, pull } => {
                    if let Some((_, held)) = self.tool {
                        self.tool = Some((at, held));
                    }
                    self.press_pull = pull;
                }
                Action::EndInteract => {
                    self.tool = None;
                    self.solver.set_pointer(None);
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
        let ray = self.camera.ray(to_ndc(at, self.css_size()), self.aspect());
        let point = self.camera.on_depth_plane(ray, held);
        self.solver.set_pointer(Some(Pointer {
            point,
            pull: self.press_pull,
        }));
    }

    pub fn reset_view(&mut self) {
        self.camera = OrbitCamera::framing(self.solver.container(), self.aspect());
        self.auto_framed = true;
    }

    pub fn step_once(&mut self) {
        self.steps_queued += 1;
    }

    /// Rebuilds the scene from the current settings: the particles start over.
    pub fn reset(&mut self) -> Result<(), String> {
        self.rebuild(self.solver.spacing())
    }

    /// A new solver for the current settings; `spacing` is what the smoothing radius in the
    /// settings is relative to.
    fn rebuild(&mut self, spacing: f32) -> Result<(), String> {
        let (mut solver, params, nozzles) = build(&self.ctx, &self.settings, spacing)?;
        solver.set_profiling(true);
        self.solver = solver;
        self.nozzles = nozzles;
        self.settings.params = params;
        self.limits.spacing = self.solver.spacing();
        self.tool = None;
        self.pick = None;
        self.timings = None;
        Ok(())
    }

    /// Starts the named preset afresh, with its own tank and parameters.
    fn load_preset(&mut self) -> Result<(), String> {
        let fresh = Settings::for_preset(
            &self.settings.scene,
            self.settings.particles,
            self.settings.render_scale,
        )
        .ok_or("the scene is missing")?;
        let spacing = crate::scene::preset(&self.settings.scene)
            .ok_or("the scene is missing")?
            .spacing;
        self.settings.container = fresh.container;
        self.settings.params = fresh.params;
        self.settings.layout = fresh.layout;
        self.rebuild(spacing)?;
        self.reset_view();
        Ok(())
    }

    /// Sets one control; on refusal nothing changes and the message says why.
    pub fn set(&mut self, name: &str, value: &Value) -> Result<(), String> {
        let before = self.settings.clone();
        let effect = self.settings.set(&self.limits, name, value)?;
        let result = match effect {
            Effect::Params => self
                .solver
                .set_params(&self.settings.params)
                .map_err(|e| e.to_string()),
            Effect::Container => {
                let min = self.solver.container().min;
                let r = self
                    .solver
                    .set_container(Aabb::new(min, min + Vec3::from(self.settings.container)))
                    .map_err(|e| e.to_string());
                if r.is_ok() && self.auto_framed {
                    self.reset_view();
                }
                r
            }
            Effect::Rebuild if name == "scene" => self.load_preset(),
            Effect::Rebuild => self.reset(),
            Effect::Tool => {
                self.gestures.pull_by_default = self.settings.pull;
                Ok(())
            }
            Effect::Style | Effect::RenderScale => Ok(()),
        };
        if result.is_err() {
            self.settings = before;
        }
        result
    }

    /// Returns every control to the running scene's defaults, keeping the particle count.
    pub fn reset_defaults(&mut self) -> Result<(), String> {
        let keep = (self.settings.particles, self.settings.render_scale);
        self.settings = Settings::for_preset(&self.settings.scene, keep.0, keep.1)
            .ok_or("the scene is missing")?;
        self.gestures.pull_by_default = false;
        self.load_preset()
    }

    /// The running scene as a description: what a share link or an export holds, camera
    /// included.
    pub fn scene(&self) -> crate::scene::Scene {
        let mut scene = self.settings.scene(self.solver.spacing());
        let c = &self.camera;
        scene.camera = Some(crate::scene::CameraSpec {
            target: c.target.to_array(),
            yaw: c.yaw,
            pitch: c.pitch,
            distance: c.distance,
        });
        scene
    }

    /// Replaces the running scene with one from a link or a file; returns what was changed
    /// from what it asked for.
    pub fn load(&mut self, decoded: share::Decoded) -> Result<Vec<String>, String> {
        let mut changes = decoded.changes;
        let scene = decoded.scene;
        let particles = scene
            .particles
            .unwrap_or(self.settings.particles)
            .clamp(controls::MIN_PARTICLES, self.budget_cap);
        if scene.particles.is_some_and(|n| n != particles) {
            changes.push(format!(
                "Using {particles} particles, the most this device runs well."
            ));
        }
        let before = self.settings.clone();
        let mut camera = scene.camera;
        let spacing = scene.spacing;
        self.settings = Settings::from_scene(scene, particles, self.settings.render_scale);
        if let Err(e) = self.rebuild(spacing) {
            changes.push(format!(
                "The scene could not be built ({e}); showing the dam break."
            ));
            let fallback = share::fallback();
            camera = None;
            let spacing = fallback.spacing;
            self.settings = Settings::from_scene(fallback, particles, self.settings.render_scale);
            if let Err(e) = self.rebuild(spacing) {
                self.settings = before;
                return Err(format!("the scene could not be built: {e}"));
            }
        }
        match camera {
            Some(c) => {
                self.camera = camera_from(c, self.solver.container(), self.aspect());
                self.auto_framed = false;
            }
            None => self.reset_view(),
        }
        Ok(changes)
    }

    /// Where a world point shows on the canvas, CSS pixels from its top left.
    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        self.camera
            .project(p, self.aspect())
            .map(|ndc| from_ndc(ndc, self.css_size()))
    }

    pub fn stats(&self) -> Stats {
        let n = self.frame_times.len().max(1) as f64;
        let mean = self.frame_times.iter().sum::<f64>() / n;
        let plan = self.solver.last_plan();
        Stats {
            fps: if mean > 0.0 { 1.0 / mean } else { 0.0 },
            frame_ms: mean * 1000.0,
            particles: self.solver.particle_count(),
            sim_time: self.solver.time(),
            substeps: plan.substeps,
            dt: plan.dt,
            slowed: plan.slowed || self.realtime < 0.95,
            realtime: self.realtime,
            paused: self.paused,
            interacting: self.gestures.interacting(),
            tool: self.solver.pointer().map(|p| p.point.to_array()),
            canvas: [self.config.width, self.config.height],
            gpu_ms: self.timings.as_ref().map(|t| {
                t.stages
                    .iter()
                    .map(|(s, ms)| (s.to_string(), *ms))
                    .collect()
            }),
            render_gpu_ms: self.render_timings.as_ref().map(|t| {
                t.stages
                    .iter()
                    .map(|(s, ms)| (s.to_string(), *ms))
                    .collect()
            }),
            timestamps: self.solver.has_timestamps(),
            adapter: self.adapter_name(),
            first_frame_ms: self.first_frame,
        }
    }
}

#[derive(Clone, Debug, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Stats {
    pub fps: f64,
    pub frame_ms: f64,
    pub particles: u32,
    pub sim_time: f64,
    pub substeps: u32,
    pub dt: f32,
    /// True when simulated time runs slower than wall time (the device cannot keep up).
    pub slowed: bool,
    /// Simulated seconds per wall second.
    pub realtime: f64,
    pub paused: bool,
    pub interacting: bool,
    /// Where the push/pull tool acts, m, while it is held on the fluid.
    pub tool: Option<[f32; 3]>,
    /// Drawing-buffer size, device pixels.
    pub canvas: [u32; 2],
    /// GPU ms per solver pass over the last timed frame, where timestamps exist.
    pub gpu_ms: Option<Vec<(String, f64)>>,
    /// GPU ms per render pass of the current mode over the last timed frame.
    pub render_gpu_ms: Option<Vec<(String, f64)>>,
    /// Whether this adapter can time passes at all.
    pub timestamps: bool,
    pub adapter: String,
    /// When the first frame ran, ms after the page started loading.
    pub first_frame_ms: Option<f64>,
}
