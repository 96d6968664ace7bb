// The neighbour structure every neighbour pass reads: particles sorted by cell key, and the
// exclusive-scan table whose entries k and k+1 bound the particles of key k.

@group(0) @binding(1) var<storage, read> offsets: array<u32>;
@group(0) @binding(2) var<storage, read> pred: array<vec4<f32>>;

fn key_range(c: vec3<i32>) -> vec2<u32> {
    let k = cell_key(c);
    return vec2<u32>(offsets[k], offsets[k + 1u]);
}

// Several cells can share a key; a particle belongs to the query cell only if its own cell
// (recomputed from its position exactly as when it was hashed) is that cell.
fn in_cell(p: vec3<f32>, c: vec3<i32>) -> bool {
    return all(cell_of(p) == c);
}

// The n-th of the 27 cells around `ci` (n = 0..26, x fastest): the order the CPU twin visits
// them in, so neighbour sums add up in the same order.
fn neighbour_cell(ci: vec3<i32>, n: i32) -> vec3<i32> {
    return ci + vec3<i32>(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1);
}

// Squared distance from `pi` to sorted particle `j` if it lies within h and really in cell
// `c` (not a key collision, nor a cell already visited under a shared key); else −1.
fn near(j: u32, c: vec3<i32>, pi: vec3<f32>) -> f32 {
    let pj = pred[j].xyz;
    let d = pj - pi;
    let r2 = dot(d, d);
    if (r2 >= params.h2 || !in_cell(pj, c)) {
        return -1.0;
    }
    return r2;
}
