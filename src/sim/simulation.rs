//! One simulation over either backend: the parameters, tank, obstacles, moving wall,
//! emitters and tool live here and are checked here, once; the backend only runs substeps.
//! The app, the CLI and the tests all drive this type.

use super::backend::{Backend, ParticleBuffers, PendingState, Substeps};
use super::emitter::{Emitter, Nozzles};
use super::error::SimError;
use super::fluid::Fluid;
use super::params::Params;
use super::pick::{PendingPick, Ray};
use super::setup::{
    check_container, check_emitters, check_obstacles, check_params, check_state, check_wall,
    MAX_PARTICLES,
};
use super::state::{Aabb, InitialState, MovingWall, Obstacle, ParticleState, Pointer};
use super::step::StepPlan;
use crate::gpu::{GpuContext, PassTimings};
use glam::Vec3;

/// Everything a simulation starts from; a scene builds one.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    pub state: InitialState,
    pub params: Params,
    /// Most particles the simulation holds: the emitters add up to it; at least the
    /// state's count.
    pub capacity: usize,
    /// Buffer room to allocate beyond `capacity`, so that later restarts up to it reuse
    /// the buffers (the builder's drags); the emitters never fill it.
    pub room: usize,
    pub obstacles: Vec<Obstacle>,
    pub wall: Option<MovingWall>,
    pub emitters: Vec<Emitter>,
}

impl Setup {
    /// Particles and parameters alone: no obstacles, wall or emitters.
    pub fn new(state: InitialState, params: Params) -> Self {
        Self {
            capacity: state.len(),
            room: 0,
            state,
            params,
            obstacles: Vec::new(),
            wall: None,
            emitters: Vec::new(),
        }
    }

    fn check(&self) -> Result<(), SimError> {
        check_state(&self.state, &self.params)?;
        check_obstacles(&self.obstacles)?;
        if self.buffers() > MAX_PARTICLES {
            return Err(SimError::TooManyParticles {
                requested: self.buffers(),
                max: MAX_PARTICLES,
            });
        }
        check_wall(self.wall)?;
        check_emitters(&self.emitters)
    }

    /// Particles the buffers are sized for.
    fn buffers(&self) -> usize {
        self.capacity.max(self.room)
    }
}

pub struct Simulation {
    backend: Box<dyn Backend>,
    world: World,
}

/// Everything but the particles: what the backend is handed each frame.
struct World {
    params: Params,
    spacing: f32,
    fluid: Fluid,
    container: Aabb,
    /// The moving wall and the tank's rest shape it moves from.
    wall: Option<(MovingWall, Aabb)>,
    obstacles: Vec<Obstacle>,
    pointer: Option<Pointer>,
    nozzles: Nozzles,
    /// Most particles the emitters fill up to: the setup's capacity, however large the
    /// buffers the backend reused.
    budget: usize,
    time: f64,
    last_plan: StepPlan,
}

impl World {
    fn new(setup: &Setup) -> Self {
        let spacing = setup.state.spacing;
        Self {
            fluid: Fluid::new(&setup.params, spacing),
            params: setup.params.clone(),
            spacing,
            container: setup.state.container,
            wall: setup.wall.map(|w| (w, setup.state.container)),
            obstacles: setup.obstacles.clone(),
            pointer: None,
            nozzles: Nozzles::new(&setup.emitters, spacing, setup.capacity),
            budget: setup.capacity,
            time: 0.0,
            last_plan: StepPlan::default(),
        }
    }
}

impl Simulation {
    /// On the GPU solver.
    pub fn gpu(ctx: &GpuContext, setup: &Setup) -> Result<Self, SimError> {
        setup.check()?;
        let backend = super::gpu::GpuBackend::new(ctx, &setup.state, setup.buffers())?;
        Ok(Self::start(Box::new(backend), setup))
    }

    /// On the CPU twin.
    pub fn cpu(setup: &Setup) -> Result<Self, SimError> {
        setup.check()?;
        let backend = super::cpu::CpuBackend::new(&setup.state, setup.buffers());
        Ok(Self::start(Box::new(backend), setup))
    }

    /// On any backend, such as the CPU twin behind a worker; it is handed the setup's
    /// particles.
    pub fn on(mut backend: Box<dyn Backend>, setup: &Setup) -> Result<Self, SimError> {
        setup.check()?;
        backend.load(&setup.state, setup.buffers())?;
        Ok(Self::start(backend, setup))
    }

    fn start(mut backend: Box<dyn Backend>, setup: &Setup) -> Self {
        backend.configure(&setup.params);
        backend.set_obstacles(&setup.obstacles);
        Self {
            backend,
            world: World::new(setup),
        }
    }

