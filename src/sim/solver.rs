//! The GPU solver: buffers, pipelines, and one frame of substeps as a chain of compute passes.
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

use super::constants::{VEC4_BYTES, WORKGROUP_SIZE};
use super::error::SimError;
use super::gpu_util::{bind, dispatch, groups, pipeline, storage, Readback};
use super::layout::{Obstacles, SimParams};
use super::params::{Params, SortMethod, StepPlan, MAX_SUBSTEPS};
use super::pick::{GpuPicker, PendingPick, Ray};
use super::setup::{check_container, check_obstacles, check_params, check_state};
use super::sort::GpuSort;
use super::state::{
    Aabb, Fluid, InitialState, MovingWall, Obstacle, Particle, ParticleState, Pointer,
};
use super::timing::{GpuTimer, PassTimings, Stage};
use crate::gpu::GpuContext;
use crate::shaders;
use glam::{Vec3, Vec4};

pub struct Solver {
    device: wgpu::Device,
    queue: wgpu::Queue,
    params: Params,
    container: Aabb,
    spacing: f32,
    fluid: Fluid,
    count: u32,
    capacity: u32,
    pos: [wgpu::Buffer; 2],
    vel: [wgpu::Buffer; 2],
    density: wgpu::Buffer,
    recovered: wgpu::Buffer,
    uniforms: wgpu::Buffer,
    obstacle_block: wgpu::Buffer,
    obstacles: Vec<Obstacle>,
    /// The moving wall and the tank's rest shape it moves from.
    wall: Option<(MovingWall, Aabb)>,
    sort: GpuSort,
    passes: Passes,
    picker: GpuPicker,
    pointer: Option<Pointer>,
    /// Which ping-pong set holds the current state.
    cur: usize,
    timer: Option<GpuTimer>,
    profiling: bool,
    last_plan: StepPlan,
    time: f64,
}

/// Pipelines with one bind group per ping-pong parity.
struct Passes {
    predict: (wgpu::ComputePipeline, [wgpu::BindGroup; 2]),
    reorder: (wgpu::ComputePipeline, [wgpu::BindGroup; 2]),
    density: (wgpu::ComputePipeline, [wgpu::BindGroup; 2]),
    pressure: (wgpu::ComputePipeline, [wgpu::BindGroup; 2]),
    integrate: (wgpu::ComputePipeline, [wgpu::BindGroup; 2]),
}

fn vec4s(v: &[Vec3], w: impl Fn(usize) -> f32) -> Vec<Vec4> {
    v.iter().enumerate().map(|(i, p)| p.extend(w(i))).collect()
}

impl Solver {
    pub fn new(ctx: &GpuContext, state: &InitialState, params: &Params) -> Result<Self, SimError> {
        Self::with_capacity(ctx, state, params, state.len())
    }

    /// A solver with room for `capacity` particles, so that [`Self::emit`] can add more to the
    /// ones `state` starts with.
    pub fn with_capacity(
        ctx: &GpuContext,
        state: &InitialState,
        params: &Params,
        capacity: usize,
    ) -> Result<Self, SimError> {
        check_state(state, params)?;
        let device = ctx.device.clone();
        let queue = ctx.queue.clone();
        let limits = device.limits();
        let max = ((limits.max_storage_buffer_binding_size / (2 * VEC4_BYTES)) as usize)
            .min(super::setup::MAX_PARTICLES);
        let capacity = capacity.max(state.len());
        if capacity > max {
            return Err(SimError::TooManyParticles {
                requested: capacity,
                max,
            });
        }
        let count = state.len() as u32;
        let capacity = capacity as u32;
        let bytes = u64::from(capacity) * VEC4_BYTES;
        let pos = [
            storage(&device, "pos 0", bytes),
            storage(&device, "pos 1", bytes),
        ];
        let vel = [
            storage(&device, "vel 0", bytes),
            storage(&device, "vel 1", bytes),
        ];
        // The id rides in pos.w as an exact float (ids < 2²⁴ by MAX_PARTICLES).
        queue.write_buffer(
            &pos[0],
            0,
            bytemuck::cast_slice(&vec4s(&state.positions, |i| i as f32)),
        );
        queue.write_buffer(
            &vel[0],
            0,
            bytemuck::cast_slice(&vec4s(&state.velocities, |_| 0.0)),
        );
        let density = storage(&device, "density", u64::from(capacity) * 8);
        let recovered = storage(&device, "recovered", 4);
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sim params"),
            size: std::mem::size_of::<SimParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let obstacle_block = super::gpu_util::uniform(&device, "obstacles", &Obstacles::new(&[]));
        let mut sort = GpuSort::new(&device, capacity, capacity);
        sort.set_count(&queue, count);
        sort.prepare(&device, params.sort);
        let passes = Passes::new(
            &device,
            &uniforms,
            &obstacle_block,
            &pos,
            &vel,
            &density,
            &recovered,
            &sort,
        );
        let picker = GpuPicker::new(&device, [&pos[0], &pos[1]]);
        let timer = ctx
            .timestamps
            .then(|| GpuTimer::new(&device, &queue, &Stage::NAMES, MAX_SUBSTEPS));
        Ok(Self {
            fluid: Fluid::new(params, state.spacing),
            device,
            queue,
            params: params.clone(),
            container: state.container,
            spacing: state.spacing,
            count,
            capacity,
            pos,
            vel,
            density,
            recovered,
            uniforms,
            obstacle_block,
            obstacles: Vec::new(),
            wall: None,
            sort,
            passes,
            picker,
            pointer: None,
            cur: 0,
            timer,
            profiling: false,
            last_plan: StepPlan {
                substeps: 0,
                dt: 0.0,
                slowed: false,
            },
            time: 0.0,
        })
    }

