//! Screen-space fluid rendering: the water as one continuous, refracting surface, in the
//! passes the seed picks for phones. Each pass is one WGSL module under
//! `shaders/render/fluid/` and one timed render pass (after the shared scene pass):
//!
//! | pass        | reads                              | writes |
//! |-------------|------------------------------------|--------|
//! | fluid depth | particle positions (anisotropic: the solver's neighbour lists, then their ellipsoids) | (ellipsoids,) raw view distance (nearest surface), splat depth |
//! | thickness   | particle positions or ellipsoids; thickness | thickness (additive chords), blurred x then y |
//! | smoothing   | raw, then smoothed                 | smoothed view distance (x then y, then y then x, …) |
//! | normals     | smoothed                           | view-space normals |
//! | shade       | scene colour and depth, smoothed, normals, thickness, raw | the output target |
//! | whitewater  | the solver's positions, velocities, neighbour lists and grid; scene depth, smoothed | diffuse particles, their sprites over the output |

pub mod anisotropy;
pub mod targets;
pub mod whitewater;

use super::method::{Method, MethodFrame, RenderMethod};
use super::pipeline::{
    begin, draw, filter_group, filter_steps, Cached, Depth, DepthOps, Draw, DrawPipeline, ADD,
};
use super::shaders;
use super::style::{DebugView, Style};
use super::uniforms::{FluidUniforms, ViewUniforms};
use crate::gpu::shader::DrawEntry;
use crate::gpu::{linear_sampler, uniform, GpuContext};
use anisotropy::Anisotropy;
use std::sync::Arc;
use targets::Targets;
use wgpu::BindingResource as R;
use whitewater::{FluidBuffers, Whitewater};

pub const METHOD: Method = Method {
    name: "screen-space",
    passes: &PASSES,
    unsupported: super::method::runs_anywhere,
    create: |ctx, format| Box::new(FluidSurface::new(ctx, format)),
};

/// Timed passes, in order (after the scene pass).
pub const PASSES: [&str; 6] = [
    "fluid depth",
    "thickness",
    "smoothing",
    "normals",
    "shade",
    "whitewater",
];

/// Largest pixel radius of the depth filters (taps per side).
pub const MAX_FILTER_PX: f32 = 24.0;
/// Depth range the filters treat as one surface, in splat radii.
const DEPTH_RANGE: f32 = 2.5;
/// Refraction offset per metre of thickness, UV units.
const REFRACTION: f32 = 0.15;

/// The depth and thickness splats, each particle its sphere or (anisotropic) its ellipsoid.
struct Splats {
    depth: DrawPipeline,
    thickness: DrawPipeline,
}

impl Splats {
    fn new(device: &wgpu::Device, (depth, thickness): (DrawEntry, DrawEntry)) -> Self {
        let splat = shaders::FLUID_SPLAT.create(device);
        Self {
            depth: Draw::new(depth, targets::DEPTH)
                .of(&splat)
                .depth(Depth::Test(wgpu::CompareFunction::Less))
                .pipeline(device),
            thickness: Draw {
                blend: Some(ADD),
                ..Draw::new(thickness, targets::THICKNESS).of(&splat)
            }
            .pipeline(device),
        }
    }

    const SPHERES: (DrawEntry, DrawEntry) = (shaders::SPLAT_DEPTH, shaders::SPLAT_THICKNESS);
    const ELLIPSOIDS: (DrawEntry, DrawEntry) = (
        shaders::SPLAT_DEPTH_ELLIPSOID,
        shaders::SPLAT_THICKNESS_ELLIPSOID,
    );

    /// Its (depth, thickness) groups over `buffer` as the binding `name`.
    fn groups(
        &self,
        device: &wgpu::Device,
        view: &wgpu::Buffer,
        (name, buffer): (&str, &wgpu::Buffer),
    ) -> (wgpu::BindGroup, wgpu::BindGroup) {
        let named = [("view", view), (name, buffer)];
        (
            self.depth.bind_buffers(device, &named),
            self.thickness.bind_buffers(device, &named),
        )
    }
}

