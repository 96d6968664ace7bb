//! The particle view: every particle as a lit sphere impostor coloured by speed, drawn
//! instanced straight from the solver's position and velocity buffers.

use super::{render_pipeline, Topology};
use crate::shaders;

pub struct ParticleView {
    pipeline: wgpu::RenderPipeline,
}

impl ParticleView {
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let module = shaders::PARTICLES.create(device);
        Self {
            pipeline: render_pipeline(device, &module, format, Topology::Triangles),
        }
    }

    /// Binds this frame's buffers: the solver swaps between two sets each substep, so the
    /// group is made per frame (a handful of bytes, no particle data).
    pub fn bind(
        &self,
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        positions: &wgpu::Buffer,
        velocities: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("particles"),
            layout: &self.pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: positions.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: velocities.as_entire_binding(),
                },
            ],
        })
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, group: &wgpu::BindGroup, count: u32) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..6, 0..count);
    }
}
