// The screen-space surface in the water's material (`material.wgsl`), through the smoothed
// depth's normals and the splatted thickness. Or, for the debug views, one intermediate
// target.

@group(0) @binding(4) var smoothed: texture_2d<f32>;
@group(0) @binding(5) var normals: texture_2d<f32>;
@group(0) @binding(6) var thickness: texture_2d<f32>;
@group(0) @binding(7) var raw_depth: texture_2d<f32>;
@group(0) @binding(9) var scene_depth: texture_depth_2d;

@fragment
fn fs_main(in: FullScreen) -> @location(0) vec4<f32> {
    let px = vec2<i32>(in.clip.xy);
    let behind = textureSampleLevel(scene_colour, linear_clamp, in.uv, 0.0).rgb;
    let z = textureLoad(smoothed, px, 0).r;
    let t = textureSampleLevel(thickness, linear_clamp, in.uv, 0.0).r;
    switch (fluid.debug_view) {
        case 1u: { return output(debug_depth(textureLoad(raw_depth, px, 0).r), 1.0); }
        case 2u: { return output(debug_depth(z), 1.0); }
        case 3u: {
            let n = textureLoad(normals, px, 0);
            return output(debug_normals(n.xyz, n.w > 0.0), 1.0);
        }
        case 4u: { return output(debug_thickness(t), 1.0); }
        default: {}
    }
    if (z <= 0.0) {
        return output(behind, 1.0);
    }
    let p_view = view_position(vec2<f32>(px), z);
    // Something solid in front of the water (an obstacle) hides it.
    let fluid_clip = view.proj * vec4<f32>(p_view, 1.0);
    if (textureLoad(scene_depth, px, 0) < fluid_clip.z / fluid_clip.w) {
        return output(behind, 1.0);
    }
    let n_view = textureLoad(normals, px, 0).xyz;
    let n = normalize((fluid.inv_view * vec4<f32>(n_view, 0.0)).xyz);
    let p = (fluid.inv_view * vec4<f32>(p_view, 1.0)).xyz;
    return output(water(p, n, n_view, in.uv, t), 1.0);
}