struct Pipelines {
    spheres: Splats,
    /// Per [`super::style::Filter`], in its order.
    smooth: [DrawPipeline; 2],
    blur: DrawPipeline,
    normals: DrawPipeline,
    shade: DrawPipeline,
}

impl Pipelines {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        use targets::{DEPTH, NORMALS, THICKNESS};
        let fullscreen = |entry, format| Draw::new(entry, format).pipeline(device);
        Self {
            spheres: Splats::new(device, Splats::SPHERES),
            smooth: [
                fullscreen(shaders::SMOOTH_BILATERAL_MAIN, DEPTH),
                fullscreen(shaders::SMOOTH_NARROW_RANGE_MAIN, DEPTH),
            ],
            blur: fullscreen(shaders::BLUR_THICKNESS_MAIN, THICKNESS),
            normals: fullscreen(shaders::FLUID_NORMALS_MAIN, NORMALS),
            shade: fullscreen(shaders::FLUID_SHADE_MAIN, format),
        }
    }
}

/// Bind groups over one set of targets and one scene.
struct Groups {
    /// Smoothing, per filter: raw → temp (x), temp → smoothed (y), then for later
    /// iterations, which alternate which direction goes first, smoothed → temp (y),
    /// temp → smoothed (x), smoothed → temp (x).
    smooth: [[wgpu::BindGroup; 5]; 2],
    /// Thickness blur: thickness → temp (x), temp → thickness (y).
    blur: [wgpu::BindGroup; 2],
    normals: wgpu::BindGroup,
    shade: wgpu::BindGroup,
}

pub struct FluidSurface {
    pipelines: Arc<Pipelines>,
    bind: Bindings,
    targets: Option<Targets>,
    /// Over the current targets and the scene's, re-made when either is replaced.
    groups: Cached<wgpu::TextureView, Groups>,
    /// The splats' (depth, thickness) groups over each of the solver's two position
    /// buffers, re-made when it allocates new ones.
    splats: Cached<wgpu::Buffer, [(wgpu::BindGroup, wgpu::BindGroup); 2]>,
    /// Anisotropic splats: the compute pass, their pipelines and groups over its
    /// ellipsoids, made on the first frame that draws them.
    anisotropy: Option<(Anisotropy, Arc<Splats>)>,
    ellipsoids: Cached<wgpu::Buffer, (wgpu::BindGroup, wgpu::BindGroup)>,
    /// While the style asks for whitewater: the budget it was made for, and it.
    whitewater: Option<(u32, Whitewater)>,
    format: wgpu::TextureFormat,
}

/// The buffers and sampler every frame binds.
struct Bindings {
    /// View uniforms of the linear offscreen passes (never sRGB-encoded), with the splat
    /// radius.
    linear_view: crate::gpu::Buffer,
    /// View uniforms of the shade pass, encoding for the output's format.
    out_view: crate::gpu::Buffer,
    fluid: crate::gpu::Buffer,
    steps: [crate::gpu::Buffer; 2],
    sampler: wgpu::Sampler,
}

impl FluidSurface {
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Self {
        let device = &ctx.device;
        Self {
            pipelines: ctx.shared(format, |d| Pipelines::new(d, format)),
            bind: Bindings {
                linear_view: uniform(device, "fluid view", &ViewUniforms::default()),
                out_view: uniform(device, "shade view", &ViewUniforms::default()),
                fluid: uniform(device, "fluid", &FluidUniforms::default()),
                steps: filter_steps(device),
                sampler: linear_sampler(device, "linear clamp"),
            },
            targets: None,
            groups: Cached::default(),
            splats: Cached::default(),
            anisotropy: None,
            ellipsoids: Cached::default(),
            whitewater: None,
            format,
        }
    }
}