    /// Starts over from `setup` on the same backend, reusing its buffers when the new
    /// particles fit; refused (nothing changed) if `setup` is unusable.
    pub fn restart(&mut self, setup: &Setup) -> Result<(), SimError> {
        setup.check()?;
        self.backend.load(&setup.state, setup.buffers())?;
        self.backend.configure(&setup.params);
        self.backend.set_obstacles(&setup.obstacles);
        self.world = World::new(setup);
        Ok(())
    }

    pub fn describe(&self) -> String {
        self.backend.describe()
    }

    pub fn particle_count(&self) -> u32 {
        self.backend.particle_count()
    }

    pub fn capacity(&self) -> u32 {
        self.backend.capacity()
    }

    /// How many times the backend has allocated particle storage.
    pub fn allocations(&self) -> u32 {
        self.backend.allocations()
    }

    pub fn params(&self) -> &Params {
        &self.world.params
    }

    /// Particle spacing the fluid was filled at, m.
    /// What the gauges of `sim::probe` need to know of this simulation's water and solids.
    pub fn water(&self) -> super::probe::Water<'_> {
        super::probe::Water {
            h: self.params().smoothing_radius,
            spacing: self.spacing(),
            particle_volume: self.mass() / self.params().rest_density,
            tank: self.container(),
            obstacles: self.obstacles(),
        }
    }

    pub fn spacing(&self) -> f32 {
        self.world.spacing
    }

    /// Particle mass, kg.
    pub fn mass(&self) -> f32 {
        self.world.fluid.mass
    }

    /// Simulated seconds since the start.
    pub fn time(&self) -> f64 {
        self.world.time
    }

    /// The substep plan of the last [`Self::step`].
    pub fn last_plan(&self) -> StepPlan {
        self.world.last_plan
    }

    /// Replaces all parameters; refused (and nothing changed) if any is invalid.
    pub fn set_params(&mut self, params: &Params) -> Result<(), SimError> {
        check_params(params, self.world.spacing)?;
        self.backend.configure(params);
        self.world.fluid = Fluid::new(params, self.world.spacing);
        self.world.params = params.clone();
        Ok(())
    }

    pub fn container(&self) -> Aabb {
        self.world.container
    }

    /// Moves or resizes the tank; particles left outside are pushed back in.
    pub fn set_container(&mut self, container: Aabb) -> Result<(), SimError> {
        check_container(&container)?;
        if let Some((_, rest)) = &mut self.world.wall {
            *rest = container;
        }
        self.world.container = container;
        Ok(())
    }

    pub fn obstacles(&self) -> &[Obstacle] {
        &self.world.obstacles
    }

    /// Replaces the static obstacles; refused (nothing changed) if there are too many or one
    /// is not a finite, non-empty shape.
    pub fn set_obstacles(&mut self, obstacles: &[Obstacle]) -> Result<(), SimError> {
        check_obstacles(obstacles)?;
        self.backend.set_obstacles(obstacles);
        self.world.obstacles = obstacles.to_vec();
        Ok(())
    }

    /// Moves one tank wall back and forth from the current tank, or stops it (the tank
    /// returns to its rest shape).
    pub fn set_moving_wall(&mut self, wall: Option<MovingWall>) -> Result<(), SimError> {
        check_wall(wall)?;
        if let Some((_, rest)) = self.world.wall.take() {
            self.world.container = rest;
        }
        self.world.wall = wall.map(|w| (w, self.world.container));
        Ok(())
    }

    /// Turns the push/pull tool on at a point, or off with `None`; a non-finite point turns
    /// it off.
    pub fn set_pointer(&mut self, pointer: Option<Pointer>) {
        self.world.pointer = pointer.filter(|p| p.point.is_finite());
    }

    pub fn pointer(&self) -> Option<Pointer> {
        self.world.pointer
    }

    /// Adds particles (finite ones, up to the capacity); returns how many were added.
    pub fn emit(&mut self, positions: &[Vec3], velocities: &[Vec3]) -> usize {
        let room = self.room();
        let (p, v): (Vec<Vec3>, Vec<Vec3>) = positions
            .iter()
            .zip(velocities)
            .filter(|(p, v)| p.is_finite() && v.is_finite())
            .take(room)
            .map(|(p, v)| (*p, *v))
            .unzip();
        if !p.is_empty() {
            self.backend.append(&p, &v);
        }
        p.len()
    }

    /// Particles the emitters may still add: up to the setup's capacity, within the buffers.
    fn room(&self) -> usize {
        let most = (self.backend.capacity() as usize).min(self.world.budget);
        most.saturating_sub(self.backend.particle_count() as usize)
    }

    /// Advances one frame of `frame_seconds` wall time, split into substeps by the CFL plan;
    /// then the wall moves and the emitters add what they owe for the time simulated.
    pub fn step(&mut self, frame_seconds: f32) -> StepPlan {
        if let Some((wall, rest)) = self.world.wall {
            self.world.container = wall.container_at(rest, self.world.time);
        }
        let plan = self.world.params.plan(frame_seconds);
        self.run(plan.substeps, plan.dt);
        self.world.last_plan = plan;
        if !self.world.nozzles.is_empty() {
            let simulated = f64::from(plan.dt) * f64::from(plan.substeps);
            let room = self.room();
            let (p, v) = self
                .world
                .nozzles
                .spawn(simulated, self.world.spacing, room);
            self.emit(&p, &v);
        }
        plan
    }

    /// Advances exactly one substep of `dt` seconds (clamped to `0..=max_dt`).
    pub fn substep(&mut self, dt: f32) {
        let dt = if dt.is_finite() {
            dt.clamp(0.0, self.world.params.max_dt())
        } else {
            0.0
        };
        self.run(1, dt);
    }

    fn run(&mut self, substeps: u32, dt: f32) {
        let frame = Substeps {
            dt,
            params: &self.world.params,
            fluid: self.world.fluid,
            container: self.world.container,
            pointer: self.world.pointer,
        };
        self.backend.run(&frame, substeps);
        self.world.time += f64::from(dt) * f64::from(substeps);
    }

    /// Starts copying the particles back (for tests, the CLI, exports and the web API;
    /// never per frame). It holds no borrow of the simulation.
    pub fn start_read(&self) -> PendingState {
        self.backend.read()
    }

    /// Copies the particles back and waits for them.
    pub async fn read_state(&self) -> Result<ParticleState, SimError> {
        self.start_read().finish().await
    }

    /// The SPH density at each particle of `state` (read back from this simulation),
    /// measured on the CPU at the positions as they are: PBF's own density is the one its
    /// last iteration corrected from, so this is the measure both solvers share.
    pub fn measure_density(&self, state: &ParticleState) -> Vec<f32> {
        let positions: Vec<Vec3> = state.particles.iter().map(|p| p.position).collect();
        super::cpu::densities(
            &positions,
            &self.world.params,
            &self.world.fluid,
            &self.world.container,
            &self.world.obstacles,
        )
    }

    /// What PBF's iterations did over the latest frame the backend knows of (the GPU's
    /// arrive a frame or two late); none for WCSPH.
    pub fn solve(&mut self) -> Option<super::Solve> {
        if !super::solvers::kind(self.world.params.solver).iterates() {
            return None;
        }
        self.backend.solve()
    }

    /// Starts a pick: where `ray` first enters a particle sphere of `radius` (the particles
    /// as they stand after the last step).
    pub fn pick(&self, ray: Ray, radius: f32) -> PendingPick {
        self.backend.pick(ray, radius)
    }

    /// The particle buffers for a renderer, on the GPU backend.
    pub fn gpu_buffers(&self) -> Option<ParticleBuffers<'_>> {
        self.backend.gpu_buffers()
    }

    /// Memory the backend holds per particle, bytes.
    pub fn bytes_per_particle(&self) -> f64 {
        self.backend.bytes_per_particle()
    }

    pub fn has_timestamps(&self) -> bool {
        self.backend.has_timestamps()
    }

    pub fn set_profiling(&mut self, on: bool) {
        self.backend.set_profiling(on);
    }

    /// The latest per-pass GPU timings, where the backend has them.
    pub fn timings(&mut self) -> Option<PassTimings> {
        self.backend.timings()
    }

    /// Whether the backend can take the next frame: a caller that steps before it is
    /// queues frames behind a slow one.
    pub fn ready(&mut self) -> bool {
        self.backend.ready()
    }

    /// The particles' positions in host memory, on a backend that keeps them there.
    pub fn host_positions(&self) -> Option<&[Vec3]> {
        self.backend.host_positions()
    }

    /// Wall milliseconds the last frame's substeps took, where the backend measures them.
    pub fn step_ms(&self) -> Option<f32> {
        self.backend.step_ms()
    }

    /// Why the backend stopped working, once it has.
    pub fn failure(&self) -> Option<String> {
        self.backend.failure()
    }

    /// What the backend has to tell the user about how it runs, once.
    pub fn take_notice(&mut self) -> Option<String> {
        self.backend.take_notice()
    }

    /// Blocks until the backend has finished all submitted work.
    pub fn wait_idle(&self) {
        self.backend.wait_idle();
    }
}
