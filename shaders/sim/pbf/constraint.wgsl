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
