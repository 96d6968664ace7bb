//! The substep's compute pipelines, built once per device: the shared stages' (predict, the
//! reorder and the neighbour lists, picking, the sorts) and each solver's
//! ([`crate::sim::solvers`]), with the boundary model's table, which is the same on every
//! device; and the bind groups one buffer set needs for each ping-pong parity.

use super::sort::SortPipelines;
use crate::gpu::compute_pipeline;
use crate::sim::boundary::Table;
use crate::sim::params::Solver;
use crate::sim::shaders;
use crate::sim::solvers::{self, group, BoundPasses, Buffers, GpuPasses};
use std::sync::Arc;

pub struct Pipelines {
    pub predict: wgpu::ComputePipeline,
    pub reorder: wgpu::ComputePipeline,
    pub list: wgpu::ComputePipeline,
    pub pick: wgpu::ComputePipeline,
    pub sort: Arc<SortPipelines>,
    /// Each solver's, in [`Solver::ALL`]'s order.
    solvers: Vec<Box<dyn GpuPasses>>,
    /// The boundary model's octant table and adhesion profile (`boundary::Table`).
    pub table: crate::gpu::Buffer,
}

/// One parity's bind groups: the substep that starts from set `c`.
pub struct Groups {
    pub predict: wgpu::BindGroup,
    pub reorder: wgpu::BindGroup,
    pub list: wgpu::BindGroup,
    /// Each solver's, in [`Solver::ALL`]'s order.
    solvers: Vec<Box<dyn BoundPasses>>,
}

impl Groups {
    /// `solver`'s groups.
    pub fn solver(&self, solver: Solver) -> &dyn BoundPasses {
        self.solvers[solvers::index(solver)].as_ref()
    }
}

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let main = |source: crate::gpu::shader::ShaderModuleSource| {
            compute_pipeline(device, &source.create(device), "main")
        };
        Self {
            predict: main(shaders::PREDICT),
            reorder: main(shaders::REORDER),
            list: main(shaders::LIST),
            pick: main(shaders::PICK),
            sort: Arc::new(SortPipelines::new(device)),
            solvers: Solver::ALL
                .iter()
                .map(|s| solvers::kind(*s).pipelines(device))
                .collect(),
            table: crate::gpu::Buffer::init(
                device,
                &wgpu::util::BufferInitDescriptor {
                    label: Some("boundary table"),
                    contents: bytemuck::cast_slice(&Table::get().gpu_words()),
                    usage: wgpu::BufferUsages::STORAGE,
                },
            ),
        }
    }

    /// The groups of the substep that starts from set `c`.
    pub fn bind(&self, device: &wgpu::Device, c: usize, b: &Buffers<'_>) -> Groups {
        let u = b.uniforms;
        let (here, there) = (c, 1 - c);
        Groups {
            predict: group(
                device,
                &self.predict,
                &[
                    (0, u),
                    (1, &b.pos[here]),
                    (2, &b.vel[here]),
                    (3, &b.pos[there]),
                    (4, b.keys),
                    (9, b.obstacles),
                ],
            ),
            reorder: group(
                device,
                &self.reorder,
                &[
                    (0, u),
                    (1, b.order),
                    (2, &b.pos[there]),
                    (3, &b.vel[here]),
                    (4, &b.pos[here]),
                    (5, &b.vel[there]),
                ],
            ),
            list: group(
                device,
                &self.list,
                &[(0, u), (1, b.offsets), (2, &b.pos[here]), (10, b.list)],
            ),
            solvers: self.solvers.iter().map(|s| s.bind(device, c, b)).collect(),
        }
    }
}
