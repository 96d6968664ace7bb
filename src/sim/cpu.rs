//! The CPU twin: the same substep as the GPU passes, in plain Rust, with the same hash,
//! kernels, sort and order of floating-point operations. It is the oracle for the GPU tests
//! and the reference for the physics tests. Particle loops run on rayon's pool (on the web
//! without threads, rayon runs them on the calling thread).

use super::constants::PULL_DAMPING;
use super::error::SimError;
use super::grid::{cell_key, cell_of};
use super::layout::SimParams;
use super::params::{Params, StepPlan};
use super::setup::{check_container, check_obstacles, check_params, check_state};
use super::state::{
    Aabb, Fluid, InitialState, MovingWall, Obstacle, Particle, ParticleState, Pointer,
};
use glam::{IVec3, Vec3};
use rayon::prelude::*;

pub struct CpuSolver {
    params: Params,
    container: Aabb,
    spacing: f32,
    fluid: Fluid,
    ids: Vec<u32>,
    pos: Vec<Vec3>,
    vel: Vec<Vec3>,
    density: Vec<[f32; 2]>,
    recovered: u32,
    pointer: Option<Pointer>,
    obstacles: Vec<Obstacle>,
    wall: Option<(MovingWall, Aabb)>,
    capacity: usize,
    time: f64,
    last_plan: StepPlan,
}

/// The neighbour structure one substep builds: `offsets[k]..offsets[k + 1]` are the sorted
/// slots of key `k`.
pub struct Neighbours<'a> {
    pub u: &'a SimParams,
    pub obstacles: &'a [Obstacle],
    pub offsets: &'a [u32],
    pub pred: &'a [Vec3],
}

impl Neighbours<'_> {
    /// Calls `f(j, x_j − x_i, r²)` for every particle within `h` of `x_i`, itself included,
    /// in the GPU's loop order.
    pub fn for_each(&self, pi: Vec3, mut f: impl FnMut(usize, Vec3, f32)) {
        let ci = cell_of(pi, self.u.inv_h);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let c = ci.wrapping_add(IVec3::new(dx, dy, dz));
                    let k = cell_key(c, self.u.table_size) as usize;
                    for j in self.offsets[k] as usize..self.offsets[k + 1] as usize {
                        let pj = self.pred[j];
                        let d = pj - pi;
                        let r2 = d.dot(d);
                        if r2 >= self.u.h2 || cell_of(pj, self.u.inv_h) != c {
                            continue;
                        }
                        f(j, d, r2);
                    }
                }
            }
        }
    }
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

impl CpuSolver {
    pub fn new(state: &InitialState, params: &Params) -> Result<Self, SimError> {
        check_state(state, params)?;
        let n = state.len();
        Ok(Self {
            params: params.clone(),
            container: state.container,
            spacing: state.spacing,
            fluid: Fluid::new(params, state.spacing),
            ids: (0..n as u32).collect(),
            pos: state.positions.clone(),
            vel: state.velocities.clone(),
            density: vec![[0.0; 2]; n],
            recovered: 0,
            pointer: None,
            obstacles: Vec::new(),
            wall: None,
            capacity: n,
            time: 0.0,
            last_plan: StepPlan {
                substeps: 0,
                dt: 0.0,
                slowed: false,
            },
        })
    }

