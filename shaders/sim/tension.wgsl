// Akinci et al. (2013)'s surface tension, shared by both solvers: the pair acceleration on i
// from j at distance r along dir (j → i), in their units: cohesion −γ K m_j C(r) x̂ and
// curvature −γ K (n_i − n_j), K = 2ρ0/(ρ_i + ρ_j), with n the outward normal h Σ V0 (−∇W).

// Akinci's cohesion spline C(r), 1/m³: attracts between h/2 and h, repels closer in.
fn cohesion(r: f32) -> f32 {
    let s = r * params.inv_h;
    if (s >= 1.0) {
        return 0.0;
    }
    let t = (1.0 - s) * s;
    let t3 = t * t * t;
    let c = select(2.0 * t3 - 1.0 / 64.0, t3, s > 0.5);
    return 32.0 / 3.14159265 * params.inv_h * params.inv_h * params.inv_h * c;
}

fn surface_tension(rho_i: f32, rho_j: f32, r: f32, dir: vec3<f32>, n_i: vec3<f32>, n_j: vec3<f32>) -> vec3<f32> {
    let k = 2.0 * params.rest_density / (rho_i + rho_j);
    return -params.surface_tension * k * (params.mass * cohesion(r) * dir + (n_i - n_j));
}
