// PBF velocity from the position change, v = (x − x_old)/dt, written as v* + (x − x*₀)/dt
// since x*₀ = x_old + v*·dt is what the substep kept, with the walls' friction and pull; the
// substep's correction stopped at the first obstacle in its way and kept in the tank (for
// iterations that stopped before any correction); the NaN guard; and the pressure the
// multipliers applied, −Σλ/dt² (over ρ0), in w for the next substep's warm start.

@group(0) @binding(1) var<storage, read> sorted: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel_pred: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> pos_io: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> vel_out: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> recovered: atomic<u32>;
@group(0) @binding(6) var<storage, read> density: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) { return; }
    let x0 = sorted[i].xyz;
    let id = pos_io[i].w;
    let lo = params.box_min.xyz;
    let hi = params.box_max.xyz;
    var x = pos_io[i].xyz;
    var ok = is_finite3(x) && is_finite3(x0);
    if (ok) {
        let d = x - x0;
        let hit = sweep(x0, d);
        if (hit.t < 1.0) {
            x = slide(x0, d, hit);
        }
        x = clamp(collide(x, vec3<f32>(0.0), lo, hi).x, lo, hi);
    }
    var v = vel_pred[i].xyz + (x - x0) * params.inv_dt;
    ok = ok && is_finite3(v);
    var pressure = 0.0;
    if (ok) {
        v = walls(x, v);
        let d = density[i];
        let applied = d.z + select(0.0, d.y, solve.capped != 0u);
        pressure = -applied * params.inv_dt * params.inv_dt;
    } else {
        atomicAdd(&recovered, 1u);
        v = vec3<f32>(0.0);
        x = clamp(select(0.5 * (lo + hi), x0, is_finite3(x0)), lo, hi);
    }
    pos_io[i] = vec4<f32>(x, id);
    vel_out[i] = vec4<f32>(v, pressure);
}
