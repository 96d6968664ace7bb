// Density ρ = m Σ W(r) and near-density ρ_near = m Σ W_near(r) over each particle's
// neighbours, the particle itself included.

@group(0) @binding(3) var<storage, read_write> density: array<vec2<f32>>;

var<private> sum: f32;
var<private> near_sum: f32;

fn visit(j: u32) {
    let r2 = near(j, x_i.xyz);
    if (r2 >= 0.0) {
        let q = 1.0 - sqrt(r2) * params.inv_h;
        let q2 = q * q;
        sum += q2;
        near_sum += q2 * q;
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) {
        return;
    }
    for_each_neighbour(i);
    density[i] = vec2<f32>(
        params.mass * params.density_coeff * sum,
        params.mass * params.near_coeff * near_sum,
    );
}
