// Thickness blur: a small separable Gaussian at the thickness target's own resolution, over
// the water's own pixels only, so the silhouette neither spreads outward nor thins inward.

const THICKNESS_TAPS: i32 = 4;

@fragment
fn fs_main(in: FullScreen) -> @location(0) f32 {
    let px = vec2<i32>(in.clip.xy);
    if (load_source(px) <= 0.0) {
        return 0.0;
    }
    var sum = 0.0;
    var weights = 0.0;
    for (var i = -THICKNESS_TAPS; i <= THICKNESS_TAPS; i++) {
        let t = load_source(px + pass_step.dir * i);
        let w = select(0.0, exp(-f32(i * i) / 8.0), t > 0.0);
        sum += t * w;
        weights += w;
    }
    return sum / weights;
}
