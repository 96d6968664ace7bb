// PBF density constraint, step 2 of an iteration: the Jacobi position correction
//   Δp_i = (m/ρ0) Σ_j (λ_i + λ_j) ∇W(r_ij) + b λ_i ∇Γ_i,
// the solids pushing with the particle's own multiplier on their share of ∇C_i
// (b = BOUNDARY_PUSH, which says why; ∇Γ as the λ pass found it at these positions), then
// settled against the tank and obstacles.

@group(0) @binding(3) var<storage, read> density: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> pos_out: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> wall: array<vec4<f32>>;

var<private> lambda_i: f32;
var<private> dp: vec3<f32>;

fn visit_pair(j: u32, p: Pair) {
    if (j == self_index) { return; }
    dp += (lambda_i + density[j].y) * constraint_gradient(p.q) * p.dir;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) { return; }
    lambda_i = density[i].y;
    for_each_neighbour(i);
    dp += (BOUNDARY_PUSH * lambda_i) * vec3<f32>(wall[i].x, wall[i].y, wall[i].z);
    pos_out[i] = vec4<f32>(settle(x_i.xyz, dp), x_i.w);
}
