//! The CPU twin of the WCSPH passes (`shaders/sim/wcsph/`): density, pressure, integrate.

use super::{collide, pair_dir, Neighbours, Stepped};
use crate::sim::layout::SimParams;
use glam::Vec3;
use rayon::prelude::*;

/// The passes after the sort: `vpred` are the sorted predicted velocities.
pub(super) fn step(nb: &Neighbours, ids: &[u32], vpred: &[Vec3]) -> Stepped {
    let n = nb.pred.len();
    let density: Vec<[f32; 2]> = (0..n).into_par_iter().map(|i| density_at(nb, i)).collect();
    let vpressure: Vec<Vec3> = (0..n)
        .into_par_iter()
        .map(|i| pressure_at(nb, &density, ids, vpred, i))
        .collect();
    let moved: Vec<(Vec3, Vec3, bool)> = (0..n)
        .into_par_iter()
        .map(|i| integrate_at(nb, &density, &vpressure, vpred, i))
        .collect();
    Stepped {
        density,
        pos: moved.iter().map(|m| m.0).collect(),
        vel: moved.iter().map(|m| m.1).collect(),
        recovered: moved.iter().filter(|m| m.2).count() as u32,
    }
}

pub(super) fn density_at(nb: &Neighbours, i: usize) -> [f32; 2] {
    let (mut sum, mut near) = (0.0f32, 0.0f32);
    nb.for_each(i, |_, _, r2| {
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
    nb.for_each(i, |j, d, r2| {
        if j == i {
            return;
        }
        let r = r2.sqrt();
        let dir = pair_dir(u, -d, r, ids[i], ids[j]);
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
    nb.for_each(i, |j, _, r2| {
        let w = u.h2 - r2;
        blend += (u.mass / density[j][0]) * (vpressure[j] - ui) * (w * w * w);
    });
    let mut v = ui + u.xsph * u.poly6_coeff * blend;
    let speed = v.length();
    if speed > u.max_speed {
        v *= u.max_speed / speed;
    }
    let mut x = pi + (v - vpred[i]) * u.dt;
    let (lo, hi) = u.bounds();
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
