// Bitonic merge sort of (key, particle index) pairs, the seed's alternative to counting sort.
// It yields the same neighbour structure: the sorted order, and a start-index table where
// offsets[k] is the first sorted slot whose key is ≥ k (found by binary search).

@group(0) @binding(1) var<storage, read_write> pairs: array<vec2<u32>>;
@group(0) @binding(2) var<uniform> sort: SortParams;
@group(0) @binding(3) var<storage, read> keys: array<u32>;
@group(0) @binding(4) var<storage, read_write> order: array<u32>;
@group(0) @binding(5) var<storage, read_write> offsets: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn init(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i < sort.count) {
        pairs[i] = vec2<u32>(keys[i], i);
    } else if (i < sort.padded) {
        pairs[i] = vec2<u32>(PAD_KEY, i);
    }
}

// Each stage of the network reads its own uniform slot (k, j); init and finish read none.
struct BitonicParams {
    k: u32,
    j: u32,
    padded: u32,
    _pad0: u32,
}

@group(0) @binding(0) var<uniform> stage: BitonicParams;

// One thread per compared pair. Ties on key are broken by index, so the result is unique.
@compute @workgroup_size(WORKGROUP_SIZE)
fn compare_exchange(@builtin(global_invocation_id) gid: vec3<u32>) {
    let t = gid.x;
    if (t >= stage.padded / 2u) { return; }
    let low = ((t & ~(stage.j - 1u)) << 1u) | (t & (stage.j - 1u));
    let high = low | stage.j;
    let a = pairs[low];
    let b = pairs[high];
    let ascending = (low & stage.k) == 0u;
    let a_after_b = a.x > b.x || (a.x == b.x && a.y > b.y);
    if (a_after_b == ascending) {
        pairs[low] = b;
        pairs[high] = a;
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn finish(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i < sort.count) {
        order[i] = pairs[i].y;
    }
    if (i <= sort.table_size) {
        var lo = 0u;
        var hi = sort.count;
        while (lo < hi) {
            let mid = (lo + hi) / 2u;
            if (pairs[mid].x < i) {
                lo = mid + 1u;
            } else {
                hi = mid;
            }
        }
        offsets[i] = lo;
    }
}