impl Bindings {
    fn groups(
        &self,
        device: &wgpu::Device,
        p: &Pipelines,
        t: &Targets,
        scene: &super::scene_pass::SceneTargets,
    ) -> Groups {
        let linear = self.linear_view.as_entire_binding();
        let fluid = self.fluid.as_entire_binding();
        let [sx, sy] = &self.steps;
        let pass = |pl: &DrawPipeline, step: &wgpu::Buffer, src: &wgpu::TextureView| {
            filter_group(device, pl, (step, src), vec![("fluid", fluid.clone())])
        };
        let smooth = |pl| {
            [
                pass(pl, sx, &t.raw.view),
                pass(pl, sy, &t.temp.view),
                pass(pl, sy, &t.smoothed.view),
                pass(pl, sx, &t.temp.view),
                pass(pl, sx, &t.smoothed.view),
            ]
        };
        let blur = |step, src| filter_group(device, &p.blur, (step, src), Vec::new());
        Groups {
            smooth: [smooth(&p.smooth[0]), smooth(&p.smooth[1])],
            blur: [
                blur(sx, &t.thickness.view),
                blur(sy, &t.thickness_temp.view),
            ],
            normals: p.normals.bind(
                device,
                vec![
                    ("view", linear),
                    ("fluid", fluid.clone()),
                    ("depth", R::TextureView(&t.smoothed.view)),
                ],
            ),
            shade: p.shade.bind(
                device,
                vec![
                    ("view", self.out_view.as_entire_binding()),
                    ("fluid", fluid),
                    ("scene_colour", R::TextureView(&scene.colour_view)),
                    ("smoothed", R::TextureView(&t.smoothed.view)),
                    ("normals", R::TextureView(&t.normals.view)),
                    ("thickness", R::TextureView(&t.thickness.view)),
                    ("raw_depth", R::TextureView(&t.raw.view)),
                    ("linear_clamp", R::Sampler(&self.sampler)),
                    ("scene_depth", R::TextureView(&scene.depth_view)),
                ],
            ),
        }
    }
}

/// The material's uniforms for a surface drawn at the output's size: what every surface
/// method shares with the screen-space one.
pub fn material_uniforms(f: &MethodFrame<'_>) -> FluidUniforms {
    let style = &f.style.fluid;
    let (w, h) = (f.size.0.max(1) as f32, f.size.1.max(1) as f32);
    let complement = super::uniforms::absorption(style.water_colour, style.absorption);
    let [r, g, b] = style.water_colour;
    FluidUniforms {
        inv_view: glam::Mat4::from_cols_array_2d(&f.view.view)
            .inverse()
            .to_cols_array_2d(),
        water_colour: [r, g, b, 1.0],
        absorption: [complement[0], complement[1], complement[2], 0.0],
        size: [w, h, 1.0 / w, 1.0 / h],
        debug_view: match style.debug {
            DebugView::None => 0,
            DebugView::Depth => 1,
            DebugView::SmoothedDepth => 2,
            DebugView::Normals => 3,
            DebugView::Thickness => 4,
        },
        refraction: REFRACTION,
        ..FluidUniforms::default()
    }
}

fn fluid_uniforms(f: &MethodFrame<'_>, t: &Targets, splat_radius: f32) -> FluidUniforms {
    let style = &f.style.fluid;
    let (w, h) = (t.size.0 as f32, t.size.1 as f32);
    let (tw, th) = (t.thickness_size.0 as f32, t.thickness_size.1 as f32);
    let projection = glam::Mat4::from_cols_array_2d(&f.view.proj);
    FluidUniforms {
        size: [w, h, 1.0 / w, 1.0 / h],
        thickness_size: [tw, th, 1.0 / tw, 1.0 / th],
        filter_radius: if style.filter_iterations > 0 {
            style.filter_radius * splat_radius
        } else {
            0.0
        },
        depth_range: DEPTH_RANGE * splat_radius,
        focal_px: projection.y_axis.y * h * 0.5,
        max_filter_px: MAX_FILTER_PX,
        ..material_uniforms(f)
    }
}

