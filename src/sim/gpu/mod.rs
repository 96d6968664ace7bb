//! The GPU solver: buffers, and one frame of substeps as a chain of compute passes. The
//! pipelines are built once per device ([`passes::Pipelines`]); a new scene only allocates
//! buffers, and only when the old ones are too small.
//!
//! State lives in two ping-pong sets of `vec4` buffers, `pos[c]` and `vel[c]`. A substep that
//! starts from set `c` uses the other set as scratch and leaves its result there:
//!
//! | pass      | reads                          | writes                          |
//! |-----------|--------------------------------|---------------------------------|
//! | predict   | pos[c], vel[c]                 | vel[c] (+g·dt), pos[1−c] = x*, keys |
//! | sort      | keys                           | order, offsets                  |
//! | reorder   | order, pos[1−c], vel[c]        | pos[c] = sorted x*, vel[1−c] = sorted v* |
//! | density   | pos[c], offsets                | density                         |
//! | pressure  | pos[c], offsets, density, vel[1−c] | vel[c] = v* + a·dt          |
//! | integrate | pos[c], offsets, density, vel[c], vel[1−c] (v*) | vel[1−c], pos[1−c], recovered |

mod passes;
mod pick;
pub mod scan;
pub mod solve;
pub mod sort;

use super::backend::{Backend, ParticleBuffers, PendingState, Substeps};
use super::constants::{table_size, MAX_NEIGHBOURS, VEC4_BYTES, WORKGROUP_SIZE};
use super::error::SimError;
use super::layout::{Obstacles, SimParams};
use super::params::{Params, Solver, SortMethod, MAX_SUBSTEPS};
use super::pick::{PendingPick, Ray};
use super::setup::MAX_PARTICLES;
use super::solvers::{self, Buffers, Run};
use super::state::{InitialState, Obstacle};
use super::state_readback::StateReadback;
use super::timing::stage_names;
use crate::gpu::{dispatch, groups, storage, GpuContext, GpuTimer, PassTimings, Readback};
use glam::{Vec3, Vec4};
use passes::{Groups, Pipelines};
use pick::GpuPicker;
use solve::SolveBuffers;
use sort::GpuSort;
use std::sync::Arc;

pub struct GpuBackend {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    pipelines: Arc<Pipelines>,
    /// Most particles one buffer binding holds on this device.
    max_particles: usize,
    particles: Particles,
    uniforms: crate::gpu::Buffer,
    obstacle_block: crate::gpu::Buffer,
    picker: GpuPicker,
    count: u32,
    /// Which ping-pong set holds the current state.
    cur: usize,
    sort_method: SortMethod,
    /// The parameters last configured and the last frame's pressure gain, which say what a
    /// read-back pressure is.
    params: Params,
    gain: f32,
    timer: Option<GpuTimer>,
    profiling: bool,
    allocations: u32,
    /// Whether a substep has listed the neighbours of the particles loaded last.
    listed: bool,
}

/// The per-particle buffers, sized for a capacity, and the bind groups over them.
struct Particles {
    capacity: u32,
    pos: [crate::gpu::Buffer; 2],
    vel: [crate::gpu::Buffer; 2],
    /// PBF's third position buffer, then its vorticities and surface normals (WCSPH's
    /// normals too); only the bind groups use it.
    scratch: crate::gpu::Buffer,
    list: crate::gpu::Buffer,
    density: crate::gpu::Buffer,
    recovered: crate::gpu::Buffer,
    sort: GpuSort,
    solve: SolveBuffers,
    /// Per parity.
    groups: Vec<Groups>,
}

/// Bytes of each particle's density record: ρ, then WCSPH's near-density or PBF's last
/// multiplier change and the multiplier applied so far.
const DENSITY_BYTES: u64 = 16;

fn vec4s(v: &[Vec3], w: impl Fn(usize) -> f32) -> Vec<Vec4> {
    v.iter().enumerate().map(|(i, p)| p.extend(w(i))).collect()
}

