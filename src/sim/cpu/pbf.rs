//! The CPU twin of the PBF passes (`shaders/sim/pbf/`), pass for pass: the constraint
//! iterations (λ, then the position correction), velocity from the position change, curl,
//! and XSPH with vorticity confinement.

use super::{collide, pair_dir, swept, Neighbours, Stepped};
use crate::sim::constants::MAX_CORRECTION;
use crate::sim::layout::SimParams;
use glam::Vec3;
use rayon::prelude::*;

/// The passes after the sort: `vstar` are the sorted predicted velocities and `nb.pred` the
/// sorted predicted positions x*₀.
pub(super) fn step(nb: &Neighbours, ids: &[u32], vstar: &[Vec3], iterations: u32) -> Stepped {
    let u = nb.u;
    let n = nb.pred.len();
    let w = Walk { nb, ids };
    let mut x = nb.pred.to_vec();
    let mut density = vec![[0.0f32; 2]; n];
    for _ in 0..iterations {
        density = (0..n).into_par_iter().map(|i| w.lambda(&x, i)).collect();
        x = (0..n)
            .into_par_iter()
            .map(|i| w.correct(&x, &density, i))
            .collect();
    }
    let moved: Vec<(Vec3, Vec3, bool)> = (0..n)
        .map(|i| velocity(u, nb.pred[i], x[i], vstar[i]))
        .collect();
    let x: Vec<Vec3> = moved.iter().map(|m| m.0).collect();
    let v: Vec<Vec3> = moved.iter().map(|m| m.1).collect();
    let omega: Vec<Vec3> = if u.vorticity > 0.0 {
        (0..n)
            .into_par_iter()
            .map(|i| w.curl(&x, &density, &v, i))
            .collect()
    } else {
        vec![Vec3::ZERO; n]
    };
    let vel = (0..n)
        .into_par_iter()
        .map(|i| w.viscosity(&x, &density, &v, &omega, i))
        .collect();
    Stepped {
        density,
        pos: x,
        vel,
        recovered: moved.iter().filter(|m| m.2).count() as u32,
    }
}

/// One substep's visits: every particle's neighbours are those listed at the sort.
struct Walk<'a> {
    nb: &'a Neighbours<'a>,
    ids: &'a [u32],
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

    /// ρ_i and λ_i, as `lambda.wgsl`.
    fn lambda(&self, x: &[Vec3], i: usize) -> [f32; 2] {
        let u = self.nb.u;
        let (mut sum, mut grad_i, mut grad_sq) = (0.0f32, Vec3::ZERO, 0.0f32);
        self.nb.each(i, x, |j, d, r2| {
            let r = r2.sqrt();
            let q = 1.0 - r * u.inv_h;
            sum += q * q;
            if j == i {
                return;
            }
            let g = gradient(u, q);
            grad_i += g * pair_dir(u, -d, r, self.ids[i], self.ids[j]);
            grad_sq += g * g;
        });
        let rho = u.mass * u.density_coeff * sum;
        let c = (rho * u.inv_rest_density - 1.0).max(0.0);
        [rho, -c / (grad_sq + grad_i.dot(grad_i) + u.pbf_epsilon)]
    }

    /// The corrected, collided position, as `correct.wgsl`.
    fn correct(&self, x: &[Vec3], density: &[[f32; 2]], i: usize) -> Vec3 {
        let u = self.nb.u;
        let lambda_i = density[i][1];
        let mut dp = Vec3::ZERO;
        self.others(x, i, |j, dir, _, q| {
            let t2 = q * u.scorr_inv_q * q * u.scorr_inv_q;
            let t4 = t2 * t2;
            let s_corr = -u.scorr_k * t4 * t4;
            dp += (lambda_i + density[j][1] + s_corr) * gradient(u, q) * dir;
        });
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

    /// ω_i, as `curl.wgsl`.
    fn curl(&self, x: &[Vec3], density: &[[f32; 2]], v: &[Vec3], i: usize) -> Vec3 {
        let u = self.nb.u;
        let mut omega = Vec3::ZERO;
        self.others(x, i, |j, dir, _, q| {
            let grad = u.density_grad_coeff * q * dir;
            omega += (u.mass / density[j][0]) * grad.cross(v[j] - v[i]);
        });
        omega
    }

    /// The final velocity, as `viscosity.wgsl`.
    fn viscosity(
        &self,
        x: &[Vec3],
        density: &[[f32; 2]],
        v: &[Vec3],
        omega: &[Vec3],
        i: usize,
    ) -> Vec3 {
        let u = self.nb.u;
        let confine = u.vorticity > 0.0;
        let w_i = omega[i];
        let mag_i = w_i.length();
        let (mut blend, mut eta) = (Vec3::ZERO, Vec3::ZERO);
        self.nb.each(i, x, |j, d, r2| {
            let vol = u.mass / density[j][0];
            let w = u.h2 - r2;
            blend += vol * (v[j] - v[i]) * (w * w * w);
            if confine && j != i {
                let r = r2.sqrt();
                let q = 1.0 - r * u.inv_h;
                let grad = u.density_grad_coeff * q * pair_dir(u, -d, r, self.ids[i], self.ids[j]);
                eta += vol * (omega[j].length() - mag_i) * grad;
            }
        });
        let mut out = v[i] + u.xsph * u.poly6_coeff * blend;
        let eta_len = eta.length();
        if confine && eta_len > 0.0 {
            out += u.dt * u.vorticity * (eta / eta_len).cross(w_i);
        }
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

/// Position (recovered if it had to be), velocity from the position change, and whether it
/// was recovered, as `velocity.wgsl`.
fn velocity(u: &SimParams, x0: Vec3, x: Vec3, vstar: Vec3) -> (Vec3, Vec3, bool) {
    let v = vstar + (x - x0) * u.inv_dt;
    if v.is_finite() && x.is_finite() {
        return (x, v, false);
    }
    let (lo, hi) = u.bounds();
    let back = if x0.is_finite() { x0 } else { 0.5 * (lo + hi) };
    (back.clamp(lo, hi), Vec3::ZERO, true)
}
