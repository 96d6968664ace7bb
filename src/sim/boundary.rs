//! The boundary model: every solid (the tank's walls, floor and lid, the moving wall, box and
//! sphere obstacles) takes part in SPH as the exact integral of the density kernel over the
//! solid within a particle's reach, Γ(x) = ∫_solid W(x − y) dy, the share of a full kernel
//! the solid fills, and its gradient ∇Γ. A particle resting against a wall then feels a full
//! kernel: the wall adds ρ0·Γ to its density and pushes back through ∇Γ in the pressure (or
//! the density constraint). The shapes allow it in closed form or from one small table, so
//! nothing is sampled: no boundary particles to sort, nothing to rebuild when the wall moves.
//!
//! In units of h (particle at the origin), with W(r) = 15/(2π)(1 − r)²:
//! - a half-space at distance t: [`half_space`], a quintic in t;
//! - a ball of radius R at distance D: [`ball`], shells of radius r cut by the ball (the cap
//!   area π r (r − u)(R + D − r)/D, u = D − R), a polynomial in r integrated exactly;
//! - an axis-aligned box (a box obstacle, and the tank as the complement of its inside):
//!   [`box_share`], products of half-line indicators per axis expanded into integrals over
//!   quadrants and octants, read from the octant table [`Table`] (T(a, b, c) = ∫ over
//!   x > a, y > b, z > c, with ∂T/∂a; any other derivative by the symmetry of T), which is
//!   computed once, here, and uploaded to the GPU as it is, so both backends read the same
//!   numbers.
//!
//! Solids that overlap each other (a sphere sunk into the floor) are counted twice where they
//! overlap; boxes are clipped to the tank first, so a box on the floor is not.

use super::state::Obstacle;
use glam::Vec3;
use std::sync::OnceLock;

/// Nodes per axis of the octant table over [0, 1] smoothing radii.
pub const TABLE_NODES: u32 = 17;
/// Entries of the adhesion profile over Γ ∈ [0, ½].
pub const ADHESION_NODES: u32 = 33;

/// Gauss–Legendre points per axis and block of the octant table.
const GAUSS: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_2),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_2),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
];

/// The density kernel in units of h: 15/(2π)(1 − r)² inside the unit ball.
fn kernel(r2: f64) -> f64 {
    if r2 >= 1.0 {
        return 0.0;
    }
    let q = 1.0 - r2.sqrt();
    15.0 / (2.0 * std::f64::consts::PI) * q * q
}

/// The octant integrals and the adhesion profile, as both backends read them.
pub struct Table {
    /// (T, ∂T/∂a) at node (i, j, k) = (a, b, c)·(N − 1), index i + N(j + N k).
    pub octant: Vec<[f32; 2]>,
    /// Akinci's adhesion kernel integrated over a flat wall, as a share of its value at the
    /// wall, at Γ = ½·i/(ADHESION_NODES − 1).
    pub adhesion: Vec<f32>,
}

impl Table {
    /// The table, computed on first use (a few milliseconds).
    pub fn get() -> &'static Table {
        static TABLE: OnceLock<Table> = OnceLock::new();
        TABLE.get_or_init(Table::compute)
    }

    fn compute() -> Table {
        Table {
            octant: octant_table(),
            adhesion: adhesion_profile(),
        }
    }

    /// What the GPU's `boundary_table` holds: the octant nodes, then the adhesion profile
    /// (its value in x).
    pub fn gpu_words(&self) -> Vec<[f32; 2]> {
        let mut out = self.octant.clone();
        out.extend(self.adhesion.iter().map(|&a| [a, 0.0]));
        out
    }

    /// (T, ∂T/∂a) at (a, b, c) ∈ [0, 1]³, trilinear between nodes, as `octant` in
    /// `boundary.wgsl`.
    pub fn octant(&self, p: Vec3) -> [f32; 2] {
        let n = TABLE_NODES as usize;
        let top = (n - 1) as f32;
        let s = (p * top).clamp(Vec3::ZERO, Vec3::splat(top));
        let c = s.floor().min(Vec3::splat(top - 1.0));
        let f = s - c;
        let (i, j, k) = (c.x as usize, c.y as usize, c.z as usize);
        let at =
            |di: usize, dj: usize, dk: usize| self.octant[(i + di) + n * ((j + dj) + n * (k + dk))];
        let mut out = [0.0f32; 2];
        for (w, node) in [
            ((1.0 - f.x) * (1.0 - f.y) * (1.0 - f.z), at(0, 0, 0)),
            (f.x * (1.0 - f.y) * (1.0 - f.z), at(1, 0, 0)),
            ((1.0 - f.x) * f.y * (1.0 - f.z), at(0, 1, 0)),
            (f.x * f.y * (1.0 - f.z), at(1, 1, 0)),
            ((1.0 - f.x) * (1.0 - f.y) * f.z, at(0, 0, 1)),
            (f.x * (1.0 - f.y) * f.z, at(1, 0, 1)),
            ((1.0 - f.x) * f.y * f.z, at(0, 1, 1)),
            (f.x * f.y * f.z, at(1, 1, 1)),
        ] {
            out[0] += w * node[0];
            out[1] += w * node[1];
        }
        out
    }

    /// The adhesion profile at boundary share `gamma`, linear between entries, as
    /// `adhesion_at` in `boundary.wgsl`.
    pub fn adhesion_at(&self, gamma: f32) -> f32 {
        let top = (ADHESION_NODES - 1) as f32;
        let s = (gamma * 2.0 * top).clamp(0.0, top);
        let i = s.floor().min(top - 1.0);
        let f = s - i;
        let i = i as usize;
        self.adhesion[i] * (1.0 - f) + self.adhesion[i + 1] * f
    }
}

