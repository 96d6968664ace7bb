//! The CPU twin of the PBF passes (`shaders/sim/pbf/`), pass for pass: the warm start (a
//! share of the last substep's multipliers applied once), the constraint iterations (λ and the
//! compression check, then the position correction) until the compression is within the
//! tolerance or the cap is reached, velocity from the position change with the walls'
//! friction and pull, curl and normals, and XSPH with vorticity confinement and surface
//! tension.

use crate::sim::constants::{BOUNDARY_PUSH, ERROR_SCALE, MAX_CORRECTION};
use crate::sim::convergence::Solve;
use crate::sim::cpu::collision::{collide, swept};
use crate::sim::cpu::forces::{surface_tension, walls};
use crate::sim::cpu::neighbours::{pair_dir, Neighbours, Stepped};
use crate::sim::layout::SimParams;
use glam::Vec3;
use rayon::prelude::*;

/// The passes after the sort: `vstar` are the sorted predicted velocities, `nb.pred` the
/// sorted predicted positions x*₀ and `pressure` each particle's last −Σλ/dt².
pub(super) fn step(nb: &Neighbours, ids: &[u32], vstar: &[Vec3], pressure: &[f32]) -> Stepped {
    let u = nb.u;
    let n = nb.pred.len();
    let w = Walk { nb, ids };
    let mut x = nb.pred.to_vec();
    let dt2 = u.dt * u.dt;
    let warm: Vec<f32> = pressure.iter().map(|p| -p * dt2 * u.warm_start).collect();
    let mut applied = vec![0.0f32; n];
    // The warm start: a share of the last substep's multipliers, applied before anything is
    // measured (Bender & Koschier 2015 warm-start DFSPH with half); the iterations can take
    // back what the flow no longer needs.
    let warmed = u.warm_start > 0.0;
    if warmed {
        let lambdas: Vec<[f32; 2]> = warm.iter().map(|&l| [0.0, l]).collect();
        x = (0..n)
            .into_par_iter()
            .map(|i| w.correct(&x, &lambdas, i, true))
            .collect();
        applied = warm;
    }
    let mut density = vec![[0.0f32; 2]; n];
    let mut solve = Solve {
        substeps: 1,
        ..Solve::default()
    };
    for _ in 0..u.max_iterations {
        let (d, errors): (Vec<[f32; 2]>, Vec<u32>) = (0..n)
            .into_par_iter()
            .map(|i| w.lambda(&x, applied[i], i))
            .unzip();
        density = d;
        let (sum, max) = errors
            .iter()
            .fold((0u64, 0u32), |(s, m), &q| (s + u64::from(q), m.max(q)));
        solve.error = [
            sum as f32 / (ERROR_SCALE * n as f32),
            max as f32 / ERROR_SCALE,
        ];
        if converged(u, sum, max) {
            break;
        }
        let first = !warmed && solve.iterations == 0;
        x = (0..n)
            .into_par_iter()
            .map(|i| w.correct(&x, &density, i, first))
            .collect();
        for (a, d) in applied.iter_mut().zip(&density) {
            *a += d[1];
        }
        solve.iterations += 1;
    }
    solve.capped = u32::from(solve.iterations == u.max_iterations);
    let moved: Vec<(Vec3, Vec3, bool)> = (0..n)
        .into_par_iter()
        .map(|i| velocity(nb, nb.pred[i], x[i], vstar[i]))
        .collect();
    let x: Vec<Vec3> = moved.iter().map(|m| m.0).collect();
    let v: Vec<Vec3> = moved.iter().map(|m| m.1).collect();
    let pressure = moved
        .iter()
        .zip(&applied)
        .map(|(m, &l)| if m.2 { 0.0 } else { -l * u.inv_dt * u.inv_dt })
        .collect();
    let surface = (u.vorticity > 0.0 || u.surface_tension > 0.0).then(|| {
        (0..n)
            .into_par_iter()
            .map(|i| w.curl(&x, &density, &v, i))
            .collect::<Vec<_>>()
    });
    let vel = (0..n)
        .into_par_iter()
        .map(|i| w.viscosity(&x, &density, &v, surface.as_deref(), i))
        .collect();
    Stepped {
        density,
        pos: x,
        vel,
        pressure,
        recovered: moved.iter().filter(|m| m.2).count() as u32,
        solve: Some(solve),
    }
}

/// A particle's density residual in whole units of 1/[`ERROR_SCALE`] (at most 1), as
/// `lambda.wgsl` counts it: nothing unless the water pushes on it (its multiplier `total` is
/// below zero); then its compression C, or, expanded, the share of the expansion its push
/// still accounts for, |λ|·`stiffness` (`residual` in `lambda.wgsl` says why).
fn error_units(c: f32, total: f32, stiffness: f32) -> u32 {
    if total >= 0.0 {
        return 0;
    }
    let residual = if c >= 0.0 {
        c
    } else {
        (-c).min(-total * stiffness)
    };
    (residual.min(1.0) * ERROR_SCALE) as u32
}

