// One direction of a separable depth-smoothing pass. The filter's own file says how each
// sample counts (`weigh`); background is never sampled and never written, so silhouettes do
// not bleed.

@fragment
fn fs_main(in: FullScreen) -> @location(0) f32 {
    let px = vec2<i32>(in.clip.xy);
    let zc = load_source(px);
    if (zc <= 0.0) {
        return 0.0;
    }
    let radius = filter_pixels(zc);
    let inv_two_sigma2 = spatial_falloff(radius);
    var sum = 0.0;
    var weights = 0.0;
    for (var i = -radius; i <= radius; i++) {
        let z = load_source(px + pass_step.dir * i);
        if (z <= 0.0) {
            continue;
        }
        // (depth it counts as, weight)
        let s = weigh(z, zc, exp(-f32(i * i) * inv_two_sigma2));
        sum += s.x * s.y;
        weights += s.y;
    }
    return sum / weights;
}
