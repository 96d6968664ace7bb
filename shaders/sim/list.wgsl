// Builds each particle's neighbour list once per substep (see `neighbour_list.wgsl`): the
// particles within h of it at the sorted positions, itself included, in the walk's order.

@group(0) @binding(10) var<storage, read_write> list: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.particle_count) { return; }
    let pi = pred[i].xyz;
    let ci = cell_of(pi);
    var count = 0u;
    for (var r = 0; r < ROWS; r++) {
        let range = row_range(ci, r);
        for (var j = range.x; j < range.y; j++) {
            if (near(j, pi) >= 0.0) {
                count++;
                if (count <= MAX_NEIGHBOURS) {
                    list[count * params.list_stride + i] = j;
                }
            }
        }
    }
    list[i] = min(count, MAX_NEIGHBOURS + 1u);
}
