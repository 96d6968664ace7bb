//! The CPU twin: the same substep as the GPU passes, in plain Rust, with the same grid,
//! kernels, sort and order of floating-point operations. It is the oracle for the GPU tests
//! and the reference for the physics tests. Particle loops run on rayon's pool (on the web
//! without threads, rayon runs them on the calling thread).

use super::backend::{Backend, PendingState, Solve, Substeps};
use super::boundary::{Share, Solids, Table};
use super::constants::PULL_DAMPING;
use super::error::SimError;
use super::fluid::Fluid;
use super::grid::Grid;
use super::layout::SimParams;
use super::params::{Params, Solver};
use super::pick::{nearest_hit, PendingPick, Ray};
use super::state::{Aabb, InitialState, Obstacle, Particle, ParticleState};
use glam::Vec3;
use rayon::prelude::*;

mod forces;
mod pbf;
mod wcsph;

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

/// The neighbour lists one substep builds, as `list.wgsl` does: for each sorted particle,
/// the particles within `h` of it at the sorted positions, itself included, in the GPU's walk
/// order (the GPU walks the grid again for a particle whose list overflows; the order and
/// the set are the same).
pub struct Neighbours<'a> {
    pub u: &'a SimParams,
    pub obstacles: &'a [Obstacle],
    pub pred: &'a [Vec3],
    lists: Vec<Vec<u32>>,
}

impl Neighbours<'_> {
    /// The solids' share of the kernel at `x`, fitted to the lattice, and its gradient, as
    /// `boundary` in `boundary.wgsl`.
    pub fn boundary(&self, x: Vec3) -> Share {
        Solids {
            tank: self.u.bounds(),
            obstacles: self.obstacles,
            h: self.u.h,
            fit: self.u.calibration(),
        }
        .share(Table::get(), x)
    }
}

impl<'a> Neighbours<'a> {
    /// Lists for `pred`, sorted by key of `grid` with `offsets` from [`counting_sort`].
    pub fn new(
        u: &'a SimParams,
        grid: Grid,
        obstacles: &'a [Obstacle],
        offsets: &[u32],
        pred: &'a [Vec3],
    ) -> Self {
        let lists = (0..pred.len())
            .into_par_iter()
            .map(|i| {
                let pi = pred[i];
                let mut list = Vec::new();
                for (first, last) in grid.rows(grid.cell_of(pi)) {
                    for j in offsets[first as usize]..offsets[last as usize + 1] {
                        let d = pred[j as usize] - pi;
                        if d.dot(d) < u.h2 {
                            list.push(j);
                        }
                    }
                }
                list
            })
            .collect();
        Self {
            u,
            obstacles,
            pred,
            lists,
        }
    }

    /// Calls `f(j, x_j − x_i, r²)` for every listed neighbour of `i`, itself included, in the
    /// GPU's order.
    pub fn for_each(&self, i: usize, f: impl FnMut(usize, Vec3, f32)) {
        self.each(i, self.pred, f);
    }

    /// The same with distances between the positions `at` (which the PBF iterations move):
    /// a listed neighbour that has left `h` is skipped.
    pub fn each(&self, i: usize, at: &[Vec3], mut f: impl FnMut(usize, Vec3, f32)) {
        let pi = at[i];
        for &j in &self.lists[i] {
            let d = at[j as usize] - pi;
            let r2 = d.dot(d);
            if r2 < self.u.h2 {
                f(j as usize, d, r2);
            }
        }
    }
}

/// What a solver's passes after the sort leave, in sorted order.
struct Stepped {
    density: Vec<[f32; 2]>,
    pos: Vec<Vec3>,
    vel: Vec<Vec3>,
    /// PBF: the pressure the next substep starts from (see [`CpuBackend::pressure`]).
    pressure: Vec<f32>,
    /// Particles recovered from a non-finite state this substep.
    recovered: u32,
    /// PBF: the iterations it ran and the compression it last measured.
    solve: Option<Solve>,
}

