//! The substep's compute pipelines, built once per device: the shared stages' (predict, the
//! reorder and the neighbour lists, picking, the sorts) and each solver's
//! ([`crate::sim::solvers`]), with the boundary model's table, which is the same on every
//! device; and the bind groups one buffer set needs for each ping-pong parity.

use super::sort::SortPipelines;
use crate::sim::boundary::Table;
use crate::sim::params::Solver;
use crate::sim::shaders::{LIST_MAIN, PICK_MAIN, PREDICT_MAIN, REORDER_MAIN};
use crate::sim::solvers::{self, BoundPasses, Buffers, GpuPasses};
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
        Self {
            predict: PREDICT_MAIN.pipeline(device),
            reorder: REORDER_MAIN.pipeline(device),
            list: LIST_MAIN.pipeline(device),
            pick: PICK_MAIN.pipeline(device),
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
        let (here, there) = (c, 1 - c);
        Groups {
            predict: b.bind(
                device,
                &PREDICT_MAIN,
                &self.predict,
                &[
                    ("pos", &b.pos[here]),
                    ("vel", &b.vel[here]),
                    ("pred_out", &b.pos[there]),
                ],
            ),
            reorder: b.bind(
                device,
                &REORDER_MAIN,
                &self.reorder,
                &[
                    ("pred_in", &b.pos[there]),
                    ("vel_in", &b.vel[here]),
                    ("pred_out", &b.pos[here]),
                    ("vel_out", &b.vel[there]),
                ],
            ),
            list: b.bind(device, &LIST_MAIN, &self.list, &[("pred", &b.pos[here])]),
            solvers: self.solvers.iter().map(|s| s.bind(device, c, b)).collect(),
        }
    }
}
