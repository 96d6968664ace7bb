// The narrow-range filter (Truong & Yuksel 2018), separable form: taps within a depth window
// around the centre (the depth range, widened by how far a surface may recede over the tap's
// distance) count fully; taps far behind it are clamped to the window's far edge, so an edge
// against fluid further back keeps its shape; taps far in front are left out, so a nearer
// surface never pulls this one forward.

fn weigh(z: f32, zc: f32, slack: f32) -> vec2<f32> {
    let window = fluid.depth_range + slack;
    if (z <= 0.0 || z < zc - window) {
        return vec2<f32>(0.0);
    }
    return vec2<f32>(min(z, zc + window), 1.0);
}
