//! SPH smoothing kernels, normalised in 3D, and the constants the GPU receives.
//!
//! Density uses `W(r) = 15/(2πh³)·(1−r/h)²` and near-density the sharper
//! `W_near(r) = 15/(πh³)·(1−r/h)³` (Clavet et al. 2005); both integrate to one over the ball of
//! radius `h`. Viscosity uses Müller's poly6 `315/(64πh⁹)·(h²−r²)³`. The normalisations follow
//! from `∫₀ʰ 4πr² W dr = 1`: `∫₀¹ (1−q)² q² dq = 1/30`, `∫₀¹ (1−q)³ q² dq = 1/60`,
//! `∫₀¹ (1−q²)³ q² dq = 16/315`.

use std::f32::consts::PI;

/// Kernel coefficients for one smoothing radius, computed once on the CPU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelCoefficients {
    pub h: f32,
    pub inv_h: f32,
    pub h2: f32,
    pub density: f32,
    pub near: f32,
    /// `dW/dr = density_grad · (1−q)`.
    pub density_grad: f32,
    /// `dW_near/dr = near_grad · (1−q)²`.
    pub near_grad: f32,
    pub poly6: f32,
}

impl KernelCoefficients {
    pub fn new(h: f32) -> Self {
        let h3 = h * h * h;
        Self {
            h,
            inv_h: 1.0 / h,
            h2: h * h,
            density: 15.0 / (2.0 * PI * h3),
            near: 15.0 / (PI * h3),
            density_grad: -15.0 / (PI * h3 * h),
            near_grad: -45.0 / (PI * h3 * h),
            poly6: 315.0 / (64.0 * PI * h3 * h3 * h3),
        }
    }

    /// Density kernel without the particle mass; zero at and beyond `h`.
    pub fn density_kernel(&self, r: f32) -> f32 {
        let q = 1.0 - r * self.inv_h;
        if q <= 0.0 {
            0.0
        } else {
            self.density * q * q
        }
    }

    pub fn near_kernel(&self, r: f32) -> f32 {
        let q = 1.0 - r * self.inv_h;
        if q <= 0.0 {
            0.0
        } else {
            self.near * q * q * q
        }
    }

    pub fn poly6_kernel(&self, r2: f32) -> f32 {
        let d = self.h2 - r2;
        if d <= 0.0 {
            0.0
        } else {
            self.poly6 * d * d * d
        }
    }
}

/// Kernel sum `Σ_j W(|x_j|)` over a cubic lattice of the given spacing around one interior
/// site, the site itself included. Particle mass is `ρ0 / lattice_sum`, so a freshly filled
/// block of fluid starts exactly at rest density instead of bouncing to it.
pub fn lattice_density_sum(spacing: f32, h: f32) -> f32 {
    let k = KernelCoefficients::new(h);
    lattice_sum(spacing, h, |r| k.density_kernel(r))
}

/// The same lattice sum for the near-density kernel.
pub fn lattice_near_sum(spacing: f32, h: f32) -> f32 {
    let k = KernelCoefficients::new(h);
    lattice_sum(spacing, h, |r| k.near_kernel(r))
}

/// `Σ_j (dW/dr)²` over the same lattice, the site itself left out: with the particle
/// volume it gives PBF's `Σ|∇C|²` at rest, the scale of its relaxation.
pub fn lattice_gradient_sum(spacing: f32, h: f32) -> f32 {
    let k = KernelCoefficients::new(h);
    lattice_sum(spacing, h, |r| {
        let q = 1.0 - r * k.inv_h;
        if r == 0.0 || q <= 0.0 {
            0.0
        } else {
            (k.density_grad * q).powi(2)
        }
    })
}

/// What the SPH gradient Σ_j (m/ρ0) (f_j − f_i) ∇W_ij of a linear field f makes of its
/// slope on a cubic lattice of `spacing` (m = ρ0 / lattice sum): not 1, since the lattice's
/// sum is not the integral (0.89 at h = 2 spacings).
pub fn lattice_gradient_gain(spacing: f32, h: f32) -> f32 {
    let k = KernelCoefficients::new(h);
    let sum = lattice_density_sum(spacing, h);
    let mut moment = 0.0f64;
    for ([_, y, _], r) in lattice_sites(spacing, h) {
        let q = 1.0 - r * k.inv_h;
        if r == 0.0 || q <= 0.0 {
            continue;
        }
        let dy = spacing * y as f32;
        moment += f64::from(k.density_grad * q * dy * dy / r);
    }
    (-moment / f64::from(sum)) as f32
}

