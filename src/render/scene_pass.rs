//! The scene pass: what surrounds the water (the floor, the obstacles, the tank's edges),
//! drawn once per frame into a linear colour target and a depth target that every render
//! method draws over, refracts and is hidden by. With shadows on, the water's shadow map
//! (`shaders/render/shadow.wgsl`: metres of water along the sun's rays, splatted in the sun's
//! view of the tank, then blurred) is drawn first and timed with it; the floor reads it for
//! the water's shadow and caustics. The map and its pipelines are made on the first frame
//! that asks for them, so a device that never shows shadows never compiles them.

use super::fluid::targets::THICKNESS;
use super::pipeline::{
    begin, draw, filter_group, filter_steps, Cached, Depth, DepthOps, Draw, DrawPipeline, ADD,
};
use super::shaders;
use super::uniforms::ViewUniforms;
use super::{Frame, BACKGROUND, DEPTH_FORMAT};
use crate::gpu::{linear_sampler, texture, uniform, GpuContext, GpuTimer};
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

const SCENE_DEPTH: Depth = Depth::Test(wgpu::CompareFunction::LessEqual);

struct Pipelines {
    floor: DrawPipeline,
    solids: DrawPipeline,
    edges: DrawPipeline,
}

impl Pipelines {
    fn new(device: &wgpu::Device) -> Self {
        let make = |entry| {
            Draw::new(entry, SCENE_FORMAT)
                .depth(SCENE_DEPTH)
                .pipeline(device)
        };
        Self {
            floor: make(shaders::FLOOR_MAIN),
            solids: make(shaders::SOLIDS_MAIN),
            edges: Draw {
                topology: wgpu::PrimitiveTopology::LineList,
                ..Draw::new(shaders::CONTAINER_MAIN, SCENE_FORMAT).depth(SCENE_DEPTH)
            }
            .pipeline(device),
        }
    }
}

struct ShadowPipelines {
    splat: DrawPipeline,
    blur: DrawPipeline,
    /// The floor in the water's shadow.
    floor: DrawPipeline,
}

impl ShadowPipelines {
    fn new(device: &wgpu::Device) -> Self {
        Self {
            splat: Draw {
                blend: Some(ADD),
                ..Draw::new(shaders::SHADOW_MAIN, THICKNESS)
            }
            .pipeline(device),
            blur: Draw::new(shaders::BLUR_THICKNESS_MAIN, THICKNESS).pipeline(device),
            floor: Draw::new(shaders::FLOOR_SHADOWED, SCENE_FORMAT)
                .depth(SCENE_DEPTH)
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
    solids: wgpu::BindGroup,
    edges: wgpu::BindGroup,
    /// Made on the first shadowed frame.
    shadow: Option<Shadow>,
}

/// The water's shadow map and what draws it.
struct Shadow {
    pipelines: Arc<ShadowPipelines>,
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
    /// The shadowed floor's: the scene's view, the map and its sampler.
    floor: wgpu::BindGroup,
}

impl Shadow {
    /// The map and what draws it, reading the scene pass's `view` uniforms.
    fn new(ctx: &GpuContext, view: &wgpu::Buffer) -> Self {
        let device = &ctx.device;
        let pipelines = ctx.shared((), ShadowPipelines::new);
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
        let size = (SHADOW_SIZE, SHADOW_SIZE);
        let (map, map_view) = texture(device, "shadow map", size, THICKNESS, usage);
        let (temp, temp_view) = texture(device, "shadow map temp", size, THICKNESS, usage);
        let steps = filter_steps(device);
        let blur = |step, src| filter_group(device, &pipelines.blur, (step, src), Vec::new());
        let sampler = linear_sampler(device, "shadow map");
        let floor = pipelines.floor.bind(
            device,
            vec![
                ("view", view.as_entire_binding()),
                ("shadow_map", R::TextureView(&map_view)),
                ("shadow_sampler", R::Sampler(&sampler)),
            ],
        );
        Self {
            blur: [blur(&steps[0], &map_view), blur(&steps[1], &temp_view)],
            _steps: steps,
            _map: map,
            map_view,
            _temp: temp,
            temp_view,
            splats: Cached::default(),
            floor,
            pipelines,
        }
    }

    /// Splats `frame`'s water into the map and blurs it, timed as the start of pass 0, with
    /// the scene pass's `view` uniforms.
    fn encode(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        view: &wgpu::Buffer,
        frame: &Frame<'_>,
        timer: Option<&GpuTimer>,
    ) {
        let p = &*self.pipelines;
        let b = frame.particles;
        let groups = self.splats.get(b.positions[0], || {
            [0, 1].map(|c| {
                p.splat
                    .bind_buffers(device, &[("view", view), ("pos", b.positions[c])])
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
        draw(&mut splats, &p.splat, &groups[b.current], 6, frame.count);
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
        Self {
            floor: pipelines.floor.bind_buffers(device, &[("view", &view)]),
            shadow: None,
            solids: pipelines
                .solids
                .bind_buffers(device, &[("view", &view), ("obstacles", &obstacle_block)]),
            edges: pipelines.edges.bind_buffers(device, &[("view", &view)]),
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
        // The scene's own shaders draw no particles: the particle radius here is the shadow
        // splats', the screen-space surface's.
        let linear = ViewUniforms {
            encode_srgb: 0,
            particle_radius: frame.particle_radius * super::SPLAT_SCALE,
            ..*view
        };
        ctx.queue
            .write_buffer(&self.view, 0, bytemuck::bytes_of(&linear));
        let shadow = if view.has_shadow() {
            let view_buffer = &self.view;
            let shadow = self
                .shadow
                .get_or_insert_with(|| Shadow::new(ctx, view_buffer));
            shadow.encode(&ctx.device, encoder, view_buffer, frame, timer);
            Some(&*shadow)
        } else {
            None
        };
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
            timer.and_then(|t| t.render_writes(0, shadow.is_none(), true)),
        );
        match shadow {
            Some(s) => draw(&mut pass, &s.pipelines.floor, &s.floor, 6, 1),
            None => draw(&mut pass, &p.floor, &self.floor, 6, 1),
        }
        // Every obstacle slot is drawn; empty ones emit nothing.
        draw(&mut pass, &p.solids, &self.solids, 36, MAX_OBSTACLES);
        draw(&mut pass, &p.edges, &self.edges, 24, 1);
    }
}
