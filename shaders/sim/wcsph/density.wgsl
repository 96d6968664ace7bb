// Density ρ = m Σ W(r) and near-density ρ_near = m Σ W_near(r) over the 9 rows of cells around
// each particle, the particle itself included.

@group(0) @binding(3) var<storage, read_write> density: array<vec2<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) {
        return;
    }
    let pi = pred[i].xyz;
    let ci = cell_of(pi);
    var sum = 0.0;
    var near_sum = 0.0;
    for (var r = 0; r < ROWS; r++) {
        let range = row_range(ci, r);
        for (var j = range.x; j < range.y; j++) {
            let r2 = near(j, pi);
            if (r2 >= 0.0) {
                let q = 1.0 - sqrt(r2) * params.inv_h;
                let q2 = q * q;
                sum += q2;
                near_sum += q2 * q;
            }
        }
    }
    density[i] = vec2<f32>(
        params.mass * params.density_coeff * sum,
        params.mass * params.near_coeff * near_sum,
    );
}
