//! The CPU twin: the same substep as the GPU passes, in plain Rust, with the same grid,
//! kernels, sort and order of floating-point operations. It is the oracle for the GPU tests
//! and the reference for the physics tests. Particle loops run on rayon's pool (on the web
//! without threads, rayon runs them on the calling thread).

use super::backend::{Backend, PendingState, Substeps};
use super::constants::PULL_DAMPING;
use super::convergence::Solve;
use super::error::SimError;
use super::fluid::Fluid;
use super::layout::SimParams;
use super::params::Params;
use super::pick::{nearest_hit, PendingPick, Ray};
use super::solvers;
use super::state::{Aabb, InitialState, Obstacle, Particle, ParticleState};
use glam::Vec3;
use rayon::prelude::*;

pub(crate) mod collision;
pub(crate) mod forces;
pub mod neighbours;

use collision::{slide, sweep};
pub use neighbours::{density_at, Neighbours, Stepped};

pub struct CpuBackend {
    ids: Vec<u32>,
    pos: Vec<Vec3>,
    vel: Vec<Vec3>,
    /// PBF: each particle's last pressure over its rest density, −λ/dt² (m²/s²), which the
    /// next substep starts from; the GPU carries it in `vel.w`.
    pressure: Vec<f32>,
    density: Vec<[f32; 2]>,
    /// What PBF's iterations did over the last frame.
    solve: Option<Solve>,
    /// The parameters last configured and the last substep's pressure gain, which say what
    /// a read-back pressure is.
    params: Params,
    gain: f32,
    recovered: u32,
    obstacles: Vec<Obstacle>,
    capacity: usize,
    allocations: u32,
}

/// SPH density `ρ = m Σ W + ρ0 κ Γ` (the solids' share included) at each of `positions`, in
/// their order: the density pass of the twin, run on positions read back from either solver,
/// so both are measured alike at the positions they end a step with.
pub fn densities(
    positions: &[Vec3],
    params: &Params,
    fluid: &Fluid,
    container: &Aabb,
    obstacles: &[Obstacle],
) -> Vec<f32> {
    let n = positions.len();
    let u = SimParams::new(params, fluid, container, n as u32, n as u32, 0.0, None);
    let grid = u.grid();
    let keys: Vec<u32> = positions
        .iter()
        .map(|p| grid.key(grid.cell_of(*p)))
        .collect();
    let (order, offsets) = counting_sort(&keys, grid.cell_count());
    let pred: Vec<Vec3> = order.iter().map(|&s| positions[s as usize]).collect();
    let nb = Neighbours::new(&u, grid, obstacles, &offsets, &pred);
    let sorted: Vec<f32> = (0..n)
        .into_par_iter()
        .map(|i| density_at(&nb, i)[0])
        .collect();
    let mut out = vec![0.0; n];
    for (slot, &i) in order.iter().enumerate() {
        out[i as usize] = sorted[slot];
    }
    out
}

/// Stable counting sort of keys `< table_size`: returns `(order, offsets)`.
pub fn counting_sort(keys: &[u32], table_size: u32) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; table_size as usize + 1];
    for &k in keys {
        offsets[k as usize] += 1;
    }
    let mut sum = 0;
    for o in offsets.iter_mut() {
        let c = *o;
        *o = sum;
        sum += c;
    }
    let mut next = offsets.clone();
    let mut order = vec![0u32; keys.len()];
    for (i, &k) in keys.iter().enumerate() {
        order[next[k as usize] as usize] = i as u32;
        next[k as usize] += 1;
    }
    (order, offsets)
}

impl CpuBackend {
    pub fn new(state: &InitialState, capacity: usize) -> Self {
        let mut b = Self {
            ids: Vec::new(),
            pos: Vec::new(),
            vel: Vec::new(),
            pressure: Vec::new(),
            density: Vec::new(),
            solve: None,
            params: Params::default(),
            gain: 1.0,
            recovered: 0,
            obstacles: Vec::new(),
            capacity: 0,
            allocations: 0,
        };
        b.fill(state, capacity);
        b
    }

