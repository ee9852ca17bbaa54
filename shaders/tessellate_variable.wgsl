// Entry point: tessellate a chunk of segments in tolerance mode, where each segment has its own
// sample count n_i. Appended to tessellate.wgsl (its params, bindings and load_segment).
//
// The uniform kernel shares basis weights across a workgroup because every segment has the same
// S; here they differ, so each invocation evaluates one output point of the chunk: it finds its
// segment by binary search over the records' out_offset (the workgroup's first point's once, over
// the chunk; then each point's over the 64 records from it) and stores the point float by float.
// In these chunks a record's third u32 is n_i, not its point count: a segment's points run to
// the next record's out_offset (the chunk's last, to params.record_count), so an open curve's
// end point is sample j = n_i, which sample_point_from returns as P_{i+1} itself.

// The chunk's record holding chunk output point `index`: the last whose out_offset is at most it,
// searched in records lo..hi (out_offset of lo at most `index`).
fn find_record(index: u32, lo_in: u32, hi_in: u32) -> u32 {
    var lo = lo_in;
    var hi = hi_in;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if records[3u * mid + 1u] - params.out_base <= index {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// The record of the workgroup's first point, searched once for the whole workgroup.
var<workgroup> group_record: u32;

// The DIMS floats of p from binding float f on.
fn store_point(f: u32, p: vec4<f32>, tangent: bool) {
    for (var i = 0u; i < DIMS; i++) {
        store_float(f + i, p[i], tangent);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn tessellate_variable(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    // params.record_count holds the chunk's output points here.
    let first = (group.z * params.groups_x + group.x) * WORKGROUP_SIZE;
    if local == 0u {
        group_record = find_record(first, 0u, params.chunk_records);
    }
    let lo = workgroupUniformLoad(&group_record);
    let index = first + local;
    if index >= params.record_count {
        return;
    }
    // Every record after lo starts past `first` and each holds a point, so the workgroup's 64
    // points lie in records lo .. lo + 63.
    let s = load_segment(find_record(index, lo, min(params.chunk_records, lo + WORKGROUP_SIZE)));
    let j = index - (s.out_start - params.out_base);
    // s.count is n_i in these chunks (see above).
    let n = s.count;
    let p = sample_point_from(s.q, s.p1, s.p2, j, n, params.tension, params.alpha);
    store_point(output.float_offset + index * DIMS, p, false);
    if (params.flags & FLAG_TANGENTS) != 0u {
        let t = sample_tangent_from(s.q, j, n, params.tension, params.alpha);
        store_point(output.tangent_float_offset + index * DIMS, t, true);
    }
}
