// External forces into velocity, predicted position x* = x + v·dt (stopped at the first
// obstacle in the way), and the cell key of x*.

@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> pred_out: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> keys: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) { return; }
    let x = pos[i];
    let v0 = vel[i].xyz;
    // w carries PBF's pressure to the next substep's warm start.
    let carried = vel[i].w;
    var v = v0 + external_accel(x.xyz, v0) * params.dt;
    var p = x.xyz + v * params.dt;
    // A step into an obstacle ends on its surface and slides along it; the velocity follows,
    // so that x* = x + v*·dt, from which both solvers recover the step, still holds.
    let hit = sweep(x.xyz, v * params.dt);
    if (hit.t < 1.0) {
        p = slide(x.xyz, v * params.dt, hit);
        v = (p - x.xyz) * params.inv_dt;
    }
    vel[i] = vec4<f32>(v, carried);
    // w carries the particle id as an exact float through every reorder.
    pred_out[i] = vec4<f32>(p, x.w);
    keys[i] = cell_key(cell_of(p));
}
