// Density ρ = m Σ W(r) + ρ0 Γ (the solids' share) and near-density ρ_near = m Σ W_near(r)
// over each particle's neighbours, the particle itself included; with surface tension on,
// the outward normal h Σ_j (m/ρ0)(−∇W) into the scratch buffer for the pressure pass.

@group(0) @binding(3) var<storage, read_write> density: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> normals: array<vec4<f32>>;

var<private> sum: f32;
var<private> near_sum: f32;
var<private> normal: vec3<f32>;

fn visit_pair(j: u32, p: Pair) {
    let q2 = p.q * p.q;
    sum += q2;
    near_sum += q2 * p.q;
    if (j != self_index) {
        normal -= params.mass * params.inv_rest_density * params.density_grad_coeff * p.q * p.dir;
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) { return; }
    for_each_neighbour(i);
    density[i] = vec4<f32>(
        params.mass * params.density_coeff * sum + params.rest_density * boundary(x_i.xyz).gamma,
        params.mass * params.near_coeff * near_sum,
        0.0,
        0.0,
    );
    if (params.surface_tension > 0.0) {
        normals[i] = vec4<f32>(normal * params.h, 0.0);
    }
}
