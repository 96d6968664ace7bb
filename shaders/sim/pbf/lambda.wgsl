// PBF density constraint, step 1 of an iteration: density ρ_i at the current positions and
//   λ_i = −C_i / (Σ_k |∇_k C_i|² + ε),  C_i = max(ρ_i/ρ0 − 1, 0)
// The constraint is one-sided: under-dense fluid (the free surface) is not pulled together.

@group(0) @binding(3) var<storage, read_write> density: array<vec2<f32>>;

var<private> sum: f32;
var<private> grad_i: vec3<f32>;
var<private> grad_sq: f32;

fn visit(j: u32) {
    let p = pair(j);
    if (!p.near) {
        return;
    }
    sum += p.q * p.q;
    if (j == self_index) {
        return;
    }
    let g = constraint_gradient(p.q);
    grad_i += g * p.dir;
    grad_sq += g * g;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) {
        return;
    }
    for_each_neighbour(i);
    let rho = params.mass * params.density_coeff * sum;
    let c = max(rho * params.inv_rest_density - 1.0, 0.0);
    let lambda = -c / (grad_sq + dot(grad_i, grad_i) + params.pbf_epsilon);
    density[i] = vec2<f32>(rho, lambda);
}
