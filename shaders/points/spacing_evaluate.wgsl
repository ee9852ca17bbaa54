// #import points/spacing_embedded
// #import shared/dispatch
// #import points/flags

// Entry point: the points (or, with WRITE_TANGENTS, the tangents; with WRITE_U, each point's u)
// of a chunk of a spacing batch, one segment per invocation after the scan: its marks in order,
// each inverted to u as `SegmentArc::invert` does (r = m D - start_i in two-float, the panel,
// guarded Newton/bisection; the panel search goes on from the last mark's), then its open
// curve's end point (u = 1); the points of the output's window only. Stored as bits, so no store
// can flush or canonicalize them. A segment of many marks is one invocation's loop.

// The batch's exclusive prefix sums of segment point counts (the total at [segments]), then from
// params.info_base each segment's spacing data.
@group(1) @binding(0) var<storage, read> segment_data: array<u32>;
@group(1) @binding(1) var<storage, read_write> out_words: array<u32>;
@group(1) @binding(2) var<uniform> destination: AdaptiveTarget;

// This pipeline writes dF/du instead of F (the same pass bound to the tangents buffer).
override WRITE_TANGENTS: bool = false;
// This pipeline writes each point's u instead (one word a point: the headless tessellator
// reports them).
override WRITE_U: bool = false;

@compute @workgroup_size(WORKGROUP_SIZE)
fn spacing_evaluate(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = record_index(group, local);
    if i >= params.count {
        return;
    }
    let s = params.out_base + i;
    let r = records[i];
    let first = segment_data[s];
    let next = segment_data[s + 1u];
    // The dispatch's y is the block of SEGMENT_BLOCK marks this invocation takes (lavapipe ends
    // an invocation after 65535 loop iterations, and a mark's inversion takes up to about 70).
    let block_first = first + group.y * SEGMENT_BLOCK;
    // The output's points: [window, window + capacity) of the batch's.
    let window = destination.first_point;
    let stop = min(min(next, window + destination.capacity), block_first + SEGMENT_BLOCK);
    if max(block_first, window) >= stop {
        return;
    }
    let w = load_window(r.first_point - params.point_base);
    let q = basis_inputs(w, tangents_of(w), params.alpha);
    let relative = relative_inputs(q, w.p1);
    let at = spacing_word(s);
    let start = TwoFloat(bitcast<f32>(segment_data[at]), bitcast<f32>(segment_data[at + 1u]));
    let first_mark = segment_data[at + 2u];
    let log2 = segment_data[at + 3u];
    // A curve written empty (spacing_marks) has no end point either.
    let marks = next - first - select(0u, 1u, (r.flags & RECORD_END_POINT) != 0u && next > first);
    // The marks in order: each one's panel search goes on from the last one's (its r is no
    // smaller), which gives the same panel as a search from panel 0 (find_panel) at a fraction of
    // the work; a smaller r (never expected) starts from panel 0 again.
    var search = PanelSearch(0u, 0.0, 0.0);
    var last = 0.0;
    for (var p = block_first; p < stop; p++) {
        let j = p - first;
        // Past the segment's marks: an open curve's end point, u = 1.
        var u = 1.0;
        if j < marks {
            let x = difference(mark(first_mark + j, params.spacing), start);
            let r = x.hi + x.lo;
            u = 0.0;
            if r > 0.0 {
                if r < last {
                    search = PanelSearch(0u, 0.0, 0.0);
                }
                search = find_panel(relative, log2, r, search);
                u = invert_in(relative, log2, r, search);
                last = r;
            }
        }
        var v: vec4<f32>;
        if WRITE_TANGENTS {
            // Mirrors `tangent_at`.
            var derivative: vec4<f32>;
            if params.alpha == 0.0 {
                derivative = cardinal_basis_derivative(u, params.tension);
            } else {
                derivative = hermite_basis_derivative(u);
            }
            v = unsigned_zeros(weighted(q.p0, q.p1, q.p2, q.p3, derivative));
        } else {
            // The control points themselves at u = 0 and 1 (bit for bit). Mirrors `point_at`.
            var basis: vec4<f32>;
            if params.alpha == 0.0 {
                basis = cardinal_basis(u, params.tension);
            } else {
                basis = hermite_basis(u);
            }
            v = weighted(q.p0, q.p1, q.p2, q.p3, basis);
            if u == 0.0 {
                v = w.p1;
            } else if u == 1.0 {
                v = w.p2;
            }
        }
        // The block's marks before the window are still inverted: each search goes on from the
        // last (the same panels either way, as find_panel from 0 would give).
        if p >= window {
            if WRITE_U {
                out_words[destination.float_offset + (p - window)] = bitcast<u32>(u);
            } else {
                for (var k = 0u; k < DIMS; k++) {
                    out_words[destination.float_offset + (p - window) * DIMS + k] = bitcast<u32>(v[k]);
                }
            }
        }
    }
}
