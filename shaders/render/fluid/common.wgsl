// Uniforms and helpers of the screen-space fluid passes. Fluid depth targets hold the
// positive view-space distance along −Z, m; 0 marks pixels with no fluid.

struct FluidUniforms {
    // Camera to world, for normals and positions.
    inv_view: mat4x4<f32>,
    // Linear RGB the water tints toward.
    water_colour: vec4<f32>,
    // Beer–Lambert absorption per channel, 1/m.
    absorption: vec4<f32>,
    // Full-resolution target: width, height, 1/width, 1/height.
    size: vec4<f32>,
    // Thickness target, the same way.
    thickness_size: vec4<f32>,
    // Smoothing radius in world space, m, and the depth range the filters keep together, m.
    filter_radius: f32,
    depth_range: f32,
    // Pixels per metre at unit depth: proj[1][1] · height / 2.
    focal_px: f32,
    // The largest pixel radius a filter may use.
    max_filter_px: f32,
    debug_view: u32,
    // Screen-space refraction offset per metre of thickness, in UV units.
    refraction: f32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(1) var<uniform> fluid: FluidUniforms;

// View-space position of full-resolution pixel `px` (centre) at view distance `z`.
fn view_position(px: vec2<f32>, z: f32) -> vec3<f32> {
    let uv = (px + 0.5) * fluid.size.zw;
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    return vec3<f32>(ndc.x * z / view.proj[0][0], ndc.y * z / view.proj[1][1], -z);
}

// The filter's pixel radius at depth z: a fixed world radius, so the look does not change
// with distance.
fn filter_pixels(z: f32) -> i32 {
    return i32(clamp(fluid.filter_radius * fluid.focal_px / max(z, 1e-4), 0.0, fluid.max_filter_px));
}
