// The water's shadow map: every particle splatted, additively, as the chord a sunbeam travels
// through its sphere, in the sun's orthographic view of the tank, so each texel holds the
// metres of water between the sun and the floor. The floor (`floor.wgsl`) reads it for the
// light the water absorbs and for the caustics its surface focuses.

@group(0) @binding(2) var<storage, read> pos: array<vec4<f32>>;

struct ShadowSplat {
    @builtin(position) clip: vec4<f32>,
    // Where on the splat, in radii from its centre.
    @location(0) on_disc: vec2<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) v: u32, @builtin(instance_index) i: u32) -> ShadowSplat {
    let corner = quad_corner(v);
    let centre = view.light_view_proj * vec4<f32>(pos[i].xyz, 1.0);
    let r = view.particle_radius * view.shadow.w;
    var out: ShadowSplat;
    out.clip = vec4<f32>(centre.xy + corner * r, 0.5, 1.0);
    out.on_disc = corner;
    return out;
}

@fragment
fn fs_main(in: ShadowSplat) -> @location(0) vec4<f32> {
    let d2 = dot(in.on_disc, in.on_disc);
    if (d2 >= 1.0) {
        discard;
    }
    return vec4<f32>(2.0 * view.particle_radius * sqrt(1.0 - d2), 0.0, 0.0, 1.0);
}
