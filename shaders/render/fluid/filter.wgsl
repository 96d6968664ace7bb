// Shared by the separable filter passes: which direction this pass runs, and the source.

struct FilterStep {
    dir: vec2<i32>,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(2) var<uniform> pass_step: FilterStep;
@group(0) @binding(3) var source: texture_2d<f32>;

// 1 / (2σ²) of the spatial Gaussian over a filter of `radius` pixels (σ = radius / 2).
fn spatial_falloff(radius: i32) -> f32 {
    let sigma = max(f32(radius) * 0.5, 0.5);
    return 1.0 / (2.0 * sigma * sigma);
}

fn load_source(px: vec2<i32>) -> f32 {
    let size = vec2<i32>(textureDimensions(source));
    return textureLoad(source, clamp(px, vec2<i32>(0), size - 1), 0).r;
}
