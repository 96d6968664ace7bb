// The container's twelve edges as a line list generated from the vertex index.

struct Edge {
    @builtin(position) clip: vec4<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) v: u32) -> Edge {
    // Each edge joins two corners that differ in one axis; corner bits are x, y, z.
    let ends = array<u32, 24>(
        0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u,
        0u, 2u, 1u, 3u, 4u, 6u, 5u, 7u,
        0u, 4u, 1u, 5u, 2u, 6u, 3u, 7u,
    );
    let c = ends[v];
    let pick = vec3<f32>(f32(c & 1u), f32((c >> 1u) & 1u), f32((c >> 2u) & 1u));
    let p = mix(view.box_min.xyz, view.box_max.xyz, pick);
    var out: Edge;
    out.clip = view.view_proj * vec4<f32>(p, 1.0);
    return out;
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return output(vec3<f32>(0.75, 0.82, 0.9), 1.0);
}
