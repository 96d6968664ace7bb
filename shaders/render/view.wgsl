// Camera, light and style uniforms shared by every render pass.

struct ViewUniforms {
    view_proj: mat4x4<f32>,
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
    // World to the sun's orthographic view of the tank (x, y in −1..1): the shadow map's.
    light_view_proj: mat4x4<f32>,
    // xyz: eye position, m.
    eye: vec4<f32>,
    // xyz: unit direction toward the sun, world space.
    light_dir: vec4<f32>,
    box_min: vec4<f32>,
    box_max: vec4<f32>,
    // rgb: absorption, 1/m, of the water the floor's light passes through; w: clip units
    // per metre across the sun's view when the shadow map holds this frame's water, else 0.
    shadow: vec4<f32>,
    // Linear RGB stops over speeds 0..speed_range.
    colormap: array<vec4<f32>, COLORMAP_STOPS>,
    particle_radius: f32,
    speed_range: f32,
    // 1 when the target is a non-sRGB format and the shader must encode the output itself.
    encode_srgb: u32,
    _pad0: u32,
}

@group(0) @binding(0) var<uniform> view: ViewUniforms;

// Corner `v` of a quad drawn as two triangles (six vertices), in −1..1.
fn quad_corner(v: u32) -> vec2<f32> {
    let corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    return corners[v];
}

fn colormap(t: f32) -> vec3<f32> {
    let x = clamp(t, 0.0, 1.0) * f32(COLORMAP_STOPS - 1u);
    let i = min(u32(x), COLORMAP_STOPS - 2u);
    return mix(view.colormap[i].rgb, view.colormap[i + 1u].rgb, x - f32(i));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn output(linear: vec3<f32>, alpha: f32) -> vec4<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    if (view.encode_srgb == 1u) {
        return vec4<f32>(linear_to_srgb(c), alpha);
    }
    return vec4<f32>(c, alpha);
}
