// Picking: the nearest distance along a ray at which it enters any particle's sphere.
// Distances are non-negative floats, whose bit patterns order like the floats, so one
// atomicMin over the bits finds the nearest hit; u32 max means no hit.

struct PickParams {
    // xyz: ray origin, m; w: sphere radius, m.
    origin: vec4<f32>,
    // xyz: unit ray direction.
    dir: vec4<f32>,
    count: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> pick: PickParams;
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> nearest: atomic<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= pick.count) { return; }
    let to_p = pos[i].xyz - pick.origin.xyz;
    let along = dot(to_p, pick.dir.xyz);
    let r2 = pick.origin.w * pick.origin.w;
    let miss2 = dot(to_p, to_p) - along * along;
    if (along <= 0.0 || miss2 > r2) {
        return;
    }
    let t = max(along - sqrt(max(r2 - miss2, 0.0)), 0.0);
    atomicMin(&nearest, bitcast<u32>(t));
}