    fn fill(&mut self, state: &InitialState, capacity: usize) {
        let n = state.len();
        let capacity = capacity.max(n);
        if capacity > self.capacity {
            self.allocations += 1;
            self.capacity = capacity;
        }
        self.ids = (0..n as u32).collect();
        self.pos = state.positions.clone();
        self.vel = state.velocities.clone();
        self.pressure = vec![0.0; n];
        self.density = vec![[0.0; 2]; n];
        self.recovered = 0;
    }

    fn substep(&mut self, frame: &Substeps<'_>) {
        let n = self.pos.len();
        let u = SimParams::new(
            frame.params,
            &frame.fluid,
            &frame.container,
            n as u32,
            self.capacity as u32,
            frame.dt,
            frame.pointer,
        );
        let dt = frame.dt;
        let grid = u.grid();

        // predict
        let mut keys = Vec::with_capacity(n);
        let mut pred = Vec::with_capacity(n);
        for i in 0..n {
            let x = self.pos[i];
            let mut v = self.vel[i] + external_accel(&u, x, self.vel[i]) * dt;
            let mut p = x + v * dt;
            let hit = sweep(&self.obstacles, u.bounds(), x, v * dt);
            if hit.t < 1.0 {
                p = slide(x, v * dt, &hit);
                v = (p - x) * u.inv_dt;
            }
            self.vel[i] = v;
            pred.push(p);
            keys.push(grid.key(grid.cell_of(p)));
        }

        // sort and reorder
        let (order, offsets) = counting_sort(&keys, grid.cell_count());
        let pred: Vec<Vec3> = order.iter().map(|&s| pred[s as usize]).collect();
        let vpred: Vec<Vec3> = order.iter().map(|&s| self.vel[s as usize]).collect();
        let pressure: Vec<f32> = order.iter().map(|&s| self.pressure[s as usize]).collect();
        self.ids = order.iter().map(|&s| self.ids[s as usize]).collect();
        let nb = Neighbours::new(&u, grid, &self.obstacles, &offsets, &pred);

        let out = solvers::kind(frame.params.solver).cpu_step(&nb, &self.ids, &vpred, &pressure);
        self.density = out.density;
        self.pos = out.pos;
        self.vel = out.vel;
        self.pressure = out.pressure;
        self.recovered += out.recovered;
        if let Some(s) = out.solve {
            self.solve = Some(self.solve.map_or(s, |f| f.then(s)));
        }
    }

    /// Positions and velocities in the order of the particles' ids.
    pub fn positions_velocities(&self) -> (Vec<Vec3>, Vec<Vec3>) {
        let mut pos = vec![Vec3::ZERO; self.pos.len()];
        let mut vel = pos.clone();
        for (i, &id) in self.ids.iter().enumerate() {
            pos[id as usize] = self.pos[i];
            vel[id as usize] = self.vel[i];
        }
        (pos, vel)
    }

    fn state(&self, params: &Params) -> ParticleState {
        let model = solvers::PressureModel::new(params, self.gain);
        ParticleState {
            particles: (0..self.pos.len())
                .map(|i| Particle {
                    id: self.ids[i],
                    position: self.pos[i],
                    velocity: self.vel[i],
                    density: self.density[i][0],
                    near_density: self.density[i][1],
                    pressure: model.of(self.density[i][0], self.pressure[i]),
                })
                .collect(),
            recovered: self.recovered,
        }
    }
}

impl Backend for CpuBackend {
    fn describe(&self) -> String {
        format!("CPU twin ({} threads)", rayon::current_num_threads())
    }

    fn particle_count(&self) -> u32 {
        self.pos.len() as u32
    }

    fn capacity(&self) -> u32 {
        self.capacity as u32
    }

    fn load(&mut self, state: &InitialState, capacity: usize) -> Result<(), SimError> {
        self.fill(state, capacity);
        Ok(())
    }

