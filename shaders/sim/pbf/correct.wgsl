// PBF density constraint, step 2 of an iteration: the Jacobi position correction
//   Δp_i = (m/ρ0) Σ_j (λ_i + λ_j + s_corr) ∇W(r_ij),  s_corr = −k·h²·(W(r)/W(Δq))⁴
// (the artificial pressure that keeps the surface from clumping), limited in length, then
// collision with the tank (as it stands this frame: the moving wall pushes) and obstacles.

@group(0) @binding(3) var<storage, read> density: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read_write> pos_out: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) {
        return;
    }
    let xi = pred[i];
    let pi = xi.xyz;
    let ci = home_cell(i);
    let lambda_i = density[i].y;
    var dp = vec3<f32>(0.0);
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
            let t2 = q * params.scorr_inv_q * q * params.scorr_inv_q;
            let t4 = t2 * t2;
            let s_corr = -params.scorr_k * t4 * t4;
            let g = constraint_gradient(q);
            dp += (lambda_i + density[j].y + s_corr) * g * pair_dir(pi - xj.xyz, dist, xi.w, xj.w);
        }
    }
    let limit = MAX_CORRECTION * params.h;
    let len = length(dp);
    if (!is_finite3(dp)) {
        dp = vec3<f32>(0.0);
    } else if (len > limit) {
        dp *= limit / len;
    }
    let moved = collide(pi + dp, vec3<f32>(0.0), params.box_min.xyz, params.box_max.xyz);
    pos_out[i] = vec4<f32>(clamp(moved.x, params.box_min.xyz, params.box_max.xyz), xi.w);
}
