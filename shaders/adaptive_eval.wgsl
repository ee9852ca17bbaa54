// Entry point: the points (or, with WRITE_TANGENTS, the tangents) of a chunk of an adaptive
// batch, one output point per invocation, after the scan has turned the counts into offsets.
// The dispatch is indirect (adaptive_draw.wgsl writes its size): the chunk's points below the
// output's capacity, so nothing is written past it.

// Where the output goes (owned by the output).
struct AdaptiveTarget {
    // f32 index in the binding of the batch's output point 0.
    float_offset: u32,
    // Output points the output holds.
    capacity: u32,
    _pad0: u32,
    _pad1: u32,
}

// The batch's exclusive prefix sums of segment point counts, the total at [segments].
@group(1) @binding(0) var<storage, read> offsets: array<u32>;
@group(1) @binding(1) var<storage, read_write> out_floats: array<f32>;
@group(1) @binding(2) var<uniform> destination: AdaptiveTarget;

// This pipeline writes dF/du instead of F (the same pass bound to the tangents buffer).
override WRITE_TANGENTS: bool = false;

// The batch's output index of record r's first point (r = records: the chunk's end).
fn first_out(r: u32) -> u32 {
    return offsets[params.segment_base + r];
}

// The last record in lo..hi whose first point is at most `index` (lo's is).
fn find_record(index: u32, lo_in: u32, hi_in: u32) -> u32 {
    var lo = lo_in;
    var hi = hi_in;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if first_out(mid) <= index {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

var<workgroup> group_record: u32;

@compute @workgroup_size(WORKGROUP_SIZE)
fn evaluate(
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
    @builtin(local_invocation_index) local: u32,
) {
    let first = first_out(0u) + (group.y * groups.x + group.x) * WORKGROUP_SIZE;
    if local == 0u {
        group_record = find_record(first, 0u, params.records);
    }
    let lo = workgroupUniformLoad(&group_record);
    let index = first + local;
    if index >= min(first_out(params.records), destination.capacity) {
        return;
    }
    // Each record holds at least one point, so the workgroup's 64 lie in records lo .. lo + 63.
    let s = find_record(index, lo, min(params.records, lo + WORKGROUP_SIZE));
    let r = records[s];
    let w = record_window(r);
    var t = array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
    if params.alpha != 0.0 {
        t = nonuniform_tangents(w, params.tension, params.alpha);
    }
    let q = basis_inputs(w, t, params.alpha);
    let j = index - first_out(s);
    // n_i: the segment's points less its curve's end point (sample j = n_i, returned as P_{i+1}).
    let n = first_out(s + 1u) - first_out(s) - select(0u, 1u, (r.flags & END_POINT) != 0u);
    var v: vec4<f32>;
    if WRITE_TANGENTS {
        v = sample_tangent_from(q, j, n, params.tension, params.alpha);
    } else {
        v = sample_point_from(q, w.p1, w.p2, j, n, params.tension, params.alpha);
    }
    let f = destination.float_offset + index * DIMS;
    for (var i = 0u; i < DIMS; i++) {
        out_floats[f + i] = v[i];
    }
}