impl Particles {
    fn new(
        device: &wgpu::Device,
        pipelines: &Pipelines,
        uniforms: &wgpu::Buffer,
        obstacles: &wgpu::Buffer,
        capacity: u32,
    ) -> Self {
        let bytes = u64::from(capacity) * VEC4_BYTES;
        let pos = ["pos 0", "pos 1"].map(|l| storage(device, l, bytes));
        let vel = ["vel 0", "vel 1"].map(|l| storage(device, l, bytes));
        let scratch = storage(device, "scratch", 2 * bytes);
        let density = storage(device, "density", u64::from(capacity) * DENSITY_BYTES);
        let list = storage(device, "neighbour list", list_bytes(capacity));
        let recovered = storage(device, "recovered", 4);
        let sort = GpuSort::with_pipelines(
            device,
            pipelines.sort.clone(),
            capacity,
            table_size(capacity),
        );
        let solve = SolveBuffers::new(device);
        let mut particles = Self {
            capacity,
            pos,
            vel,
            scratch,
            list,
            density,
            recovered,
            sort,
            solve,
            groups: Vec::new(),
        };
        particles.groups = (0..2)
            .map(|c| {
                let b = particles.buffers(uniforms, obstacles, &pipelines.table);
                pipelines.bind(device, c, &b)
            })
            .collect();
        particles
    }

    /// Everything the passes bind, with the backend's `uniforms` and `obstacles` and the
    /// boundary `table`.
    fn buffers<'a>(
        &'a self,
        uniforms: &'a wgpu::Buffer,
        obstacles: &'a wgpu::Buffer,
        table: &'a wgpu::Buffer,
    ) -> Buffers<'a> {
        Buffers {
            uniforms,
            obstacles,
            pos: &self.pos,
            vel: &self.vel,
            scratch: &self.scratch,
            density: &self.density,
            list: &self.list,
            recovered: &self.recovered,
            offsets: &self.sort.offsets,
            keys: &self.sort.keys,
            order: &self.sort.order,
            solve: &self.solve.state,
            args: &self.solve.args,
            table,
        }
    }
}

impl GpuBackend {
    pub fn new(ctx: &GpuContext, state: &InitialState, capacity: usize) -> Result<Self, SimError> {
        let device = ctx.device.clone();
        let pipelines = ctx.shared((), Pipelines::new);
        let max_particles = max_particles(&device.limits());
        let capacity = fit(capacity.max(state.len()), max_particles)?;
        let uniforms = crate::gpu::Buffer::new(
            &device,
            &wgpu::BufferDescriptor {
                label: Some("sim params"),
                size: std::mem::size_of::<SimParams>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            },
        );
        let obstacle_block = crate::gpu::uniform(&device, "obstacles", &Obstacles::new(&[]));
        let particles = Particles::new(&device, &pipelines, &uniforms, &obstacle_block, capacity);
        let picker = GpuPicker::new(
            &device,
            &pipelines.pick,
            [&particles.pos[0], &particles.pos[1]],
        );
        let mut backend = Self {
            queue: ctx.queue.clone(),
            adapter: ctx.adapter_name(),
            pipelines,
            max_particles,
            particles,
            uniforms,
            obstacle_block,
            picker,
            count: 0,
            cur: 0,
            sort_method: SortMethod::DEFAULT,
            params: Params::default(),
            gain: 1.0,
            timer: ctx.timestamps.then(|| {
                let names = stage_names(Solver::DEFAULT).to_vec();
                GpuTimer::new(&device, &ctx.queue, names, MAX_SUBSTEPS)
            }),
            profiling: false,
            allocations: 1,
            listed: false,
            device,
        };
        backend.upload(state);
        Ok(backend)
    }

    /// Writes `state` as the particles, ids in order.
    fn upload(&mut self, state: &InitialState) {
        self.cur = 0;
        self.listed = false;
        let p = &self.particles;
        // The id rides in pos.w as an exact float (ids < 2²⁴ by MAX_PARTICLES).
        self.queue.write_buffer(
            &p.pos[0],
            0,
            bytemuck::cast_slice(&vec4s(&state.positions, |i| i as f32)),
        );
        self.queue.write_buffer(
            &p.vel[0],
            0,
            bytemuck::cast_slice(&vec4s(&state.velocities, |_| 0.0)),
        );
        self.queue.write_buffer(&p.recovered, 0, &[0; 4]);
        self.count = state.len() as u32;
        self.particles.sort.set_count(&self.queue, self.count);
    }
}

