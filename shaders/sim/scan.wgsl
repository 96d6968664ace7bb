// Work-efficient exclusive scan (Blelloch) of any length, in levels: each workgroup scans
// SCAN_BLOCK elements in workgroup memory and writes its total to block_sums; the block sums
// are scanned the same way one level up, and add_block_sums folds them back down.

struct ScanParams {
    len: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> scan: ScanParams;
@group(0) @binding(1) var<storage, read_write> data: array<u32>;
@group(0) @binding(2) var<storage, read_write> block_sums: array<u32>;
@group(0) @binding(3) var<storage, read> scanned_sums: array<u32>;

var<workgroup> tile: array<u32, SCAN_BLOCK>;

@compute @workgroup_size(SCAN_THREADS)
fn scan_blocks(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let t = lid.x;
    let a = wid.x * SCAN_BLOCK + 2u * t;
    let b = a + 1u;
    tile[2u * t] = 0u;
    tile[2u * t + 1u] = 0u;
    if (a < scan.len) {
        tile[2u * t] = data[a];
    }
    if (b < scan.len) {
        tile[2u * t + 1u] = data[b];
    }

    var stride = 1u;
    for (var width = SCAN_BLOCK >> 1u; width > 0u; width >>= 1u) {
        workgroupBarrier();
        if (t < width) {
            let lo = stride * (2u * t + 1u) - 1u;
            let hi = stride * (2u * t + 2u) - 1u;
            tile[hi] += tile[lo];
        }
        stride <<= 1u;
    }
    workgroupBarrier();
    if (t == 0u) {
        block_sums[wid.x] = tile[SCAN_BLOCK - 1u];
        tile[SCAN_BLOCK - 1u] = 0u;
    }
    for (var width = 1u; width < SCAN_BLOCK; width <<= 1u) {
        stride >>= 1u;
        workgroupBarrier();
        if (t < width) {
            let lo = stride * (2u * t + 1u) - 1u;
            let hi = stride * (2u * t + 2u) - 1u;
            let left = tile[lo];
            tile[lo] = tile[hi];
            tile[hi] += left;
        }
    }
    workgroupBarrier();
    if (a < scan.len) {
        data[a] = tile[2u * t];
    }
    if (b < scan.len) {
        data[b] = tile[2u * t + 1u];
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn add_block_sums(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i < scan.len) {
        data[i] += scanned_sums[i / SCAN_BLOCK];
    }
}
