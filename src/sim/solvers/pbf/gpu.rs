//! PBF's passes (`shaders/sim/pbf/`). Its iterations move positions between three buffers:
//! the sorted x*₀ in `pos[c]` (read, never written, so the iterations' cells stay those of
//! the sort), `pos[1−c]`, where a substep leaves its result, and `scratch`. The warm start
//! moves x*₀ into `pos[1−c]`; iteration k then moves [`from`]`(k)` to the other of the two,
//! and an odd number of corrections is copied back into `pos[1−c]` at the end (the GPU
//! decides how many ran). `scratch` then holds the vorticities, and the surface normals
//! after them.

use crate::gpu::{compute_pipeline, dispatch};
use crate::sim::gpu::solve::COPY_ARGS;
use crate::sim::shaders;
use crate::sim::solvers::{group, BoundPasses, Buffers, GpuPasses, Run};
use std::sync::Arc;

pub struct Pipelines(Arc<Stages>);

struct Stages {
    warm: wgpu::ComputePipeline,
    lambda: wgpu::ComputePipeline,
    begin: wgpu::ComputePipeline,
    decide: wgpu::ComputePipeline,
    correct: wgpu::ComputePipeline,
    copy: wgpu::ComputePipeline,
    velocity: wgpu::ComputePipeline,
    curl: wgpu::ComputePipeline,
    viscosity: wgpu::ComputePipeline,
}

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let main = |source: crate::gpu::shader::ShaderModuleSource| {
            compute_pipeline(device, &source.create(device), "main")
        };
        let decide = shaders::DECIDE.create(device);
        Self(Arc::new(Stages {
            warm: main(shaders::WARM),
            lambda: main(shaders::LAMBDA),
            begin: compute_pipeline(device, &decide, "begin"),
            decide: compute_pipeline(device, &decide, "decide"),
            correct: main(shaders::CORRECT),
            copy: main(shaders::COPY),
            velocity: main(shaders::VELOCITY),
            curl: main(shaders::CURL),
            viscosity: main(shaders::VISCOSITY),
        }))
    }
}

/// Where one iteration reads or writes positions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// `pos[1−c]`: where the substep's result goes.
    Result,
    Scratch,
}

impl Slot {
    fn other(self) -> Self {
        match self {
            Slot::Result => Slot::Scratch,
            Slot::Scratch => Slot::Result,
        }
    }
}

/// The buffer iteration `k` (1-based) reads; it writes the other.
pub fn from(k: u32) -> Slot {
    if k % 2 == 1 {
        Slot::Result
    } else {
        Slot::Scratch
    }
}

struct Groups {
    stages: Arc<Stages>,
    begin: wgpu::BindGroup,
    warm: wgpu::BindGroup,
    /// λ at the positions in Result, Scratch.
    lambda: [wgpu::BindGroup; 2],
    decide: wgpu::BindGroup,
    /// Result → Scratch, Scratch → Result.
    correct: [wgpu::BindGroup; 2],
    copy: wgpu::BindGroup,
    velocity: wgpu::BindGroup,
    curl: wgpu::BindGroup,
    viscosity: wgpu::BindGroup,
}

impl GpuPasses for Pipelines {
    fn bind(&self, device: &wgpu::Device, c: usize, b: &Buffers<'_>) -> Box<dyn BoundPasses> {
        let p = &self.0;
        let (u, table) = (b.uniforms, b.table);
        let (sorted, result) = (&b.pos[c], &b.pos[1 - c]);
        let at = |slot: Slot| match slot {
            Slot::Result => result,
            Slot::Scratch => b.scratch,
        };
        let lambda = |from: Slot| {
            group(
                device,
                &p.lambda,
                &b.visiting(
                    at(from),
                    &[(4, sorted), (9, b.obstacles), (11, table), (12, b.solve)],
                ),
            )
        };
        let correct = |from: Slot| {
            group(
                device,
                &p.correct,
                &b.visiting(
                    at(from),
                    &[
                        (4, sorted),
                        (5, at(from.other())),
                        (9, b.obstacles),
                        (11, table),
                    ],
                ),
            )
        };
        let (v_new, v_pred) = (&b.vel[c], &b.vel[1 - c]);
        Box::new(Groups {
            stages: p.clone(),
            begin: group(device, &p.begin, &[(0, u), (12, b.solve), (13, b.args)]),
            warm: group(
                device,
                &p.warm,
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
            decide: group(device, &p.decide, &[(0, u), (12, b.solve), (13, b.args)]),
            correct: [Slot::Result, Slot::Scratch].map(correct),
            copy: group(device, &p.copy, &[(0, u), (2, b.scratch), (3, result)]),
            velocity: group(
                device,
                &p.velocity,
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
            curl: group(
                device,
                &p.curl,
                &b.visiting(result, &[(4, sorted), (5, v_new), (6, b.scratch)]),
            ),
            viscosity: group(
                device,
                &p.viscosity,
                &b.visiting(
                    result,
                    &[(4, sorted), (5, v_new), (6, b.scratch), (7, v_pred)],
                ),
            ),
        })
    }
}

impl BoundPasses for Groups {
    fn encode(&self, stage: usize, pass: &mut wgpu::ComputePass<'_>, run: &Run<'_>) {
        let (p, n, params) = (&self.stages, run.workgroups, run.params);
        match stage {
            // constraint: every iteration up to the cap is encoded; the decide pass sets the
            // dispatches after convergence to no workgroups.
            0 => {
                dispatch(pass, &p.begin, &self.begin, 1);
                dispatch(pass, &p.warm, &self.warm, n);
                for k in 1..=params.iterations {
                    let at = from(k) as usize;
                    indirect(pass, &p.lambda, &self.lambda[at], run.args, 0);
                    dispatch(pass, &p.decide, &self.decide, 1);
                    indirect(pass, &p.correct, &self.correct[at], run.args, 0);
                }
                indirect(pass, &p.copy, &self.copy, run.args, COPY_ARGS);
            }
            // velocity: v from the position change and, with confinement or tension on, the
            // curl and normals.
            1 => {
                dispatch(pass, &p.velocity, &self.velocity, n);
                if params.vorticity > 0.0 || params.surface_tension > 0.0 {
                    dispatch(pass, &p.curl, &self.curl, n);
                }
            }
            // viscosity: XSPH and the confinement force.
            _ => dispatch(pass, &p.viscosity, &self.viscosity, n),
        }
    }
}

/// A dispatch whose workgroup count the GPU wrote at `offset` of `args`.
fn indirect(
    pass: &mut wgpu::ComputePass<'_>,
    pipeline: &wgpu::ComputePipeline,
    group: &wgpu::BindGroup,
    args: &wgpu::Buffer,
    offset: u64,
) {
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, group, &[]);
    pass.dispatch_workgroups_indirect(args, offset);
}