/// T and ∂T/∂a at every node: the integral over each block between nodes by 4³-point
/// Gauss–Legendre, then suffix sums; the derivative, −∫ over the quarter of the plane
/// x = a, the same way in two dimensions.
fn octant_table() -> Vec<[f32; 2]> {
    let n = TABLE_NODES as usize;
    let step = 1.0 / (n - 1) as f64;
    let blocks = n - 1;
    let points = |i: usize| GAUSS.map(|(x, w)| ((i as f64 + 0.5 + 0.5 * x) * step, 0.5 * w * step));
    let mut value = vec![0.0f64; n * n * n];
    let idx = |i: usize, j: usize, k: usize| i + n * (j + n * k);
    for k in 0..blocks {
        for j in 0..blocks {
            for i in 0..blocks {
                let near = ((i * i + j * j + k * k) as f64) * step * step;
                if near >= 1.0 {
                    continue;
                }
                let mut sum = 0.0;
                for (z, wz) in points(k) {
                    for (y, wy) in points(j) {
                        for (x, wx) in points(i) {
                            sum += wx * wy * wz * kernel(x * x + y * y + z * z);
                        }
                    }
                }
                value[idx(i, j, k)] = sum;
            }
        }
    }
    suffix_sums(&mut value, n, 3);
    let mut slope = vec![0.0f64; n * n * n];
    for i in 0..n {
        let x = i as f64 * step;
        let mut plane = vec![0.0f64; n * n];
        for k in 0..blocks {
            for j in 0..blocks {
                let mut sum = 0.0;
                for (z, wz) in points(k) {
                    for (y, wy) in points(j) {
                        sum += wy * wz * kernel(x * x + y * y + z * z);
                    }
                }
                plane[j + n * k] = sum;
            }
        }
        suffix_sums(&mut plane, n, 2);
        for k in 0..n {
            for j in 0..n {
                slope[idx(i, j, k)] = -plane[j + n * k];
            }
        }
    }
    value
        .iter()
        .zip(&slope)
        .map(|(&v, &d)| [v as f32, d as f32])
        .collect()
}

/// In place: each entry of an `n`-per-axis grid of `dims` axes becomes the sum of every
/// entry at or above it on every axis.
fn suffix_sums(grid: &mut [f64], n: usize, dims: u32) {
    for axis in 0..dims {
        let stride = n.pow(axis);
        for at in (0..grid.len()).rev() {
            if (at / stride) % n < n - 1 {
                grid[at] += grid[at + stride];
            }
        }
    }
}

