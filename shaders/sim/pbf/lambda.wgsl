// PBF density constraint, step 1 of an iteration: density ρ_i at the current positions and
//   λ_i = −C_i / (Σ_k |∇_k C_i|² + ε),  C_i = max(ρ_i/ρ0 − 1, 0)
// The constraint is one-sided: under-dense fluid (the free surface) is not pulled together.

@group(0) @binding(3) var<storage, read_write> density: array<vec2<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) {
        return;
    }
    let xi = pred[i];
    let pi = xi.xyz;
    let ci = home_cell(i);
    var sum = 0.0;
    var grad_i = vec3<f32>(0.0);
    var grad_sq = 0.0;
    for (var r = 0; r < ROWS; r++) {
        let range = row_range(ci, r);
        for (var j = range.x; j < range.y; j++) {
            let r2 = near(j, pi);
            if (r2 < 0.0) {
                continue;
            }
            let dist = sqrt(r2);
            let q = 1.0 - dist * params.inv_h;
            sum += q * q;
            if (j == i) {
                continue;
            }
            let xj = pred[j];
            let g = constraint_gradient(q);
            grad_i += g * pair_dir(pi - xj.xyz, dist, xi.w, xj.w);
            grad_sq += g * g;
        }
    }
    let rho = params.mass * params.density_coeff * sum;
    let c = max(rho * params.inv_rest_density - 1.0, 0.0);
    let lambda = -c / (grad_sq + dot(grad_i, grad_i) + params.pbf_epsilon);
    density[i] = vec2<f32>(rho, lambda);
}
