// The narrow-range filter (Truong & Yuksel 2018), separable form: Gaussian weights over a
// depth window around the centre. Samples far behind it are clamped to the window's far
// edge, so an edge against fluid further back keeps its shape; samples far in front are left
// out, so a nearer surface never pulls this one forward.

fn weigh(z: f32, zc: f32, spatial: f32) -> vec2<f32> {
    if (z < zc - fluid.depth_range) {
        return vec2<f32>(0.0);
    }
    return vec2<f32>(min(z, zc + fluid.depth_range), spatial);
}
