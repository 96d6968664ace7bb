//! Obstacles and the tank's walls on the CPU, as `collide.wgsl`: a move swept to the first
//! obstacle in its way, sliding along it, and the collision response.

use crate::sim::state::Obstacle;
use glam::Vec3;

/// A box's extent for the inside tests, as `reach_lo`/`reach_hi` in `collide.wgsl`: a face
/// on or past a tank wall reaches on beyond it.
pub(crate) fn reach(min: Vec3, max: Vec3, (lo, hi): (Vec3, Vec3)) -> (Vec3, Vec3) {
    (
        Vec3::select(min.cmple(lo), Vec3::splat(-3.4e38), min),
        Vec3::select(max.cmpge(hi), Vec3::splat(3.4e38), max),
    )
}

/// Where a move by `d` from `x` first enters an obstacle, as `Hit` in `collide.wgsl`.
pub(crate) struct Hit {
    pub(crate) t: f32,
    pub(crate) n: Vec3,
    /// The box face's axis and coordinate; none for a sphere.
    pub(crate) plane: Option<(usize, f32)>,
}

/// Radii outside a sphere's surface below which a particle is not swept, as in the WGSL.
const SPHERE_MARGIN: f32 = 1e-4;

/// As `sweep` in `collide.wgsl`.
pub(crate) fn sweep(obstacles: &[Obstacle], tank: (Vec3, Vec3), x: Vec3, d: Vec3) -> Hit {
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
pub(crate) fn slide(x: Vec3, d: Vec3, hit: &Hit) -> Vec3 {
    let mut p = x + d - (1.0 - hit.t) * d.dot(hit.n) * hit.n;
    if let Some((axis, face)) = hit.plane {
        p[axis] = face;
    }
    p
}

/// The move by `d` from `x`, stopped at the first obstacle in the way.
pub(crate) fn swept(obstacles: &[Obstacle], tank: (Vec3, Vec3), x: Vec3, d: Vec3) -> Vec3 {
    let hit = sweep(obstacles, tank, x, d);
    if hit.t < 1.0 {
        slide(x, d, &hit)
    } else {
        x + d
    }
}

/// Obstacle collision, as `collide` in `collide.wgsl`.
pub(crate) fn collide(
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