/// Akinci et al. (2013)'s adhesion kernel A(r) ∝ (−4r² + 6r − 2)^¼ on (½, 1], integrated
/// over a flat wall at distance d: P(d) = ∫ A(r) π (r² − d²) dr over r > max(d, ½), the
/// normal pull of a half-space. Tabulated against the wall's Γ(d) rather than d, so that
/// any solid's Γ says how hard it pulls; scaled to 1 at the wall.
fn adhesion_profile() -> Vec<f32> {
    let pull = |d: f64| {
        let steps = 2000;
        let lo = d.max(0.5);
        let dr = (1.0 - lo) / steps as f64;
        (0..steps)
            .map(|s| {
                let r = lo + (s as f64 + 0.5) * dr;
                let a = (-4.0 * r * r + 6.0 * r - 2.0).max(0.0).powf(0.25);
                a * std::f64::consts::PI * (r * r - d * d) * dr
            })
            .sum::<f64>()
    };
    let at_wall = pull(0.0);
    (0..ADHESION_NODES)
        .map(|i| {
            let gamma = 0.5 * f64::from(i) / f64::from(ADHESION_NODES - 1);
            // Γ falls from ½ at the wall to 0 at h: find the distance by bisection (in f64:
            // the quintic cancels to noise in f32 near h).
            let wall = |t: f64| (2.0 - 5.0 * t) * 0.25 + t * t * t * (2.5 + t * (-2.5 + 0.75 * t));
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if wall(mid) > gamma {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            (pull(0.5 * (lo + hi)) / at_wall) as f32
        })
        .collect()
}

/// Γ and dΓ/dt of the half-space beyond a plane at distance `t` (in h; negative when the
/// particle is inside it), as `half_space` in `boundary.wgsl`:
/// Γ = 15 ∫ₜ¹ (1 − s)² s (s − t) ds.
pub fn half_space(t: f32) -> (f32, f32) {
    let a = t.abs();
    if a >= 1.0 {
        return if t > 0.0 { (0.0, 0.0) } else { (1.0, 0.0) };
    }
    let a2 = a * a;
    let g = (2.0 - 5.0 * a) * 0.25 + a2 * a * (2.5 + a * (-2.5 + 0.75 * a));
    let dg = -1.25 + a2 * (7.5 + a * (-10.0 + 3.75 * a));
    if t >= 0.0 {
        (g, dg)
    } else {
        (1.0 - g, dg)
    }
}

/// ∫ₐᵇ (1 − s)² s^k ds for k = 1, 2, 3.
fn moments(a: f32, b: f32) -> (f32, f32, f32) {
    let f = |s: f32| {
        let s2 = s * s;
        (
            s2 * (0.5 + s * (-2.0 / 3.0 + 0.25 * s)),
            s2 * s * (1.0 / 3.0 + s * (-0.5 + 0.2 * s)),
            s2 * s2 * (0.25 + s * (-0.4 + s / 6.0)),
        )
    };
    let (fa, fb) = (f(a), f(b));
    (fb.0 - fa.0, fb.1 - fa.1, fb.2 - fa.2)
}

/// Γ and dΓ/dD of a ball of radius `r` whose centre is `d` away (both in h), as `ball` in
/// `boundary.wgsl`.
pub fn ball(d: f32, r: f32) -> (f32, f32) {
    let d = d.max(1e-6);
    let u = d - r;
    if u >= 1.0 {
        return (0.0, 0.0);
    }
    // Shells wholly inside the ball (the particle inside it): 4πr² each.
    let inner = (-u).clamp(0.0, 1.0);
    let mut g = 30.0 * moments(0.0, inner).1;
    // Shells the ball's surface cuts, from |u| to min(1, D + R).
    let (lo, hi) = (u.abs(), (d + r).min(1.0));
    let mut dg = 0.0;
    if lo < hi {
        let (m1, m2, m3) = moments(lo, hi);
        g += 7.5 * ((r + d) / d * (m2 - u * m1) - (m3 - u * m2) / d);
        dg = -7.5 * ((1.0 + (r / d) * (r / d)) * m1 - m3 / (d * d));
    }
    (g, dg)
}

/// How the exact integrals are fitted to the particles' lattice: the lattice's kernel sum
/// differs from the integral (its self term is the larger part), so a particle of the fill
/// lattice half a spacing from a flat wall misses 18.1% of its sum where the wall's Γ is
/// 21.8% (h = 2 spacings), and at an edge and a corner the overlaps differ again. Each order
/// of the expansion is fitted so that the lattice's first layer is at rest density against a
/// wall, along an edge and in a corner: a plane gives up `offset` (max(Γ − ΔΓ, 0): taking it
/// off rather than scaling keeps Γ's full slope, so a particle pressed closer to the wall is
/// denser and is pushed back), an edge's overlap is scaled by `edge`, a corner's by `corner`.
/// Left unfitted, the water would start 2–4% compressed along every edge of the tank, which
/// a weakly compressible solver turns into a splash of c·δρ/ρ ≈ 0.6 m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    pub offset: f32,
    pub edge: f32,
    pub corner: f32,
}

impl Calibration {
    /// The exact integrals as they are.
    pub const EXACT: Calibration = Calibration {
        offset: 0.0,
        edge: 1.0,
        corner: 1.0,
    };

