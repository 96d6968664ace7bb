// Each particle's neighbours as `list.wgsl` found them when the substep sorted the particles:
// entry 0 (at i) is the count, entry k (at k·list_stride + i) the k-th sorted index. A pass
// includes this file, defines `home(j)` (the sorted position of j) and `visit(j)` (what it
// does with one neighbour), and calls `for_each_neighbour(i)`.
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

// The particle a pass works on (set by `start`), and one neighbour of it at the current
// positions (`pred`).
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

struct Pair {
    // False once the iterations have moved the neighbour out of reach (h).
    near: bool,
    // Unit vector from the neighbour to the particle, squared distance, q = 1 − r/h.
    dir: vec3<f32>,
    r2: f32,
    q: f32,
}

fn pair(j: u32) -> Pair {
    let r2 = near(j, x_i.xyz);
    if (r2 < 0.0) {
        return Pair(false, vec3<f32>(0.0), 0.0, 0.0);
    }
    let xj = pred[j];
    let r = sqrt(r2);
    return Pair(true, pair_dir(x_i.xyz - xj.xyz, r, x_i.w, xj.w), r2, 1.0 - r * params.inv_h);
}

// `pair(j)`, with the particle itself out of reach.
fn other(j: u32) -> Pair {
    if (j == self_index) {
        return Pair(false, vec3<f32>(0.0), 0.0, 0.0);
    }
    return pair(j);
}
