// #import points/tessellate
// #import points/evaluate_points
// #import shared/dispatch
// #import points/flags

// Entry point: tessellate a chunk of segments in tolerance mode, where each segment has its own
// sample count n_i, made on the host (the headless path, after reading the GPU's counts back).
// Uses tessellate.wgsl's params, bindings and stores and evaluate_points.wgsl, which
// evaluates one segment per invocation.
//
// In these chunks a record's count is n_i, not its point count: a segment's points run to
// the next record's out_offset (the chunk's last, to params.record_count, the chunk's points),
// so an open curve's end point is sample j = n_i, which sample_point_from returns as P_{i+1}.

// The chunk's output index of record r's first point; for r = chunk_records, the chunk's end.
fn point_first(r: u32) -> u32 {
    if r >= params.chunk_records {
        return params.record_count;
    }
    return records[r].out_offset - params.out_base;
}

fn point_samples(r: u32) -> u32 {
    return records[r].count;
}

fn segment_window(r: u32) -> Window {
    return load_window(records[r].first_point - params.point_base);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn tessellate_variable(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let r = dispatch_index(group.x, group.z, params.groups_x, local);
    if r >= params.chunk_records {
        return;
    }
    let tangents = (params.flags & FLAG_TANGENTS) != 0u;
    // params.record_count holds the chunk's output points here.
    // The dispatch's y is the block of the segment's points (the largest n_i sizes it).
    evaluate_segment(
        r,
        group.y,
        params.record_count,
        params.tension,
        params.alpha,
        output.float_offset,
        output.tangent_float_offset,
        true,
        tangents,
    );
}
