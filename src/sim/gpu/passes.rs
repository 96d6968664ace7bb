//! The solver's compute pipelines, built once per device and shared by every solver on it
//! (with the boundary model's table, which is the same on every device), and the bind groups
//! one buffer set needs for each ping-pong parity.
//!
//! PBF's iterations move positions between three buffers: the sorted x*₀ in `pos[c]` (read,
//! never written, so the iterations' cells stay those of the sort), `pos[1−c]`, where a
//! substep leaves its result, and `scratch`. The warm start moves x*₀ into `pos[1−c]`;
//! iteration k then moves [`from`]`(k)` to the other of the two, and an odd number of
//! corrections is copied back into `pos[1−c]` at the end (the GPU decides how many ran).
//! `scratch` then holds the vorticities, and the surface normals after them; WCSPH keeps its
//! normals there too.

use super::sort::{GpuSort, SortPipelines};
use crate::gpu::{bind_group, buffers, compute_pipeline};
use crate::sim::boundary::Table;
use crate::sim::shaders;
use std::sync::Arc;

pub struct Pipelines {
    pub predict: wgpu::ComputePipeline,
    pub reorder: wgpu::ComputePipeline,
    pub list: wgpu::ComputePipeline,
    pub density: wgpu::ComputePipeline,
    pub pressure: wgpu::ComputePipeline,
    pub integrate: wgpu::ComputePipeline,
    pub warm: wgpu::ComputePipeline,
    pub lambda: wgpu::ComputePipeline,
    pub begin: wgpu::ComputePipeline,
    pub decide: wgpu::ComputePipeline,
    pub correct: wgpu::ComputePipeline,
    pub copy: wgpu::ComputePipeline,
    pub velocity: wgpu::ComputePipeline,
    pub curl: wgpu::ComputePipeline,
    pub viscosity: wgpu::ComputePipeline,
    pub pick: wgpu::ComputePipeline,
    pub sort: Arc<SortPipelines>,
    /// The boundary model's octant table and adhesion profile (`boundary::Table`).
    pub table: crate::gpu::Buffer,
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
    /// `pos[1−c]`: where the substep's result goes.
    Result,
    Scratch,
}

/// The buffer iteration `k` (1-based) reads; it writes the other.
pub fn from(k: u32) -> Slot {
    if k % 2 == 1 {
        Slot::Result
    } else {
        Slot::Scratch
    }
}

pub struct PbfGroups {
    pub begin: wgpu::BindGroup,
    pub warm: wgpu::BindGroup,
    /// λ at the positions in Result, Scratch.
    lambda: [wgpu::BindGroup; 2],
    pub decide: wgpu::BindGroup,
    /// Result → Scratch, Scratch → Result.
    correct: [wgpu::BindGroup; 2],
    pub copy: wgpu::BindGroup,
    pub velocity: wgpu::BindGroup,
    pub curl: wgpu::BindGroup,
    pub viscosity: wgpu::BindGroup,
}

impl PbfGroups {
    pub fn lambda(&self, at: Slot) -> &wgpu::BindGroup {
        &self.lambda[at as usize]
    }

    pub fn correct(&self, from: Slot) -> &wgpu::BindGroup {
        &self.correct[from as usize]
    }
}