impl RenderMethod for FluidSurface {
    fn resize(&mut self, ctx: &GpuContext, size: (u32, u32), style: &Style) {
        let scale = style.fluid.thickness.scale();
        if self.targets.as_ref().is_none_or(|t| !t.fit(size, scale)) {
            self.targets = Some(Targets::new(&ctx.device, size, scale));
            self.groups.clear();
        }
    }

    fn encode(&mut self, f: &mut MethodFrame<'_>) {
        let (queue, device) = (&f.ctx.queue, &f.ctx.device);
        let Some(t) = self.targets.as_ref() else {
            return;
        };
        let (p, bind) = (&self.pipelines, &self.bind);
        let scene = f.scene;
        let g = self
            .groups
            .get(&scene.colour_view, || bind.groups(device, p, t, scene));
        let b = f.frame.particles;
        let count = f.frame.count;
        // Ellipsoids where the style asks for them and the solver listed the neighbours.
        let shapes = match b.neighbours {
            Some(n) if f.style.fluid.anisotropic && count > 0 => {
                let (anisotropy, _) = self.anisotropy.get_or_insert_with(|| {
                    let splats = f.ctx.shared("fluid ellipsoid splats", |d| {
                        Splats::new(d, Splats::ELLIPSOIDS)
                    });
                    (Anisotropy::new(f.ctx), splats)
                });
                // The compute pass opens the timed "fluid depth" pass.
                let stamps = f.stamps.compute_begins(0);
                anisotropy
                    .encode(
                        f.ctx,
                        (f.encoder, stamps),
                        n,
                        (b.positions, b.current),
                        count,
                    )
                    .cloned()
            }
            _ => None,
        };
        let (splats, (depth_group, thickness_group)) = match (&shapes, &self.anisotropy) {
            (Some(shapes), Some((_, splats))) => (
                &**splats,
                self.ellipsoids.get(shapes, || {
                    splats.groups(device, &bind.linear_view, ("shapes", shapes))
                }),
            ),
            _ => (
                &p.spheres,
                &self.splats.get(b.positions[0], || {
                    [0, 1].map(|c| {
                        p.spheres
                            .groups(device, &bind.linear_view, ("pos", b.positions[c]))
                    })
                })[b.current],
            ),
        };
        let splat_radius = f.frame.particle_radius * super::SPLAT_SCALE;
        let linear = ViewUniforms {
            encode_srgb: 0,
            particle_radius: splat_radius,
            ..f.view
        };
        queue.write_buffer(&bind.linear_view, 0, bytemuck::bytes_of(&linear));
        let out = ViewUniforms {
            particle_radius: splat_radius,
            ..f.view
        };
        queue.write_buffer(&bind.out_view, 0, bytemuck::bytes_of(&out));
        let u = fluid_uniforms(f, t, splat_radius);
        queue.write_buffer(&bind.fluid, 0, bytemuck::bytes_of(&u));

        let zero = wgpu::Color::TRANSPARENT;
        let [red, green, blue] = super::BACKGROUND.map(f64::from);
        let background = wgpu::Color {
            r: red,
            g: green,
            b: blue,
            a: 1.0,
        };

        // One render pass: (label, target, clear colour, depth), the timed pass it begins
        // and/or ends, and what it draws.
        let (stamps, output) = (f.stamps, f.target);
        let encoder = &mut *f.encoder;
        let mut pass = |(label, target, clear, depth): (
            &str,
            &wgpu::TextureView,
            wgpu::Color,
            Option<DepthOps<'_>>,
        ),
                        (index, first, last): (usize, bool, bool),
                        (pipeline, group, vertices, instances): (
            &DrawPipeline,
            &wgpu::BindGroup,
            u32,
            u32,
        )| {
            let timestamps = stamps.writes(index, first, last);
            let mut rp = begin(encoder, label, target, clear, depth, timestamps);
            draw(&mut rp, pipeline, group, vertices, instances);
        };
        pass(
            (
                "fluid depth",
                &t.raw.view,
                zero,
                Some(DepthOps::Clear(&t.splat_depth.view, false)),
            ),
            (0, shapes.is_none(), true),
            (&splats.depth, depth_group, 6, count),
        );
        pass(
            ("thickness", &t.thickness.view, zero, None),
            (1, true, false),
            (&splats.thickness, thickness_group, 6, count),
        );
        pass(
            ("thickness blur x", &t.thickness_temp.view, zero, None),
            (1, false, false),
            (&p.blur, &g.blur[0], 3, 1),
        );
        pass(
            ("thickness blur y", &t.thickness.view, zero, None),
            (1, false, true),
            (&p.blur, &g.blur[1], 3, 1),
        );
        let filter = f.style.fluid.filter as usize;
        let (smooth, groups) = (&p.smooth[filter], &g.smooth[filter]);
        let iterations = f.style.fluid.filter_iterations.max(1);
        for i in 0..iterations {
            let (first, last) = (i == 0, i + 1 == iterations);
            // Alternating which direction goes first keeps either from leaving streaks.
            let (a, b) = match (first, i % 2) {
                (true, _) => (0, 1),
                (false, 1) => (2, 3),
                (false, _) => (4, 1),
            };
            pass(
                ("smoothing", &t.temp.view, zero, None),
                (2, first, false),
                (smooth, &groups[a], 3, 1),
            );
            pass(
                ("smoothing", &t.smoothed.view, zero, None),
                (2, false, last),
                (smooth, &groups[b], 3, 1),
            );
        }
        pass(
            ("normals", &t.normals.view, zero, None),
            (3, true, true),
            (&p.normals, &g.normals, 3, 1),
        );
        pass(
            ("shade", output, background, None),
            (4, true, true),
            (&p.shade, &g.shade, 3, 1),
        );
        let budget = f.style.fluid.whitewater_budget;
        let Some(n) = b
            .neighbours
            .filter(|_| f.style.fluid.whitewater && count > 0)
        else {
            self.whitewater = None;
            // An empty pass keeps the timed pass's stamps written.
            drop(f.encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("whitewater"),
                timestamp_writes: stamps.compute(5),
            }));
            return;
        };
        let whitewater = match &mut self.whitewater {
            Some((made, w)) if *made == budget => w,
            slot => {
                &mut slot
                    .insert((budget, Whitewater::new(f.ctx, self.format, budget)))
                    .1
            }
        };
        let fluid = FluidBuffers {
            neighbours: n,
            positions: b.positions,
            velocities: b.velocities,
            current: b.current,
            count,
        };
        whitewater.step(
            f.ctx,
            (f.encoder, stamps.compute_begins(5)),
            &fluid,
            f.frame.time,
        );
        whitewater.draw(
            device,
            f.encoder,
            (output, stamps.writes(5, false, true)),
            &bind.out_view,
            (&t.smoothed.view, &scene.depth_view),
        );
    }

    fn buffers(&self) -> Vec<(&'static str, &wgpu::Buffer)> {
        self.whitewater
            .iter()
            .map(|(_, w)| ("diffuse particles", w.diffuse()))
            .collect()
    }

    fn intermediates(&self) -> Vec<(&'static str, &wgpu::Texture)> {
        self.targets.as_ref().map_or_else(Vec::new, |t| {
            vec![
                ("fluid depth", &*t.raw.texture),
                ("smoothed depth", &*t.smoothed.texture),
                ("normals", &*t.normals.texture),
                ("thickness", &*t.thickness.texture),
            ]
        })
    }
}
