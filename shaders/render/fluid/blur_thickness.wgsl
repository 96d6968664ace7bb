// Thickness blur: a small separable Gaussian at the thickness target's own resolution.

const THICKNESS_TAPS: i32 = 4;

@fragment
fn fs_main(in: FullScreen) -> @location(0) f32 {
    let px = vec2<i32>(in.clip.xy);
    var sum = 0.0;
    var weights = 0.0;
    for (var i = -THICKNESS_TAPS; i <= THICKNESS_TAPS; i++) {
        let w = exp(-f32(i * i) / 8.0);
        sum += load_source(px + pass_step.dir * i) * w;
        weights += w;
    }
    return sum / weights;
}
