// The marching-cubes mesh, drawn twice: once adding each fragment's signed distance from the
// eye (minus where the ray enters the water, plus where it leaves) into the thickness
// target, then over the scene in the water's material, the nearest surface winning the depth
// test.

@group(0) @binding(19) var<storage, read> vertices: array<vec4<u32>>;
@group(0) @binding(21) var thickness: texture_2d<f32>;

struct MeshVertex {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

@vertex
fn vs_mesh(@builtin(vertex_index) v: u32) -> MeshVertex {
    let raw = vertices[v];
    var out: MeshVertex;
    out.world = bitcast<vec3<f32>>(raw.xyz);
    out.normal = unpack4x8snorm(raw.w).xyz;
    out.clip = view.view_proj * vec4<f32>(out.world, 1.0);
    return out;
}

@fragment
fn fs_thickness(in: MeshVertex) -> @location(0) vec4<f32> {
    let to = in.world - view.eye.xyz;
    let entering = dot(in.normal, to) < 0.0;
    return vec4<f32>(select(1.0, -1.0, entering) * length(to), 0.0, 0.0, 0.0);
}

@fragment
fn fs_shade(in: MeshVertex) -> @location(0) vec4<f32> {
    let px = vec2<i32>(in.clip.xy);
    let n = normalize(in.normal);
    let n_view = (view.view * vec4<f32>(n, 0.0)).xyz;
    let t = max(textureLoad(thickness, px, 0).r, 0.0);
    let z = -(view.view * vec4<f32>(in.world, 1.0)).z;
    let debug = debug_surface(z, n_view, t);
    if (debug.a > 0.0) {
        return output(debug.rgb, 1.0);
    }
    let uv = in.clip.xy * fluid.size.zw;
    return output(water(in.world, n, n_view, uv, t), 1.0);
}

// Where no mesh is drawn: the scene, or the debug views' background.
@fragment
fn fs_behind(in: FullScreen) -> @location(0) vec4<f32> {
    let off = debug_surface(0.0, vec3<f32>(0.0), 0.0);
    let behind = textureLoad(scene_colour, vec2<i32>(in.clip.xy), 0).rgb;
    return output(select(behind, off.rgb, off.a > 0.0), 1.0);
}
