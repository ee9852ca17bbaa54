// #import points/adaptive_common
// #import shared/dispatch
// #import points/flags

// Entry point: the line-strip indices of a chunk of an adaptive batch, one block of a segment's
// points per invocation (the dispatch's y, as evaluate's): its points below the capacity, and
// (block 0) after a curve that fits whole its closing index (closed curves) and the restart;
// each into the index window bound (an output's indices past one storage binding are written
// window by window).

// Where the indices go. Kept in sync with `IndexTarget` in src/gpu_types.rs.
struct IndexTarget {
    // Output points the output holds: the whole curves below it are indexed.
    capacity: u32,
    // The index position at word 0 of `indices`.
    first_index: u32,
    // Index positions the binding holds from `first_index`.
    count: u32,
    _pad: u32,
}

@group(1) @binding(0) var<storage, read> offsets: array<u32>;
@group(1) @binding(1) var<storage, read_write> indices: array<u32>;
@group(1) @binding(2) var<uniform> destination: IndexTarget;

// Writes index position `k` when this window holds it.
fn put(k: u32, value: u32) {
    let local = k - destination.first_index;
    if k >= destination.first_index && local < destination.count {
        indices[local] = value;
    }
}

const PRIMITIVE_RESTART: u32 = 0xffffffffu;

@compute @workgroup_size(WORKGROUP_SIZE)
fn write_indices(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = record_index(group, local);
    if i >= params.records {
        return;
    }
    let s = params.segment_base + i;
    let r = records[i];
    let end = offsets[s + 1u];
    let first = offsets[s] + group.y * SEGMENT_BLOCK;
    let stop = min(min(end, destination.capacity), first + SEGMENT_BLOCK);
    for (var q = first; q < stop; q++) {
        put(q + r.index_base, q);
    }
    if group.y == 0u && (r.flags & RECORD_CURVE_LAST) != 0u && end <= destination.capacity {
        var k = end + r.index_base;
        if (r.flags & RECORD_CLOSED) != 0u {
            put(k, offsets[r.curve_first_segment]);
            k += 1u;
        }
        put(k, PRIMITIVE_RESTART);
    }
}
