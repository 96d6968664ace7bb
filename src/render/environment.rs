//! What surrounds the fluid: the floor under the tank, the obstacles in it, and the tank's
//! wireframe edges.

use super::{render_pipeline, uniform_group, Topology};
use crate::shaders;

pub struct Environment {
    floor: (wgpu::RenderPipeline, wgpu::BindGroup),
    edges: (wgpu::RenderPipeline, wgpu::BindGroup),
    solids: (wgpu::RenderPipeline, wgpu::BindGroup),
}

impl Environment {
    pub fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        uniforms: &wgpu::Buffer,
        obstacles: &wgpu::Buffer,
    ) -> Self {
        let build = |source: shaders::ShaderModuleSource, topology| {
            let module = source.create(device);
            let p = render_pipeline(device, &module, format, topology);
            let g = uniform_group(device, &p, uniforms);
            (p, g)
        };
        let module = shaders::SOLIDS.create(device);
        let solids = render_pipeline(device, &module, format, Topology::Triangles);
        let solids_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("obstacles"),
            layout: &solids.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: obstacles.as_entire_binding(),
                },
            ],
        });
        Self {
            floor: build(shaders::FLOOR, Topology::Triangles),
            edges: build(shaders::CONTAINER, Topology::Lines),
            solids: (solids, solids_group),
        }
    }

    pub fn draw_floor(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.floor.0);
        pass.set_bind_group(0, &self.floor.1, &[]);
        pass.draw(0..6, 0..1);
    }

    /// Every obstacle slot is drawn; empty ones emit nothing.
    pub fn draw_obstacles(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.solids.0);
        pass.set_bind_group(0, &self.solids.1, &[]);
        pass.draw(0..36, 0..crate::sim::constants::MAX_OBSTACLES);
    }

    pub fn draw_edges(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.edges.0);
        pass.set_bind_group(0, &self.edges.1, &[]);
        pass.draw(0..24, 0..1);
    }
}