    pub fn particle_count(&self) -> u32 {
        self.pos.len() as u32
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn mass(&self) -> f32 {
        self.fluid.mass
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn last_plan(&self) -> StepPlan {
        self.last_plan
    }

    pub fn set_params(&mut self, params: &Params) -> Result<(), SimError> {
        check_params(params, self.spacing)?;
        self.fluid = Fluid::new(params, self.spacing);
        self.params = params.clone();
        Ok(())
    }

    pub fn set_container(&mut self, container: Aabb) -> Result<(), SimError> {
        check_container(&container)?;
        if let Some((_, rest)) = &mut self.wall {
            *rest = container;
        }
        self.container = container;
        Ok(())
    }

    /// Room for `capacity` particles, like [`super::Solver::with_capacity`].
    pub fn with_capacity(
        state: &InitialState,
        params: &Params,
        capacity: usize,
    ) -> Result<Self, SimError> {
        let mut s = Self::new(state, params)?;
        s.capacity = capacity.max(state.len());
        Ok(s)
    }

    pub fn capacity(&self) -> u32 {
        self.capacity as u32
    }

    /// Adds particles up to the capacity, like [`super::Solver::emit`].
    pub fn emit(&mut self, positions: &[Vec3], velocities: &[Vec3]) -> usize {
        let room = self.capacity - self.pos.len();
        let mut added = 0;
        for (p, v) in positions
            .iter()
            .zip(velocities)
            .filter(|(p, v)| p.is_finite() && v.is_finite())
            .take(room)
        {
            self.ids.push(self.pos.len() as u32);
            self.pos.push(*p);
            self.vel.push(*v);
            self.density.push([0.0; 2]);
            added += 1;
        }
        added
    }

    /// Moves one tank wall, like [`super::Solver::set_moving_wall`].
    pub fn set_moving_wall(&mut self, wall: Option<MovingWall>) -> Result<(), SimError> {
        if let Some((_, rest)) = self.wall.take() {
            self.container = rest;
        }
        if let Some(w) = wall {
            if !w.is_valid() {
                return Err(SimError::State("the moving wall is not valid".into()));
            }
            self.wall = Some((w, self.container));
        }
        Ok(())
    }

    /// Replaces the static obstacles, like [`super::Solver::set_obstacles`].
    pub fn set_obstacles(&mut self, obstacles: &[Obstacle]) -> Result<(), SimError> {
        check_obstacles(obstacles)?;
        self.obstacles = obstacles.to_vec();
        Ok(())
    }

    /// Turns the push/pull tool on at a point, or off with `None`, like
    /// [`super::Solver::set_pointer`].
    pub fn set_pointer(&mut self, pointer: Option<Pointer>) {
        self.pointer = pointer.filter(|p| p.point.is_finite());
    }

    pub fn step(&mut self, frame_seconds: f32) -> StepPlan {
        if let Some((wall, rest)) = self.wall {
            self.container = wall.container_at(rest, self.time);
        }
        let plan = self.params.plan(frame_seconds);
        for _ in 0..plan.substeps {
            self.substep_unchecked(plan.dt);
        }
        self.last_plan = plan;
        plan
    }

    /// One substep of `dt` seconds (clamped to `0..=max_dt`), like [`super::Solver::substep`].
    pub fn substep(&mut self, dt: f32) {
        let dt = if dt.is_finite() {
            dt.clamp(0.0, self.params.max_dt())
        } else {
            0.0
        };
        self.substep_unchecked(dt);
    }

    fn substep_unchecked(&mut self, dt: f32) {
        let n = self.pos.len();
        let u = SimParams::new(
            &self.params,
            &self.fluid,
            &self.container,
            n as u32,
            n as u32,
            dt,
            self.pointer,
        );

        // predict
        let mut keys = Vec::with_capacity(n);
        let mut pred = Vec::with_capacity(n);
        for i in 0..n {
            let v = self.vel[i] + external_accel(&u, self.pos[i], self.vel[i]) * dt;
            self.vel[i] = v;
            let p = self.pos[i] + v * dt;
            pred.push(p);
            keys.push(cell_key(cell_of(p, u.inv_h), u.table_size));
        }

        // sort and reorder
        let (order, offsets) = counting_sort(&keys, u.table_size);
        let pred: Vec<Vec3> = order.iter().map(|&s| pred[s as usize]).collect();
        let vpred: Vec<Vec3> = order.iter().map(|&s| self.vel[s as usize]).collect();
        self.ids = order.iter().map(|&s| self.ids[s as usize]).collect();
        let nb = Neighbours {
            u: &u,
            obstacles: &self.obstacles,
            offsets: &offsets,
            pred: &pred,
        };

        self.density = (0..n).into_par_iter().map(|i| density_at(&nb, i)).collect();
        let vpressure: Vec<Vec3> = (0..n)
            .into_par_iter()
            .map(|i| pressure_at(&nb, &self.density, &self.ids, &vpred, i))
            .collect();
        let moved: Vec<(Vec3, Vec3, bool)> = (0..n)
            .into_par_iter()
            .map(|i| integrate_at(&nb, &self.density, &vpressure, &vpred, i))
            .collect();
        self.recovered += moved.iter().filter(|m| m.2).count() as u32;
        self.pos = moved.iter().map(|m| m.0).collect();
        self.vel = moved.iter().map(|m| m.1).collect();
        self.time += f64::from(dt);
    }

    pub fn state(&self) -> ParticleState {
        ParticleState {
            particles: (0..self.pos.len())
                .map(|i| Particle {
                    id: self.ids[i],
                    position: self.pos[i],
                    velocity: self.vel[i],
                    density: self.density[i][0],
                    near_density: self.density[i][1],
                })
                .collect(),
            recovered: self.recovered,
        }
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

fn density_at(nb: &Neighbours, i: usize) -> [f32; 2] {
    let (mut sum, mut near) = (0.0f32, 0.0f32);
    nb.for_each(nb.pred[i], |_, _, r2| {
        let q = 1.0 - r2.sqrt() * nb.u.inv_h;
        let q2 = q * q;
        sum += q2;
        near += q2 * q;
    });
    [
        nb.u.mass * nb.u.density_coeff * sum,
        nb.u.mass * nb.u.near_coeff * near,
    ]
}

fn pressure_of(u: &SimParams, rho: f32) -> f32 {
    let p = u.stiffness * (rho - u.rest_density);
    if p < 0.0 {
        p * u.tension
    } else {
        p
    }
}

fn near_pressure_of(u: &SimParams, rho_near: f32) -> f32 {
    u.near_stiffness * (rho_near - u.near_rest_density).max(0.0)
}

fn pressure_at(nb: &Neighbours, density: &[[f32; 2]], ids: &[u32], vel: &[Vec3], i: usize) -> Vec3 {
    let u = nb.u;
    let rho_i = density[i];
    let p_i = pressure_of(u, rho_i[0]);
    let pn_i = near_pressure_of(u, rho_i[1]);
    let mut acc = Vec3::ZERO;
    nb.for_each(nb.pred[i], |j, d, r2| {
        if j == i {
            return;
        }
        let d = -d;
        let r = r2.sqrt();
        let dir = if r > 1e-6 * u.h {
            d / r
        } else {
            Vec3::new(0.0, if ids[i] > ids[j] { 1.0 } else { -1.0 }, 0.0)
        };
        let q = 1.0 - r * u.inv_h;
        let rho_j = density[j];
        let p_j = pressure_of(u, rho_j[0]);
        let pn_j = near_pressure_of(u, rho_j[1]);
        let slope = u.density_grad_coeff * q;
        let near_slope = u.near_grad_coeff * q * q;
        let shared = 0.5 * (p_i + p_j) * slope + 0.5 * (pn_i + pn_j) * near_slope;
        acc -= (u.mass / rho_j[0]) * shared * dir;
    });
    acc /= rho_i[0];
    vel[i] + acc * u.dt
}

/// New position, new velocity, and whether the particle had to be recovered from a
/// non-finite state.
fn integrate_at(
    nb: &Neighbours,
    density: &[[f32; 2]],
    vpressure: &[Vec3],
    vpred: &[Vec3],
    i: usize,
) -> (Vec3, Vec3, bool) {
    let u = nb.u;
    let pi = nb.pred[i];
    let ui = vpressure[i];
    let mut blend = Vec3::ZERO;
    nb.for_each(pi, |j, _, r2| {
        let w = u.h2 - r2;
        blend += (u.mass / density[j][0]) * (vpressure[j] - ui) * (w * w * w);
    });
    let mut v = ui + u.xsph * u.poly6_coeff * blend;
    let speed = v.length();
    if speed > u.max_speed {
        v *= u.max_speed / speed;
    }
    let mut x = pi + (v - vpred[i]) * u.dt;
    let lo = Vec3::from_slice(&u.box_min[..3]);
    let hi = Vec3::from_slice(&u.box_max[..3]);
    let mut recovered = false;
    if !v.is_finite() || !x.is_finite() {
        recovered = true;
        v = Vec3::ZERO;
        x = if pi.is_finite() { pi } else { 0.5 * (lo + hi) };
    }
    for a in 0..3 {
        if (x[a] < lo[a] && v[a] < 0.0) || (x[a] > hi[a] && v[a] > 0.0) {
            v[a] *= -u.damping;
        }
    }
    let (x, v) = collide(nb.obstacles, u.damping, (lo, hi), x, v);
    (x.clamp(lo, hi), v, recovered)
}

/// Obstacle collision, as `collide` in `integrate.wgsl`.
fn collide(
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
                if x.cmple(min).any() || x.cmpge(max).any() {
                    continue;
                }
                let (to_min, to_max) = (x - min, max - x);
                let faces = [
                    (
                        min.x >= lo.x,
                        to_min.x,
                        Vec3::NEG_X,
                        Vec3::new(min.x, x.y, x.z),
                    ),
                    (max.x <= hi.x, to_max.x, Vec3::X, Vec3::new(max.x, x.y, x.z)),
                    (
                        min.y >= lo.y,
                        to_min.y,
                        Vec3::NEG_Y,
                        Vec3::new(x.x, min.y, x.z),
                    ),
                    (max.y <= hi.y, to_max.y, Vec3::Y, Vec3::new(x.x, max.y, x.z)),
                    (
                        min.z >= lo.z,
                        to_min.z,
                        Vec3::NEG_Z,
                        Vec3::new(x.x, x.y, min.z),
                    ),
                    (max.z <= hi.z, to_max.z, Vec3::Z, Vec3::new(x.x, x.y, max.z)),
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
        let container = Aabb::new(Vec3::ZERO, Vec3::splat(0.5));
        let mut cpu = CpuSolver::new(
            &InitialState::at_rest(positions, container, 0.02),
            &Params::default(),
        )
        .unwrap();
        cpu.vel[5] = Vec3::new(f32::NAN, 0.0, 0.0);
        cpu.pos[9] = Vec3::splat(f32::INFINITY);
        cpu.substep(1e-4);
        let s = cpu.state();
        assert!(s.recovered >= 2, "recovered {}", s.recovered);
        for _ in 0..20 {
            cpu.substep(1e-4);
        }
        let s = cpu.state();
        assert!(s
            .particles
            .iter()
            .all(|p| p.position.is_finite() && p.velocity.is_finite()));
        assert!(s.particles.iter().all(|p| container.contains(p.position)));
    }

    #[test]
    fn counting_sort_is_stable_and_complete() {
        let keys = [3, 1, 3, 0, 1, 3];
        let (order, offsets) = counting_sort(&keys, 5);
        assert_eq!(order, vec![3, 1, 4, 0, 2, 5]);
        assert_eq!(offsets, vec![0, 1, 3, 3, 6, 6]);
    }
}