/// Unit vector from j to i at distance `r` (`d` = x_i − x_j), as `pair_dir` in
/// `neighbours.wgsl`: coincident particles get an antisymmetric direction ordered by id.
fn pair_dir(u: &SimParams, d: Vec3, r: f32, id_i: u32, id_j: u32) -> Vec3 {
    if r > 1e-6 * u.h {
        d / r
    } else {
        Vec3::new(0.0, if id_i > id_j { 1.0 } else { -1.0 }, 0.0)
    }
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
        .map(|i| wcsph::density_at(&nb, i)[0])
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

        let out = match frame.params.solver {
            Solver::Wcsph => wcsph::step(&nb, &self.ids, &vpred),
            Solver::Pbf => pbf::step(&nb, &self.ids, &vpred, &pressure),
        };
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
        let model = params.pressure_model(self.gain);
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

/// A box's extent for the inside tests, as `reach_lo`/`reach_hi` in `collide.wgsl`: a face
/// on or past a tank wall reaches on beyond it.
fn reach(min: Vec3, max: Vec3, (lo, hi): (Vec3, Vec3)) -> (Vec3, Vec3) {
    (
        Vec3::select(min.cmple(lo), Vec3::splat(-3.4e38), min),
        Vec3::select(max.cmpge(hi), Vec3::splat(3.4e38), max),
    )
}

/// Where a move by `d` from `x` first enters an obstacle, as `Hit` in `collide.wgsl`.
pub(super) struct Hit {
    t: f32,
    n: Vec3,
    /// The box face's axis and coordinate; none for a sphere.
    plane: Option<(usize, f32)>,
}

/// Radii outside a sphere's surface below which a particle is not swept, as in the WGSL.
const SPHERE_MARGIN: f32 = 1e-4;

/// As `sweep` in `collide.wgsl`.
pub(super) fn sweep(obstacles: &[Obstacle], tank: (Vec3, Vec3), x: Vec3, d: Vec3) -> Hit {
    let mut hit = Hit {
        t: 1.0,
        n: Vec3::ZERO,
        plane: None,
    };
    for o in obstacles {
        match *o {
            Obstacle::Sphere { centre, radius } => {
                let m = x - centre;
                let c = m.dot(m) - radius * radius;
                let b = m.dot(d);
                let a = d.dot(d);
                let disc = b * b - a * c;
                if c > 2.0 * SPHERE_MARGIN * radius * radius && b < 0.0 && disc >= 0.0 {
                    let t = (-b - disc.sqrt()) / a;
                    if t < hit.t {
                        hit = Hit {
                            t,
                            n: (m + t * d).normalize(),
                            plane: None,
                        };
                    }
                }
            }
            Obstacle::Box { min, max } => {
                let (min, max) = reach(min, max, tank);
                if !(x.cmple(min).any() || x.cmpge(max).any()) {
                    continue;
                }
                let (mut t0, mut t1) = (0.0f32, 1.0f32);
                let mut entry = None;
                for axis in 0..3 {
                    if d[axis].abs() < 1e-12 {
                        if x[axis] <= min[axis] || x[axis] >= max[axis] {
                            t1 = -1.0;
                        }
                        continue;
                    }
                    let ta = (min[axis] - x[axis]) / d[axis];
                    let tb = (max[axis] - x[axis]) / d[axis];
                    let enter = ta.min(tb);
                    if enter >= t0 {
                        t0 = enter;
                        let mut n = Vec3::ZERO;
                        let into = d[axis] > 0.0;
                        n[axis] = if into { -1.0 } else { 1.0 };
                        let face = if into { min[axis] } else { max[axis] };
                        entry = Some(Hit {
                            t: enter,
                            n,
                            plane: Some((axis, face)),
                        });
                    }
                    t1 = t1.min(ta.max(tb));
                }
                if let Some(e) = entry {
                    if t0 < t1 && t0 < hit.t {
                        hit = e;
                    }
                }
            }
        }
    }
    hit
}

/// Where the move by `d` from `x` that `hit` stopped ends, as `slide` in `collide.wgsl`.
pub(super) fn slide(x: Vec3, d: Vec3, hit: &Hit) -> Vec3 {
    let mut p = x + d - (1.0 - hit.t) * d.dot(hit.n) * hit.n;
    if let Some((axis, face)) = hit.plane {
        p[axis] = face;
    }
    p
}

/// The move by `d` from `x`, stopped at the first obstacle in the way.
pub(super) fn swept(obstacles: &[Obstacle], tank: (Vec3, Vec3), x: Vec3, d: Vec3) -> Vec3 {
    let hit = sweep(obstacles, tank, x, d);
    if hit.t < 1.0 {
        slide(x, d, &hit)
    } else {
        x + d
    }
}

/// Obstacle collision, as `collide` in `collide.wgsl`.
pub(super) fn collide(
    obstacles: &[Obstacle],
    damping: f32,
    (lo, hi): (Vec3, Vec3),
    x: Vec3,
    mut v: Vec3,
) -> (Vec3, Vec3) {
    let mut x = x.clamp(lo, hi);
    for o in obstacles {
        let normal = match *o {
            Obstacle::Sphere { centre: c, radius } => {
                let d = x - c;
                let r = d.length();
                if r >= radius {
                    continue;
                }
                let mut n = if r > 1e-6 { d / r } else { Vec3::Y };
                let mut p = c + n * radius;
                let out = p.cmplt(lo) | p.cmpgt(hi);
                if out.any() {
                    p = p.clamp(lo, hi);
                    let fixed = Vec3::select(out, p - c, Vec3::ZERO);
                    let mut free = Vec3::select(out, Vec3::ZERO, p - c);
                    if free.dot(free) < 1e-12 {
                        free = if out.x { Vec3::Z } else { Vec3::X };
                    }
                    let left = radius * radius - fixed.dot(fixed);
                    if left > 0.0 {
                        p = c + fixed + free * (left / free.dot(free)).sqrt();
                    }
                    n = (p - c).normalize();
                }
                x = p;
                n
            }
            Obstacle::Box { min, max } => {
                let (a, b) = reach(min, max, (lo, hi));
                if x.cmple(a).any() || x.cmpge(b).any() {
                    continue;
                }
                let (to_min, to_max) = (x - min, max - x);
                let faces = [
                    (
                        min.x > lo.x,
                        to_min.x,
                        Vec3::NEG_X,
                        Vec3::new(min.x, x.y, x.z),
                    ),
                    (max.x < hi.x, to_max.x, Vec3::X, Vec3::new(max.x, x.y, x.z)),
                    (
                        min.y > lo.y,
                        to_min.y,
                        Vec3::NEG_Y,
                        Vec3::new(x.x, min.y, x.z),
                    ),
                    (max.y < hi.y, to_max.y, Vec3::Y, Vec3::new(x.x, max.y, x.z)),
                    (
                        min.z > lo.z,
                        to_min.z,
                        Vec3::NEG_Z,
                        Vec3::new(x.x, x.y, min.z),
                    ),
                    (max.z < hi.z, to_max.z, Vec3::Z, Vec3::new(x.x, x.y, max.z)),
                ];
                // The first nearest face that keeps the particle in the tank, in the
                // shader's order.
                let mut best: Option<(f32, Vec3, Vec3)> = None;
                for (ok, dist, n, at) in faces {
                    if ok && best.is_none_or(|b| dist < b.0) {
                        best = Some((dist, n, at));
                    }
                }
                let Some((_, n, at)) = best else {
                    continue;
                };
                x = at;
                n
            }
        };
        let vn = v.dot(normal);
        if vn < 0.0 {
            v -= (1.0 + damping) * vn * normal;
        }
    }
    (x, v)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        for solver in [Solver::Pbf, Solver::Wcsph] {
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
