// PBF density constraint, step 2 of an iteration: the Jacobi position correction
//   Δp_i = (m/ρ0) Σ_j (λ_i + λ_j + s_corr) ∇W(r_ij),  s_corr = −k·h²·(W(r)/W(Δq))⁴
// (the artificial pressure that keeps the surface from clumping), limited in length, then
// collision with the tank (as it stands this frame: the moving wall pushes) and obstacles.

@group(0) @binding(3) var<storage, read> density: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read_write> pos_out: array<vec4<f32>>;

var<private> lambda_i: f32;
var<private> dp: vec3<f32>;

fn visit(j: u32) {
    let p = other(j);
    if (!p.near) {
        return;
    }
    let t2 = p.q * params.scorr_inv_q * p.q * params.scorr_inv_q;
    let t4 = t2 * t2;
    let s_corr = -params.scorr_k * t4 * t4;
    dp += (lambda_i + density[j].y + s_corr) * constraint_gradient(p.q) * p.dir;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (!start(i)) {
        return;
    }
    lambda_i = density[i].y;
    for_each_neighbour(i);
    let limit = MAX_CORRECTION * params.h;
    let len = length(dp);
    // A zero-length step (time frozen) moves nothing.
    if (!is_finite3(dp) || params.inv_dt == 0.0) {
        dp = vec3<f32>(0.0);
    } else if (len > limit) {
        dp *= limit / len;
    }
    let lo = params.box_min.xyz;
    let hi = params.box_max.xyz;
    // A correction, too, slides along an obstacle rather than crossing it.
    var x = x_i.xyz + dp;
    let hit = sweep(x_i.xyz, dp);
    if (hit.t < 1.0) {
        x = slide(x_i.xyz, dp, hit);
    }
    let moved = collide(x, vec3<f32>(0.0), lo, hi);
    pos_out[i] = vec4<f32>(clamp(moved.x, lo, hi), x_i.w);
}