    pub fn particle_count(&self) -> u32 {
        self.count
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn container(&self) -> Aabb {
        self.container
    }

    /// Particle mass, kg.
    pub fn mass(&self) -> f32 {
        self.fluid.mass
    }

    /// Simulated seconds since creation.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The substep plan of the last [`Self::step`].
    pub fn last_plan(&self) -> StepPlan {
        self.last_plan
    }

    /// Replaces all parameters; refused (and nothing changed) if any is invalid.
    pub fn set_params(&mut self, params: &Params) -> Result<(), SimError> {
        check_params(params, self.spacing)?;
        self.sort.prepare(&self.device, params.sort);
        self.fluid = Fluid::new(params, self.spacing);
        self.params = params.clone();
        Ok(())
    }

    /// Moves or resizes the container; particles left outside are pushed back in.
    pub fn set_container(&mut self, container: Aabb) -> Result<(), SimError> {
        check_container(&container)?;
        if let Some((_, rest)) = &mut self.wall {
            *rest = container;
        }
        self.container = container;
        Ok(())
    }

    /// Most particles this solver holds.
    pub fn capacity(&self) -> u32 {
        self.capacity
    }

    /// Adds particles (up to the capacity) at rest positions and velocities given; returns how
    /// many were added. Non-finite ones are skipped.
    pub fn emit(&mut self, positions: &[Vec3], velocities: &[Vec3]) -> usize {
        let room = (self.capacity - self.count) as usize;
        let new: Vec<(Vec3, Vec3)> = positions
            .iter()
            .zip(velocities)
            .filter(|(p, v)| p.is_finite() && v.is_finite())
            .take(room)
            .map(|(p, v)| (*p, *v))
            .collect();
        if new.is_empty() {
            return 0;
        }
        let first = self.count;
        let pos: Vec<Vec4> = new
            .iter()
            .enumerate()
            .map(|(i, (p, _))| p.extend((first as usize + i) as f32))
            .collect();
        let vel: Vec<Vec4> = new.iter().map(|(_, v)| v.extend(0.0)).collect();
        let at = u64::from(first) * VEC4_BYTES;
        self.queue
            .write_buffer(&self.pos[self.cur], at, bytemuck::cast_slice(&pos));
        self.queue
            .write_buffer(&self.vel[self.cur], at, bytemuck::cast_slice(&vel));
        self.count += new.len() as u32;
        self.sort.set_count(&self.queue, self.count);
        new.len()
    }

    /// Moves one tank wall back and forth from the current container, or stops it (the tank
    /// returns to its rest shape).
    pub fn set_moving_wall(&mut self, wall: Option<MovingWall>) -> Result<(), SimError> {
        if let Some((_, rest)) = self.wall.take() {
            self.container = rest;
        }
        if let Some(w) = wall {
            if !w.is_valid() {
                return Err(SimError::State(
                    "a moving wall needs axis 0..=2, a finite amplitude within ±100 m and a period of at least 0.05 s".into(),
                ));
            }
            self.wall = Some((w, self.container));
        }
        Ok(())
    }

    /// Replaces the static obstacles; refused (nothing changed) if there are more than
    /// `MAX_OBSTACLES` or one is not a finite, non-empty shape.
    pub fn set_obstacles(&mut self, obstacles: &[Obstacle]) -> Result<(), SimError> {
        check_obstacles(obstacles)?;
        self.queue.write_buffer(
            &self.obstacle_block,
            0,
            bytemuck::bytes_of(&Obstacles::new(obstacles)),
        );
        self.obstacles = obstacles.to_vec();
        Ok(())
    }

    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Turns the push/pull tool on at a point, or off with `None`; a non-finite point is
    /// ignored (the tool turns off).
    pub fn set_pointer(&mut self, pointer: Option<Pointer>) {
        self.pointer = pointer.filter(|p| p.point.is_finite());
    }

    pub fn pointer(&self) -> Option<Pointer> {
        self.pointer
    }

    /// Starts a GPU pick: where `ray` first enters a particle sphere of `radius` (the
    /// particles as they stand after the last submitted step).
    pub fn pick(&self, ray: Ray, radius: f32) -> PendingPick {
        self.picker
            .pick(&self.device, &self.queue, self.cur, self.count, ray, radius)
    }

    /// Particle spacing the fluid was filled at, m.
    pub fn spacing(&self) -> f32 {
        self.spacing
    }

    pub fn set_sort(&mut self, method: SortMethod) {
        self.sort.prepare(&self.device, method);
        self.params.sort = method;
    }

    /// GPU memory the solver holds per particle, bytes, all buffers included.
    pub fn bytes_per_particle(&self) -> f64 {
        4.0 * VEC4_BYTES as f64 + 8.0 + self.sort.bytes_per_item()
    }

    /// Whether this adapter can time passes.
    pub fn has_timestamps(&self) -> bool {
        self.timer.is_some()
    }

    /// Records per-pass GPU time on frames where no earlier readback is pending.
    pub fn set_profiling(&mut self, on: bool) {
        self.profiling = on && self.timer.is_some();
    }

    /// The latest complete per-pass timings, if profiling is on and the adapter has timestamps.
    pub fn timings(&mut self) -> Option<PassTimings> {
        self.timer.as_mut()?.latest()
    }

    /// Advances one frame of `frame_seconds` wall time, split into substeps by the CFL plan.
    pub fn step(&mut self, frame_seconds: f32) -> StepPlan {
        if let Some((wall, rest)) = self.wall {
            self.container = wall.container_at(rest, self.time);
        }
        let plan = self.params.plan(frame_seconds);
        self.run(plan.substeps, plan.dt);
        self.last_plan = plan;
        plan
    }

    /// Advances exactly one substep of `dt` seconds (clamped to `0..=max_dt`).
    pub fn substep(&mut self, dt: f32) {
        let dt = if dt.is_finite() {
            dt.clamp(0.0, self.params.max_dt())
        } else {
            0.0
        };
        self.run(1, dt);
    }

    fn run(&mut self, substeps: u32, dt: f32) {
        let uniforms = SimParams::new(
            &self.params,
            &self.fluid,
            &self.container,
            self.count,
            self.capacity,
            dt,
            self.pointer,
        );
        self.queue
            .write_buffer(&self.uniforms, 0, bytemuck::bytes_of(&uniforms));
        let timed = self.profiling && self.timer.as_mut().is_some_and(|t| t.can_record());
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("solver frame"),
            });
        for s in 0..substeps {
            self.encode_substep(&mut encoder, timed.then_some(s));
            self.cur = 1 - self.cur;
        }
        if timed {
            if let Some(t) = self.timer.as_mut() {
                t.resolve(&mut encoder, substeps);
            }
        }
        self.queue.submit([encoder.finish()]);
        if timed {
            if let Some(t) = &self.timer {
                t.map();
            }
        }
        self.time += f64::from(dt) * f64::from(substeps);
    }

    fn encode_substep(&self, encoder: &mut wgpu::CommandEncoder, timed: Option<u32>) {
        let c = self.cur;
        let n = groups(self.count, WORKGROUP_SIZE);
        let p = &self.passes;
        for (s, stage) in Stage::ALL.iter().enumerate() {
            let timestamp_writes = match (timed, &self.timer) {
                (Some(sub), Some(t)) => Some(t.writes(sub, s)),
                _ => None,
            };
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(stage.name()),
                timestamp_writes,
            });
            match stage {
                Stage::Predict => dispatch(&mut pass, &p.predict.0, &p.predict.1[c], n),
                Stage::Sort => self.sort.encode(&mut pass, self.params.sort),
                Stage::Reorder => dispatch(&mut pass, &p.reorder.0, &p.reorder.1[c], n),
                Stage::Density => dispatch(&mut pass, &p.density.0, &p.density.1[c], n),
                Stage::Pressure => dispatch(&mut pass, &p.pressure.0, &p.pressure.1[c], n),
                Stage::Integrate => dispatch(&mut pass, &p.integrate.0, &p.integrate.1[c], n),
            }
        }
    }

    /// Buffers the renderer can draw from without copying: current positions (`xyz`, id in
    /// `w`) and velocities, `vec4<f32>` each, valid after the last submitted step.
    pub fn current_buffers(&self) -> (&wgpu::Buffer, &wgpu::Buffer) {
        (&self.pos[self.cur], &self.vel[self.cur])
    }

    /// Starts copying the particles back to the CPU (for tests, the CLI, exports and the web
    /// API; never per frame). The copy holds no borrow of the solver.
    pub fn start_read(&self) -> StateReadback {
        let n = self.count as usize;
        let mut encoder = self.device.create_command_encoder(&Default::default());
        let d = &self.device;
        let pos = Readback::encode(d, &mut encoder, &self.pos[self.cur], n);
        let vel = Readback::encode(d, &mut encoder, &self.vel[self.cur], n);
        let density = Readback::encode(d, &mut encoder, &self.density, n);
        let recovered = Readback::encode(d, &mut encoder, &self.recovered, 1);
        self.queue.submit([encoder.finish()]);
        StateReadback {
            device: self.device.clone(),
            pos: pos.map(),
            vel: vel.map(),
            density: density.map(),
            recovered: recovered.map(),
        }
    }

    /// Copies the particles back to the CPU and waits for them.
    pub async fn read_state(&self) -> Result<ParticleState, SimError> {
        self.start_read().finish().await
    }

    /// Blocks until the GPU has finished all submitted work (native only).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait_idle(&self) {
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }

    /// The sort buffers, for tests that check the neighbour structure directly.
    pub fn sort_buffers(&self) -> &GpuSort {
        &self.sort
    }
}

