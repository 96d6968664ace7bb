//! PBF's passes (`shaders/sim/pbf/`). Its iterations move positions between three buffers:
//! the sorted x*₀ in `pos[c]` (read, never written, so the iterations' cells stay those of
//! the sort), `pos[1−c]`, where a substep leaves its result, and `scratch`. The warm start
//! moves x*₀ into `pos[1−c]`; iteration k then moves [`from`]`(k)` to the other of the two,
//! and an odd number of corrections is copied back into `pos[1−c]` at the end (the GPU
//! decides how many ran). `scratch` then holds the vorticities, and the surface normals
//! after them. Each λ pass leaves the solids' ∇Γ in `vel[c]`, free until the velocity pass
//! writes v there, for its correction.

use crate::gpu::dispatch;
use crate::sim::gpu::solve::COPY_ARGS;
use crate::sim::shaders::{
    COPY_MAIN, CORRECT_MAIN, CURL_MAIN, DECIDE, DECIDE_BEGIN, DECIDE_MAIN, LAMBDA_MAIN,
    VELOCITY_MAIN, VISCOSITY_MAIN, WARM_MAIN,
};
use crate::sim::solvers::{BoundPasses, Buffers, GpuPasses, Run};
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
        let decide = DECIDE.create(device);
        Self(Arc::new(Stages {
            warm: WARM_MAIN.pipeline(device),
            lambda: LAMBDA_MAIN.pipeline(device),
            begin: DECIDE_BEGIN.pipeline_of(device, &decide),
            decide: DECIDE_MAIN.pipeline_of(device, &decide),
            correct: CORRECT_MAIN.pipeline(device),
            copy: COPY_MAIN.pipeline(device),
            velocity: VELOCITY_MAIN.pipeline(device),
            curl: CURL_MAIN.pipeline(device),
            viscosity: VISCOSITY_MAIN.pipeline(device),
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
        let (sorted, result) = (&b.pos[c], &b.pos[1 - c]);
        let (v_new, v_pred) = (&b.vel[c], &b.vel[1 - c]);
        let at = |slot: Slot| match slot {
            Slot::Result => result,
            Slot::Scratch => b.scratch,
        };
        let lambda = |from: Slot| {
            b.bind(
                device,
                &LAMBDA_MAIN,
                &p.lambda,
                &[("pred", at(from)), ("sorted", sorted), ("wall_out", v_new)],
            )
        };
        let correct = |from: Slot| {
            let own = [
                ("pred", at(from)),
                ("sorted", sorted),
                ("pos_out", at(from.other())),
                ("wall", v_new),
            ];
            b.bind(device, &CORRECT_MAIN, &p.correct, &own)
        };
        Box::new(Groups {
            stages: p.clone(),
            begin: b.bind(device, &DECIDE_BEGIN, &p.begin, &[]),
            warm: b.bind(
                device,
                &WARM_MAIN,
                &p.warm,
                &[
                    ("pred", sorted),
                    ("sorted", sorted),
                    ("pos_out", result),
                    ("vel_pred", v_pred),
                ],
            ),
            lambda: [Slot::Result, Slot::Scratch].map(lambda),
            decide: b.bind(device, &DECIDE_MAIN, &p.decide, &[]),
            correct: [Slot::Result, Slot::Scratch].map(correct),
            copy: b.bind(
                device,
                &COPY_MAIN,
                &p.copy,
                &[("pos_in", b.scratch), ("pos_out", result)],
            ),
            velocity: b.bind(
                device,
                &VELOCITY_MAIN,
                &p.velocity,
                &[
                    ("sorted", sorted),
                    ("vel_pred", v_pred),
                    ("pos_io", result),
                    ("vel_out", v_new),
                ],
            ),
            curl: b.bind(
                device,
                &CURL_MAIN,
                &p.curl,
                &[
                    ("pred", result),
                    ("sorted", sorted),
                    ("vel", v_new),
                    ("surface_out", b.scratch),
                ],
            ),
            viscosity: b.bind(
                device,
                &VISCOSITY_MAIN,
                &p.viscosity,
                &[
                    ("pred", result),
                    ("sorted", sorted),
                    ("vel", v_new),
                    ("surface", b.scratch),
                    ("vel_out", v_pred),
                ],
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
