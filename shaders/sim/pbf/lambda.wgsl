// PBF density constraint, step 1 of an iteration: density ρ_i at the current positions, the
// solids' share included, and the multiplier's change
//   Δλ_i = −C_i / (Σ_k |∇_k C_i|² + ε),  C_i = ρ_i/ρ0 − 1,
// projected so that the multiplier the particle has taken so far (the warm start's and every
// earlier iteration's, density.z + density.y) never passes zero: the water pushes, never
// pulls. Each pushed particle's residual (see `residual`) is summed and maxed into `solve`
// for the decide pass.

@group(0) @binding(3) var<storage, read_write> density: array<vec4<f32>>;
// The solids' ∇Γ at the current positions, for the correction that follows at the same
// positions: the boundary costs as much as a neighbour walk near a wall, once is enough.
@group(0) @binding(7) var<storage, read_write> wall_out: array<vec4<f32>>;

var<private> sum: f32;
var<private> grad_i: vec3<f32>;
var<private> grad_sq: f32;

var<workgroup> group_sum: atomic<u32>;
var<workgroup> group_max: atomic<u32>;

// The inequality constraint's residual C ≥ 0 while the particle is pushed (λ < 0): its
// compression, or, expanded, the share of the expansion that its own push still accounts for
// (|λ|·(Σ|∇C|² + ε), what releasing it would take back). An expanded particle whose push has
// all but gone is done: counting its whole |C| kept the iterations going for particles that a
// wall holds in a thin sheet (half the dam break's substeps at the cap).
fn residual(c: f32, total: f32, stiffness: f32) -> f32 {
    if (c >= 0.0) { return c; }
    return min(-c, -total * stiffness);
}

fn visit_pair(j: u32, p: Pair) {
    sum += p.q * p.q;
    if (j == self_index) { return; }
    let g = constraint_gradient(p.q) * p.dir;
    grad_i += g;
    grad_sq += dot(g, g);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let i = gid.x;
    var units = 0u;
    if (start(i)) {
        for_each_neighbour(i);
        let wall = boundary(x_i.xyz);
        wall_out[i] = vec4<f32>(wall.grad, 0.0);
        grad_i += wall.grad;
        let rho = params.mass * params.density_coeff * sum + params.rest_density * wall.gamma;
        let c = rho * params.inv_rest_density - 1.0;
        let d = density[i];
        let applied = d.z + d.y;
        let stiffness = grad_sq + dot(grad_i, grad_i) + params.pbf_epsilon;
        let total = min(applied - c / stiffness, 0.0);
        density[i] = vec4<f32>(rho, total - applied, applied, 0.0);
        if (total < 0.0) {
            units = u32(min(residual(c, total, stiffness), 1.0) * ERROR_SCALE);
        }
    }
    atomicAdd(&group_sum, units);
    atomicMax(&group_max, units);
    workgroupBarrier();
    if (lid == 0u) {
        let s = atomicLoad(&group_sum);
        let before = atomicAdd(&solve.sum_lo, s);
        if (before > 0xffffffffu - s) {
            atomicAdd(&solve.sum_hi, 1u);
        }
        atomicMax(&solve.max_units, atomicLoad(&group_max));
    }
}
