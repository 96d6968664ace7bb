//! Forces both solvers add after their pressure: Akinci et al. (2013)'s surface tension
//! between particles, and the walls' friction and adhesion, as `tension.wgsl` and `walls` in
//! `boundary.wgsl`.

use super::neighbours::Neighbours;
use crate::sim::boundary::Share;
use crate::sim::boundary::Table;
use crate::sim::layout::SimParams;
use glam::Vec3;

/// Akinci et al. (2013)'s pair acceleration on i from j at distance `r` along `dir` (j → i),
/// in their units: cohesion −γ K m_j C(r) x̂ and curvature −γ K (n_i − n_j), K = 2ρ0/(ρ_i +
/// ρ_j), as `surface_tension` in `tension.wgsl`.
pub(crate) fn surface_tension(
    u: &SimParams,
    rho_i: f32,
    rho_j: f32,
    r: f32,
    dir: Vec3,
    n_i: Vec3,
    n_j: Vec3,
) -> Vec3 {
    let k = 2.0 * u.rest_density / (rho_i + rho_j);
    -u.surface_tension * k * (u.mass * cohesion(u, r) * dir + (n_i - n_j))
}

/// Akinci's cohesion spline C(r) (1/m³), as `cohesion` in `tension.wgsl`: attracts between
/// h/2 and h, repels closer in.
fn cohesion(u: &SimParams, r: f32) -> f32 {
    let s = r * u.inv_h;
    if s >= 1.0 {
        return 0.0;
    }
    let t = (1.0 - s) * s;
    let t3 = t * t * t;
    let c = if s > 0.5 { t3 } else { 2.0 * t3 - 1.0 / 64.0 };
    32.0 / std::f32::consts::PI * u.inv_h * u.inv_h * u.inv_h * c
}

/// The walls' friction (the velocity along them damped at `wall_friction`, fully at contact)
/// and adhesion (a pull along ∇Γ by the adhesion profile), as `walls` in `boundary.wgsl`.
pub(crate) fn walls(nb: &Neighbours, x: Vec3, mut v: Vec3) -> Vec3 {
    let u = nb.u;
    if u.wall_friction <= 0.0 && u.adhesion <= 0.0 {
        return v;
    }
    let Share { gamma, grad, .. } = nb.boundary(x);
    let len = grad.length();
    if gamma <= 0.0 || len <= 0.0 {
        return v;
    }
    let n = grad / len;
    let along = v - v.dot(n) * n;
    v -= (u.wall_friction * u.dt * (2.0 * gamma).min(1.0)).min(1.0) * along;
    v + (u.adhesion * u.dt * Table::get().adhesion_at(gamma)) * n
}
