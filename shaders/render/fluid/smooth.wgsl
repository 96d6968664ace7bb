// One direction of a separable depth-smoothing pass, as a local linear fit: the taps (weighed
// by pixel distance and by `weigh`, in the filter's own file) are fitted with a line, and the
// pixel takes the line's depth at its centre. A plane stays exactly where it was at any angle
// and wherever the kernel is cut short, so a surface next to a silhouette or next to a splash
// in front of it is smoothed without being pulled toward the edge (the bias that drew bright
// seams along every depth jump). Background is never sampled and never written, so
// silhouettes stay sharp.

@fragment
fn fs_main(in: FullScreen) -> @location(0) f32 {
    let px = vec2<i32>(in.clip.xy);
    let zc = load_source(px);
    if (zc <= 0.0) {
        return 0.0;
    }
    let radius = filter_pixels(zc);
    let inv_two_sigma2 = spatial_falloff(radius);
    // How far a surface may recede per pixel and still be one surface: seen up to about 76°
    // from face-on (tan 76° = 4; a pixel spans zc / focal_px metres). Steeper than that, a
    // jump of more than the depth range is another surface.
    let slope = 4.0 * zc / fluid.focal_px;
    // Weighted sums of 1, i, i², z and i·z over the taps.
    var s = vec3<f32>(1.0, 0.0, 0.0);
    var t = vec2<f32>(zc, 0.0);
    for (var i = -radius; i <= radius; i++) {
        if (i == 0) {
            continue;
        }
        let f = f32(i);
        let tap = weigh(load_source(px + pass_step.dir * i), zc, abs(f) * slope);
        let w = tap.y * exp(-f * f * inv_two_sigma2);
        s += w * vec3<f32>(1.0, f, f * f);
        t += w * tap.x * vec2<f32>(1.0, f);
    }
    let det = s.x * s.z - s.y * s.y;
    if (det <= 1e-6 * s.x * s.z) {
        return t.x / s.x;
    }
    return (s.z * t.x - s.y * t.y) / det;
}
