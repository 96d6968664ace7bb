//! Screen-space fluid rendering: the water as one continuous, refracting surface, in the
//! passes the seed picks for phones. Each pass is one WGSL module under
//! `shaders/render/fluid/` and one timed render pass:
//!
//! | pass        | reads                              | writes |
//! |-------------|------------------------------------|--------|
//! | scene       | —                                  | scene colour (floor, tank) + scene depth |
//! | fluid depth | particle positions                 | raw view distance (nearest surface), splat depth |
//! | thickness   | particle positions; thickness      | thickness (additive chords), blurred x then y |
//! | smoothing   | raw, then smoothed                 | smoothed view distance (filter x then y, per iteration) |
//! | normals     | smoothed                           | view-space normals |
//! | shade       | scene, smoothed, normals, thickness, raw | the colour target |

pub mod style;
pub mod targets;

use super::environment::Environment;
use super::uniforms::{FilterStep, FluidUniforms};
use crate::shaders;
use crate::sim::timing::GpuTimer;
use glam::Mat4;
use style::{DebugView, Filter, FluidStyle};
use targets::Targets;

/// Drawn radius of a fluid splat relative to the particle view's sphere: a little larger,
/// so neighbouring spheres always overlap into one surface.
pub const SPLAT_SCALE: f32 = 1.2;
/// Largest pixel radius of the depth filters (taps per side).
pub const MAX_FILTER_PX: f32 = 24.0;
/// Depth range the filters treat as one surface, in splat radii.
const DEPTH_RANGE: f32 = 2.5;
/// Refraction offset per metre of thickness, UV units.
const REFRACTION: f32 = 0.15;

/// Timed passes, in order.
pub const PASSES: [&str; 6] = [
    "scene",
    "fluid depth",
    "thickness",
    "smoothing",
    "normals",
    "shade",
];

struct Pipelines {
    depth: wgpu::RenderPipeline,
    thickness: wgpu::RenderPipeline,
    bilateral: wgpu::RenderPipeline,
    narrow_range: wgpu::RenderPipeline,
    blur: wgpu::RenderPipeline,
    normals: wgpu::RenderPipeline,
    shade: wgpu::RenderPipeline,
}

/// Bind groups over one set of targets.
struct Groups {
    depth: wgpu::BindGroup,
    thickness: wgpu::BindGroup,
    /// Smoothing: raw → temp (x), temp → smoothed (y), smoothed → temp (x), per filter.
    smooth: [[wgpu::BindGroup; 3]; 2],
    /// Thickness blur: thickness → temp (x), temp → thickness (y).
    blur: [wgpu::BindGroup; 2],
    normals: wgpu::BindGroup,
    shade: wgpu::BindGroup,
}

pub struct FluidSurface {
    pipelines: Pipelines,
    environment: Environment,
    /// View uniforms for the linear offscreen passes (never sRGB-encoded).
    linear_view: wgpu::Buffer,
    uniforms: wgpu::Buffer,
    steps: [wgpu::Buffer; 2],
    sampler: wgpu::Sampler,
    targets: Option<(Targets, Groups)>,
    /// Positions buffer the splat groups were made for.
    bound_positions: Option<wgpu::Buffer>,
}

enum Blend {
    Replace,
    Add,
}

fn pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    vertex: &str,
    fragment: &str,
    format: wgpu::TextureFormat,
    blend: Blend,
    depth: bool,
) -> wgpu::RenderPipeline {
    let blend = match blend {
        Blend::Replace => None,
        Blend::Add => Some(wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        }),
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(fragment),
        layout: None,
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vertex),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: depth.then(|| wgpu::DepthStencilState {
            format: super::DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn group(
    device: &wgpu::Device,
    pipeline: &wgpu::RenderPipeline,
    entries: &[(u32, wgpu::BindingResource<'_>)],
) -> wgpu::BindGroup {
    let entries: Vec<_> = entries
        .iter()
        .map(|(binding, resource)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: resource.clone(),
        })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    })
}

/// What one frame of the fluid surface needs beyond the shared [`super::Scene`].
pub struct FluidFrame<'a> {
    pub view_uniforms: &'a super::uniforms::ViewUniforms,
    pub out_view: &'a wgpu::Buffer,
    pub target: &'a wgpu::TextureView,
    pub size: (u32, u32),
    pub positions: &'a wgpu::Buffer,
    pub count: u32,
    pub view: Mat4,
    pub projection: Mat4,
}