/// Bytes of the neighbour list for `capacity` particles: a count and MAX_NEIGHBOURS entries.
fn list_bytes(capacity: u32) -> u64 {
    u64::from(capacity) * u64::from(MAX_NEIGHBOURS + 1) * 4
}

/// Most particles one solver holds on a device with `limits`: the neighbour list, 196 B a
/// particle, is its largest binding (the scratch buffer's 32 B comes next).
pub fn max_particles(limits: &wgpu::Limits) -> usize {
    ((limits.max_storage_buffer_binding_size / list_bytes(1)) as usize).min(MAX_PARTICLES)
}

fn fit(capacity: usize, max: usize) -> Result<u32, SimError> {
    if capacity > max {
        return Err(SimError::TooManyParticles {
            requested: capacity,
            max,
        });
    }
    Ok(capacity as u32)
}

impl Backend for GpuBackend {
    fn describe(&self) -> String {
        self.adapter.clone()
    }

    fn particle_count(&self) -> u32 {
        self.count
    }

    fn capacity(&self) -> u32 {
        self.particles.capacity
    }

    fn load(&mut self, state: &InitialState, capacity: usize) -> Result<(), SimError> {
        let capacity = fit(capacity.max(state.len()), self.max_particles)?;
        // Buffers far larger than needed go too: the hash table, the sorts' work and the
        // memory follow the capacity.
        let held = self.particles.capacity;
        if capacity > held || capacity.saturating_mul(2) < held {
            self.particles = Particles::new(
                &self.device,
                &self.pipelines,
                &self.uniforms,
                &self.obstacle_block,
                capacity,
            );
            self.picker = GpuPicker::new(
                &self.device,
                &self.pipelines.pick,
                [&self.particles.pos[0], &self.particles.pos[1]],
            );
            self.particles.sort.prepare(&self.device, self.sort_method);
            self.allocations += 1;
        }
        self.upload(state);
        Ok(())
    }

    fn append(&mut self, positions: &[Vec3], velocities: &[Vec3]) {
        let first = self.count;
        let pos = vec4s(positions, |i| (first as usize + i) as f32);
        let vel = vec4s(velocities, |_| 0.0);
        let at = u64::from(first) * VEC4_BYTES;
        let p = &self.particles;
        self.queue
            .write_buffer(&p.pos[self.cur], at, bytemuck::cast_slice(&pos));
        self.queue
            .write_buffer(&p.vel[self.cur], at, bytemuck::cast_slice(&vel));
        self.count += positions.len() as u32;
        self.particles.sort.set_count(&self.queue, self.count);
    }

    fn set_obstacles(&mut self, obstacles: &[Obstacle]) {
        self.queue.write_buffer(
            &self.obstacle_block,
            0,
            bytemuck::bytes_of(&Obstacles::new(obstacles)),
        );
    }

    fn configure(&mut self, params: &Params) {
        self.particles.sort.prepare(&self.device, params.sort);
        self.sort_method = params.sort;
        self.params = params.clone();
        if let Some(t) = self.timer.as_mut() {
            t.rename(stage_names(params.solver).to_vec());
        }
    }

