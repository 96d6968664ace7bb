// Each particle adds its kernel to the samples within h. Atomic adds of fixed-point values
// commute, so the field does not depend on the order threads run in.

@group(0) @binding(13) var<storage, read> positions: array<vec4<f32>>;
@group(0) @binding(14) var<storage, read_write> field: array<atomic<u32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn splat(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= vol.dims.w) { return; }
    let p = positions[i].xyz;
    let local = lattice(p);
    let reach = vol.h / vol.origin.w;
    let top = vec3<f32>(vol.dims.xyz - 1u);
    let lo = vec3<u32>(clamp(ceil(local - reach), vec3<f32>(0.0), top));
    // A position that is not a number must not make the loop unbounded.
    let span = u32(ceil(2.0 * MAX_REACH_SAMPLES));
    let hi = min(vec3<u32>(clamp(floor(local + reach), vec3<f32>(0.0), top)), lo + span);
    for (var z = lo.z; z <= hi.z; z++) {
        for (var y = lo.y; y <= hi.y; y++) {
            for (var x = lo.x; x <= hi.x; x++) {
                let c = vec3<u32>(x, y, z);
                let r = length(vol.origin.xyz + vec3<f32>(c) * vol.origin.w - p);
                if (r < vol.h) {
                    let q = 1.0 - r / vol.h;
                    atomicAdd(&field[sample_index(c)], u32(vol.kernel * q * q * FIELD_SCALE + 0.5));
                }
            }
        }
    }
}