/// The shares of [`lattice_density_sum`] from sites at least one spacing beyond one wall,
/// either of two and any of three (offsets −1 or less on z; on x or y; on x, y or z): what a
/// site of the lattice's first layer half a spacing from a flat wall, an edge and a corner
/// misses, were the lattice to go on through them.
pub fn lattice_deficits(spacing: f32, h: f32) -> (f32, f32, f32) {
    let k = KernelCoefficients::new(h);
    let (mut all, mut plane, mut edge, mut corner) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for ([x, y, z], r) in lattice_sites(spacing, h) {
        let w = f64::from(k.density_kernel(r));
        all += w;
        if z <= -1 {
            plane += w;
        }
        if x <= -1 || y <= -1 {
            edge += w;
        }
        if x <= -1 || y <= -1 || z <= -1 {
            corner += w;
        }
    }
    (
        (plane / all) as f32,
        (edge / all) as f32,
        (corner / all) as f32,
    )
}

fn lattice_sum(spacing: f32, h: f32, w: impl Fn(f32) -> f32) -> f32 {
    let mut sum = 0.0f64;
    for (_, r) in lattice_sites(spacing, h) {
        sum += f64::from(w(r));
    }
    sum as f32
}

/// The sites of a cubic lattice of `spacing` around the origin out to `h` on each axis,
/// x fastest, then y, then z (the order every sum over them adds in), each with its offset
/// in spacings and its distance from the origin, m.
fn lattice_sites(spacing: f32, h: f32) -> impl Iterator<Item = ([i32; 3], f32)> {
    let reach = (h / spacing).ceil() as i32;
    (-reach..=reach).flat_map(move |z| {
        (-reach..=reach).flat_map(move |y| {
            (-reach..=reach).map(move |x| {
                let r = spacing * ((x * x + y * y + z * z) as f32).sqrt();
                ([x, y, z], r)
            })
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates a radial kernel over the ball numerically (midpoint rule).
    fn integrate(f: impl Fn(f32) -> f32, h: f32) -> f64 {
        let n = 20_000;
        let dr = f64::from(h) / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                4.0 * std::f64::consts::PI * r * r * f64::from(f(r as f32)) * dr
            })
            .sum()
    }

    #[test]
    fn kernels_are_normalised_in_3d() {
        for h in [0.01f32, 0.04, 1.0] {
            let k = KernelCoefficients::new(h);
            assert!((integrate(|r| k.density_kernel(r), h) - 1.0).abs() < 1e-4);
            assert!((integrate(|r| k.near_kernel(r), h) - 1.0).abs() < 1e-4);
            assert!((integrate(|r| k.poly6_kernel(r * r), h) - 1.0).abs() < 1e-4);
        }
    }

    #[test]
    fn gradients_match_finite_differences() {
        let h = 0.04;
        let k = KernelCoefficients::new(h);
        for r in [0.005f32, 0.02, 0.035] {
            let e = 1e-5;
            let fd = (k.density_kernel(r + e) - k.density_kernel(r - e)) / (2.0 * e);
            let q = 1.0 - r / h;
            assert!((fd - k.density_grad * q).abs() / fd.abs() < 1e-2);
            let fd = (k.near_kernel(r + e) - k.near_kernel(r - e)) / (2.0 * e);
            assert!((fd - k.near_grad * q * q).abs() / fd.abs() < 1e-2);
        }
    }

    #[test]
    fn the_gradient_gain_approaches_one_on_a_fine_lattice() {
        let gain = lattice_gradient_gain(0.01, 0.02);
        assert!((gain - 0.892).abs() < 0.002, "{gain}");
        assert!((lattice_gradient_gain(0.01, 0.05) - 1.0).abs() < 0.03);
    }

    #[test]
    fn lattice_sum_approaches_one_over_cell_volume() {
        // A smooth normalised kernel sampled on a fine lattice sums to 1/s³.
        let s = 0.01;
        let sum = lattice_density_sum(s, 4.0 * s);
        assert!((sum * s * s * s - 1.0).abs() < 0.05, "{}", sum * s * s * s);
    }
}