    /// The fit for a cubic lattice of `spacing` with smoothing radius `h`: the share of a
    /// site's kernel sum beyond one, two and three walls half a spacing away, matched.
    pub fn fit(table: &Table, spacing: f32, h: f32) -> Calibration {
        let (plane, edge, corner) = super::kernels::lattice_deficits(spacing, h);
        let d = 0.5 * spacing / h;
        let g1 = half_space(d).0;
        let g2 = 2.0 * table.octant(Vec3::new(d, d, 0.0))[0];
        let g3 = table.octant(Vec3::splat(d))[0];
        let offset = (g1 - plane).max(0.0);
        let g1 = g1 - offset;
        let edge_scale = if g2 > 1e-6 {
            (2.0 * g1 - edge) / g2
        } else {
            1.0
        };
        let corner_scale = if g3 > 1e-6 {
            (corner - 3.0 * g1 + 3.0 * edge_scale * g2) / g3
        } else {
            1.0
        };
        Calibration {
            offset,
            edge: edge_scale.max(0.0),
            corner: corner_scale.max(0.0),
        }
    }
}

/// A factor of the box's indicator along one axis: `coef` · 1[s·x > t], or `coef` alone
/// when `s` is 0.
#[derive(Clone, Copy)]
struct Term {
    coef: f32,
    t: f32,
    s: f32,
}

/// The factors of the slab `lo < x < hi` (in h, particle at 0) that reach the particle.
fn slab(lo: f32, hi: f32) -> ([Term; 3], usize) {
    let none = Term {
        coef: 0.0,
        t: 0.0,
        s: 0.0,
    };
    let mut out = [none; 3];
    let mut n = 0;
    let mut push = |coef: f32, t: f32, s: f32| {
        if s == 0.0 || t < 1.0 {
            out[n] = Term { coef, t, s };
            n += 1;
        }
    };
    if lo >= 0.0 {
        push(1.0, lo, 1.0);
        push(-1.0, hi, 1.0);
    } else if hi <= 0.0 {
        push(1.0, -hi, -1.0);
        push(-1.0, -lo, -1.0);
    } else {
        push(1.0, 0.0, 0.0);
        push(-1.0, -lo, -1.0);
        push(-1.0, hi, 1.0);
    }
    (out, n)
}

/// ∫ over the box with corners `lo`, `hi` (in h, relative to the particle) of the kernel,
/// and its gradient with respect to the particle's position (per h), as `box_share` in
/// `boundary.wgsl`.
pub fn box_share(table: &Table, fit: &Calibration, lo: Vec3, hi: Vec3) -> (f32, Vec3) {
    let axes = [slab(lo.x, hi.x), slab(lo.y, hi.y), slab(lo.z, hi.z)];
    let mut value = 0.0f32;
    let mut grad = Vec3::ZERO;
    for a in &axes[0].0[..axes[0].1] {
        for b in &axes[1].0[..axes[1].1] {
            for c in &axes[2].0[..axes[2].1] {
                let coef = a.coef * b.coef * c.coef;
                // The factors that cut, with their axes.
                let mut cut = [(0usize, 0.0f32, 0.0f32); 3];
                let mut n = 0;
                for (axis, f) in [a, b, c].into_iter().enumerate() {
                    if f.s != 0.0 {
                        cut[n] = (axis, f.t, f.s);
                        n += 1;
                    }
                }
                let (g, dg) = orthant(table, fit, &cut[..n]);
                value += coef * g;
                for (m, &(axis, _, s)) in cut[..n].iter().enumerate() {
                    grad[axis] -= coef * s * dg[m];
                }
            }
        }
    }
    (value, grad)
}

/// ∫ over x_k > t_k for the listed axes (each t in [0, 1)), fitted to the lattice, and its
/// derivatives in each t.
fn orthant(table: &Table, fit: &Calibration, cut: &[(usize, f32, f32)]) -> (f32, [f32; 3]) {
    match *cut {
        [] => (1.0, [0.0; 3]),
        [(_, t, _)] => offset(half_space(t), fit.offset),
        [(_, a, _), (_, b, _)] => {
            let p = table.octant(Vec3::new(a, b, 0.0));
            let q = table.octant(Vec3::new(b, a, 0.0));
            let k = 2.0 * fit.edge;
            (k * p[0], [k * p[1], k * q[1], 0.0])
        }
        [(_, a, _), (_, b, _), (_, c, _)] => {
            let p = table.octant(Vec3::new(a, b, c));
            let q = table.octant(Vec3::new(b, a, c));
            let r = table.octant(Vec3::new(c, b, a));
            let k = fit.corner;
            (k * p[0], [k * p[1], k * q[1], k * r[1]])
        }
        _ => unreachable!("a box has three axes"),
    }
}

