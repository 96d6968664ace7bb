// PBF's last pass: XSPH viscosity, vorticity confinement and the speed clamp.
//   v_i ← v_i + c Σ_j (m/ρ_j)(v_j − v_i) W_poly6(r_ij)
//   f_i = ε (N × ω_i),  N = η/|η|,  η = Σ_j (m/ρ_j)(|ω_j| − |ω_i|) ∇W(r_ij)

@group(0) @binding(3) var<storage, read> density: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> omega: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> vel_out: array<vec4<f32>>;

var<private> v_i: vec3<f32>;
var<private> mag_i: f32;
var<private> blend: vec3<f32>;
var<private> eta: vec3<f32>;

fn visit(j: u32) {
    let p = pair(j);
    if (!p.near) {
        return;
    }
    let vol = params.mass / density[j].x;
    let w = params.h2 - p.r2;
    blend += vol * (vel[j].xyz - v_i) * (w * w * w);
    if (params.vorticity > 0.0 && j != self_index) {
        let grad = params.density_grad_coeff * p.q * p.dir;
        eta += vol * (length(omega[j].xyz) - mag_i) * grad;
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) {
        return;
    }
    v_i = vel[i].xyz;
    let confine = params.vorticity > 0.0;
    var w_i = vec3<f32>(0.0);
    if (confine) {
        w_i = omega[i].xyz;
    }
    mag_i = length(w_i);
    for_each_neighbour(i);
    var v = v_i + params.xsph * params.poly6_coeff * blend;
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
