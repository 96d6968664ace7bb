// The fixed-point field into the texture the methods sample: density and its gradient
// (central differences, one-sided at the lattice's faces), and per occupancy block the
// largest density, which lets a ray skip blocks that cannot hold the surface.

@group(0) @binding(14) var<storage, read> field: array<u32>;
@group(0) @binding(15) var volume_out: texture_storage_3d<rgba16float, write>;
@group(0) @binding(16) var occupancy_out: texture_storage_3d<r32float, write>;

fn field_at(c: vec3<i32>) -> f32 {
    let k = clamp(c, vec3<i32>(0), vec3<i32>(vol.dims.xyz) - 1);
    return f32(field[sample_index(vec3<u32>(k))]) / FIELD_SCALE;
}

@compute @workgroup_size(4, 4, 4)
fn resolve(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (any(gid >= vol.dims.xyz)) { return; }
    let c = vec3<i32>(gid);
    let x = vec3<i32>(1, 0, 0);
    let y = vec3<i32>(0, 1, 0);
    let z = vec3<i32>(0, 0, 1);
    let g = vec3<f32>(
        field_at(c + x) - field_at(c - x),
        field_at(c + y) - field_at(c - y),
        field_at(c + z) - field_at(c - z),
    ) / (2.0 * vol.origin.w);
    textureStore(volume_out, gid, vec4<f32>(field_at(c), g));
}

@compute @workgroup_size(4, 4, 4)
fn occupancy(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (any(gid >= vol.blocks.xyz)) { return; }
    let lo = gid * vol.blocks.w;
    let hi = min(lo + vol.blocks.w, vol.dims.xyz - 1u);
    var m = 0u;
    for (var z = lo.z; z <= hi.z; z++) {
        for (var y = lo.y; y <= hi.y; y++) {
            for (var x = lo.x; x <= hi.x; x++) {
                m = max(m, field[sample_index(vec3<u32>(x, y, z))]);
            }
        }
    }
    textureStore(occupancy_out, gid, vec4<f32>(f32(m) / FIELD_SCALE, 0.0, 0.0, 0.0));
}
