// Where a position correction dp from x ends: limited in length (a constraint that explodes
// moves a particle at most MAX_CORRECTION·h), stopped at the first obstacle in its way and
// slid along it, then kept in the tank (as it stands this frame: the moving wall pushes) and
// out of the obstacles. A zero-length step (time frozen) moves nothing.
fn settle(x: vec3<f32>, dp_in: vec3<f32>) -> vec3<f32> {
    var dp = dp_in;
    let limit = MAX_CORRECTION * params.h;
    let len = length(dp);
    if (!is_finite3(dp) || params.inv_dt == 0.0) {
        dp = vec3<f32>(0.0);
    } else if (len > limit) {
        dp *= limit / len;
    }
    let lo = params.box_min.xyz;
    let hi = params.box_max.xyz;
    var moved = x + dp;
    let hit = sweep(x, dp);
    if (hit.t < 1.0) {
        moved = slide(x, dp, hit);
    }
    return clamp(collide(moved, vec3<f32>(0.0), lo, hi).x, lo, hi);
}
