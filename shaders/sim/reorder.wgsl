// Physically reorders predicted positions and velocities into key order, so that the
// neighbour passes read each cell's particles from consecutive memory.

@group(0) @binding(1) var<storage, read> order: array<u32>;
@group(0) @binding(2) var<storage, read> pred_in: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> vel_in: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> pred_out: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> vel_out: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) { return; }
    let src = order[i];
    pred_out[i] = pred_in[src];
    vel_out[i] = vel_in[src];
}
