// #import points/adaptive_common
// #import shared/dispatch
// #import points/flags

// Entry point: the line-strip indices of a chunk of an adaptive batch, one block of a segment's
// points per invocation (the dispatch's y, as evaluate's): its points below the capacity, and
// (block 0) after a curve that fits whole its closing index (closed curves) and the restart.


@group(1) @binding(0) var<storage, read> offsets: array<u32>;
@group(1) @binding(1) var<storage, read_write> indices: array<u32>;
@group(1) @binding(2) var<uniform> destination: AdaptiveTarget;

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
        indices[q + r.index_base] = q;
    }
    if group.y == 0u && (r.flags & RECORD_CURVE_LAST) != 0u && end <= destination.capacity {
        var k = end + r.index_base;
        if (r.flags & RECORD_CLOSED) != 0u {
            indices[k] = offsets[r.curve_first_segment];
            k += 1u;
        }
        indices[k] = PRIMITIVE_RESTART;
    }
}
