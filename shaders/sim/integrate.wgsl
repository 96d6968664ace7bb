// XSPH viscosity, speed clamp, position update, the NaN guard, and collision with the
// container and the static obstacles.
//   u_i ← u_i + ε Σ_j (m/ρ_j)(u_j − u_i) W_poly6(r_ij)
// The new position is x + u·dt, written as x* + (u − v*)·dt since x* = x + v*·dt is what the
// pass has (v* is the predicted velocity the neighbour search used).

@group(0) @binding(3) var<storage, read> density: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> vel_in: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> vel_io: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> pos_out: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> recovered: atomic<u32>;

@group(0) @binding(8) var<uniform> obstacles: Obstacles;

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
    for (var k = 0u; k < obstacles.count; k++) {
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
            if (any(x <= o.a.xyz) || any(x >= o.b.xyz)) {
                continue;
            }
            let to_min = x - o.a.xyz;
            let to_max = o.b.xyz - x;
            // The nearest face whose far side is still in the tank, in the order
            // -x, +x, -y, +y, -z, +z.
            var best = 3.4e38;
            var face = x;
            if (o.a.x >= lo.x && to_min.x < best) { best = to_min.x; normal = vec3<f32>(-1.0, 0.0, 0.0); face = vec3<f32>(o.a.x, x.y, x.z); }
            if (o.b.x <= hi.x && to_max.x < best) { best = to_max.x; normal = vec3<f32>(1.0, 0.0, 0.0); face = vec3<f32>(o.b.x, x.y, x.z); }
            if (o.a.y >= lo.y && to_min.y < best) { best = to_min.y; normal = vec3<f32>(0.0, -1.0, 0.0); face = vec3<f32>(x.x, o.a.y, x.z); }
            if (o.b.y <= hi.y && to_max.y < best) { best = to_max.y; normal = vec3<f32>(0.0, 1.0, 0.0); face = vec3<f32>(x.x, o.b.y, x.z); }
            if (o.a.z >= lo.z && to_min.z < best) { best = to_min.z; normal = vec3<f32>(0.0, 0.0, -1.0); face = vec3<f32>(x.x, x.y, o.a.z); }
            if (o.b.z <= hi.z && to_max.z < best) { best = to_max.z; normal = vec3<f32>(0.0, 0.0, 1.0); face = vec3<f32>(x.x, x.y, o.b.z); }
            x = face;
        }
        let vn = dot(u, normal);
        if (vn < 0.0) {
            u -= (1.0 + params.damping) * vn * normal;
        }
    }
    return Moved(x, u);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) {
        return;
    }
    let xi = pred[i];
    let pi = xi.xyz;
    let ci = cell_of(pi);
    let ui = vel_in[i].xyz;
    var blend = vec3<f32>(0.0);
    for (var n = 0; n < 27; n++) {
        let c = neighbour_cell(ci, n);
        let range = key_range(c);
        for (var j = range.x; j < range.y; j++) {
            let r2 = near(j, c, pi);
            if (r2 < 0.0) {
                continue;
            }
            // A particle's own term is zero (u_i − u_i), so it needs no skipping.
            let w = params.h2 - r2;
            blend += (params.mass / density[j].x) * (vel_in[j].xyz - ui) * (w * w * w);
        }
    }
    var u = ui + params.xsph * params.poly6_coeff * blend;
    let speed = length(u);
    if (speed > params.max_speed) {
        u *= params.max_speed / speed;
    }
    var x = pi + (u - vel_io[i].xyz) * params.dt;

    let lo = params.box_min.xyz;
    let hi = params.box_max.xyz;
    if (!is_finite3(u) || !is_finite3(x)) {
        atomicAdd(&recovered, 1u);
        u = vec3<f32>(0.0);
        x = select(0.5 * (lo + hi), pi, is_finite3(pi));
    }
    let below = x < lo;
    let above = x > hi;
    let bounce = -params.damping * u;
    u = select(u, bounce, (below & (u < vec3<f32>(0.0))) | (above & (u > vec3<f32>(0.0))));
    let moved = collide(x, u, lo, hi);
    x = clamp(moved.x, lo, hi);
    u = moved.u;
    pos_out[i] = vec4<f32>(x, xi.w);
    vel_io[i] = vec4<f32>(u, 0.0);
}
