//! What surrounds the fluid: the floor under the tank and the tank's wireframe edges.

use super::{render_pipeline, uniform_group, Topology};
use crate::shaders;

pub struct Environment {
    floor: (wgpu::RenderPipeline, wgpu::BindGroup),
    edges: (wgpu::RenderPipeline, wgpu::BindGroup),
}

impl Environment {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        uniforms: &wgpu::Buffer,
    ) -> Self {
        let build = |source: shaders::ShaderModuleSource, topology| {
            let module = source.create(device);
            let p = render_pipeline(device, &module, format, topology);
            let g = uniform_group(device, &p, uniforms);
            (p, g)
        };
        Self {
            floor: build(shaders::FLOOR, Topology::Triangles),
            edges: build(shaders::CONTAINER, Topology::Lines),
        }
    }

    pub fn draw_floor(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.floor.0);
        pass.set_bind_group(0, &self.floor.1, &[]);
        pass.draw(0..6, 0..1);
    }

    pub fn draw_edges(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.edges.0);
        pass.set_bind_group(0, &self.edges.1, &[]);
        pass.draw(0..24, 0..1);
    }
}
