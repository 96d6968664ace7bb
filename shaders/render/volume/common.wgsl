// The density volume: a lattice of samples over the padded tank, the field 1 in water at
// rest and 0 far from it. Shared by the passes that build it and the methods that read it.

struct VolumeUniforms {
    // Clip space to world, for the rays.
    inv_view_proj: mat4x4<f32>,
    // xyz: world position of sample (0, 0, 0), m; w: sample spacing, m.
    origin: vec4<f32>,
    // xyz: samples per axis; w: particles splatted.
    dims: vec4<u32>,
    // xyz: occupancy blocks per axis; w: samples per block side.
    blocks: vec4<u32>,
    h: f32,
    // The density kernel's coefficient times a particle's volume.
    kernel: f32,
    iso: f32,
    max_steps: u32,
    max_triangles: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(10) var<uniform> vol: VolumeUniforms;

fn sample_index(c: vec3<u32>) -> u32 {
    return (c.z * vol.dims.y + c.y) * vol.dims.x + c.x;
}

// Lattice coordinates (in samples) of world position p.
fn lattice(p: vec3<f32>) -> vec3<f32> {
    return (p - vol.origin.xyz) / vol.origin.w;
}
