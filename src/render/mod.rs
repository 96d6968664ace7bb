//! Rendering: the camera, and one module per way of drawing the fluid and its surroundings.
//! The renderer reads the solver's buffers in place; nothing goes back to the CPU per frame.

pub mod camera;
pub mod colormap;
mod environment;
pub mod fluid;
mod particles;
pub mod uniforms;

use crate::sim::timing::{GpuTimer, PassTimings};
use crate::sim::Aabb;
use camera::OrbitCamera;
use colormap::Colormap;
use environment::Environment;
use fluid::style::FluidStyle;
use fluid::{FluidFrame, FluidSurface};
use particles::ParticleView;
use serde::{Deserialize, Serialize};
use uniforms::ViewUniforms;

/// Linear RGB of the background, also the colour the floor fades into.
pub const BACKGROUND: [f32; 3] = [0.012, 0.016, 0.026];
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How the fluid is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RenderMode {
    /// Every particle as a lit sphere coloured by speed.
    Particles,
    /// A continuous, refracting water surface rendered in screen space.
    #[default]
    ScreenSpace,
}

impl RenderMode {
    pub const ALL: [RenderMode; 2] = [RenderMode::ScreenSpace, RenderMode::Particles];

    pub fn name(self) -> &'static str {
        match self {
            RenderMode::Particles => "particles",
            RenderMode::ScreenSpace => "screen-space",
        }
    }

    pub fn parse(name: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| format!("unknown render mode \"{name}\": use screen-space or particles"))
    }
}

/// How the fluid looks, as the panel sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    pub mode: RenderMode,
    pub colormap: Colormap,
    /// Speed at the top of the colormap, m/s.
    pub speed_range: f32,
    pub fluid: FluidStyle,
}

impl Default for Style {
    fn default() -> Self {
        Self {
            mode: RenderMode::default(),
            colormap: Colormap::Ocean,
            speed_range: 2.5,
            fluid: FluidStyle::default(),
        }
    }
}

/// Timed passes of the particle view.
pub const PARTICLE_PASSES: [&str; 1] = ["particles"];

/// What one frame draws.
pub struct Scene<'a> {
    pub camera: &'a OrbitCamera,
    pub container: Aabb,
    pub positions: &'a wgpu::Buffer,
    pub velocities: &'a wgpu::Buffer,
    pub count: u32,
    /// Drawn radius of a particle, m.
    pub particle_radius: f32,
    pub obstacles: &'a [crate::sim::Obstacle],
}

pub struct Renderer {
    format: wgpu::TextureFormat,
    uniforms: wgpu::Buffer,
    obstacle_block: wgpu::Buffer,
    /// What `obstacle_block` holds.
    drawn_obstacles: Vec<crate::sim::Obstacle>,
    particles: ParticleView,
    environment: Environment,
    /// Made on first use of the screen-space mode.
    fluid: Option<FluidSurface>,
    depth: Option<(wgpu::TextureView, (u32, u32))>,
    /// Per-pass timers for each mode, where the device has timestamp queries.
    timers: Option<[GpuTimer; 2]>,
    profiling: bool,
    /// The mode whose timestamps were resolved into the frame being submitted.
    pending_map: Option<usize>,
    pub style: Style,
}

#[derive(Clone, Copy)]
enum Topology {
    Triangles,
    Lines,
}

fn render_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    topology: Topology,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: None,
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState {
            topology: match topology {
                Topology::Triangles => wgpu::PrimitiveTopology::TriangleList,
                Topology::Lines => wgpu::PrimitiveTopology::LineList,
            },
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::LessEqual),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A 2D texture of at least 1×1 pixels and its default view: render targets here, offscreen
/// targets in the CLI and tests.
pub fn texture(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> (wgpu::Texture, wgpu::TextureView) {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: width.max(1),
            height: height.max(1),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    (texture, view)
}

fn uniform_group(
    device: &wgpu::Device,
    pipeline: &wgpu::RenderPipeline,
    uniforms: &wgpu::Buffer,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: uniforms.as_entire_binding(),
        }],
    })
}

