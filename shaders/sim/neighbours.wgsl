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
