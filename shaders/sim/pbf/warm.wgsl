// PBF's first correction of a substep: a share of each particle's last multipliers (its
// pressure over ρ0 in the predicted velocity's w, rescaled to this dt) applied before any is
// measured, with the artificial pressure
//   s_corr = −k·h²·(W(r)/W(Δq))⁴
// against clumping at the surface, which acts here only so that it does not grow with the
// iterations. It leaves the multiplier applied in density.z for the λ passes.

@group(0) @binding(3) var<storage, read_write> density: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> pos_out: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> vel_pred: array<vec4<f32>>;

var<private> lambda_i: f32;
var<private> dp: vec3<f32>;

fn carried(j: u32) -> f32 {
    return -vel_pred[j].w * params.dt * params.dt * params.warm_start;
}

fn visit_pair(j: u32, p: Pair) {
    if (j == self_index) { return; }
    let t2 = p.q * params.scorr_inv_q * p.q * params.scorr_inv_q;
    let t4 = t2 * t2;
    let s_corr = -params.scorr_k * t4 * t4;
    dp += (lambda_i + carried(j) + s_corr) * constraint_gradient(p.q) * p.dir;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) { return; }
    lambda_i = carried(i);
    for_each_neighbour(i);
    dp += (BOUNDARY_PUSH * lambda_i) * boundary(x_i.xyz).grad;
    pos_out[i] = vec4<f32>(settle(x_i.xyz, dp), x_i.w);
    density[i] = vec4<f32>(0.0, 0.0, lambda_i, 0.0);
}
