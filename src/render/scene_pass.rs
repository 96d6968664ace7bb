//! The scene pass: what surrounds the water (the floor, the obstacles, the tank's edges),
//! drawn once per frame into a linear colour target and a depth target that every render
//! method draws over, refracts and is hidden by.

use super::pipeline::{begin, draw, Depth, DepthOps, Draw};
use super::shaders;
use super::uniforms::ViewUniforms;
use super::{BACKGROUND, DEPTH_FORMAT};
use crate::gpu::{bind_group, buffers, texture, uniform, GpuContext, GpuTimer};
use crate::sim::constants::MAX_OBSTACLES;
use crate::sim::layout::Obstacles;
use crate::sim::Obstacle;
use std::sync::Arc;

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
    solids: wgpu::RenderPipeline,
    edges: wgpu::RenderPipeline,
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
        let edges = shaders::CONTAINER.create(device);
        Self {
            floor: make(shaders::FLOOR),
            solids: make(shaders::SOLIDS),
            edges: Draw {
                topology: wgpu::PrimitiveTopology::LineList,
                ..Draw::new(&edges, SCENE_FORMAT).depth(depth)
            }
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
        Self {
            floor: group(&pipelines.floor, &[(0, &view)]),
            solids: group(&pipelines.solids, &[(0, &view), (1, &obstacle_block)]),
            edges: group(&pipelines.edges, &[(0, &view)]),
            pipelines,
            view,
            obstacle_block,
            drawn: Vec::new(),
        }
    }

    /// Draws the surroundings into `targets`, timed as pass 0 of `timer`.
    pub fn encode(
        &mut self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        targets: &SceneTargets,
        view: &ViewUniforms,
        obstacles: &[Obstacle],
        timer: Option<&GpuTimer>,
    ) {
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
            timer.and_then(|t| t.render_writes(0, true, true)),
        );
        draw(&mut pass, &p.floor, &self.floor, 6, 1);
        // Every obstacle slot is drawn; empty ones emit nothing.
        draw(&mut pass, &p.solids, &self.solids, 36, MAX_OBSTACLES);
        draw(&mut pass, &p.edges, &self.edges, 24, 1);
    }
}