/// Whether the iterations may stop, as `decide.wgsl` judges it.
fn converged(u: &SimParams, sum: u64, max: u32) -> bool {
    let hi = (sum >> 32) as u32;
    let lo = sum as u32;
    let total = hi as f32 * 4_294_967_296.0 + lo as f32;
    total <= u.tolerance * ERROR_SCALE * u.particle_count as f32
        && max as f32 <= u.tolerance_max * ERROR_SCALE
}

/// One substep's visits: every particle's neighbours are those listed at the sort.
struct Walk<'a> {
    nb: &'a Neighbours<'a>,
    ids: &'a [u32],
}

/// A particle's outward surface normal h Σ (m/ρ0) ∇W scaled to h (zero inside the water),
/// and its vorticity: what `curl.wgsl` leaves for the last pass.
#[derive(Clone, Copy)]
struct Surface {
    omega: Vec3,
    normal: Vec3,
}

impl Walk<'_> {
    /// Calls `f(j, unit vector j → i, distance, q = 1 − r/h)` for every other particle
    /// within `h` of `x[i]`.
    fn others(&self, x: &[Vec3], i: usize, mut f: impl FnMut(usize, Vec3, f32, f32)) {
        let u = self.nb.u;
        self.nb.each(i, x, |j, d, r2| {
            if j == i {
                return;
            }
            let r = r2.sqrt();
            let q = 1.0 - r * u.inv_h;
            f(j, pair_dir(u, -d, r, self.ids[i], self.ids[j]), r, q);
        });
    }

    /// ρ_i and this iteration's Δλ_i, the solids' share included, and the particle's error
    /// units, as `lambda.wgsl`. The multiplier a particle has taken so far, `applied` (the
    /// warm start's and every earlier iteration's), may shrink towards zero but never pass
    /// it: the water pushes, never pulls, however far the warm start or an iteration
    /// overshot.
    fn lambda(&self, x: &[Vec3], applied: f32, i: usize) -> ([f32; 2], u32) {
        let u = self.nb.u;
        let (mut sum, mut grad_i, mut grad_sq) = (0.0f32, Vec3::ZERO, 0.0f32);
        self.nb.each(i, x, |j, d, r2| {
            let r = r2.sqrt();
            let q = 1.0 - r * u.inv_h;
            sum += q * q;
            if j == i {
                return;
            }
            let g = gradient(u, q) * pair_dir(u, -d, r, self.ids[i], self.ids[j]);
            grad_i += g;
            grad_sq += g.length_squared();
        });
        let wall = self.nb.boundary(x[i]);
        grad_i += wall.grad;
        let rho = u.mass * u.density_coeff * sum + u.rest_density * wall.gamma;
        let c = rho * u.inv_rest_density - 1.0;
        let stiffness = grad_sq + grad_i.dot(grad_i) + u.pbf_epsilon;
        let total = (applied - c / stiffness).min(0.0);
        ([rho, total - applied], error_units(c, total, stiffness))
    }

    /// The corrected, collided position, as `correct.wgsl`: x + Σ_j (λ_i + λ_j + s_corr)
    /// (m/ρ0)∇W_ij + b λ_i ∇Γ, the solids pushing with the particle's own multiplier on their
    /// share of ∇C_i, b = [`BOUNDARY_PUSH`]. The artificial pressure acts in the substep's
    /// first correction only (`first`), so it does not grow with the iterations.
    fn correct(&self, x: &[Vec3], density: &[[f32; 2]], i: usize, first: bool) -> Vec3 {
        let u = self.nb.u;
        let lambda_i = density[i][1];
        let scorr_k = if first { u.scorr_k } else { 0.0 };
        let mut dp = Vec3::ZERO;
        self.others(x, i, |j, dir, _, q| {
            let t2 = q * u.scorr_inv_q * q * u.scorr_inv_q;
            let t4 = t2 * t2;
            let s_corr = -scorr_k * t4 * t4;
            dp += (lambda_i + density[j][1] + s_corr) * gradient(u, q) * dir;
        });
        dp += (BOUNDARY_PUSH * lambda_i) * self.nb.boundary(x[i]).grad;
        let limit = MAX_CORRECTION * u.h;
        let len = dp.length();
        if !dp.is_finite() || u.inv_dt == 0.0 {
            dp = Vec3::ZERO;
        } else if len > limit {
            dp *= limit / len;
        }
        let (lo, hi) = u.bounds();
        let x_new = swept(self.nb.obstacles, (lo, hi), x[i], dp);
        let (moved, _) = collide(self.nb.obstacles, u.damping, (lo, hi), x_new, Vec3::ZERO);
        moved.clamp(lo, hi)
    }

    /// ω_i and the surface normal, as `curl.wgsl`.
    fn curl(&self, x: &[Vec3], density: &[[f32; 2]], v: &[Vec3], i: usize) -> Surface {
        let u = self.nb.u;
        let mut omega = Vec3::ZERO;
        let mut normal = Vec3::ZERO;
        let volume = u.mass * u.inv_rest_density;
        self.others(x, i, |j, dir, _, q| {
            let grad = u.density_grad_coeff * q * dir;
            omega += (u.mass / density[j][0]) * grad.cross(v[j] - v[i]);
            normal -= volume * grad;
        });
        Surface {
            omega,
            normal: normal * u.h,
        }
    }

    /// The final velocity, as `viscosity.wgsl`.
    fn viscosity(
        &self,
        x: &[Vec3],
        density: &[[f32; 2]],
        v: &[Vec3],
        surface: Option<&[Surface]>,
        i: usize,
    ) -> Vec3 {
        let u = self.nb.u;
        let confine = u.vorticity > 0.0;
        let tense = u.surface_tension > 0.0;
        let here = surface.map(|s| s[i]);
        let w_i = here.map_or(Vec3::ZERO, |s| s.omega);
        let n_i = here.map_or(Vec3::ZERO, |s| s.normal);
        let mag_i = w_i.length();
        let (mut blend, mut eta, mut tension) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
        self.nb.each(i, x, |j, d, r2| {
            let vol = u.mass / density[j][0];
            let w = u.h2 - r2;
            blend += vol * (v[j] - v[i]) * (w * w * w);
            if j == i || !(confine || tense) {
                return;
            }
            let r = r2.sqrt();
            let q = 1.0 - r * u.inv_h;
            let dir = pair_dir(u, -d, r, self.ids[i], self.ids[j]);
            let there = surface.map(|s| s[j]).unwrap_or(Surface {
                omega: Vec3::ZERO,
                normal: Vec3::ZERO,
            });
            if confine {
                eta += vol * (there.omega.length() - mag_i) * (u.density_grad_coeff * q * dir);
            }
            if tense {
                tension +=
                    surface_tension(u, density[i][0], density[j][0], r, dir, n_i, there.normal);
            }
        });
        let mut out = v[i] + u.xsph * u.poly6_coeff * blend;
        let eta_len = eta.length();
        if confine && eta_len > 0.0 {
            out += u.dt * u.vorticity * (eta / eta_len).cross(w_i);
        }
        out += u.dt * tension;
        let speed = out.length();
        if speed > u.max_speed {
            out *= u.max_speed / speed;
        }
        out
    }
}

