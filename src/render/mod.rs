//! Rendering: the camera, and one module per way of drawing the fluid and its surroundings.
//! The renderer reads the solver's buffers in place; nothing goes back to the CPU per frame.

pub mod camera;
pub mod colormap;
mod environment;
mod particles;
pub mod uniforms;

use crate::sim::Aabb;
use camera::OrbitCamera;
use colormap::Colormap;
use environment::Environment;
use particles::ParticleView;
use uniforms::ViewUniforms;

/// Linear RGB of the background, also the colour the floor fades into.
pub const BACKGROUND: [f32; 3] = [0.012, 0.016, 0.026];
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// How the fluid looks, as the panel sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    pub colormap: Colormap,
    /// Speed at the top of the colormap, m/s.
    pub speed_range: f32,
}

impl Default for Style {
    fn default() -> Self {
        Self {
            colormap: Colormap::Ocean,
            speed_range: 2.5,
        }
    }
}

/// What one frame draws.
pub struct Scene<'a> {
    pub camera: &'a OrbitCamera,
    pub container: Aabb,
    pub positions: &'a wgpu::Buffer,
    pub velocities: &'a wgpu::Buffer,
    pub count: u32,
    /// Drawn radius of a particle, m.
    pub particle_radius: f32,
}

pub struct Renderer {
    format: wgpu::TextureFormat,
    uniforms: wgpu::Buffer,
    particles: ParticleView,
    environment: Environment,
    depth: Option<(wgpu::TextureView, (u32, u32))>,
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
    /// A renderer drawing into targets of `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let uniforms = crate::sim::gpu_util::uniform(device, "view", &ViewUniforms::default());
        Self {
            format,
            particles: ParticleView::new(device, format),
            environment: Environment::new(device, format, &uniforms),
            uniforms,
            depth: None,
            style: Style::default(),
        }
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
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("depth"),
            size: wgpu::Extent3d {
                width: size.0.max(1),
                height: size.1.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        self.depth = Some((view.clone(), size));
        view
    }

    /// Records one frame into `target` (`size` pixels) on `encoder`.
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
        let u = ViewUniforms::new(
            scene.camera,
            aspect,
            scene.container,
            self.style.colormap,
            scene.particle_radius,
            self.style.speed_range,
            self.format,
        );
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));
        let depth = self.depth_view(device, size);
        let group = self
            .particles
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
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.environment.draw_floor(&mut pass);
        self.particles.draw(&mut pass, &group, scene.count);
        self.environment.draw_edges(&mut pass);
    }
}

fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}
