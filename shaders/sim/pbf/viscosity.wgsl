// PBF's last pass: XSPH viscosity, vorticity confinement and the speed clamp.
//   v_i ← v_i + c Σ_j (m/ρ_j)(v_j − v_i) W_poly6(r_ij)
//   f_i = ε (N × ω_i),  N = η/|η|,  η = Σ_j (m/ρ_j)(|ω_j| − |ω_i|) ∇W(r_ij)

@group(0) @binding(3) var<storage, read> density: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> omega: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> vel_out: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) {
        return;
    }
    let xi = pred[i];
    let pi = xi.xyz;
    let ci = home_cell(i);
    let vi = vel[i].xyz;
    let confine = params.vorticity > 0.0;
    var w_i = vec3<f32>(0.0);
    if (confine) {
        w_i = omega[i].xyz;
    }
    let mag_i = length(w_i);
    var blend = vec3<f32>(0.0);
    var eta = vec3<f32>(0.0);
    for (var r = 0; r < ROWS; r++) {
        let range = row_range(ci, r);
        for (var j = range.x; j < range.y; j++) {
            let r2 = near(j, pi);
            if (r2 < 0.0) {
                continue;
            }
            let xj = pred[j];
            let vol = params.mass / density[j].x;
            let w = params.h2 - r2;
            blend += vol * (vel[j].xyz - vi) * (w * w * w);
            if (confine && j != i) {
                let dist = sqrt(r2);
                let q = 1.0 - dist * params.inv_h;
                let grad = params.density_grad_coeff * q * pair_dir(pi - xj.xyz, dist, xi.w, xj.w);
                eta += vol * (length(omega[j].xyz) - mag_i) * grad;
            }
        }
    }
    var v = vi + params.xsph * params.poly6_coeff * blend;
    let eta_len = length(eta);
    if (confine && eta_len > 0.0) {
        v += params.dt * params.vorticity * cross(eta / eta_len, w_i);
    }
    let speed = length(v);
    if (speed > params.max_speed) {
        v *= params.max_speed / speed;
    }
    vel_out[i] = vec4<f32>(v, 0.0);
}
