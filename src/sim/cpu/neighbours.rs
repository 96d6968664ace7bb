//! What both solvers' CPU twins walk: each particle's neighbour list as `list.wgsl` builds
//! it, the solids' share at a point, the SPH density, and what a solver's passes leave.

use crate::sim::boundary::{Share, Solids, Table};
use crate::sim::convergence::Solve;
use crate::sim::grid::Grid;
use crate::sim::layout::SimParams;
use crate::sim::state::Obstacle;
use glam::Vec3;
use rayon::prelude::*;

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
pub struct Stepped {
    pub density: Vec<[f32; 2]>,
    pub pos: Vec<Vec3>,
    pub vel: Vec<Vec3>,
    /// PBF: the pressure the next substep starts from (the twin keeps it per particle).
    pub pressure: Vec<f32>,
    /// Particles recovered from a non-finite state this substep.
    pub recovered: u32,
    /// PBF: the iterations it ran and the compression it last measured.
    pub solve: Option<Solve>,
}

/// Unit vector from j to i at distance `r` (`d` = x_i − x_j), as `pair_dir` in
/// `neighbours.wgsl`: coincident particles get an antisymmetric direction ordered by id.
pub fn pair_dir(u: &SimParams, d: Vec3, r: f32, id_i: u32, id_j: u32) -> Vec3 {
    if r > 1e-6 * u.h {
        d / r
    } else {
        Vec3::new(0.0, if id_i > id_j { 1.0 } else { -1.0 }, 0.0)
    }
}

/// ρ (the solids' share included) and ρ_near, as `density.wgsl`.
pub fn density_at(nb: &Neighbours, i: usize) -> [f32; 2] {
    let (mut sum, mut near) = (0.0f32, 0.0f32);
    nb.for_each(i, |_, _, r2| {
        let q = 1.0 - r2.sqrt() * nb.u.inv_h;
        let q2 = q * q;
        sum += q2;
        near += q2 * q;
    });
    [
        nb.u.mass * nb.u.density_coeff * sum + nb.u.rest_density * nb.boundary(nb.pred[i]).gamma,
        nb.u.mass * nb.u.near_coeff * near,
    ]
}
