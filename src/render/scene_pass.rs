//! The scene pass: what surrounds the water (the floor, the obstacles, the tank's edges),
//! drawn once per frame into a linear colour target and a depth target that every render
//! method draws over, refracts and is hidden by. With shadows on, the water's shadow map
//! (`shaders/render/shadow.wgsl`: metres of water along the sun's rays, splatted in the sun's
//! view of the tank, then blurred) is drawn first and timed with it; the floor reads it for
//! the water's shadow and caustics.

use super::fluid::targets::THICKNESS;
use super::pipeline::{begin, draw, Cached, Depth, DepthOps, Draw, ADD};
use super::shaders;
use super::uniforms::{FilterStep, ViewUniforms};
use super::{Frame, BACKGROUND, DEPTH_FORMAT};
use crate::gpu::{bind_group, buffers, texture, uniform, GpuContext, GpuTimer};
use crate::sim::constants::MAX_OBSTACLES;
use crate::sim::layout::Obstacles;
use crate::sim::Obstacle;
use std::sync::Arc;
use wgpu::BindingResource as R;

/// Texels across the shadow map, over the sun's view of the tank: at 1.6 m, 6 mm each, about
/// a particle radius at the page's software budget.
pub const SHADOW_SIZE: u32 = 256;

/// Linear colour of the surroundings.
pub const SCENE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// The surroundings as drawn this frame, at the output's size.
pub struct SceneTargets {
    pub size: (u32, u32),
    pub colour: crate::gpu::Texture,
    pub colour_view: wgpu::TextureView,
    pub depth: crate::gpu::Texture,
    pub depth_view: wgpu::TextureView,
}

impl SceneTargets {
    pub fn new(device: &wgpu::Device, size: (u32, u32)) -> Self {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC;
        let (colour, colour_view) = texture(device, "scene colour", size, SCENE_FORMAT, usage);
        let (depth, depth_view) = texture(device, "scene depth", size, DEPTH_FORMAT, usage);
        Self {
            size,
            colour,
            colour_view,
            depth,
            depth_view,
        }
    }
}

struct Pipelines {
    floor: wgpu::RenderPipeline,
    /// The floor in the water's shadow.
    floor_shadowed: wgpu::RenderPipeline,
    solids: wgpu::RenderPipeline,
    edges: wgpu::RenderPipeline,
    shadow: wgpu::RenderPipeline,
    blur: wgpu::RenderPipeline,
}

impl Pipelines {
    fn new(device: &wgpu::Device) -> Self {
        let depth = Depth::Test(wgpu::CompareFunction::LessEqual);
        let make = |source: crate::gpu::shader::ShaderModuleSource| {
            let module = source.create(device);
            Draw::new(&module, SCENE_FORMAT)
                .depth(depth)
                .pipeline(device)
        };
        let floor = shaders::FLOOR.create(device);
        let edges = shaders::CONTAINER.create(device);
        Self {
            floor: Draw::new(&floor, SCENE_FORMAT)
                .depth(depth)
                .pipeline(device),
            floor_shadowed: Draw {
                fragment: "fs_shadowed",
                ..Draw::new(&floor, SCENE_FORMAT).depth(depth)
            }
            .pipeline(device),
            solids: make(shaders::SOLIDS),
            edges: Draw {
                topology: wgpu::PrimitiveTopology::LineList,
                ..Draw::new(&edges, SCENE_FORMAT).depth(depth)
            }
            .pipeline(device),
            shadow: Draw {
                blend: Some(ADD),
                ..Draw::new(&shaders::SHADOW.create(device), THICKNESS)
            }
            .pipeline(device),
            blur: Draw::fullscreen(&shaders::BLUR_THICKNESS.create(device), THICKNESS)
                .pipeline(device),
        }
    }
}

pub struct ScenePass {
    pipelines: Arc<Pipelines>,
    /// Never sRGB-encoded: the scene target is linear.
    view: crate::gpu::Buffer,
    obstacle_block: crate::gpu::Buffer,
    /// What `obstacle_block` holds.
    drawn: Vec<Obstacle>,
    floor: wgpu::BindGroup,
    floor_shadowed: wgpu::BindGroup,
    solids: wgpu::BindGroup,
    edges: wgpu::BindGroup,
    shadow: Shadow,
}

/// The water's shadow map and what draws it.
struct Shadow {
    /// The scene's view uniforms with the fluid's splat radius.
    view: crate::gpu::Buffer,
    /// Splatted, then blurred x into `temp` and y back. The textures are held for their
    /// views.
    _map: crate::gpu::Texture,
    map_view: wgpu::TextureView,
    _temp: crate::gpu::Texture,
    temp_view: wgpu::TextureView,
    /// temp ← map (x), map ← temp (y), and their steps' uniforms.
    blur: [wgpu::BindGroup; 2],
    _steps: [crate::gpu::Buffer; 2],
    /// The splat's group over each of the solver's two position buffers, re-made when it
    /// allocates new ones.
    splats: Cached<wgpu::Buffer, [wgpu::BindGroup; 2]>,
}

