// PBF vorticity, for the confinement that follows: ω_i = Σ_j (m/ρ_j) ∇W(r_ij) × (v_j − v_i);
// and, for surface tension, the outward normal n_i = h Σ_j (m/ρ0)(−∇W(r_ij)), after the
// vorticities (at capacity + i) in the same scratch buffer.

@group(0) @binding(3) var<storage, read> density: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> surface_out: array<vec4<f32>>;

var<private> v_i: vec3<f32>;
var<private> omega: vec3<f32>;
var<private> normal: vec3<f32>;

fn visit_pair(j: u32, p: Pair) {
    if (j == self_index) { return; }
    let grad = params.density_grad_coeff * p.q * p.dir;
    omega += (params.mass / density[j].x) * cross(grad, vec3<f32>(vel[j].x, vel[j].y, vel[j].z) - v_i);
    normal -= params.mass * params.inv_rest_density * grad;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) { return; }
    v_i = vel[i].xyz;
    for_each_neighbour(i);
    surface_out[i] = vec4<f32>(omega, 0.0);
    surface_out[params.list_stride + i] = vec4<f32>(normal * params.h, 0.0);
}
