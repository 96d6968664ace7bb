// Depth smoothing, the narrow-range filter (Truong & Yuksel 2018), separable form: Gaussian
// weights over a depth window around the centre. Samples far behind it are clamped to the
// window's far edge, so an edge against fluid further back keeps its shape; samples far in
// front are left out, so a nearer surface never pulls this one forward. Background is never
// sampled or written.

@fragment
fn fs_main(in: FullScreen) -> @location(0) f32 {
    let px = vec2<i32>(in.clip.xy);
    let zc = load_source(px);
    if (zc <= 0.0) {
        return 0.0;
    }
    let radius = filter_pixels(zc);
    let inv_two_sigma2 = spatial_falloff(radius);
    let far_edge = zc + fluid.depth_range;
    let near_edge = zc - fluid.depth_range;
    var sum = 0.0;
    var weights = 0.0;
    for (var i = -radius; i <= radius; i++) {
        var z = load_source(px + pass_step.dir * i);
        if (z <= 0.0 || z < near_edge) {
            continue;
        }
        z = min(z, far_edge);
        let w = exp(-f32(i * i) * inv_two_sigma2);
        sum += z * w;
        weights += w;
    }
    return sum / weights;
}
