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
    pub pos: &'a [crate::gpu::Buffer; 2],
    pub vel: &'a [crate::gpu::Buffer; 2],
    pub scratch: &'a wgpu::Buffer,
    pub density: &'a wgpu::Buffer,
    /// Each particle's neighbours, `(MAX_NEIGHBOURS + 1) × capacity` entries.
    pub list: &'a wgpu::Buffer,
    pub recovered: &'a wgpu::Buffer,
    pub sort: &'a GpuSort,
}

/// The bind group of `p` over `list`.
fn group(
    device: &wgpu::Device,
    p: &wgpu::ComputePipeline,
    list: &[(u32, &wgpu::Buffer)],
) -> wgpu::BindGroup {
    bind_group(device, &p.get_bind_group_layout(0), &buffers(list))
}

impl<'a> Buffers<'a> {
    /// What every pass that visits the neighbour lists binds (the uniforms, the grid's
    /// offsets for a crowded particle's walk, the positions it measures at, density and the
    /// lists), then its own.
    fn visiting(
        &self,
        at: &'a wgpu::Buffer,
        own: &[(u32, &'a wgpu::Buffer)],
    ) -> Vec<(u32, &'a wgpu::Buffer)> {
        let mut list = vec![
            (0, self.uniforms),
            (1, &self.sort.offsets),
            (2, at),
            (3, self.density),
            (10, self.list),
        ];
        list.extend_from_slice(own);
        list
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
        let bind =
            |p: &wgpu::ComputePipeline, list: &[(u32, &wgpu::Buffer)]| group(device, p, list);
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
            density: bind(&self.density, &b.visiting(&b.pos[here], &[])),
            pressure: bind(
                &self.pressure,
                &b.visiting(&b.pos[here], &[(4, &b.vel[there]), (5, &b.vel[here])]),
            ),
            integrate: bind(
                &self.integrate,
                &b.visiting(
                    &b.pos[here],
                    &[
                        (4, &b.vel[here]),
                        (5, &b.vel[there]),
                        (6, &b.pos[there]),
                        (7, b.recovered),
                        (9, b.obstacles),
                    ],
                ),
            ),
            pbf: self.bind_pbf(device, c, b),
        }
    }

    fn bind_pbf(&self, device: &wgpu::Device, c: usize, b: &Buffers<'_>) -> PbfGroups {
        let bind =
            |p: &wgpu::ComputePipeline, list: &[(u32, &wgpu::Buffer)]| group(device, p, list);
        let u = b.uniforms;
        let (sorted, result) = (&b.pos[c], &b.pos[1 - c]);
        let at = |slot: Slot| match slot {
            Slot::Sorted => sorted,
            Slot::Result => result,
            Slot::Scratch => b.scratch,
        };
        let lambda = |from: Slot| bind(&self.lambda, &b.visiting(at(from), &[(4, sorted)]));
        let correct = |(from, to): (Slot, Slot)| {
            bind(
                &self.correct,
                &b.visiting(at(from), &[(4, sorted), (5, at(to)), (9, b.obstacles)]),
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
                &b.visiting(result, &[(4, sorted), (5, v_new), (6, b.scratch)]),
            ),
            viscosity: bind(
                &self.viscosity,
                &b.visiting(
                    result,
                    &[(4, sorted), (5, v_new), (6, b.scratch), (7, v_out)],
                ),
            ),
        }
    }
}