impl Shadow {
    fn new(device: &wgpu::Device, p: &Pipelines) -> Self {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
        let size = (SHADOW_SIZE, SHADOW_SIZE);
        let (map, map_view) = texture(device, "shadow map", size, THICKNESS, usage);
        let (temp, temp_view) = texture(device, "shadow map temp", size, THICKNESS, usage);
        let step = |dir: [i32; 2]| {
            uniform(
                device,
                "shadow blur step",
                &FilterStep {
                    dir,
                    ..FilterStep::default()
                },
            )
        };
        let (sx, sy) = (step([1, 0]), step([0, 1]));
        let blur = |step: &wgpu::Buffer, src: &wgpu::TextureView| {
            bind_group(
                device,
                &p.blur.get_bind_group_layout(0),
                &[(2, step.as_entire_binding()), (3, R::TextureView(src))],
            )
        };
        Self {
            view: uniform(device, "shadow view", &ViewUniforms::default()),
            blur: [blur(&sx, &map_view), blur(&sy, &temp_view)],
            _steps: [sx, sy],
            _map: map,
            map_view,
            _temp: temp,
            temp_view,
            splats: Cached::default(),
        }
    }

    /// Splats `frame`'s water into the map and blurs it, timed as the start of pass 0.
    fn encode(
        &mut self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        p: &Pipelines,
        view: &ViewUniforms,
        frame: &Frame<'_>,
        timer: Option<&GpuTimer>,
    ) {
        let splat = ViewUniforms {
            particle_radius: frame.particle_radius * super::fluid::SPLAT_SCALE,
            ..*view
        };
        ctx.queue
            .write_buffer(&self.view, 0, bytemuck::bytes_of(&splat));
        let b = frame.particles;
        let device = &ctx.device;
        let groups = self.splats.get(b.positions[0], || {
            [0, 1].map(|c| {
                bind_group(
                    device,
                    &p.shadow.get_bind_group_layout(0),
                    &buffers(&[(0, &self.view), (2, b.positions[c])]),
                )
            })
        });
        let zero = wgpu::Color::TRANSPARENT;
        let mut splats = begin(
            encoder,
            "shadow map",
            &self.map_view,
            zero,
            None,
            timer.and_then(|t| t.render_writes(0, true, false)),
        );
        draw(&mut splats, &p.shadow, &groups[b.current], 6, frame.count);
        drop(splats);
        let blurs = [
            (&self.temp_view, &self.blur[0]),
            (&self.map_view, &self.blur[1]),
        ];
        for (target, group) in blurs {
            let mut pass = begin(encoder, "shadow blur", target, zero, None, None);
            draw(&mut pass, &p.blur, group, 3, 1);
        }
    }
}

impl ScenePass {
    pub fn new(ctx: &GpuContext) -> Self {
        let device = &ctx.device;
        let pipelines = ctx.shared((), Pipelines::new);
        let view = uniform(device, "scene view", &ViewUniforms::default());
        let obstacle_block = uniform(device, "obstacles to draw", &Obstacles::new(&[]));
        let group = |p: &wgpu::RenderPipeline, list: &[(u32, &wgpu::Buffer)]| {
            bind_group(device, &p.get_bind_group_layout(0), &buffers(list))
        };
        let shadow = Shadow::new(device, &pipelines);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow map"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let floor_shadowed = bind_group(
            device,
            &pipelines.floor_shadowed.get_bind_group_layout(0),
            &[
                (0, view.as_entire_binding()),
                (1, R::TextureView(&shadow.map_view)),
                (2, R::Sampler(&sampler)),
            ],
        );
        Self {
            floor: group(&pipelines.floor, &[(0, &view)]),
            floor_shadowed,
            shadow,
            solids: group(&pipelines.solids, &[(0, &view), (1, &obstacle_block)]),
            edges: group(&pipelines.edges, &[(0, &view)]),
            pipelines,
            view,
            obstacle_block,
            drawn: Vec::new(),
        }
    }

    /// Draws the surroundings of `frame` into `targets`, timed as pass 0 of `timer`, and
    /// first the water's shadow map where `view` asks for it.
    pub fn encode(
        &mut self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        targets: &SceneTargets,
        view: &ViewUniforms,
        frame: &Frame<'_>,
        timer: Option<&GpuTimer>,
    ) {
        let obstacles = frame.obstacles;
        let shadowed = view.has_shadow();
        if shadowed {
            self.shadow
                .encode(ctx, encoder, &self.pipelines, view, frame, timer);
        }
        let linear = ViewUniforms {
            encode_srgb: 0,
            ..*view
        };
        ctx.queue
            .write_buffer(&self.view, 0, bytemuck::bytes_of(&linear));
        // Obstacles are static: upload them only when the list changes.
        if self.drawn != obstacles {
            ctx.queue.write_buffer(
                &self.obstacle_block,
                0,
                bytemuck::bytes_of(&Obstacles::new(obstacles)),
            );
            self.drawn = obstacles.to_vec();
        }
        let [r, g, b] = BACKGROUND.map(f64::from);
        let p = &self.pipelines;
        let mut pass = begin(
            encoder,
            "scene",
            &targets.colour_view,
            wgpu::Color { r, g, b, a: 1.0 },
            Some(DepthOps::Clear(&targets.depth_view, true)),
            timer.and_then(|t| t.render_writes(0, !shadowed, true)),
        );
        if shadowed {
            draw(&mut pass, &p.floor_shadowed, &self.floor_shadowed, 6, 1);
        } else {
            draw(&mut pass, &p.floor, &self.floor, 6, 1);
        }
        // Every obstacle slot is drawn; empty ones emit nothing.
        draw(&mut pass, &p.solids, &self.solids, 36, MAX_OBSTACLES);
        draw(&mut pass, &p.edges, &self.edges, 24, 1);
    }
}