impl Renderer {
    /// A renderer drawing into targets of `format`; `timestamps` when the device has the
    /// feature.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        timestamps: bool,
    ) -> Self {
        let uniforms = crate::sim::gpu_util::uniform(device, "view", &ViewUniforms::default());
        let obstacle_block = crate::sim::gpu_util::uniform(
            device,
            "obstacles to draw",
            &crate::sim::layout::Obstacles::new(&[]),
        );
        Self {
            format,
            particles: ParticleView::new(device, format),
            environment: Environment::new(device, format, &uniforms, &obstacle_block),
            uniforms,
            obstacle_block,
            drawn_obstacles: Vec::new(),
            fluid: None,
            depth: None,
            timers: timestamps.then(|| {
                [
                    GpuTimer::new(device, queue, &PARTICLE_PASSES, 1),
                    GpuTimer::new(device, queue, &fluid::PASSES, 1),
                ]
            }),
            profiling: false,
            pending_map: None,
            style: Style::default(),
        }
    }

    /// Records per-pass GPU time on frames where no earlier readback is pending.
    pub fn set_profiling(&mut self, on: bool) {
        self.profiling = on && self.timers.is_some();
    }

    /// The latest per-pass timings of the current mode.
    pub fn timings(&mut self) -> Option<PassTimings> {
        let i = self.mode_index();
        self.timers.as_mut()?[i].latest()
    }

    fn mode_index(&self) -> usize {
        match self.style.mode {
            RenderMode::Particles => 0,
            RenderMode::ScreenSpace => 1,
        }
    }

    /// The screen-space renderer, once it has been used.
    pub fn fluid_surface(&self) -> Option<&FluidSurface> {
        self.fluid.as_ref()
    }

    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// The depth target for this size, re-created only when the size changes.
    fn depth_view(&mut self, device: &wgpu::Device, size: (u32, u32)) -> wgpu::TextureView {
        if let Some((view, s)) = &self.depth {
            if *s == size {
                return view.clone();
            }
        }
        let (_, view) = texture(
            device,
            "depth",
            size,
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        self.depth = Some((view.clone(), size));
        view
    }

    /// Records one frame into `target` (`size` pixels) on `encoder`. With profiling on, call
    /// [`Self::after_submit`] once the encoder is submitted.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        size: (u32, u32),
        scene: &Scene<'_>,
    ) {
        let aspect = size.0.max(1) as f32 / size.1.max(1) as f32;
        let screen_space = self.style.mode == RenderMode::ScreenSpace;
        let radius = if screen_space {
            scene.particle_radius * fluid::SPLAT_SCALE
        } else {
            scene.particle_radius
        };
        let u = ViewUniforms::new(
            scene.camera,
            aspect,
            scene.container,
            self.style.colormap,
            radius,
            self.style.speed_range,
            self.format,
        );
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        // Obstacles are static: upload them only when the scene's list changes.
        if self.drawn_obstacles != scene.obstacles {
            queue.write_buffer(
                &self.obstacle_block,
                0,
                bytemuck::bytes_of(&crate::sim::layout::Obstacles::new(scene.obstacles)),
            );
            self.drawn_obstacles = scene.obstacles.to_vec();
        }
        let depth = (!screen_space).then(|| self.depth_view(device, size));
        let mode = self.mode_index();
        let timed = self.profiling && self.timers.as_mut().is_some_and(|t| t[mode].can_record());
        let timer = if timed {
            self.timers.as_ref().map(|t| &t[mode])
        } else {
            None
        };
        if screen_space {
            let fluid = self.fluid.get_or_insert_with(|| {
                FluidSurface::new(device, self.format, &self.obstacle_block)
            });
            fluid.render(
                device,
                queue,
                encoder,
                &FluidFrame {
                    view_uniforms: &u,
                    out_view: &self.uniforms,
                    target,
                    size,
                    positions: scene.positions,
                    count: scene.count,
                    view: scene.camera.view(),
                    projection: scene.camera.projection(aspect),
                },
                &self.style.fluid,
                timer,
            );
        } else if let Some(depth) = depth {
            let group =
                self.particles
                    .bind(device, &self.uniforms, scene.positions, scene.velocities);
            let [r, g, b] = BACKGROUND.map(|c| {
                if self.format.is_srgb() {
                    f64::from(c)
                } else {
                    f64::from(linear_to_srgb(c))
                }
            });
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("particle view"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: timer.map(|t| t.render_writes(0, 0)),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.environment.draw_floor(&mut pass);
            self.environment.draw_obstacles(&mut pass);
            self.particles.draw(&mut pass, &group, scene.count);
            self.environment.draw_edges(&mut pass);
        }
        if timed {
            if let Some(t) = self.timers.as_mut() {
                t[mode].resolve(encoder, 1);
            }
            self.pending_map = Some(mode);
        }
    }

    /// Starts reading back this frame's timestamps; call right after submitting the encoder
    /// that [`Self::render`] recorded into.
    pub fn after_submit(&mut self) {
        if let (Some(mode), Some(t)) = (self.pending_map.take(), self.timers.as_ref()) {
            t[mode].map();
        }
    }
}

fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}
