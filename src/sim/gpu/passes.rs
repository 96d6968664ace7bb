//! The solver's compute pipelines, built once per device and shared by every solver on it,
//! and the bind groups one buffer set needs for each ping-pong parity.
//!
//! PBF's iterations move positions between three buffers: the sorted x*₀ in `pos[c]`
//! (read, never written, so the iterations' cells stay those of the sort), `pos[1−c]` and
//! `scratch`. Iteration k writes [`target`], so the last one always lands in `pos[1−c]`,
//! where a substep leaves its result, and `scratch` is free for the vorticity.

use super::sort::{GpuSort, SortPipelines};
use crate::gpu::{bind_group, buffers, compute_pipeline};
use crate::sim::shaders;
use std::sync::Arc;

pub struct Pipelines {
    pub predict: wgpu::ComputePipeline,
    pub reorder: wgpu::ComputePipeline,
    pub list: wgpu::ComputePipeline,
    pub density: wgpu::ComputePipeline,
    pub pressure: wgpu::ComputePipeline,
    pub integrate: wgpu::ComputePipeline,
    pub lambda: wgpu::ComputePipeline,
    pub correct: wgpu::ComputePipeline,
    pub velocity: wgpu::ComputePipeline,
    pub curl: wgpu::ComputePipeline,
    pub viscosity: wgpu::ComputePipeline,
    pub pick: wgpu::ComputePipeline,
    pub sort: Arc<SortPipelines>,
}

/// One parity's bind groups: the substep that starts from set `c`.
pub struct Groups {
    pub predict: wgpu::BindGroup,
    pub reorder: wgpu::BindGroup,
    pub list: wgpu::BindGroup,
    pub density: wgpu::BindGroup,
    pub pressure: wgpu::BindGroup,
    pub integrate: wgpu::BindGroup,
    pub pbf: PbfGroups,
}

/// Where one PBF iteration reads or writes positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// `pos[c]`: x*₀ as sorted.
    Sorted,
    /// `pos[1−c]`: where the substep's result goes.
    Result,
    Scratch,
}

/// The buffer iteration `k` (1-based) of `iterations` writes: the last one writes
/// [`Slot::Result`], and each reads what the one before wrote ([`Slot::Sorted`] for the
/// first).
pub fn target(k: u32, iterations: u32) -> Slot {
    if (iterations - k).is_multiple_of(2) {
        Slot::Result
    } else {
        Slot::Scratch
    }
}

/// The moves iterations make, `(from, to)`, in the order of [`PbfGroups::correct`].
const MOVES: [(Slot, Slot); 4] = [
    (Slot::Sorted, Slot::Result),
    (Slot::Sorted, Slot::Scratch),
    (Slot::Scratch, Slot::Result),
    (Slot::Result, Slot::Scratch),
];

pub struct PbfGroups {
    /// λ at the positions in Sorted, Result, Scratch.
    lambda: [wgpu::BindGroup; 3],
    correct: [wgpu::BindGroup; 4],
    pub velocity: wgpu::BindGroup,
    pub curl: wgpu::BindGroup,
    pub viscosity: wgpu::BindGroup,
}

impl PbfGroups {
    pub fn lambda(&self, at: Slot) -> &wgpu::BindGroup {
        &self.lambda[at as usize]
    }

    pub fn correct(&self, from: Slot, to: Slot) -> &wgpu::BindGroup {
        let i = MOVES
            .iter()
            .position(|m| *m == (from, to))
            .expect("iterations only make the moves in MOVES");
        &self.correct[i]
    }
}

/// Everything the passes bind.
pub struct Buffers<'a> {
    pub uniforms: &'a wgpu::Buffer,
    pub obstacles: &'a wgpu::Buffer,
    pub pos: &'a [wgpu::Buffer; 2],
    pub vel: &'a [wgpu::Buffer; 2],
    pub scratch: &'a wgpu::Buffer,
    pub density: &'a wgpu::Buffer,
    /// Each particle's neighbours, `(MAX_NEIGHBOURS + 1) × capacity` entries.
    pub list: &'a wgpu::Buffer,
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
            list: main(shaders::LIST),
            density: main(shaders::DENSITY),
            pressure: main(shaders::PRESSURE),
            integrate: main(shaders::INTEGRATE),
            lambda: main(shaders::LAMBDA),
            correct: main(shaders::CORRECT),
            velocity: main(shaders::VELOCITY),
            curl: main(shaders::CURL),
            viscosity: main(shaders::VISCOSITY),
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
                    (9, b.obstacles),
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
            list: bind(
                &self.list,
                &[(0, u), (1, &s.offsets), (2, &b.pos[here]), (10, b.list)],
            ),
            density: bind(
                &self.density,
                &[
                    (0, u),
                    (1, &s.offsets),
                    (2, &b.pos[here]),
                    (3, b.density),
                    (10, b.list),
                ],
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
                    (10, b.list),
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
                    (9, b.obstacles),
                    (10, b.list),
                ],
            ),
            pbf: self.bind_pbf(device, c, b),
        }
    }

    fn bind_pbf(&self, device: &wgpu::Device, c: usize, b: &Buffers<'_>) -> PbfGroups {
        let bind = |p: &wgpu::ComputePipeline, list: &[(u32, &wgpu::Buffer)]| {
            bind_group(device, &p.get_bind_group_layout(0), &buffers(list))
        };
        let (u, offsets) = (b.uniforms, &b.sort.offsets);
        let (sorted, result) = (&b.pos[c], &b.pos[1 - c]);
        let at = |slot: Slot| match slot {
            Slot::Sorted => sorted,
            Slot::Result => result,
            Slot::Scratch => b.scratch,
        };
        let lambda = |from: Slot| {
            bind(
                &self.lambda,
                &[
                    (0, u),
                    (1, offsets),
                    (2, at(from)),
                    (3, b.density),
                    (4, sorted),
                    (10, b.list),
                ],
            )
        };
        let correct = |(from, to): (Slot, Slot)| {
            bind(
                &self.correct,
                &[
                    (0, u),
                    (1, offsets),
                    (2, at(from)),
                    (3, b.density),
                    (4, sorted),
                    (5, at(to)),
                    (9, b.obstacles),
                    (10, b.list),
                ],
            )
        };
        let (v_new, v_out) = (&b.vel[c], &b.vel[1 - c]);
        PbfGroups {
            lambda: [Slot::Sorted, Slot::Result, Slot::Scratch].map(lambda),
            correct: MOVES.map(correct),
            velocity: bind(
                &self.velocity,
                &[
                    (0, u),
                    (1, sorted),
                    (2, v_out),
                    (3, result),
                    (4, v_new),
                    (5, b.recovered),
                ],
            ),
            curl: bind(
                &self.curl,
                &[
                    (0, u),
                    (1, offsets),
                    (2, result),
                    (3, b.density),
                    (4, sorted),
                    (5, v_new),
                    (6, b.scratch),
                    (10, b.list),
                ],
            ),
            viscosity: bind(
                &self.viscosity,
                &[
                    (0, u),
                    (1, offsets),
                    (2, result),
                    (3, b.density),
                    (4, sorted),
                    (5, v_new),
                    (6, b.scratch),
                    (7, v_out),
                    (10, b.list),
                ],
            ),
        }
    }
}
