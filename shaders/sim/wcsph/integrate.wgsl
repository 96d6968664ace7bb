// XSPH viscosity, speed clamp, position update, the NaN guard, and collision with the
// container and the static obstacles.
//   u_i ← u_i + ε Σ_j (m/ρ_j)(u_j − u_i) W_poly6(r_ij)
// The new position is x + u·dt, written as x* + (u − v*)·dt since x* = x + v*·dt is what the
// pass has (v* is the predicted velocity the neighbour search used).

@group(0) @binding(3) var<storage, read> density: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> vel_in: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> vel_io: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> pos_out: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> recovered: atomic<u32>;

var<private> u_i: vec3<f32>;
var<private> blend: vec3<f32>;

fn visit(j: u32) {
    let r2 = near(j, x_i.xyz);
    if (r2 < 0.0) { return; }
    // A particle's own term is zero (u_i − u_i), so it needs no skipping.
    let w = params.h2 - r2;
    blend += (params.mass / density[j].x) * (vec3<f32>(vel_in[j].x, vel_in[j].y, vel_in[j].z) - u_i) * (w * w * w);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) { return; }
    let xi = x_i;
    let pi = xi.xyz;
    let ui = vel_in[i].xyz;
    u_i = ui;
    for_each_neighbour(i);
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
