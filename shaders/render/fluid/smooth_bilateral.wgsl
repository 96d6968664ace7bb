// Depth smoothing, separable bilateral Gaussian: weights fall off with pixel distance and
// with depth difference, so separate surfaces stay apart. Background is never sampled and
// never written, so silhouettes do not bleed.

@fragment
fn fs_main(in: FullScreen) -> @location(0) f32 {
    let px = vec2<i32>(in.clip.xy);
    let zc = load_source(px);
    if (zc <= 0.0) {
        return 0.0;
    }
    let radius = filter_pixels(zc);
    let inv_two_sigma2 = spatial_falloff(radius);
    let inv_two_range2 = 1.0 / (2.0 * fluid.depth_range * fluid.depth_range);
    var sum = 0.0;
    var weights = 0.0;
    for (var i = -radius; i <= radius; i++) {
        let z = load_source(px + pass_step.dir * i);
        if (z <= 0.0) {
            continue;
        }
        let dz = z - zc;
        let w = exp(-f32(i * i) * inv_two_sigma2 - dz * dz * inv_two_range2);
        sum += z * w;
        weights += w;
    }
    return sum / weights;
}
