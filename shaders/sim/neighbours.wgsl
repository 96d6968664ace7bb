// The neighbour structure every neighbour pass reads: particles sorted by cell key, and the
// exclusive-scan table whose entries k and k+1 bound the particles of key k.

@group(0) @binding(1) var<storage, read> offsets: array<u32>;
@group(0) @binding(2) var<storage, read> pred: array<vec4<f32>>;

// Rows a walk visits: the 3 × 3 rows of x-adjacent cells around a cell.
const ROWS: i32 = 9;

// The sorted slots of row r (r = 0..8, y fastest, then z) around cell `ci`: cells x−1..x+1
// of that row, clamped to the grid, are consecutive keys and so one range. The CPU twin
// visits rows in the same order, so neighbour sums add up in the same order.
fn row_range(ci: vec3<i32>, r: i32) -> vec2<u32> {
    let d = vec3<i32>(params.grid_dims.xyz);
    let y = ci.y + r % 3 - 1;
    let z = ci.z + r / 3 - 1;
    if (y < 0 || y >= d.y || z < 0 || z >= d.z) {
        return vec2<u32>(0u, 0u);
    }
    let first = cell_key(vec3<i32>(max(ci.x - 1, 0), y, z));
    let last = cell_key(vec3<i32>(min(ci.x + 1, d.x - 1), y, z));
    return vec2<u32>(offsets[first], offsets[last + 1u]);
}

// Sorted particle j's position, read a component at a time: lavapipe loads a storage vector
// one component and one lane at a time, so the id in w that a pass does not use would cost
// as much as a coordinate. Neighbour passes read their neighbours' vectors so throughout.
fn position(j: u32) -> vec3<f32> {
    return vec3<f32>(pred[j].x, pred[j].y, pred[j].z);
}

// |d|² if a particle `d` away lies within h; else −1.
fn reach(d: vec3<f32>) -> f32 {
    let r2 = dot(d, d);
    return select(-1.0, r2, r2 < params.h2);
}

// Squared distance from `pi` to sorted particle `j` if it lies within h; else −1. Cells are
// at least h wide and no two share a key, so the 9 rows hold every neighbour exactly once.
fn near(j: u32, pi: vec3<f32>) -> f32 {
    return reach(position(j) - pi);
}

// Unit vector from sorted particle j to i at distance r (d = x_i − x_j). Coincident
// particles get an arbitrary but antisymmetric direction, ordered by their ids (w), so the
// pair still separates.
fn pair_dir(d: vec3<f32>, r: f32, id_i: f32, id_j: f32) -> vec3<f32> {
    if (r > 1e-6 * params.h) {
        return d / r;
    }
    return vec3<f32>(0.0, select(-1.0, 1.0, id_i > id_j), 0.0);
}
