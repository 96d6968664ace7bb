// Collision with the container and the static obstacles, shared by WCSPH's integrate pass
// and PBF's constraint iterations, and the swept test of predictions and corrections.
// Needs `obstacles` (obstacle_block.wgsl).

// A box's extent for the inside tests: a face on or past a tank wall reaches on beyond it,
// so a particle on the floor under a box standing there is inside the box, not on its face.
fn reach_lo(o: ObstacleGpu, lo: vec3<f32>) -> vec3<f32> {
    return select(o.a.xyz, vec3<f32>(-3.4e38), o.a.xyz <= lo);
}

fn reach_hi(o: ObstacleGpu, hi: vec3<f32>) -> vec3<f32> {
    return select(o.b.xyz, vec3<f32>(3.4e38), o.b.xyz >= hi);
}

struct Moved {
    x: vec3<f32>,
    u: vec3<f32>,
}

// Pushes a particle that ended inside an obstacle out through the nearest surface that
// keeps it in the tank, and reflects (damped) the velocity component that points inward.
// Where a sphere sits on a wall, a particle between them slides round the sphere along the
// wall instead of being pushed through it.
fn collide(x_in: vec3<f32>, u_in: vec3<f32>, lo: vec3<f32>, hi: vec3<f32>) -> Moved {
    var x = clamp(x_in, lo, hi);
    var u = u_in;
    for (var k = 0u; k < obstacle_count(x_in); k++) {
        let o = obstacles.items[k];
        var normal = vec3<f32>(0.0);
        if (o.a.w > 0.5) {
            let c = o.a.xyz;
            let radius = o.b.x;
            let d = x - c;
            let r = length(d);
            if (r >= radius) {
                continue;
            }
            normal = select(vec3<f32>(0.0, 1.0, 0.0), d / r, r > 1e-6);
            var p = c + normal * radius;
            let out = (p < lo) | (p > hi);
            if (any(out)) {
                p = clamp(p, lo, hi);
                let fixed = select(vec3<f32>(0.0), p - c, out);
                var free = select(p - c, vec3<f32>(0.0), out);
                if (dot(free, free) < 1e-12) {
                    free = select(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(1.0, 0.0, 0.0), !out.x);
                }
                let left = radius * radius - dot(fixed, fixed);
                if (left > 0.0) {
                    p = c + fixed + free * sqrt(left / dot(free, free));
                }
                normal = normalize(p - c);
            }
            x = p;
        } else {
            if (any(x <= reach_lo(o, lo)) || any(x >= reach_hi(o, hi))) {
                continue;
            }
            let to_min = x - o.a.xyz;
            let to_max = o.b.xyz - x;
            // The nearest face whose far side is still in the tank (not one lying on a tank
            // wall, which would leave the particle in the box's footprint), in the order
            // -x, +x, -y, +y, -z, +z.
            var best = 3.4e38;
            var face = x;
            if (o.a.x > lo.x && to_min.x < best) { best = to_min.x; normal = vec3<f32>(-1.0, 0.0, 0.0); face = vec3<f32>(o.a.x, x.y, x.z); }
            if (o.b.x < hi.x && to_max.x < best) { best = to_max.x; normal = vec3<f32>(1.0, 0.0, 0.0); face = vec3<f32>(o.b.x, x.y, x.z); }
            if (o.a.y > lo.y && to_min.y < best) { best = to_min.y; normal = vec3<f32>(0.0, -1.0, 0.0); face = vec3<f32>(x.x, o.a.y, x.z); }
            if (o.b.y < hi.y && to_max.y < best) { best = to_max.y; normal = vec3<f32>(0.0, 1.0, 0.0); face = vec3<f32>(x.x, o.b.y, x.z); }
            if (o.a.z > lo.z && to_min.z < best) { best = to_min.z; normal = vec3<f32>(0.0, 0.0, -1.0); face = vec3<f32>(x.x, x.y, o.a.z); }
            if (o.b.z < hi.z && to_max.z < best) { best = to_max.z; normal = vec3<f32>(0.0, 0.0, 1.0); face = vec3<f32>(x.x, x.y, o.b.z); }
            x = face;
        }
        let vn = dot(u, normal);
        if (vn < 0.0) {
            u -= (1.0 + params.damping) * vn * normal;
        }
    }
    return Moved(x, u);
}

// Where a move by d from x first enters an obstacle: the share of the move made before it
// (1 if it enters none), the surface normal there, and for a box the axis of the face it
// enters (else −1) and that face's coordinate. A move longer than half an obstacle's
// thickness would otherwise end past its middle, and `collide` would push the particle out
// through the far side. A particle on a box face counts as outside, and the caller puts it
// exactly on the face, so rounding never leaves it inside; spheres are swept only from
// further out than SPHERE_MARGIN, so one resting on the surface is left to `collide`.
struct Hit {
    t: f32,
    n: vec3<f32>,
    axis: i32,
    plane: f32,
}

const SPHERE_MARGIN: f32 = 1e-4;

fn sweep(x: vec3<f32>, d: vec3<f32>) -> Hit {
    var hit = Hit(1.0, vec3<f32>(0.0), -1, 0.0);
    for (var k = 0u; k < obstacle_count(x); k++) {
        let o = obstacles.items[k];
        if (o.a.w > 0.5) {
            let r = o.b.x;
            let m = x - o.a.xyz;
            let c = dot(m, m) - r * r;
            let b = dot(m, d);
            let a = dot(d, d);
            let disc = b * b - a * c;
            if (c > 2.0 * SPHERE_MARGIN * r * r && b < 0.0 && disc >= 0.0) {
                let t = (-b - sqrt(disc)) / a;
                if (t < hit.t) {
                    hit = Hit(t, normalize(m + t * d), -1, 0.0);
                }
            }
            continue;
        }
        let lo = reach_lo(o, params.box_min.xyz);
        let hi = reach_hi(o, params.box_max.xyz);
        if (!any(x <= lo) && !any(x >= hi)) {
            continue;
        }
        var t0 = 0.0;
        var t1 = 1.0;
        var entry = Hit(0.0, vec3<f32>(0.0), -1, 0.0);
        for (var axis = 0; axis < 3; axis++) {
            if (abs(d[axis]) < 1e-12) {
                if (x[axis] <= lo[axis] || x[axis] >= hi[axis]) {
                    t1 = -1.0;
                }
                continue;
            }
            let ta = (lo[axis] - x[axis]) / d[axis];
            let tb = (hi[axis] - x[axis]) / d[axis];
            let enter = min(ta, tb);
            if (enter >= t0) {
                t0 = enter;
                var n = vec3<f32>(0.0);
                n[axis] = select(1.0, -1.0, d[axis] > 0.0);
                entry = Hit(enter, n, axis, select(hi[axis], lo[axis], d[axis] > 0.0));
            }
            t1 = min(t1, max(ta, tb));
        }
        if (entry.axis >= 0 && t0 < t1 && t0 < hit.t) {
            hit = entry;
        }
    }
    return hit;
}

// Where the move by d from x that `hit` stopped ends: on the surface, slid along it.
fn slide(x: vec3<f32>, d: vec3<f32>, hit: Hit) -> vec3<f32> {
    var p = x + d - (1.0 - hit.t) * dot(d, hit.n) * hit.n;
    if (hit.axis >= 0) {
        p[hit.axis] = hit.plane;
    }
    return p;
}
