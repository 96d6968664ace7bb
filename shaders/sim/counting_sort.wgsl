// Counting sort of cell keys: clear → histogram (each particle's rank within its key comes
// from the atomic it increments) → exclusive scan of the counts (scan.wgsl) → scatter.
// The scanned counts are the start-index table: key k owns sorted slots
// [offsets[k], offsets[k + 1]).

@group(0) @binding(0) var<uniform> sort: SortParams;
@group(0) @binding(1) var<storage, read> keys: array<u32>;
@group(0) @binding(2) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(3) var<storage, read_write> rank: array<u32>;
@group(0) @binding(4) var<storage, read> offsets: array<u32>;
@group(0) @binding(5) var<storage, read_write> order: array<u32>;

// The table has table_size + 1 entries so that the last key's end is offsets[table_size].
@compute @workgroup_size(WORKGROUP_SIZE)
fn clear(@builtin(global_invocation_id) gid: vec3<u32>) {
    if (gid.x <= sort.table_size) {
        atomicStore(&counts[gid.x], 0u);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn histogram(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i < sort.count) {
        rank[i] = atomicAdd(&counts[keys[i]], 1u);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn scatter(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i < sort.count) {
        order[offsets[keys[i]] + rank[i]] = i;
    }
}
