// One triangle that covers the viewport, for the full-screen passes.

struct FullScreen {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}

@vertex
fn vs_fullscreen(@builtin(vertex_index) v: u32) -> FullScreen {
    let p = vec2<f32>(f32((v << 1u) & 2u), f32(v & 2u));
    var out: FullScreen;
    out.clip = vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
    out.uv = vec2<f32>(p.x, 1.0 - p.y);
    return out;
}
