//! The substep's compute pipelines, built once per device: the shared stages' (predict, the
//! reorder and the neighbour lists, picking, the sorts) and each solver's
//! ([`crate::sim::solvers`]), with the boundary model's table, which is the same on every
//! device; and the bind groups one buffer set needs for each ping-pong parity. A solver's
//! pipelines and groups are made the first time it steps: compiling them is most of a
//! software adapter's start-up, and a page that never switches solver never needs the
//! other's.

use super::sort::SortPipelines;
use crate::sim::boundary::Table;
use crate::sim::params::Solver;
use crate::sim::shaders::{LIST_MAIN, PICK_MAIN, PREDICT_MAIN, REORDER_MAIN};
use crate::sim::solvers::{self, BoundPasses, Buffers, GpuPasses};
use std::sync::{Arc, OnceLock};

pub struct Pipelines {
    pub predict: wgpu::ComputePipeline,
    pub reorder: wgpu::ComputePipeline,
    pub list: wgpu::ComputePipeline,
    pub pick: wgpu::ComputePipeline,
    pub sort: Arc<SortPipelines>,
    /// Each solver's, in [`Solver::ALL`]'s order, once it has stepped.
    solvers: Vec<OnceLock<Box<dyn GpuPasses>>>,
    /// The boundary model's octant table and adhesion profile (`boundary::Table`).
    pub table: crate::gpu::Buffer,
}

/// One parity's bind groups: the substep that starts from set `c`.
pub struct Groups {
    pub predict: wgpu::BindGroup,
    pub reorder: wgpu::BindGroup,
    pub list: wgpu::BindGroup,
    /// Each solver's, in [`Solver::ALL`]'s order, once it has stepped.
    solvers: Vec<OnceLock<Box<dyn BoundPasses>>>,
}

impl Groups {
    /// `solver`'s groups, made by `bind` the first time.
    pub fn solver(
        &self,
        solver: Solver,
        bind: impl FnOnce() -> Box<dyn BoundPasses>,
    ) -> &dyn BoundPasses {
        self.solvers[solvers::index(solver)]
            .get_or_init(bind)
            .as_ref()
    }
}

fn unmade<T>() -> Vec<OnceLock<T>> {
    Solver::ALL.iter().map(|_| OnceLock::new()).collect()
}

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        Self {
            predict: PREDICT_MAIN.pipeline(device),
            reorder: REORDER_MAIN.pipeline(device),
            list: LIST_MAIN.pipeline(device),
            pick: PICK_MAIN.pipeline(device),
            sort: Arc::new(SortPipelines::new(device)),
            solvers: unmade(),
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

    /// `solver`'s pipelines, compiled the first time.
    pub fn solver(&self, device: &wgpu::Device, solver: Solver) -> &dyn GpuPasses {
        self.solvers[solvers::index(solver)]
            .get_or_init(|| solvers::kind(solver).pipelines(device))
            .as_ref()
    }

    /// The shared stages' groups of the substep that starts from set `c`; each solver's
    /// are made when it first steps ([`Groups::solver`]).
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
            solvers: unmade(),
        }
    }
}
