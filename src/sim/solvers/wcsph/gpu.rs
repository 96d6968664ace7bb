//! WCSPH's passes (`shaders/sim/wcsph/`): density, pressure, integrate, one dispatch each.

use crate::gpu::{compute_pipeline, dispatch};
use crate::sim::shaders;
use crate::sim::solvers::{group, BoundPasses, Buffers, GpuPasses, Run};
use std::sync::Arc;

pub struct Pipelines(Arc<Stages>);

struct Stages {
    density: wgpu::ComputePipeline,
    pressure: wgpu::ComputePipeline,
    integrate: wgpu::ComputePipeline,
}

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Self {
        let main = |source: crate::gpu::shader::ShaderModuleSource| {
            compute_pipeline(device, &source.create(device), "main")
        };
        Self(Arc::new(Stages {
            density: main(shaders::DENSITY),
            pressure: main(shaders::PRESSURE),
            integrate: main(shaders::INTEGRATE),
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
        Box::new(Groups {
            stages: p.clone(),
            density: group(
                device,
                &p.density,
                &b.visiting(
                    &b.pos[here],
                    &[(6, b.scratch), (9, b.obstacles), (11, b.table)],
                ),
            ),
            pressure: group(
                device,
                &p.pressure,
                &b.visiting(
                    &b.pos[here],
                    &[
                        (4, &b.vel[there]),
                        (5, &b.vel[here]),
                        (6, b.scratch),
                        (9, b.obstacles),
                        (11, b.table),
                    ],
                ),
            ),
            integrate: group(
                device,
                &p.integrate,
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
