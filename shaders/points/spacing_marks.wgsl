// #import points/spacing_common
// #import shared/dispatch
// #import points/status

// Entry points: steps 2 and 3 of src/cpu/spacing.rs on the GPU, one invocation per curve: its
// segments' L_i summed in order in two-float and `first_mark` of each start, exactly as the
// CPU's `prefix_marks` (so the counts are the CPU's and the headless path's given the same L_i).
// `spacing_marks` writes each segment's point count (its marks, plus the end point after an open
// curve's last segment) for the scan, and its start_i and first mark for spacing_evaluate.
//
// Each curve is walked in blocks of params.record_count segments, one dispatch a block, the sums
// carried from block to block in 4 words per curve: llvmpipe (lavapipe, and Mesa's GL) ends any
// invocation after 65535 loop iterations in all, which one walk over a long curve would pass. So
// a record runs `spacing_totals` once per block (the curve's total, to refuse it before any mark
// is searched for: `prefix_marks`' check), then `spacing_marks` once per block. A curve past
// MAX_SPACING_POINTS (or whose length overflowed), which the CPU refuses, is written as no points
// at all and counted in the status's clamped_segments.
//
// SpacingParams here: count: the curves; groups_x: workgroups in x; spacing: D; zero;
// info_base: as in spacing_embedded.wgsl; point_base: the word of curve 0's carry; out_base: the
// block's first segment (from each curve's first); record_count: segments a block.

@group(0) @binding(0) var<uniform> params: SpacingParams;
// The curve table (adaptive_draw.wgsl): per curve its end segment and the index base of the
// curve after it (which grows by 2 after a closed curve, 1 after an open one).
@group(0) @binding(1) var<storage, read> table: array<u32>;
// Per segment its point count, from params.info_base its spacing data, from params.point_base
// each curve's carry: the total (spacing_totals), then start, mark and whether it fits.
@group(0) @binding(2) var<storage, read_write> segment_data: array<u32>;
// Its clamped_segments counts spacing mode's curves written empty.
@group(0) @binding(3) var<storage, read_write> status: AdaptiveStatus;

// A curve's block: its segments (empty past the curve's end), the curve's end segment, whether
// it is open, and the word of its carry.
struct Block {
    begin: u32,
    to: u32,
    end: u32,
    open: bool,
    carry: u32,
}

// The invocation's curve (past the last when params.count or more).
fn curve_index(group: vec3<u32>, local: u32) -> u32 {
    return dispatch_index(group.x, group.z, params.groups_x, local);
}

fn block_of(c: u32) -> Block {
    var first = 0u;
    var base = 0u;
    if c > 0u {
        first = table[2u * c - 2u];
        base = table[2u * c - 1u];
    }
    let end = table[2u * c];
    let begin = min(first + params.out_base, end);
    let to = min(begin + params.record_count, end);
    let open = table[2u * c + 1u] - base == 1u;
    return Block(begin, to, end, open, params.point_base + 4u * c);
}

// Where curve c's arc length starts: curve 0 at params' start (a piece of a longer curve), the
// others at 0.
fn curve_start(c: u32) -> TwoFloat {
    if c == 0u {
        return TwoFloat(params.start_hi, params.start_lo);
    }
    return TwoFloat(0.0, 0.0);
}

fn length_of(s: u32) -> f32 {
    return bitcast<f32>(segment_data[params.info_base + SPACING_WORDS * s]);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn spacing_totals(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let c = curve_index(group, local);
    if c >= params.count {
        return;
    }
    let b = block_of(c);
    if b.begin == b.to && params.out_base > 0u {
        return;
    }
    var total = curve_start(c);
    if params.out_base > 0u {
        total = TwoFloat(bitcast<f32>(segment_data[b.carry]), bitcast<f32>(segment_data[b.carry + 1u]));
    }
    for (var s = b.begin; s < b.to; s++) {
        total = add_f32(total, length_of(s));
    }
    segment_data[b.carry] = bitcast<u32>(total.hi);
    segment_data[b.carry + 1u] = bitcast<u32>(total.lo);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn spacing_marks(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let c = curve_index(group, local);
    if c >= params.count {
        return;
    }
    let b = block_of(c);
    if b.begin == b.to && params.out_base > 0u {
        return;
    }
    let d = params.spacing;
    var start = curve_start(c);
    var m = 0u;
    var fits = true;
    if params.out_base == 0u {
        // Written so that NaN (an overflowed length) is refused too.
        let total = bitcast<f32>(segment_data[b.carry]) + bitcast<f32>(segment_data[b.carry + 1u]);
        fits = opaque(total) / d < f32(MAX_SPACING_POINTS - 2u);
        if fits {
            m = first_mark(start, d);
        } else {
            atomicAdd(&status.clamped_segments, 1u);
        }
    } else {
        start = TwoFloat(bitcast<f32>(segment_data[b.carry]), bitcast<f32>(segment_data[b.carry + 1u]));
        m = segment_data[b.carry + 2u];
        fits = segment_data[b.carry + 3u] != 0u;
    }
    for (var s = b.begin; s < b.to; s++) {
        if !fits {
            segment_data[s] = 0u;
            continue;
        }
        let at = params.info_base + SPACING_WORDS * s;
        let next = add_f32(start, bitcast<f32>(segment_data[at]));
        let next_mark = first_mark(next, d);
        // L_i (word 0) is read above, before start_i takes its place.
        segment_data[at] = bitcast<u32>(start.hi);
        segment_data[at + 1u] = bitcast<u32>(start.lo);
        segment_data[at + 2u] = m;
        let points = next_mark - m + select(0u, 1u, b.open && s + 1u == b.end);
        segment_data[s] = points;
        // The evaluate and index passes split a segment's points in blocks by the largest.
        atomicMax(&status.largest_segment, points);
        start = next;
        m = next_mark;
    }
    segment_data[b.carry] = bitcast<u32>(start.hi);
    segment_data[b.carry + 1u] = bitcast<u32>(start.lo);
    segment_data[b.carry + 2u] = m;
    segment_data[b.carry + 3u] = u32(fits);
}
