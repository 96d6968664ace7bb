// PBF velocity from the position change, v = (x − x_old)/dt, written as
// v* + (x − x*₀)/dt since x*₀ = x_old + v*·dt is what the substep kept; and the NaN guard.

@group(0) @binding(1) var<storage, read> sorted: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel_pred: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> pos_io: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> vel_out: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> recovered: atomic<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) {
        return;
    }
    let x0 = sorted[i].xyz;
    let x = pos_io[i];
    var v = vel_pred[i].xyz + (x.xyz - x0) * params.inv_dt;
    if (!is_finite3(v) || !is_finite3(x.xyz)) {
        atomicAdd(&recovered, 1u);
        v = vec3<f32>(0.0);
        let lo = params.box_min.xyz;
        let hi = params.box_max.xyz;
        let back = select(0.5 * (lo + hi), x0, is_finite3(x0));
        pos_io[i] = vec4<f32>(clamp(back, lo, hi), x.w);
    }
    vel_out[i] = vec4<f32>(v, 0.0);
}
