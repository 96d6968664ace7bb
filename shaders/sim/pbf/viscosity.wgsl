// PBF's last pass: XSPH viscosity, vorticity confinement, surface tension and the speed
// clamp.
//   v_i ← v_i + c Σ_j (m/ρ_j)(v_j − v_i) W_poly6(r_ij)
//   f_i = ε (N × ω_i),  N = η/|η|,  η = Σ_j (m/ρ_j)(|ω_j| − |ω_i|) ∇W(r_ij)

@group(0) @binding(3) var<storage, read> density: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> surface: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> vel_out: array<vec4<f32>>;

var<private> v_i: vec3<f32>;
var<private> mag_i: f32;
var<private> n_i: vec3<f32>;
var<private> rho_i: f32;
var<private> blend: vec3<f32>;
var<private> eta: vec3<f32>;
var<private> pull: vec3<f32>;

fn visit_pair(j: u32, p: Pair) {
    let vol = params.mass / density[j].x;
    let w = params.h2 - p.r2;
    blend += vol * (vec3<f32>(vel[j].x, vel[j].y, vel[j].z) - v_i) * (w * w * w);
    if (j == self_index) { return; }
    if (params.vorticity > 0.0) {
        let grad = params.density_grad_coeff * p.q * p.dir;
        eta += vol * (length(surface[j].xyz) - mag_i) * grad;
    }
    if (params.surface_tension > 0.0) {
        let n_j = surface[params.list_stride + j].xyz;
        pull += surface_tension(rho_i, density[j].x, sqrt(p.r2), p.dir, n_i, n_j);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) { return; }
    v_i = vel[i].xyz;
    rho_i = density[i].x;
    let confine = params.vorticity > 0.0;
    let tense = params.surface_tension > 0.0;
    var w_i = vec3<f32>(0.0);
    if (confine) {
        w_i = surface[i].xyz;
    }
    if (tense) {
        n_i = surface[params.list_stride + i].xyz;
    }
    mag_i = length(w_i);
    for_each_neighbour(i);
    var v = v_i + params.xsph * params.poly6_coeff * blend;
    let eta_len = length(eta);
    if (confine && eta_len > 0.0) {
        v += params.dt * params.vorticity * cross(eta / eta_len, w_i);
    }
    v += params.dt * pull;
    let speed = length(v);
    if (speed > params.max_speed) {
        v *= params.max_speed / speed;
    }
    vel_out[i] = vec4<f32>(v, vel[i].w);
}
