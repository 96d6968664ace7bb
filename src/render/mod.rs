//! Rendering: the camera, a scene pass that draws the surroundings once, and one module per
//! way of drawing the water behind one trait ([`method::RenderMethod`]). The renderer reads
//! the solver's buffers in place; nothing goes back to the CPU per frame.

pub mod camera;
pub mod colormap;
pub mod fluid;
pub mod host;
pub mod marching_cubes;
pub mod method;
mod particles;
mod pipeline;
pub mod raymarch;
mod scene_pass;
pub mod shaders;
pub mod style;
pub mod uniforms;
pub mod volume;

use crate::gpu::{GpuContext, GpuTimer, PassTimings};
use crate::sim::{Aabb, Obstacle, ParticleBuffers};
use camera::OrbitCamera;
use method::{Method, MethodFrame, RenderMethod};
use scene_pass::{ScenePass, SceneTargets};
use uniforms::ViewUniforms;

/// Linear RGB of the background, also the colour the floor fades into.
pub const BACKGROUND: [f32; 3] = [0.012, 0.016, 0.026];
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

pub use style::Style;

/// Every render method, the default first.
pub const METHODS: &[Method] = &[
    fluid::METHOD,
    particles::METHOD,
    raymarch::METHOD,
    marching_cubes::METHOD,
];

/// Drawn radius of a fluid splat relative to the particle view's sphere: a little larger,
/// so neighbouring spheres always overlap into one surface. The scene pass's shadow splats
/// are the surface's.
pub const SPLAT_SCALE: f32 = 1.2;

/// What every renderer WGSL module starts with: the solver's constants and the numbers the
/// renderer's methods share with their shaders, each declared once in Rust.
fn shader_prelude() -> String {
    use colormap::STOPS;
    use fluid::anisotropy::{MAX_STRETCH, MIN_NEIGHBOURS, SMOOTHING, SWEEPS};
    use fluid::whitewater as ww;
    use volume::{FIELD_SCALE, MAX_REACH_SAMPLES};
    let [r, g, b] = BACKGROUND;
    format!(
        "{}const COLORMAP_STOPS: u32 = {STOPS}u;\n\
         const BACKGROUND: vec3<f32> = vec3<f32>({r:?}, {g:?}, {b:?});\n\
         const FIELD_SCALE: f32 = {FIELD_SCALE:?};\n\
         const MAX_REACH_SAMPLES: f32 = {MAX_REACH_SAMPLES:?};\n\
         const ANISOTROPY_MIN_NEIGHBOURS: u32 = {MIN_NEIGHBOURS}u;\n\
         const ANISOTROPY_MAX_STRETCH: f32 = {MAX_STRETCH:?};\n\
         const ANISOTROPY_SMOOTHING: f32 = {SMOOTHING:?};\n\
         const ANISOTROPY_SWEEPS: u32 = {SWEEPS}u;\n\
         const WHITEWATER_SURFACE: f32 = {:?};\n\
         const WHITEWATER_FACING: f32 = {:?};\n\
         const WHITEWATER_MAX_SPAWN: u32 = {}u;\n\
         const WHITEWATER_SPREAD: f32 = {:?};\n\
         const WHITEWATER_SPRAY_BELOW: u32 = {}u;\n\
         const WHITEWATER_BUBBLE_ABOVE: u32 = {}u;\n",
        crate::sim::constants::wgsl_prelude(),
        ww::SURFACE,
        ww::FACING,
        ww::MAX_SPAWN,
        ww::SPREAD,
        ww::SPRAY_BELOW,
        ww::BUBBLE_ABOVE,
    )
}

fn pixel_bytes(format: wgpu::TextureFormat) -> u64 {
    u64::from(format.block_copy_size(None).unwrap_or(16))
}

/// Bytes of render targets per drawing-buffer pixel at most: the canvas's own, the scene
/// pass's and the largest method's (the screen-space surface, thickness at full resolution).
pub fn target_bytes_per_pixel(canvas: wgpu::TextureFormat) -> u64 {
    use fluid::targets;
    pixel_bytes(canvas)
        + pixel_bytes(scene_pass::SCENE_FORMAT)
        + pixel_bytes(DEPTH_FORMAT)
        + 3 * pixel_bytes(targets::DEPTH)
        + pixel_bytes(targets::NORMALS)
        + 2 * pixel_bytes(targets::THICKNESS)
        + pixel_bytes(DEPTH_FORMAT)
}