impl FluidSurface {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        obstacles: &wgpu::Buffer,
    ) -> Self {
        use targets::{DEPTH, NORMALS, SCENE, THICKNESS};
        let splat = shaders::FLUID_SPLAT.create(device);
        let fullscreen = |source: shaders::ShaderModuleSource, format| {
            let m = source.create(device);
            pipeline(
                device,
                &m,
                "vs_fullscreen",
                "fs_main",
                format,
                Blend::Replace,
                false,
            )
        };
        let pipelines = Pipelines {
            depth: pipeline(
                device,
                &splat,
                "vs_main",
                "fs_depth",
                DEPTH,
                Blend::Replace,
                true,
            ),
            thickness: pipeline(
                device,
                &splat,
                "vs_main",
                "fs_thickness",
                THICKNESS,
                Blend::Add,
                false,
            ),
            bilateral: fullscreen(shaders::SMOOTH_BILATERAL, DEPTH),
            narrow_range: fullscreen(shaders::SMOOTH_NARROW_RANGE, DEPTH),
            blur: fullscreen(shaders::BLUR_THICKNESS, THICKNESS),
            normals: fullscreen(shaders::FLUID_NORMALS, NORMALS),
            shade: fullscreen(shaders::FLUID_SHADE, format),
        };
        let linear_view = crate::sim::gpu_util::uniform(
            device,
            "linear view",
            &super::uniforms::ViewUniforms::default(),
        );
        let step = |dir: [i32; 2]| {
            crate::sim::gpu_util::uniform(
                device,
                "filter step",
                &FilterStep {
                    dir,
                    ..FilterStep::default()
                },
            )
        };
        Self {
            environment: Environment::new(device, SCENE, &linear_view, obstacles),
            pipelines,
            linear_view,
            uniforms: crate::sim::gpu_util::uniform(device, "fluid", &FluidUniforms::default()),
            steps: [step([1, 0]), step([0, 1])],
            sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("linear clamp"),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                ..Default::default()
            }),
            targets: None,
            bound_positions: None,
        }
    }

    /// The current targets, for tests that read intermediates back.
    pub fn targets(&self) -> Option<&Targets> {
        self.targets.as_ref().map(|(t, _)| t)
    }

    fn groups(
        &self,
        device: &wgpu::Device,
        t: &Targets,
        positions: &wgpu::Buffer,
        out_view: &wgpu::Buffer,
    ) -> Groups {
        use wgpu::BindingResource as R;
        let p = &self.pipelines;
        let linear = self.linear_view.as_entire_binding();
        let fluid = self.uniforms.as_entire_binding();
        let [sx, sy] = &self.steps;
        let smooth = |pl: &wgpu::RenderPipeline| {
            let pass = |step: &wgpu::Buffer, src: &wgpu::TextureView| {
                group(
                    device,
                    pl,
                    &[
                        (1, fluid.clone()),
                        (2, step.as_entire_binding()),
                        (3, R::TextureView(src)),
                    ],
                )
            };
            [
                pass(sx, &t.raw.view),
                pass(sy, &t.temp.view),
                pass(sx, &t.smoothed.view),
            ]
        };
        let blur = |step: &wgpu::Buffer, src: &wgpu::TextureView| {
            group(
                device,
                &p.blur,
                &[(2, step.as_entire_binding()), (3, R::TextureView(src))],
            )
        };
        Groups {
            depth: group(
                device,
                &p.depth,
                &[(0, linear.clone()), (2, positions.as_entire_binding())],
            ),
            thickness: group(
                device,
                &p.thickness,
                &[
                    (0, linear.clone()),
                    (1, fluid.clone()),
                    (2, positions.as_entire_binding()),
                ],
            ),
            smooth: [smooth(&p.bilateral), smooth(&p.narrow_range)],
            blur: [
                blur(sx, &t.thickness.view),
                blur(sy, &t.thickness_temp.view),
            ],
            normals: group(
                device,
                &p.normals,
                &[
                    (0, linear.clone()),
                    (1, fluid.clone()),
                    (3, R::TextureView(&t.smoothed.view)),
                ],
            ),
            shade: self.shade_group(device, t, out_view),
        }
    }

    fn shade_group(
        &self,
        device: &wgpu::Device,
        t: &Targets,
        out_view: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        use wgpu::BindingResource as R;
        group(
            device,
            &self.pipelines.shade,
            &[
                (0, out_view.as_entire_binding()),
                (1, self.uniforms.as_entire_binding()),
                (3, R::TextureView(&t.scene.view)),
                (4, R::TextureView(&t.smoothed.view)),
                (5, R::TextureView(&t.normals.view)),
                (6, R::TextureView(&t.thickness.view)),
                (7, R::TextureView(&t.raw.view)),
                (8, R::Sampler(&self.sampler)),
                (9, R::TextureView(&t.scene_depth)),
            ],
        )
    }

    /// Records the whole chain into `encoder`, timing each pass when `timer` is given.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        frame: &FluidFrame<'_>,
        style: &FluidStyle,
        timer: Option<&GpuTimer>,
    ) {
        let fits = self
            .targets
            .as_ref()
            .is_some_and(|(t, _)| t.fit(frame.size, style.thickness_scale));
        let same_buffer = self.bound_positions.as_ref() == Some(frame.positions);
        if !fits || !same_buffer {
            let targets = match self.targets.take() {
                Some((t, _)) if fits => t,
                _ => Targets::new(device, frame.size, style.thickness_scale),
            };
            let groups = self.groups(device, &targets, frame.positions, frame.out_view);
            self.targets = Some((targets, groups));
            self.bound_positions = Some(frame.positions.clone());
        }
        let (t, g) = self.targets.as_ref().expect("targets were just made");

        let mut linear = *frame.view_uniforms;
        linear.encode_srgb = 0;
        queue.write_buffer(&self.linear_view, 0, bytemuck::bytes_of(&linear));
        let (w, h) = (t.size.0 as f32, t.size.1 as f32);
        let (tw, th) = (t.thickness_size.0 as f32, t.thickness_size.1 as f32);
        let complement = style
            .water_colour
            .map(|c| style.absorption * (1.0 - c).max(0.05));
        let smoothing = style.filter_iterations > 0;
        let u = FluidUniforms {
            inv_view: frame.view.inverse().to_cols_array_2d(),
            water_colour: [
                style.water_colour[0],
                style.water_colour[1],
                style.water_colour[2],
                1.0,
            ],
            absorption: [complement[0], complement[1], complement[2], 0.0],
            size: [w, h, 1.0 / w, 1.0 / h],
            thickness_size: [tw, th, 1.0 / tw, 1.0 / th],
            filter_radius: if smoothing {
                style.filter_radius * frame.view_uniforms.particle_radius
            } else {
                0.0
            },
            depth_range: DEPTH_RANGE * frame.view_uniforms.particle_radius,
            focal_px: frame.projection.y_axis.y * h * 0.5,
            max_filter_px: MAX_FILTER_PX,
            debug_view: match style.debug {
                DebugView::None => 0,
                DebugView::Depth => 1,
                DebugView::SmoothedDepth => 2,
                DebugView::Normals => 3,
                DebugView::Thickness => 4,
            },
            refraction: REFRACTION,
            thickness_gain: 1.0,
            _pad0: 0,
        };
        queue.write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&u));

        let time = |pass: usize, begin: bool, end: bool| {
            timer.filter(|_| begin || end).map(|tm| {
                let mut w = tm.render_writes(0, pass);
                if !begin {
                    w.beginning_of_pass_write_index = None;
                }
                if !end {
                    w.end_of_pass_write_index = None;
                }
                w
            })
        };
        let [r, gr, b] = super::BACKGROUND.map(f64::from);
        let background = wgpu::Color {
            r,
            g: gr,
            b,
            a: 1.0,
        };
        let zero = wgpu::Color::TRANSPARENT;
        let pass = |encoder: &mut wgpu::CommandEncoder,
                    label: &str,
                    target: &wgpu::TextureView,
                    clear: wgpu::Color,
                    depth_view: Option<&wgpu::TextureView>,
                    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
                    draw: &mut dyn FnMut(&mut wgpu::RenderPass<'_>)| {
            let mut rp = begin(encoder, label, target, clear, depth_view, timestamps);
            draw(&mut rp);
        };
        let fullscreen =
            |rp: &mut wgpu::RenderPass<'_>, pl: &wgpu::RenderPipeline, bg: &wgpu::BindGroup| {
                rp.set_pipeline(pl);
                rp.set_bind_group(0, bg, &[]);
                rp.draw(0..3, 0..1);
            };
        let p = &self.pipelines;
        let env = &self.environment;

        pass(
            encoder,
            "scene",
            &t.scene.view,
            background,
            Some(&t.scene_depth),
            time(0, true, true),
            &mut |rp| {
                env.draw_floor(rp);
                env.draw_obstacles(rp);
                env.draw_edges(rp);
            },
        );
        let splat =
            |rp: &mut wgpu::RenderPass<'_>, pl: &wgpu::RenderPipeline, bg: &wgpu::BindGroup| {
                rp.set_pipeline(pl);
                rp.set_bind_group(0, bg, &[]);
                rp.draw(0..6, 0..frame.count);
            };
        pass(
            encoder,
            "fluid depth",
            &t.raw.view,
            zero,
            Some(&t.splat_depth),
            time(1, true, true),
            &mut |rp| splat(rp, &p.depth, &g.depth),
        );
        pass(
            encoder,
            "thickness",
            &t.thickness.view,
            zero,
            None,
            time(2, true, false),
            &mut |rp| splat(rp, &p.thickness, &g.thickness),
        );
        pass(
            encoder,
            "thickness blur x",
            &t.thickness_temp.view,
            zero,
            None,
            None,
            &mut |rp| fullscreen(rp, &p.blur, &g.blur[0]),
        );
        pass(
            encoder,
            "thickness blur y",
            &t.thickness.view,
            zero,
            None,
            time(2, false, true),
            &mut |rp| fullscreen(rp, &p.blur, &g.blur[1]),
        );
        let (filter, groups) = match style.filter {
            Filter::Bilateral => (&p.bilateral, &g.smooth[0]),
            Filter::NarrowRange => (&p.narrow_range, &g.smooth[1]),
        };
        let iterations = style.filter_iterations.max(1);
        for i in 0..iterations {
            let first = i == 0;
            let last = i + 1 == iterations;
            let x_group = if first { &groups[0] } else { &groups[2] };
            pass(
                encoder,
                "smoothing x",
                &t.temp.view,
                zero,
                None,
                time(3, first, false),
                &mut |rp| fullscreen(rp, filter, x_group),
            );
            pass(
                encoder,
                "smoothing y",
                &t.smoothed.view,
                zero,
                None,
                time(3, false, last),
                &mut |rp| fullscreen(rp, filter, &groups[1]),
            );
        }
        pass(
            encoder,
            "normals",
            &t.normals.view,
            zero,
            None,
            time(4, true, true),
            &mut |rp| fullscreen(rp, &p.normals, &g.normals),
        );
        pass(
            encoder,
            "shade",
            frame.target,
            background,
            None,
            time(5, true, true),
            &mut |rp| fullscreen(rp, &p.shade, &g.shade),
        );
    }
}

fn begin<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    target: &wgpu::TextureView,
    clear: wgpu::Color,
    depth: Option<&wgpu::TextureView>,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    // The scene pass's depth is read again by the shade pass; the splats' is not.
    let keep_depth = label == "scene";
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(clear),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: depth.map(|view| wgpu::RenderPassDepthStencilAttachment {
            view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: if keep_depth {
                    wgpu::StoreOp::Store
                } else {
                    wgpu::StoreOp::Discard
                },
            }),
            stencil_ops: None,
        }),
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
