// Pressure P = k(ρ − ρ0) (scaled by `tension` where ρ < ρ0) and near-pressure
// P_near = k_near·max(ρ_near − ρ_near,0, 0), shared symmetrically
// between each pair so momentum is conserved:
//   a_i = −(1/ρ_i) Σ_j (m/ρ_j) [ (P_i+P_j)/2 ∇W(r_ij) + (Pn_i+Pn_j)/2 ∇W_near(r_ij) ]

@group(0) @binding(3) var<storage, read> density: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> vel_in: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> vel_out: array<vec4<f32>>;

fn pressure_of(rho: f32) -> f32 {
    let p = params.stiffness * (rho - params.rest_density);
    return select(p, p * params.tension, p < 0.0);
}

// Clavet et al. take a rest near-density of zero; here near-pressure starts above the rest
// lattice's near-density instead, so that it only repels neighbours closer than the lattice
// and does not inflate the whole body of water below rest density.
fn near_pressure_of(rho_near: f32) -> f32 {
    return params.near_stiffness * max(rho_near - params.near_rest_density, 0.0);
}

var<private> p_i: f32;
var<private> pn_i: f32;
var<private> acc: vec3<f32>;

fn visit(j: u32) {
    let p = other(j);
    if (!p.near) {
        return;
    }
    let q = p.q;
    let rho_j = density[j];
    let p_j = pressure_of(rho_j.x);
    let pn_j = near_pressure_of(rho_j.y);
    let slope = params.density_grad_coeff * q;
    let near_slope = params.near_grad_coeff * q * q;
    let shared_p = 0.5 * (p_i + p_j) * slope + 0.5 * (pn_i + pn_j) * near_slope;
    acc -= (params.mass / rho_j.x) * shared_p * p.dir;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) {
        return;
    }
    let rho_i = density[i];
    p_i = pressure_of(rho_i.x);
    pn_i = near_pressure_of(rho_i.y);
    for_each_neighbour(i);
    acc /= rho_i.x;
    vel_out[i] = vec4<f32>(vel_in[i].xyz + acc * params.dt, 0.0);
}
