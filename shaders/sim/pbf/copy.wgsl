// Moves a substep's result from the scratch buffer, where an odd number of corrections left
// it, to where the velocity pass and the next substep read it.

@group(0) @binding(2) var<storage, read> pos_in: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> pos_out: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) { return; }
    pos_out[i] = pos_in[i];
}