/// Everything the passes bind.
pub struct Buffers<'a> {
    pub uniforms: &'a wgpu::Buffer,
    pub obstacles: &'a wgpu::Buffer,
    pub pos: &'a [crate::gpu::Buffer; 2],
    pub vel: &'a [crate::gpu::Buffer; 2],
    /// Twice the capacity: PBF's third position buffer, then its vorticities and normals.
    pub scratch: &'a wgpu::Buffer,
    pub density: &'a wgpu::Buffer,
    /// Each particle's neighbours, `(MAX_NEIGHBOURS + 1) × capacity` entries.
    pub list: &'a wgpu::Buffer,
    pub recovered: &'a wgpu::Buffer,
    pub sort: &'a GpuSort,
    /// PBF's iteration state (`pbf/solve.wgsl`) and its indirect dispatch arguments.
    pub solve: &'a wgpu::Buffer,
    pub args: &'a wgpu::Buffer,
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
        let entry = |source: crate::gpu::shader::ShaderModuleSource, name: &str| {
            compute_pipeline(device, &source.create(device), name)
        };
        let main = |source| entry(source, "main");
        let decide = shaders::DECIDE.create(device);
        Self {
            predict: main(shaders::PREDICT),
            reorder: main(shaders::REORDER),
            list: main(shaders::LIST),
            density: main(shaders::DENSITY),
            pressure: main(shaders::PRESSURE),
            integrate: main(shaders::INTEGRATE),
            warm: main(shaders::WARM),
            lambda: main(shaders::LAMBDA),
            begin: compute_pipeline(device, &decide, "begin"),
            decide: compute_pipeline(device, &decide, "decide"),
            correct: main(shaders::CORRECT),
            copy: main(shaders::COPY),
            velocity: main(shaders::VELOCITY),
            curl: main(shaders::CURL),
            viscosity: main(shaders::VISCOSITY),
            pick: main(shaders::PICK),
            sort: Arc::new(SortPipelines::new(device)),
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
        let bind =
            |p: &wgpu::ComputePipeline, list: &[(u32, &wgpu::Buffer)]| group(device, p, list);
        let (u, s) = (b.uniforms, b.sort);
        let (here, there) = (c, 1 - c);
        let table = &self.table;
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
                &b.visiting(
                    &b.pos[here],
                    &[(6, b.scratch), (9, b.obstacles), (11, table)],
                ),
            ),
            pressure: bind(
                &self.pressure,
                &b.visiting(
                    &b.pos[here],
                    &[
                        (4, &b.vel[there]),
                        (5, &b.vel[here]),
                        (6, b.scratch),
                        (9, b.obstacles),
                        (11, table),
                    ],
                ),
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
        let table = &self.table;
        let (sorted, result) = (&b.pos[c], &b.pos[1 - c]);
        let at = |slot: Slot| match slot {
            Slot::Result => result,
            Slot::Scratch => b.scratch,
        };
        let other = |slot: Slot| match slot {
            Slot::Result => Slot::Scratch,
            Slot::Scratch => Slot::Result,
        };
        let lambda = |from: Slot| {
            bind(
                &self.lambda,
                &b.visiting(
                    at(from),
                    &[(4, sorted), (9, b.obstacles), (11, table), (12, b.solve)],
                ),
            )
        };
        let correct = |from: Slot| {
            bind(
                &self.correct,
                &b.visiting(
                    at(from),
                    &[
                        (4, sorted),
                        (5, at(other(from))),
                        (9, b.obstacles),
                        (11, table),
                    ],
                ),
            )
        };
        let (v_new, v_pred) = (&b.vel[c], &b.vel[1 - c]);
        PbfGroups {
            begin: bind(&self.begin, &[(0, u), (12, b.solve), (13, b.args)]),
            warm: bind(
                &self.warm,
                &b.visiting(
                    sorted,
                    &[
                        (4, sorted),
                        (5, result),
                        (7, v_pred),
                        (9, b.obstacles),
                        (11, table),
                    ],
                ),
            ),
            lambda: [Slot::Result, Slot::Scratch].map(lambda),
            decide: bind(&self.decide, &[(0, u), (12, b.solve), (13, b.args)]),
            correct: [Slot::Result, Slot::Scratch].map(correct),
            copy: bind(&self.copy, &[(0, u), (2, b.scratch), (3, result)]),
            velocity: bind(
                &self.velocity,
                &[
                    (0, u),
                    (1, sorted),
                    (2, v_pred),
                    (3, result),
                    (4, v_new),
                    (5, b.recovered),
                    (6, b.density),
                    (9, b.obstacles),
                    (11, table),
                    (12, b.solve),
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
                    &[(4, sorted), (5, v_new), (6, b.scratch), (7, v_pred)],
                ),
            ),
        }
    }
}