    fn run(&mut self, frame: &Substeps<'_>, substeps: u32) {
        let uniforms = SimParams::new(
            frame.params,
            &frame.fluid,
            &frame.container,
            self.count,
            self.particles.capacity,
            frame.dt,
            frame.pointer,
        );
        self.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        self.gain = frame.fluid.pressure_gain;
        let timed = self.profiling && self.timer.as_mut().is_some_and(|t| t.can_record());
        let iterates = solvers::kind(frame.params.solver).iterates();
        if iterates {
            self.particles.solve.begin_frame(&self.queue);
        }
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("solver frame"),
            });
        for s in 0..substeps {
            self.encode_substep(&mut encoder, frame.params, timed.then_some(s));
            self.cur = 1 - self.cur;
            self.listed = true;
        }
        if timed {
            if let Some(t) = self.timer.as_mut() {
                t.resolve(&mut encoder, substeps);
            }
        }
        let counted = iterates && self.particles.solve.end_frame(&mut encoder);
        self.queue.submit([encoder.finish()]);
        if timed {
            if let Some(t) = &self.timer {
                t.map();
            }
        }
        if counted {
            self.particles.solve.map();
        }
    }

    fn read(&self) -> PendingState {
        let n = self.count as usize;
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let d = &self.device;
        let p = &self.particles;
        let pos = Readback::encode(d, &mut encoder, &p.pos[self.cur], n);
        let vel = Readback::encode(d, &mut encoder, &p.vel[self.cur], n);
        let density = Readback::encode(d, &mut encoder, &p.density, n);
        let recovered = Readback::encode(d, &mut encoder, &p.recovered, 1);
        self.queue.submit([encoder.finish()]);
        PendingState::Gpu(StateReadback {
            device: self.device.clone(),
            pressure: crate::sim::solvers::PressureModel::new(&self.params, self.gain),
            pos: pos.map(),
            vel: vel.map(),
            density: density.map(),
            recovered: recovered.map(),
        })
    }

    fn pick(&self, ray: Ray, radius: f32) -> PendingPick {
        self.picker
            .pick(&self.device, &self.queue, self.cur, self.count, ray, radius)
    }

    /// Positions and velocities (4·16 B), scratch (2·16 B), density (16 B), the neighbour
    /// list and the sort's share.
    fn bytes_per_particle(&self) -> f64 {
        6.0 * VEC4_BYTES as f64
            + DENSITY_BYTES as f64
            + list_bytes(1) as f64
            + self.particles.sort.bytes_per_item()
    }

    fn allocations(&self) -> u32 {
        self.allocations
    }

    fn gpu_buffers(&self) -> Option<ParticleBuffers<'_>> {
        let p = &self.particles;
        Some(ParticleBuffers {
            positions: [&p.pos[0], &p.pos[1]],
            velocities: [&p.vel[0], &p.vel[1]],
            current: self.cur,
            neighbours: self.listed.then_some(super::backend::NeighbourLists {
                params: &self.uniforms,
                list: &p.list,
                offsets: &p.sort.offsets,
            }),
        })
    }

    fn has_timestamps(&self) -> bool {
        self.timer.is_some()
    }

    fn solve(&mut self) -> Option<crate::sim::Solve> {
        self.particles.solve.latest()
    }

    fn set_profiling(&mut self, on: bool) {
        self.profiling = on && self.timer.is_some();
    }

    fn timings(&mut self) -> Option<PassTimings> {
        self.timer.as_mut()?.latest()
    }

    fn wait_idle(&self) {
        #[cfg(not(target_arch = "wasm32"))]
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }
}

impl GpuBackend {
    fn encode_substep(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        params: &Params,
        timed: Option<u32>,
    ) {
        let n = groups(self.count, WORKGROUP_SIZE);
        let p = &self.pipelines;
        let g = &self.particles.groups[self.cur];
        let run = Run {
            workgroups: n,
            params,
            args: &self.particles.solve.args,
        };
        for (s, name) in stage_names(params.solver).into_iter().enumerate() {
            let timestamp_writes = match (timed, &self.timer) {
                (Some(sub), Some(t)) => Some(t.writes(sub, s)),
                _ => None,
            };
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(name),
                timestamp_writes,
            });
            match s {
                0 => dispatch(&mut pass, &p.predict, &g.predict, n),
                1 => self.particles.sort.encode(&mut pass, self.sort_method),
                2 => {
                    dispatch(&mut pass, &p.reorder, &g.reorder, n);
                    dispatch(&mut pass, &p.list, &g.list, n);
                }
                own => {
                    let bind = || {
                        let b =
                            self.particles
                                .buffers(&self.uniforms, &self.obstacle_block, &p.table);
                        p.solver(&self.device, params.solver)
                            .bind(&self.device, self.cur, &b)
                    };
                    g.solver(params.solver, bind)
                        .encode(own - 3, &mut pass, &run)
                }
            }
        }
    }
}