/// What one frame draws.
pub struct Frame<'a> {
    pub camera: &'a OrbitCamera,
    pub container: Aabb,
    pub particles: ParticleBuffers<'a>,
    pub count: u32,
    /// Drawn radius of a particle, m.
    pub particle_radius: f32,
    /// What the density volume is splatted with.
    pub field: volume::FieldSource,
    pub obstacles: &'a [Obstacle],
    /// Simulated seconds so far: what the whitewater advances by between frames.
    pub time: f64,
}

/// Draws frames into targets of one format, with whichever method the style names.
pub struct Renderer {
    format: wgpu::TextureFormat,
    scene_pass: ScenePass,
    targets: Option<SceneTargets>,
    /// Made on first use, one slot per entry of [`METHODS`].
    methods: Vec<Option<Box<dyn RenderMethod>>>,
    /// Per-method timers (the scene pass first), where the device has timestamp queries.
    timers: Vec<Option<GpuTimer>>,
    timestamps: bool,
    profiling: bool,
    /// The method whose timestamps were resolved into the frame being submitted.
    pending_map: Option<usize>,
    pub style: Style,
}

impl Renderer {
    /// A renderer drawing into targets of `format`.
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Self {
        Self {
            format,
            scene_pass: ScenePass::new(ctx),
            targets: None,
            methods: METHODS.iter().map(|_| None).collect(),
            timers: METHODS.iter().map(|_| None).collect(),
            timestamps: ctx.timestamps,
            profiling: false,
            pending_map: None,
            style: Style::default(),
        }
    }

    /// Records per-pass GPU time on frames where no earlier readback is pending.
    pub fn set_profiling(&mut self, on: bool) {
        self.profiling = on && self.timestamps;
    }

    /// The latest per-pass timings of the current method, the scene pass first.
    pub fn timings(&mut self) -> Option<PassTimings> {
        self.timers[self.style.mode.index()].as_mut()?.latest()
    }

    /// Timed passes of the current method, the scene pass first.
    pub fn passes(&self) -> Vec<&'static str> {
        self.style.mode.passes()
    }

    /// The current method, once it has drawn a frame.
    pub fn method(&self) -> Option<&dyn RenderMethod> {
        self.methods[self.style.mode.index()].as_deref()
    }

    /// Records one frame into `target` (`size` pixels) on `encoder`. With profiling on, call
    /// [`Self::after_submit`] once the encoder is submitted.
    pub fn render(
        &mut self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: (u32, u32),
        frame: &Frame<'_>,
    ) {
        let aspect = size.0.max(1) as f32 / size.1.max(1) as f32;
        let view = ViewUniforms::new(
            frame.camera,
            aspect,
            frame.container,
            self.style.colormap,
            frame.particle_radius,
            self.style.speed_range,
            self.format,
        );
        let f = &self.style.fluid;
        let view = if self.style.shadows && frame.count > 0 {
            view.shadowed(
                frame.container,
                uniforms::absorption(f.water_colour, f.absorption),
            )
        } else {
            view
        };
        if self.targets.as_ref().is_none_or(|t| t.size != size) {
            self.targets = Some(SceneTargets::new(&ctx.device, size));
        }
        let m = self.style.mode.index();
        let format = self.format;
        let method = self.methods[m].get_or_insert_with(|| (METHODS[m].create)(ctx, format));
        method.resize(ctx, size, &self.style);
        if self.timestamps && self.timers[m].is_none() {
            self.timers[m] = Some(GpuTimer::new(
                &ctx.device,
                &ctx.queue,
                self.style.mode.passes(),
                1,
            ));
        }
        let timed = self.profiling && self.timers[m].as_mut().is_some_and(|t| t.can_record());
        let timer = self.timers[m].as_ref().filter(|_| timed);
        let targets = self.targets.as_ref().expect("made above");
        self.scene_pass
            .encode(ctx, encoder, targets, &view, frame, timer);
        method.encode(&mut MethodFrame {
            ctx,
            encoder,
            target,
            size,
            scene: targets,
            view,
            frame,
            style: &self.style,
            stamps: method::Stamps(timer),
        });
        if timed {
            if let Some(t) = self.timers[m].as_mut() {
                t.resolve(encoder, 1);
            }
            self.pending_map = Some(m);
        }
    }

    /// Starts reading back this frame's timestamps; call right after submitting the encoder
    /// that [`Self::render`] recorded into.
    pub fn after_submit(&mut self) {
        if let Some(t) = self
            .pending_map
            .take()
            .and_then(|m| self.timers[m].as_ref())
        {
            t.map();
        }
    }
}