    fn append(&mut self, positions: &[Vec3], velocities: &[Vec3]) {
        for (p, v) in positions.iter().zip(velocities) {
            self.ids.push(self.pos.len() as u32);
            self.pos.push(*p);
            self.vel.push(*v);
            self.pressure.push(0.0);
            self.density.push([0.0; 2]);
        }
    }

    fn set_obstacles(&mut self, obstacles: &[Obstacle]) {
        self.obstacles = obstacles.to_vec();
    }

    /// The twin always sorts by counting; both GPU sorts yield the same structure.
    fn configure(&mut self, params: &Params) {
        self.params = params.clone();
    }

    fn run(&mut self, frame: &Substeps<'_>, substeps: u32) {
        self.solve = None;
        self.gain = frame.fluid.pressure_gain;
        for _ in 0..substeps {
            self.substep(frame);
        }
    }

    fn read(&self) -> PendingState {
        PendingState::Ready(self.state(&self.params))
    }

    fn solve(&mut self) -> Option<Solve> {
        self.solve
    }

    fn pick(&self, ray: Ray, radius: f32) -> PendingPick {
        PendingPick::ready(ray, nearest_hit(self.pos.iter().copied(), ray, radius))
    }

    /// Ids, positions, velocities and densities.
    fn bytes_per_particle(&self) -> f64 {
        4.0 + 12.0 + 12.0 + 8.0
    }

    fn allocations(&self) -> u32 {
        self.allocations
    }

    fn host_positions(&self) -> Option<&[Vec3]> {
        Some(&self.pos)
    }
}

/// Gravity plus the push/pull tool, as `external_accel` in `common.wgsl`.
fn external_accel(u: &SimParams, x: Vec3, v: Vec3) -> Vec3 {
    let g = Vec3::from_slice(&u.gravity[..3]);
    let a = u.pointer_accel;
    let radius = u.pointer[3];
    let d = Vec3::from_slice(&u.pointer[..3]) - x;
    let r = d.length();
    if a == 0.0 || r >= radius {
        return g;
    }
    let falloff = 1.0 - r / radius;
    let dir = d / r.max(1e-6);
    if a > 0.0 {
        return g - a * falloff * dir;
    }
    g * (1.0 - falloff) + falloff * (-a * dir - PULL_DAMPING * v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Solver;

    #[test]
    fn non_finite_particles_are_recovered_not_spread() {
        let positions = (0..64)
            .map(|i| Vec3::new((i % 4) as f32, ((i / 4) % 4) as f32, (i / 16) as f32) * 0.02 + 0.1)
            .collect();
        let container = crate::sim::Aabb::new(Vec3::ZERO, Vec3::splat(0.5));
        // Values the simulation's checks refuse, planted as a broken substep would leave them.
        let mut state = InitialState::at_rest(positions, container, 0.02);
        state.velocities[5] = Vec3::new(f32::NAN, 0.0, 0.0);
        state.positions[9] = Vec3::splat(f32::INFINITY);
        for solver in Solver::ALL.iter().copied() {
            let mut backend = CpuBackend::new(&state, 64);
            let params = Params {
                solver,
                ..Params::default()
            };
            backend.configure(&params);
            let frame = Substeps {
                dt: 1e-4,
                params: &params,
                fluid: crate::sim::fluid::Fluid::new(&params, 0.02),
                container,
                pointer: None,
            };
            backend.run(&frame, 1);
            let s = backend.state(&params);
            assert!(s.recovered >= 2, "{solver:?}: recovered {}", s.recovered);
            backend.run(&frame, 20);
            let s = backend.state(&params);
            assert!(s
                .particles
                .iter()
                .all(|p| p.position.is_finite() && p.velocity.is_finite()));
            assert!(s.particles.iter().all(|p| container.contains(p.position)));
        }
    }

    #[test]
    fn counting_sort_is_stable_and_complete() {
        let keys = [3, 1, 3, 0, 1, 3];
        let (order, offsets) = counting_sort(&keys, 5);
        assert_eq!(order, vec![3, 1, 4, 0, 2, 5]);
        assert_eq!(offsets, vec![0, 1, 3, 3, 6, 6]);
    }
}
