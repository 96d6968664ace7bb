//! The particle view: every particle as a lit sphere impostor coloured by speed, drawn
//! instanced straight from the solver's position and velocity buffers over the scene.

use super::method::{Method, MethodFrame, RenderMethod};
use super::pipeline::{begin, draw, Cached, Depth, DepthOps, Draw, DrawPipeline};
use super::uniforms::ViewUniforms;
use super::{shaders, Style};
use crate::gpu::{uniform, GpuContext};
use std::sync::Arc;
use wgpu::BindingResource as R;

pub const METHOD: Method = Method {
    name: "particles",
    passes: &["particles"],
    unsupported: super::method::runs_anywhere,
    create: |ctx, format| Box::new(ParticleView::new(ctx, format)),
};

struct Pipelines {
    /// Copies the scene into the output, encoding it for the output's format.
    composite: DrawPipeline,
    spheres: DrawPipeline,
}

impl Pipelines {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        Self {
            composite: Draw::new(shaders::COMPOSITE_MAIN, format)
                .depth(Depth::Ignore)
                .pipeline(device),
            spheres: Draw::new(shaders::PARTICLES_MAIN, format)
                .depth(Depth::Test(wgpu::CompareFunction::LessEqual))
                .pipeline(device),
        }
    }
}

pub struct ParticleView {
    pipelines: Arc<Pipelines>,
    view: crate::gpu::Buffer,
    /// Over the scene colour target, re-made when a resize replaces it.
    composite: Cached<wgpu::TextureView, wgpu::BindGroup>,
    /// Over each of the solver's two buffer sets, re-made when it allocates new ones.
    spheres: Cached<wgpu::Buffer, [wgpu::BindGroup; 2]>,
}

impl ParticleView {
    pub fn new(ctx: &GpuContext, format: wgpu::TextureFormat) -> Self {
        Self {
            pipelines: ctx.shared(format, |d| Pipelines::new(d, format)),
            view: uniform(&ctx.device, "particle view", &ViewUniforms::default()),
            composite: Cached::default(),
            spheres: Cached::default(),
        }
    }
}

impl RenderMethod for ParticleView {
    fn resize(&mut self, _: &GpuContext, _: (u32, u32), _: &Style) {}

    fn encode(&mut self, f: &mut MethodFrame<'_>) {
        let device = &f.ctx.device;
        f.ctx
            .queue
            .write_buffer(&self.view, 0, bytemuck::bytes_of(&f.view));
        let p = &self.pipelines;
        let view = &self.view;
        let scene = &f.scene.colour_view;
        let composite = self.composite.get(scene, || {
            p.composite.bind(
                device,
                vec![
                    ("view", view.as_entire_binding()),
                    ("scene_colour", R::TextureView(scene)),
                ],
            )
        });
        let b = f.frame.particles;
        let spheres = &self.spheres.get(b.positions[0], || {
            [0, 1].map(|c| {
                let named = [
                    ("view", &**view),
                    ("pos", b.positions[c]),
                    ("vel", b.velocities[c]),
                ];
                p.spheres.bind_buffers(device, &named)
            })
        })[b.current];
        let timestamps = f.stamps.writes(0, true, true);
        let mut pass = begin(
            f.encoder,
            "particles",
            f.target,
            wgpu::Color::BLACK,
            Some(DepthOps::Load(&f.scene.depth_view)),
            timestamps,
        );
        draw(&mut pass, &p.composite, composite, 3, 1);
        draw(&mut pass, &p.spheres, spheres, 6, f.frame.count);
    }
}
