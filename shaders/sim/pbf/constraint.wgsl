// What the PBF passes that visit neighbours share: the sorted positions x*₀, at which the
// substep listed each particle's neighbours (Macklin & Müller 2013 find neighbours once per
// substep), and the kernel gradient.

@group(0) @binding(4) var<storage, read> sorted: array<vec4<f32>>;

fn home(j: u32) -> vec3<f32> {
    return sorted[j].xyz;
}

// ∇W(r) for q = 1 − r/h along `dir`, times the rest volume m/ρ0: ∇_j C_i of the density
// constraint C_i = ρ_i/ρ0 − 1, up to sign.
fn constraint_gradient(q: f32) -> f32 {
    return params.mass * params.inv_rest_density * params.density_grad_coeff * q;
}

// The particle a pass works on, and one neighbour of it at the current positions.
var<private> self_index: u32;
var<private> x_i: vec4<f32>;

struct Pair {
    // False once the iterations have moved the neighbour out of reach (h).
    near: bool,
    // Unit vector from the neighbour to the particle, squared distance, q = 1 − r/h.
    dir: vec3<f32>,
    r2: f32,
    q: f32,
}

fn pair(j: u32) -> Pair {
    let r2 = near(j, x_i.xyz);
    if (r2 < 0.0) {
        return Pair(false, vec3<f32>(0.0), 0.0, 0.0);
    }
    let xj = pred[j];
    let r = sqrt(r2);
    return Pair(true, pair_dir(x_i.xyz - xj.xyz, r, x_i.w, xj.w), r2, 1.0 - r * params.inv_h);
}
