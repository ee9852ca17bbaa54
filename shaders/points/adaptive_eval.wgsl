// #import points/adaptive_common
// #import points/evaluate_points
// #import points/adaptive_stores
// #import points/flags

// Entry point: the points (or, with WRITE_TANGENTS, the tangents) of a chunk of an adaptive
// batch, one segment per invocation (evaluate_points.wgsl), after the scan has turned the counts
// into offsets: the points below the output's capacity, so nothing is written past it.


// The batch's exclusive prefix sums of segment point counts, the total at [segments].
@group(1) @binding(0) var<storage, read> offsets: array<u32>;
// Binding 1, the output, and its stores come from adaptive_stores.wgsl.
@group(1) @binding(2) var<uniform> destination: AdaptiveTarget;

// This pipeline writes dF/du instead of F (the same pass bound to the tangents buffer).
override WRITE_TANGENTS: bool = false;

// The batch's output index of record r's first point (r = records: the chunk's end).
fn point_first(r: u32) -> u32 {
    return offsets[params.segment_base + r];
}

// n_i: the segment's points less its curve's end point (sample j = n_i, returned as P_{i+1}).
fn point_samples(r: u32) -> u32 {
    let end_point = select(0u, 1u, (records[r].flags & RECORD_END_POINT) != 0u);
    return point_first(r + 1u) - point_first(r) - end_point;
}

fn segment_window(r: u32) -> Window {
    return record_window(records[r]);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn evaluate(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = record_index(group, local);
    if i >= params.records {
        return;
    }
    let base = destination.float_offset;
    // The dispatch's y is the block of the segment's points (adaptive_draw.wgsl sizes it).
    evaluate_segment(
        i,
        group.y,
        destination.first_point,
        destination.first_point + destination.capacity,
        params.tension,
        params.alpha,
        base,
        base,
        !WRITE_TANGENTS,
        WRITE_TANGENTS,
    );
}
