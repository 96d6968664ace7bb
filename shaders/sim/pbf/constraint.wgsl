// What the PBF passes that walk neighbours share: the sort-time positions x*₀, whose cells
// fix each particle's candidate neighbours for the whole substep (Macklin & Müller 2013
// find neighbours once per substep), and the kernel gradient.

@group(0) @binding(4) var<storage, read> sorted: array<vec4<f32>>;

// The cell whose rows a walk visits: particle i's cell when the substep sorted it.
fn home_cell(i: u32) -> vec3<i32> {
    return cell_of(sorted[i].xyz);
}

// ∇W(r) for q = 1 − r/h along `dir`, times the rest volume m/ρ0: ∇_j C_i of the density
// constraint C_i = ρ_i/ρ0 − 1, up to sign.
fn constraint_gradient(q: f32) -> f32 {
    return params.mass * params.inv_rest_density * params.density_grad_coeff * q;
}
