// Entry points: an exclusive prefix scan of u32 counts in place, reduce-then-scan, for any
// number of elements a binding holds. Adds saturate at 0xffffffff (a total past u32 reads as
// "at least that"), which keeps them associative.
//
// 1. reduce_tiles: each workgroup sums one tile of SCAN_TILE = 1024 counts into sums[tile].
// 2. scan_tile_sums: one workgroup scans the tile sums in place, 1024 at a time with a running
//    carry, so any number of tiles works in one dispatch (ceil(tiles / 1024) rounds).
// 3. add_tile_sums: each workgroup scans its tile and adds the tile's base; the invocation
//    holding the last element writes the total after it, at data[n].
// Passes 1 and 3 run in dispatches of at most 65535 tiles from params.tile_base, so the scan
// spans any number of dispatches.

struct ScanParams {
    // Elements to scan.
    n: u32,
    // The tile of workgroup 0 of this dispatch.
    tile_base: u32,
    _pad0: u32,
    _pad1: u32,
}

// 64 invocations (the engine's required workgroup size) of 16 counts: a tile of 1024.
const SCAN_THREADS: u32 = 64u;
const PER_THREAD: u32 = 16u;
const SCAN_TILE: u32 = 1024u;

@group(0) @binding(0) var<uniform> scan: ScanParams;
@group(0) @binding(1) var<storage, read_write> data: array<u32>;
@group(0) @binding(2) var<storage, read_write> sums: array<u32>;

var<workgroup> shared_sums: array<u32, SCAN_THREADS>;

fn saturating_add(a: u32, b: u32) -> u32 {
    let s = a + b;
    return select(s, 0xffffffffu, s < a);
}

// The element at i, 0 past the end.
fn element(i: u32) -> u32 {
    return select(0u, data[i], i < scan.n);
}

// The exclusive scan of every invocation's value across the workgroup (Hillis-Steele in
// workgroup memory), and the workgroup's total through `total`.
fn workgroup_exclusive_scan(local: u32, value: u32, total: ptr<function, u32>) -> u32 {
    shared_sums[local] = value;
    workgroupBarrier();
    for (var step = 1u; step < SCAN_THREADS; step = step * 2u) {
        var add = 0u;
        if local >= step {
            add = shared_sums[local - step];
        }
        workgroupBarrier();
        shared_sums[local] = saturating_add(shared_sums[local], add);
        workgroupBarrier();
    }
    *total = shared_sums[SCAN_THREADS - 1u];
    workgroupBarrier();
    return select(0u, shared_sums[max(local, 1u) - 1u], local > 0u);
}

@compute @workgroup_size(SCAN_THREADS)
fn reduce_tiles(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let tile = scan.tile_base + group.x;
    let first = tile * SCAN_TILE + local * PER_THREAD;
    var sum = 0u;
    for (var i = 0u; i < PER_THREAD; i++) {
        sum = saturating_add(sum, element(first + i));
    }
    var total = 0u;
    _ = workgroup_exclusive_scan(local, sum, &total);
    if local == 0u {
        sums[tile] = total;
    }
}

@compute @workgroup_size(SCAN_THREADS)
fn scan_tile_sums(@builtin(local_invocation_index) local: u32) {
    let tiles = (scan.n + SCAN_TILE - 1u) / SCAN_TILE;
    var carry = 0u;
    for (var base = 0u; base < tiles; base += SCAN_TILE) {
        let first = base + local * PER_THREAD;
        var values: array<u32, PER_THREAD>;
        var sum = 0u;
        for (var i = 0u; i < PER_THREAD; i++) {
            values[i] = select(0u, sums[first + i], first + i < tiles);
            sum = saturating_add(sum, values[i]);
        }
        var total = 0u;
        var running = saturating_add(carry, workgroup_exclusive_scan(local, sum, &total));
        for (var i = 0u; i < PER_THREAD; i++) {
            if first + i < tiles {
                sums[first + i] = running;
            }
            running = saturating_add(running, values[i]);
        }
        carry = saturating_add(carry, total);
    }
}

@compute @workgroup_size(SCAN_THREADS)
fn add_tile_sums(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let tile = scan.tile_base + group.x;
    let first = tile * SCAN_TILE + local * PER_THREAD;
    var values: array<u32, PER_THREAD>;
    var sum = 0u;
    for (var i = 0u; i < PER_THREAD; i++) {
        values[i] = element(first + i);
        sum = saturating_add(sum, values[i]);
    }
    var total = 0u;
    var running = saturating_add(sums[tile], workgroup_exclusive_scan(local, sum, &total));
    for (var i = 0u; i < PER_THREAD; i++) {
        let at = first + i;
        let after = saturating_add(running, values[i]);
        if at < scan.n {
            data[at] = running;
        }
        if at + 1u == scan.n {
            data[scan.n] = after;
        }
        running = after;
    }
}
