// Each particle's neighbours as `list.wgsl` found them when the substep sorted the particles:
// entry 0 (at i) is the count, entry k (at k·list_stride + i) the k-th sorted index. A pass
// includes this file, defines `home(j)` (the sorted position of j) and `visit(j)` (what it
// does with one neighbour; `pairs.wgsl` defines it for the passes that work on pairs), and
// calls `for_each_neighbour(i)`.
//
// A particle with more than MAX_NEIGHBOURS (count MAX_NEIGHBOURS + 1, no entries) walks the
// grid instead and keeps the same particles in the same order, so a crowded particle loses
// nothing; only the list's memory is bounded.

@group(0) @binding(10) var<storage, read> list: array<u32>;

fn for_each_neighbour(i: u32) {
    let count = list[i];
    if (count <= MAX_NEIGHBOURS) {
        for (var k = 1u; k <= count; k++) {
            visit(list[k * params.list_stride + i]);
        }
        return;
    }
    let hi = home(i);
    let ci = cell_of(hi);
    for (var r = 0; r < ROWS; r++) {
        let range = row_range(ci, r);
        for (var j = range.x; j < range.y; j++) {
            let d = home(j) - hi;
            if (dot(d, d) < params.h2) {
                visit(j);
            }
        }
    }
}

// The particle a pass works on and its current position (`pred`), set by `start`.
var<private> self_index: u32;
var<private> x_i: vec4<f32>;

// Makes sorted particle i the one the pass works on; false past the live particles.
fn start(i: u32) -> bool {
    if (i >= params.particle_count) {
        return false;
    }
    self_index = i;
    x_i = pred[i];
    return true;
}
