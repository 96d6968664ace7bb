//! Shared by the GPU test files: the device, which must exist (lavapipe on CI), and
//! simulations of a state on either backend.

#![allow(dead_code)]

use tidepool::gpu::GpuContext;
use tidepool::sim::{InitialState, Params, ParticleState, Setup, Simulation};

/// The machine's wgpu adapter. There is no silent skip: a missing adapter fails the test,
/// with the fix in the message (the README's test command installs lavapipe).
pub fn gpu() -> GpuContext {
    GpuContext::native().unwrap_or_else(|e| {
        panic!(
            "GPU tests need a wgpu adapter: {e}. Install Mesa's lavapipe \
             (apt-get install mesa-vulkan-drivers) or run the README's test command, which does."
        )
    })
}

/// `state` and `params` on the GPU solver.
pub fn on_gpu(ctx: &GpuContext, state: &InitialState, params: &Params) -> Simulation {
    Simulation::gpu(ctx, &Setup::new(state.clone(), params.clone())).unwrap()
}

/// `state` and `params` on the CPU twin.
pub fn on_cpu(state: &InitialState, params: &Params) -> Simulation {
    Simulation::cpu(&Setup::new(state.clone(), params.clone())).unwrap()
}

pub fn read(sim: &Simulation) -> ParticleState {
    pollster::block_on(sim.read_state()).unwrap()
}

/// Runs `substeps` substeps of `dt` on both simulations, then compares them particle by
/// particle: the largest position difference in smoothing radii, and the largest velocity
/// difference relative to the CPU twin's speed (at least 1 cm/s).
pub fn twins_apart(
    gpu: &mut Simulation,
    cpu: &mut Simulation,
    substeps: u32,
    dt: f32,
) -> (f32, f32) {
    for _ in 0..substeps {
        gpu.substep(dt);
        cpu.substep(dt);
    }
    let h = cpu.params().smoothing_radius;
    let (g, c) = (read(gpu).by_id(), read(cpu).by_id());
    assert_eq!(g.len(), c.len());
    let (mut dx, mut dv) = (0.0f32, 0.0f32);
    for (a, b) in g.iter().zip(&c) {
        assert_eq!(a.id, b.id);
        dx = dx.max((a.position - b.position).length() / h);
        dv = dv.max((a.velocity - b.velocity).length() / b.velocity.length().max(0.01));
    }
    (dx, dv)
}

/// The points of a cubic lattice of `spacing` around `centre` that lie within `radius` of it:
/// a ball of water as the solver lays one out.
pub fn lattice_ball(centre: glam::Vec3, radius: f32, spacing: f32) -> Vec<glam::Vec3> {
    let n = (radius / spacing).ceil() as i32;
    let mut out = Vec::new();
    for z in -n..=n {
        for y in -n..=n {
            for x in -n..=n {
                let p = centre + glam::Vec3::new(x as f32, y as f32, z as f32) * spacing;
                if (p - centre).length() <= radius {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// `points` as the renderer reads particle positions: the particle's id in w.
pub fn with_ids(points: &[glam::Vec3]) -> Vec<glam::Vec4> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| p.extend(i as f32))
        .collect()
}

/// A storage buffer holding `data`, as the renderer reads particles.
pub fn storage(ctx: &GpuContext, data: &[glam::Vec4]) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("test particles"),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::STORAGE,
        })
}

/// A frame of fixed particles at `positions` (`count` of them, on a lattice of `spacing`) in
/// `container`, with nothing else in the tank.
pub fn lattice_frame<'a>(
    camera: &'a tidepool::render::camera::OrbitCamera,
    container: tidepool::sim::Aabb,
    positions: &'a wgpu::Buffer,
    count: usize,
    spacing: f32,
) -> tidepool::render::Frame<'a> {
    tidepool::render::Frame {
        camera,
        container,
        particles: tidepool::sim::ParticleBuffers::one(positions, positions),
        count: count as u32,
        particle_radius: 0.5 * spacing,
        field: tidepool::render::volume::FieldSource {
            h: 2.0 * spacing,
            particle_volume: spacing * spacing * spacing,
        },
        obstacles: &[],
    }
}