/// A plane's (or a ball's) Γ and slope less the lattice's offset, never below zero.
fn offset((g, dg): (f32, f32), by: f32) -> (f32, [f32; 3]) {
    if g > by {
        (g - by, [dg, 0.0, 0.0])
    } else {
        (0.0, [0.0; 3])
    }
}

/// The solids around the fluid: the tank (as it stands this substep) and the obstacles.
pub struct Solids<'a> {
    pub tank: (Vec3, Vec3),
    pub obstacles: &'a [Obstacle],
    pub h: f32,
    pub fit: Calibration,
}

/// What the solids are to one particle: their kernel share Γ and its gradient ∇Γ (1/m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Share {
    pub gamma: f32,
    pub grad: Vec3,
}

impl Solids<'_> {
    /// The tank's and every obstacle's [`Share`] at `x`, summed, as `boundary` in
    /// `boundary.wgsl`.
    pub fn share(&self, table: &Table, x: Vec3) -> Share {
        let inv_h = 1.0 / self.h;
        let (lo, hi) = self.tank;
        let mut out = Share::default();
        // The tank: the complement of its inside, felt only within h of a wall.
        if (x - lo).min(hi - x).min_element() < self.h {
            let (g, dg) = box_share(table, &self.fit, (lo - x) * inv_h, (hi - x) * inv_h);
            out.gamma += 1.0 - g;
            out.grad -= dg * inv_h;
        }
        for o in self.obstacles {
            match *o {
                Obstacle::Box { min, max } => {
                    let (min, max) = (min.max(lo), max.min(hi));
                    let outside = (min - x).max(x - max).max(Vec3::ZERO);
                    if outside.length() >= self.h || (max - min).min_element() <= 0.0 {
                        continue;
                    }
                    let (g, dg) = box_share(table, &self.fit, (min - x) * inv_h, (max - x) * inv_h);
                    out.gamma += g;
                    out.grad += dg * inv_h;
                }
                Obstacle::Sphere { centre, radius } => {
                    let d = x - centre;
                    let dist = d.length();
                    if dist - radius >= self.h || dist <= 1e-6 * self.h {
                        continue;
                    }
                    let (g, [dg, ..]) = offset(ball(dist * inv_h, radius * inv_h), self.fit.offset);
                    out.gamma += g;
                    out.grad += d * (dg * inv_h / dist);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ of the kernel over the cube of side 2 around the particle where `inside` holds,
    /// by the midpoint rule on `n`³ cells: the brute force the closed forms are held to.
    fn brute(n: usize, inside: impl Fn(Vec3) -> bool) -> f64 {
        let step = 2.0 / n as f64;
        let mut sum = 0.0;
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    let p = [i, j, k].map(|c| -1.0 + (c as f64 + 0.5) * step);
                    let r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
                    if r2 < 1.0 && inside(Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)) {
                        sum += kernel(r2);
                    }
                }
            }
        }
        sum * step * step * step
    }

    #[test]
    fn a_half_space_is_exact_and_its_slope_is_its_derivative() {
        assert_eq!(half_space(0.0).0, 0.5);
        assert_eq!(half_space(1.0), (0.0, 0.0));
        assert_eq!(half_space(-1.5), (1.0, 0.0));
        for t in [0.1f32, 0.25, 0.4, 0.7] {
            let want = brute(160, |p| p.x > t);
            assert!(
                (f64::from(half_space(t).0) - want).abs() < 2e-4,
                "{t}: {want}"
            );
            assert!((half_space(-t).0 + half_space(t).0 - 1.0).abs() < 1e-6);
            let e = 1e-3;
            let fd = (half_space(t + e).0 - half_space(t - e).0) / (2.0 * e);
            assert!((fd - half_space(t).1).abs() < 2e-3, "{t}: {fd}");
        }
    }

    #[test]
    fn a_ball_is_exact_inside_and_out_and_a_big_one_is_a_wall() {
        for (d, r) in [
            (1.2f32, 0.5f32),
            (0.9, 0.5),
            (0.6, 0.5),
            (0.3, 0.8),
            (1.4, 2.0),
        ] {
            let c = Vec3::new(d, 0.0, 0.0);
            let want = brute(160, |p| (p - c).length() < r);
            let (g, dg) = ball(d, r);
            assert!(
                (f64::from(g) - want).abs() < 3e-4,
                "{d}, {r}: {g} vs {want}"
            );
            let e = 1e-3;
            let fd = (ball(d + e, r).0 - ball(d - e, r).0) / (2.0 * e);
            assert!((fd - dg).abs() < 3e-3, "{d}, {r}: {fd} vs {dg}");
        }
        assert_eq!(ball(1.6, 0.5), (0.0, 0.0));
        assert!((ball(0.0, 2.0).0 - 1.0).abs() < 1e-5);
        for t in [0.0f32, 0.25, 0.6] {
            let (g, dg) = ball(1e4 + t, 1e4);
            let (w, dw) = half_space(t);
            assert!(
                (g - w).abs() < 1e-3 && (dg - dw).abs() < 1e-3,
                "{t}: {g} {w}"
            );
        }
    }

    #[test]
    fn the_octant_table_matches_brute_force() {
        let table = Table::get();
        for p in [
            Vec3::ZERO,
            Vec3::new(0.25, 0.25, 0.0),
            Vec3::new(0.1, 0.3, 0.2),
            Vec3::new(0.55, 0.05, 0.4),
            Vec3::new(0.3, 0.3, 0.3),
        ] {
            let want = brute(200, |q| q.cmpgt(p).all());
            let got = table.octant(p);
            assert!(
                (f64::from(got[0]) - want).abs() < 5e-4,
                "{p}: {got:?} vs {want}"
            );
            let e = 0.02;
            let fd = (table.octant(p + Vec3::X * e)[0]
                - table.octant((p - Vec3::X * e).max(Vec3::ZERO))[0])
                / (p.x.min(e) + e);
            assert!((fd - got[1]).abs() < 0.02, "{p}: {fd} vs {}", got[1]);
        }
        assert!((table.octant(Vec3::ZERO)[0] - 0.125).abs() < 1e-4);
        assert_eq!(table.octant(Vec3::ONE), [0.0, 0.0]);
    }

    /// Within h of an edge and a corner of the tank, and beside and over a box: the
    /// expansion into orthants matches brute force, and its gradient finite differences.
    #[test]
    fn boxes_and_the_tank_match_brute_force() {
        let table = Table::get();
        let solids = Solids {
            tank: (Vec3::ZERO, Vec3::splat(4.0)),
            obstacles: &[Obstacle::Box {
                min: Vec3::new(2.0, 0.0, 1.0),
                max: Vec3::new(2.5, 0.8, 3.0),
            }],
            h: 1.0,
            fit: Calibration::EXACT,
        };
        let solid = |p: Vec3| {
            !(p.cmpgt(Vec3::ZERO).all() && p.cmplt(Vec3::splat(4.0)).all())
                || solids.obstacles[0].contains(p, 0.0)
        };
        for x in [
            Vec3::new(0.3, 0.25, 2.0),
            Vec3::new(0.3, 0.25, 0.6),
            Vec3::new(1.7, 0.5, 2.0),
            Vec3::new(2.2, 1.3, 2.0),
            Vec3::new(2.9, 1.1, 0.7),
            Vec3::new(2.25, 0.4, 0.5),
        ] {
            let want = brute(200, |q| solid(x + q));
            let Share { gamma: g, grad, .. } = solids.share(table, x);
            assert!((f64::from(g) - want).abs() < 1e-3, "{x}: {g} vs {want}");
            let e = 2e-3;
            for axis in 0..3 {
                let mut d = Vec3::ZERO;
                d[axis] = e;
                let fd = (solids.share(table, x + d).gamma - solids.share(table, x - d).gamma)
                    / (2.0 * e);
                assert!(
                    (fd - grad[axis]).abs() < 0.02,
                    "{x} axis {axis}: {fd} vs {}",
                    grad[axis]
                );
            }
        }
        assert_eq!(
            solids.share(table, Vec3::new(1.0, 2.5, 2.0)),
            Share::default()
        );
    }

    #[test]
    fn adhesion_pulls_hardest_at_the_wall_and_fades_out() {
        let table = Table::get();
        assert_eq!(table.adhesion_at(0.5), 1.0);
        assert!(table.adhesion_at(0.0).abs() < 1e-6);
        let mut last = 0.0;
        for i in 0..=20 {
            let a = table.adhesion_at(0.5 * i as f32 / 20.0);
            assert!(a >= last - 1e-6, "{i}: {a} < {last}");
            last = a;
        }
    }
}