/// `(m/ρ0)·dW/dr` at `q`, as `constraint_gradient` in `constraint.wgsl`.
fn gradient(u: &SimParams, q: f32) -> f32 {
    u.mass * u.inv_rest_density * u.density_grad_coeff * q
}

/// Position (the substep's correction stopped at the first obstacle in its way, then kept in
/// the tank and out of the obstacles; recovered if it had to be), velocity from the position change with the
/// walls' friction and pull, and whether it was recovered, as `velocity.wgsl`.
fn velocity(nb: &Neighbours, x0: Vec3, x: Vec3, vstar: Vec3) -> (Vec3, Vec3, bool) {
    let u = nb.u;
    let (lo, hi) = u.bounds();
    if x.is_finite() {
        let x = swept(nb.obstacles, (lo, hi), x0, x - x0);
        let (x, _) = collide(nb.obstacles, u.damping, (lo, hi), x, Vec3::ZERO);
        let x = x.clamp(lo, hi);
        let v = vstar + (x - x0) * u.inv_dt;
        if v.is_finite() {
            return (x, walls(nb, x, v), false);
        }
    }
    let back = if x0.is_finite() { x0 } else { 0.5 * (lo + hi) };
    (back.clamp(lo, hi), Vec3::ZERO, true)
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: f32 = 1.0 / ERROR_SCALE;

    #[test]
    fn the_residual_counts_compression_and_only_the_expansion_a_push_explains() {
        // Not pushed: nothing, compressed or not.
        assert_eq!(error_units(0.05, 0.0, 1e3), 0);
        // Compressed and pushed: its whole compression.
        assert_eq!(error_units(0.05, -1e-4, 1e3), (0.05 * ERROR_SCALE) as u32);
        // Expanded by 7% under a push that would take back 10%: the whole 7%.
        assert_eq!(error_units(-0.07, -1e-4, 1e3), (0.07 * ERROR_SCALE) as u32);
        // Expanded by 7% with its push all but released (it would take back 0.1%): 0.1%.
        let released = error_units(-0.07, -1e-6, 1e3);
        assert!(
            (released as f32 * UNIT - 1e-3).abs() <= UNIT,
            "{released} units"
        );
        // Never more than one whole unit of error.
        assert_eq!(error_units(3.0, -1.0, 1e3), ERROR_SCALE as u32);
    }
}
