//! WCSPH's passes (`shaders/sim/wcsph/`): density, pressure, integrate, one dispatch each.

use crate::gpu::dispatch;
use crate::sim::shaders::{DENSITY_MAIN, INTEGRATE_MAIN, PRESSURE_MAIN};
use crate::sim::solvers::{BoundPasses, Buffers, GpuPasses, Run};
use std::sync::Arc;

pub struct Pipelines(Arc<Stages>);

struct Stages {
    density: wgpu::ComputePipeline,
    pressure: wgpu::ComputePipeline,
    integrate: wgpu::ComputePipeline,
}

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        Self(Arc::new(Stages {
            density: DENSITY_MAIN.pipeline(device),
            pressure: PRESSURE_MAIN.pipeline(device),
            integrate: INTEGRATE_MAIN.pipeline(device),
        }))
    }
}

struct Groups {
    stages: Arc<Stages>,
    density: wgpu::BindGroup,
    pressure: wgpu::BindGroup,
    integrate: wgpu::BindGroup,
}

impl GpuPasses for Pipelines {
    fn bind(&self, device: &wgpu::Device, c: usize, b: &Buffers<'_>) -> Box<dyn BoundPasses> {
        let p = &self.0;
        let (here, there) = (c, 1 - c);
        let at = &b.pos[here];
        Box::new(Groups {
            stages: p.clone(),
            density: b.bind(
                device,
                &DENSITY_MAIN,
                &p.density,
                &[("pred", at), ("normals", b.scratch)],
            ),
            pressure: b.bind(
                device,
                &PRESSURE_MAIN,
                &p.pressure,
                &[
                    ("pred", at),
                    ("vel_in", &b.vel[there]),
                    ("vel_out", &b.vel[here]),
                    ("normals", b.scratch),
                ],
            ),
            integrate: b.bind(
                device,
                &INTEGRATE_MAIN,
                &p.integrate,
                &[
                    ("pred", at),
                    ("vel_in", &b.vel[here]),
                    ("vel_io", &b.vel[there]),
                    ("pos_out", &b.pos[there]),
                ],
            ),
        })
    }
}

impl BoundPasses for Groups {
    fn encode(&self, stage: usize, pass: &mut wgpu::ComputePass<'_>, run: &Run<'_>) {
        let (p, n) = (&self.stages, run.workgroups);
        match stage {
            0 => dispatch(pass, &p.density, &self.density, n),
            1 => dispatch(pass, &p.pressure, &self.pressure, n),
            _ => dispatch(pass, &p.integrate, &self.integrate, n),
        }
    }
}