/// The particles on their way back from the GPU; see [`Solver::start_read`].
pub struct StateReadback {
    device: wgpu::Device,
    pos: Readback<Vec4>,
    vel: Readback<Vec4>,
    density: Readback<[f32; 2]>,
    recovered: Readback<u32>,
}

impl StateReadback {
    pub async fn finish(self) -> Result<ParticleState, SimError> {
        let d = &self.device;
        let failed = |_| SimError::Readback;
        let pos = self.pos.wait(d).await.map_err(failed)?;
        let vel = self.vel.wait(d).await.map_err(failed)?;
        let density = self.density.wait(d).await.map_err(failed)?;
        let recovered = self.recovered.wait(d).await.map_err(failed)?;
        let particles = pos
            .iter()
            .zip(&vel)
            .zip(&density)
            .map(|((p, v), d)| Particle {
                id: p.w as u32,
                position: p.truncate(),
                velocity: v.truncate(),
                density: d[0],
                near_density: d[1],
            })
            .collect();
        Ok(ParticleState {
            particles,
            recovered: recovered.first().copied().unwrap_or(0),
        })
    }
}

impl Passes {
    #[allow(clippy::too_many_arguments)]
    fn new(
        device: &wgpu::Device,
        uniforms: &wgpu::Buffer,
        obstacles: &wgpu::Buffer,
        pos: &[wgpu::Buffer; 2],
        vel: &[wgpu::Buffer; 2],
        density: &wgpu::Buffer,
        recovered: &wgpu::Buffer,
        sort: &GpuSort,
    ) -> Self {
        let build = |source: shaders::ShaderModuleSource,
                     bindings: [Vec<(u32, &wgpu::Buffer)>; 2]| {
            let module = source.create(device);
            let p = pipeline(device, &module, "main");
            let [b0, b1] = bindings;
            let bgs = [bind(device, &p, &b0), bind(device, &p, &b1)];
            (p, bgs)
        };
        let u = uniforms;
        Self {
            predict: build(
                shaders::PREDICT,
                [0, 1].map(|c| {
                    vec![
                        (0, u),
                        (1, &pos[c]),
                        (2, &vel[c]),
                        (3, &pos[1 - c]),
                        (4, &sort.keys),
                    ]
                }),
            ),
            reorder: build(
                shaders::REORDER,
                [0, 1].map(|c| {
                    vec![
                        (0, u),
                        (1, &sort.order),
                        (2, &pos[1 - c]),
                        (3, &vel[c]),
                        (4, &pos[c]),
                        (5, &vel[1 - c]),
                    ]
                }),
            ),
            density: build(
                shaders::DENSITY,
                [0, 1].map(|c| vec![(0, u), (1, &sort.offsets), (2, &pos[c]), (3, density)]),
            ),
            pressure: build(
                shaders::PRESSURE,
                [0, 1].map(|c| {
                    vec![
                        (0, u),
                        (1, &sort.offsets),
                        (2, &pos[c]),
                        (3, density),
                        (4, &vel[1 - c]),
                        (5, &vel[c]),
                    ]
                }),
            ),
            integrate: build(
                shaders::INTEGRATE,
                [0, 1].map(|c| {
                    vec![
                        (0, u),
                        (1, &sort.offsets),
                        (2, &pos[c]),
                        (3, density),
                        (4, &vel[c]),
                        (5, &vel[1 - c]),
                        (6, &pos[1 - c]),
                        (7, recovered),
                        (8, obstacles),
                    ]
                }),
            ),
        }
    }
}
