// PBF vorticity, for the confinement that follows: ω_i = Σ_j (m/ρ_j) ∇W(r_ij) × (v_j − v_i).

@group(0) @binding(3) var<storage, read> density: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> omega_out: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) {
        return;
    }
    let xi = pred[i];
    let pi = xi.xyz;
    let ci = home_cell(i);
    let vi = vel[i].xyz;
    var omega = vec3<f32>(0.0);
    for (var r = 0; r < ROWS; r++) {
        let range = row_range(ci, r);
        for (var j = range.x; j < range.y; j++) {
            if (j == i) {
                continue;
            }
            let r2 = near(j, pi);
            if (r2 < 0.0) {
                continue;
            }
            let xj = pred[j];
            let dist = sqrt(r2);
            let q = 1.0 - dist * params.inv_h;
            let grad = params.density_grad_coeff * q * pair_dir(pi - xj.xyz, dist, xi.w, xj.w);
            omega += (params.mass / density[j].x) * cross(grad, vel[j].xyz - vi);
        }
    }
    omega_out[i] = vec4<f32>(omega, 0.0);
}
