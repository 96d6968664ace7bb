//! The solver's compute pipelines, built once per device and shared by every solver on it,
//! and the bind groups one buffer set needs for each ping-pong parity.

use super::sort::{GpuSort, SortPipelines};
use crate::gpu::{bind_group, buffers, compute_pipeline};
use crate::sim::shaders;
use std::sync::Arc;

pub struct Pipelines {
    pub predict: wgpu::ComputePipeline,
    pub reorder: wgpu::ComputePipeline,
    pub density: wgpu::ComputePipeline,
    pub pressure: wgpu::ComputePipeline,
    pub integrate: wgpu::ComputePipeline,
    pub pick: wgpu::ComputePipeline,
    pub sort: Arc<SortPipelines>,
}

/// One parity's bind groups: the substep that starts from set `c`.
pub struct Groups {
    pub predict: wgpu::BindGroup,
    pub reorder: wgpu::BindGroup,
    pub density: wgpu::BindGroup,
    pub pressure: wgpu::BindGroup,
    pub integrate: wgpu::BindGroup,
}

/// Everything the passes bind.
pub struct Buffers<'a> {
    pub uniforms: &'a wgpu::Buffer,
    pub obstacles: &'a wgpu::Buffer,
    pub pos: &'a [wgpu::Buffer; 2],
    pub vel: &'a [wgpu::Buffer; 2],
    pub density: &'a wgpu::Buffer,
    pub recovered: &'a wgpu::Buffer,
    pub sort: &'a GpuSort,
}

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let main = |source: crate::gpu::shader::ShaderModuleSource| {
            compute_pipeline(device, &source.create(device), "main")
        };
        Self {
            predict: main(shaders::PREDICT),
            reorder: main(shaders::REORDER),
            density: main(shaders::DENSITY),
            pressure: main(shaders::PRESSURE),
            integrate: main(shaders::INTEGRATE),
            pick: main(shaders::PICK),
            sort: Arc::new(SortPipelines::new(device)),
        }
    }

    /// The groups of the substep that starts from set `c`.
    pub fn bind(&self, device: &wgpu::Device, c: usize, b: &Buffers<'_>) -> Groups {
        let bind = |p: &wgpu::ComputePipeline, list: &[(u32, &wgpu::Buffer)]| {
            bind_group(device, &p.get_bind_group_layout(0), &buffers(list))
        };
        let (u, s) = (b.uniforms, b.sort);
        let (here, there) = (c, 1 - c);
        Groups {
            predict: bind(
                &self.predict,
                &[
                    (0, u),
                    (1, &b.pos[here]),
                    (2, &b.vel[here]),
                    (3, &b.pos[there]),
                    (4, &s.keys),
                ],
            ),
            reorder: bind(
                &self.reorder,
                &[
                    (0, u),
                    (1, &s.order),
                    (2, &b.pos[there]),
                    (3, &b.vel[here]),
                    (4, &b.pos[here]),
                    (5, &b.vel[there]),
                ],
            ),
            density: bind(
                &self.density,
                &[(0, u), (1, &s.offsets), (2, &b.pos[here]), (3, b.density)],
            ),
            pressure: bind(
                &self.pressure,
                &[
                    (0, u),
                    (1, &s.offsets),
                    (2, &b.pos[here]),
                    (3, b.density),
                    (4, &b.vel[there]),
                    (5, &b.vel[here]),
                ],
            ),
            integrate: bind(
                &self.integrate,
                &[
                    (0, u),
                    (1, &s.offsets),
                    (2, &b.pos[here]),
                    (3, b.density),
                    (4, &b.vel[here]),
                    (5, &b.vel[there]),
                    (6, &b.pos[there]),
                    (7, b.recovered),
                    (8, b.obstacles),
                ],
            ),
        }
    }
}
