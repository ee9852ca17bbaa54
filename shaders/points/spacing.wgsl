// #import shared/cardinal
// #import points/spacing_common
// #import points/spacing_arc
// #import shared/window_points
// #import shared/dispatch
// #import points/flags

// Equal arc-length spacing: the two passes of src/gpu/points/headless_spacing.rs, mirroring src/cpu/spacing.rs
// step for step (its module docs; the same order of arithmetic).
// Structs are kept in sync with src/gpu/points/headless_spacing.rs.
//
// `arc_lengths`: one segment per invocation, L_i and its panel count (step 1).
// `spacing_points`: one output point per invocation: its segment by binary search over the
// chunk's records, r = m D - start_i in two-float, u by guarded Newton/bisection (step 4), then
// the point (and tangent) at u.

// Words per record of spacing_points: first_point, out_offset, marks, first_mark, start_hi,
// start_lo (f32 bits), panels, unused.
const RECORD_WORDS: u32 = 8u;

// Components per point (2, 3 or 4), set when the pipeline is created.
override DIMS: u32 = 2u;

@group(0) @binding(0) var<uniform> params: SpacingParams;
@group(0) @binding(1) var<storage, read> points: array<f32>;
// arc_lengths: each segment's first_point; spacing_points: RECORD_WORDS per segment.
@group(0) @binding(2) var<storage, read> records: array<u32>;
// arc_lengths: (L_i bits, panels) per segment; spacing_points: the chunk's positions (DIMS floats
// a point), then its u (one a point). Written as bits, so no store can flush or canonicalize them.
@group(0) @binding(3) var<storage, read_write> out: array<u32>;
@group(0) @binding(4) var<storage, read_write> tangents: array<u32>;

// The invocation's index over the chunk.
fn invocation(group: vec3<u32>, local: u32) -> u32 {
    return dispatch_index(group.x, group.y, params.groups_x, local);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn arc_lengths(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let index = invocation(group, local);
    if index >= params.count {
        return;
    }
    let w = load_window(records[index] - params.point_base);
    let arc = segment_arc(relative_inputs(basis_inputs(w, tangents_of(w), params.alpha), w.p1));
    out[2u * index] = bitcast<u32>(arc.x);
    out[2u * index + 1u] = u32(arc.y);
}

// The chunk's last record whose out_offset is at most output point `at` (of the batch).
fn find_record(at: u32) -> u32 {
    var lo = 0u;
    var hi = params.record_count;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if records[RECORD_WORDS * mid + 1u] <= at {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

// The DIMS components of v as bits into `out` (or `tangents`) from word f on.
fn store_point(f: u32, v: vec4<f32>, tangent: bool) {
    for (var i = 0u; i < DIMS; i++) {
        if tangent {
            tangents[f + i] = bitcast<u32>(v[i]);
        } else {
            out[f + i] = bitcast<u32>(v[i]);
        }
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn spacing_points(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let index = invocation(group, local);
    if index >= params.count {
        return;
    }
    let at = params.out_base + index;
    let r = RECORD_WORDS * find_record(at);
    let w = load_window(records[r] - params.point_base);
    let q = basis_inputs(w, tangents_of(w), params.alpha);
    let j = at - records[r + 1u];
    // Past the segment's marks: an open curve's end point, u = 1.
    var u = 1.0;
    if j < records[r + 2u] {
        let start = TwoFloat(bitcast<f32>(records[r + 4u]), bitcast<f32>(records[r + 5u]));
        let s = difference(mark(records[r + 3u] + j, params.spacing), start);
        u = invert(relative_inputs(q, w.p1), records[r + 6u], s.hi + s.lo);
    }
    // The control points themselves at u = 0 and 1 (bit for bit). Mirrors `point_at`.
    var basis: vec4<f32>;
    if params.alpha == 0.0 {
        basis = cardinal_basis(u, params.tension);
    } else {
        basis = hermite_basis(u);
    }
    var p = weighted(q.p0, q.p1, q.p2, q.p3, basis);
    if u == 0.0 {
        p = w.p1;
    } else if u == 1.0 {
        p = w.p2;
    }
    store_point(index * DIMS, p, false);
    out[params.count * DIMS + index] = bitcast<u32>(u);
    if (params.flags & FLAG_TANGENTS) != 0u {
        // Mirrors `tangent_at`.
        var derivative: vec4<f32>;
        if params.alpha == 0.0 {
            derivative = cardinal_basis_derivative(u, params.tension);
        } else {
            derivative = hermite_basis_derivative(u);
        }
        store_point(index * DIMS, unsigned_zeros(weighted(q.p0, q.p1, q.p2, q.p3, derivative)), true);
    }
}
