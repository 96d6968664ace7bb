// Marching cubes on the GPU, with no read-back: `classify` counts each cube's triangles from
// its corners' case, the project's scan turns the counts into offsets, `emit` writes each
// cube's triangles there, and `finish` writes the indirect draw's vertex count.
//
// A vertex on an edge is interpolated from the edge's lower corner to its upper one in every
// cube that shares the edge, so neighbouring cubes write bit-identical vertices.

@group(0) @binding(11) var volume: texture_3d<f32>;
// The case table: 257 offsets into the triangles that follow, each three edges of 4 bits.
@group(0) @binding(17) var<storage, read> table: array<u32>;
@group(0) @binding(18) var<storage, read_write> offsets: array<u32>;
// Per vertex: position bits (xyz) and the normal as four signed bytes (w).
@group(0) @binding(19) var<storage, read_write> vertices: array<vec4<u32>>;
// drawIndirect's vertex count, instance count, first vertex, first instance; then the
// triangles the field asked for, kept or not.
@group(0) @binding(20) var<storage, read_write> draw_args: array<u32>;

const CASES: u32 = 256u;

fn cells() -> vec3<u32> {
    return max(vol.dims.xyz, vec3<u32>(2u)) - 1u;
}

fn cell_count() -> u32 {
    let c = cells();
    return c.x * c.y * c.z;
}

fn cell_of(i: u32) -> vec3<u32> {
    let c = cells();
    return vec3<u32>(i % c.x, (i / c.x) % c.y, i / (c.x * c.y));
}

fn corner(cell: vec3<u32>, k: u32) -> vec3<u32> {
    return cell + vec3<u32>(k & 1u, (k >> 1u) & 1u, (k >> 2u) & 1u);
}

fn corner_sample(c: vec3<u32>) -> vec4<f32> {
    return textureLoad(volume, vec3<i32>(c), 0);
}

fn case_of(cell: vec3<u32>) -> u32 {
    var case_index = 0u;
    for (var k = 0u; k < 8u; k++) {
        if (corner_sample(corner(cell, k)).x >= vol.iso) {
            case_index |= 1u << k;
        }
    }
    return case_index;
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn classify(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    let n = cell_count();
    if (i > n) {
        return;
    }
    // The element past the last cube stays 0, so the scan leaves the total there.
    var count = 0u;
    if (i < n) {
        let c = case_of(cell_of(i));
        count = table[c + 1u] - table[c];
    }
    offsets[i] = count;
}

fn edge_vertex(cell: vec3<u32>, e: u32) -> vec4<u32> {
    let axis = e / 4u;
    let k = e % 4u;
    let lo = ((k >> axis) << (axis + 1u)) | (k & ((1u << axis) - 1u));
    let a = corner(cell, lo);
    let b = corner(cell, lo | (1u << axis));
    let sa = corner_sample(a);
    let sb = corner_sample(b);
    let t = (vol.iso - sa.x) / (sb.x - sa.x);
    let p = vol.origin.xyz + (vec3<f32>(a) + t * vec3<f32>(b - a)) * vol.origin.w;
    let g = mix(sa.yzw, sb.yzw, t);
    let n = select(vec3<f32>(0.0, 1.0, 0.0), -normalize(g), dot(g, g) > 1e-12);
    return vec4<u32>(bitcast<vec3<u32>>(p), pack4x8snorm(vec4<f32>(n, 0.0)));
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn emit(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= cell_count()) { return; }
    let cell = cell_of(i);
    let c = case_of(cell);
    let first = table[c];
    let count = table[c + 1u] - first;
    for (var k = 0u; k < count; k++) {
        let tri = offsets[i] + k;
        if (tri >= vol.max_triangles) {
            return;
        }
        let edges = table[CASES + 1u + first + k];
        for (var j = 0u; j < 3u; j++) {
            vertices[3u * tri + j] = edge_vertex(cell, (edges >> (4u * j)) & 15u);
        }
    }
}

@compute @workgroup_size(1)
fn finish() {
    let total = offsets[cell_count()];
    draw_args[0] = 3u * min(total, vol.max_triangles);
    draw_args[1] = 1u;
    draw_args[2] = 0u;
    draw_args[3] = 0u;
    draw_args[4] = total;
}
