// #import shared/cardinal
// #import shared/window_points
// #import shared/dispatch
// #import points/flags

// Entry point: tessellate a chunk of segments. Helpers come from shared/cardinal.wgsl and the
// output's stores from stores_vec4.wgsl or stores_f32.wgsl (imported by tessellate_vec4.wgsl
// and tessellate_f32.wgsl). Structs are kept in sync with
// src/gpu_types.rs; tests/cpu/shader_layout.rs checks them.
//
// An invocation evaluates one block of BLOCK_POINTS consecutive samples of one segment. The
// block index is the workgroup's y, so every invocation of a workgroup evaluates the same
// samples j and the basis weights are computed once for all of them; the invocation then writes
// its points as whole 16-byte vectors (2D: two points per vec4; 3D: four points in three; 4D:
// one): scalar f32 stores were the limit. A vector that two blocks share is written whole by the
// block holding its first float, completed with the next block's first point, so no float is
// stored twice and none one by one. The chunk's first and last records and partial blocks run
// point by point under the same rule (write_points).

struct Params {
    tension: f32,
    samples: u32,
    alpha: f32,
    // FLAG_TANGENTS: also write dF/du.
    flags: u32,
    // Subtracted from a record's first_point: the window point at index 0 of the points binding.
    point_base: u32,
    // Subtracted from a record's out_offset: the output point at the start of this chunk.
    out_base: u32,
    // Segment records in this chunk.
    chunk_records: u32,
    // Workgroups in x: invocation (z * groups_x + x) * WORKGROUP_SIZE + the local index.
    groups_x: u32,
    // Invocation i runs record record_base + i * record_stride, for i < record_count.
    record_base: u32,
    record_stride: u32,
    record_count: u32,
    // The block of workgroup y = 0.
    block_base: u32,
    // Point by point: 1 where whole blocks run beside this dispatch, so that each 16-byte vector
    // is written by the block holding its first float (see write_points).
    owned: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

// One segment to tessellate (`SegmentRecord` in src/gpu_types.rs).
struct SegmentRecord {
    // Index of the segment's first window point P_{i-1}; it reads four consecutive points.
    first_point: u32,
    // The batch's output index of its first point.
    out_offset: u32,
    // Points the segment emits: S, or S + 1 for the last segment of an open curve.
    count: u32,
}

// Where this chunk's points go in the bound output (owned by the output, not the batch).
struct OutputParams {
    // f32 index in the binding of the chunk's first point's first coordinate.
    float_offset: u32,
    // The same in the tangents binding.
    tangent_float_offset: u32,
    _pad0: u32,
    _pad1: u32,
}

// Components per point (2, 3 or 4), set when the pipeline is created.
override DIMS: u32 = 2u;
// Set when the pipeline is created: every block this dispatch runs is whole (BLOCK_POINTS
// samples, the last segment's end point apart) and in 2D (4D) its points start on 2 (4)
// floats. The general form stores point by point; one shader holding both ran at half speed.
override WHOLE_BLOCKS: bool = true;
// Keep in sync with BLOCK_POINTS in src/gpu_types.rs.
const BLOCK_POINTS: u32 = 16u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> points: array<f32>;
// The chunk's segment records.
@group(0) @binding(2) var<storage, read> records: array<SegmentRecord>;
// The positions (binding 0), the tangents (binding 2) and `store_vector` / `store_float`, which
// write them, come from stores_vec4.wgsl or stores_f32.wgsl.
@group(1) @binding(1) var<uniform> output: OutputParams;

// load_point and load_window come from shared/window_points.wgsl.

// A segment: what its basis weights multiply, its end points, and its record.
struct Segment {
    q: Window,
    p1: vec4<f32>,
    p2: vec4<f32>,
    // The batch's output index of its sample 0, and its number of samples.
    out_start: u32,
    count: u32,
}

// The per-segment step: the window and, for non-uniform knots, its tangents.
fn load_segment(record: u32) -> Segment {
    let r = records[record];
    let w = load_window(r.first_point - params.point_base);
    var t = array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
    if params.alpha != 0.0 {
        t = nonuniform_tangents(w, params.tension, params.alpha);
    }
    return Segment(basis_inputs(w, t, params.alpha), w.p1, w.p2, r.out_offset, r.count);
}

// F (or dF/du) at sample j of segment s: sample_point (sample_tangent) with the segment's part
// made once.
fn sample(s: Segment, j: u32, tangent: bool) -> vec4<f32> {
    if tangent {
        return sample_tangent_from(s.q, j, params.samples, params.tension, params.alpha);
    }
    return sample_point_from(s.q, s.p1, s.p2, j, params.samples, params.tension, params.alpha);
}

// Floats delta..delta + 3 of the eight floats (a, b).
fn shifted(a: vec4<f32>, b: vec4<f32>, delta: u32) -> vec4<f32> {
    let one = vec4<f32>(a.yzw, b.x);
    let two = vec4<f32>(a.zw, b.xy);
    let three = vec4<f32>(a.w, b.xyz);
    return select(select(select(a, one, delta == 1u), two, delta == 2u), three, delta == 3u);
}

// The first point after block j0 of segment s (record `record`): the segment's next sample, or
// after its last block the next record's sample 0 (the chunk's last record has none).
fn next_point(s: Segment, record: u32, j0: u32, segment_last: bool, tangent: bool) -> vec4<f32> {
    if !segment_last {
        return sample(s, j0 + BLOCK_POINTS, tangent);
    }
    let next = min(record + 1u, params.chunk_records - 1u);
    if tangent {
        return sample(load_segment(next), 0u, true);
    }
    return load_point(records[next].first_point - params.point_base + 1u);
}

// Writes samples j0 .. j0 + n of segment s from binding float f0 on, point by point. Beside whole
// blocks (params.owned) it follows their rule: a 16-byte vector is the block's that holds its
// first float, so the block leaves the floats before its first vector boundary to the block
// before (unless it starts the chunk) and completes its last vector with the next block's first
// point (unless it ends the chunk).
fn write_points(s: Segment, record: u32, j0: u32, n: u32, f0: u32, segment_last: bool, tangent: bool) {
    let end = f0 + n * DIMS;
    var start = f0;
    var stop = end;
    if params.owned != 0u {
        if record != 0u || j0 != 0u {
            start = (f0 + 3u) & ~3u;
        }
        if record + 1u < params.chunk_records || !segment_last {
            stop = (end + 3u) & ~3u;
        }
    }
    for (var m = 0u; m < n; m++) {
        let p = sample(s, j0 + m, tangent);
        for (var i = 0u; i < DIMS; i++) {
            let f = f0 + m * DIMS + i;
            if f >= start {
                store_float(f, p[i], tangent);
            }
        }
    }
    if stop > end {
        let q = next_point(s, record, j0, segment_last, tangent);
        for (var i = 0u; i < stop - end; i++) {
            store_float(end + i, q[i], tangent);
        }
    }
}

// Writes the whole block of samples j0 .. j0 + n (n = BLOCK_POINTS, or one more for an open
// curve's end point) of segment s from binding float f0 on, as whole vectors: those whose first
// float is the block's, the last completed with the next block's first point. (The floats before
// the block's first vector boundary are in the block before's last vector.)
fn write_block(s: Segment, record: u32, j0: u32, n: u32, f0: u32, segment_last: bool, tangent: bool) {
    let delta = (4u - (f0 & 3u)) & 3u;
    let v0 = (f0 + delta) >> 2u;
    let p0 = sample(s, j0, tangent);
    let p16 = sample(s, j0 + 16u, tangent);
    let next = select(p16, next_point(s, record, j0, segment_last, tangent), segment_last);
    // The point after the block's first 16: its own end point, or the next block's first.
    let after = select(next, p16, n > BLOCK_POINTS);
    if DIMS == 2u {
        // Vectors of (P_2t, P_2t+1), or past a 2-float head of (P_2t+1, P_2t+2).
        let odd = delta != 0u;
        var previous = p0;
        for (var t = 0u; t < 7u; t++) {
            let a = sample(s, j0 + 2u * t + 1u, tangent);
            let b = sample(s, j0 + 2u * t + 2u, tangent);
            store_vector(v0 + t, select(vec4<f32>(previous.xy, a.xy), vec4<f32>(a.xy, b.xy), odd), tangent);
            previous = b;
        }
        let p15 = sample(s, j0 + 15u, tangent);
        store_vector(v0 + 7u, select(vec4<f32>(previous.xy, p15.xy), vec4<f32>(p15.xy, after.xy), odd), tangent);
        // An open curve's end point after whole pairs.
        if n > BLOCK_POINTS && !odd {
            store_vector(v0 + 8u, vec4<f32>(p16.xy, next.xy), tangent);
        }
    } else if DIMS == 3u {
        // Groups of four points, twelve floats: three vectors, shifted past the head.
        var q0 = p0;
        for (var g = 0u; g < 4u; g++) {
            let base = j0 + 4u * g;
            let q1 = sample(s, base + 1u, tangent);
            let q2 = sample(s, base + 2u, tangent);
            let q3 = sample(s, base + 3u, tangent);
            var q4 = after;
            if g < 3u {
                q4 = sample(s, base + 4u, tangent);
            }
            let f = array<vec4<f32>, 4>(
                vec4<f32>(q0.xyz, q1.x),
                vec4<f32>(q1.yz, q2.xy),
                vec4<f32>(q2.z, q3.xyz),
                vec4<f32>(q4.xyz, 0.0),
            );
            store_vector(v0 + 3u * g, shifted(f[0], f[1], delta), tangent);
            store_vector(v0 + 3u * g + 1u, shifted(f[1], f[2], delta), tangent);
            store_vector(v0 + 3u * g + 2u, shifted(f[2], f[3], delta), tangent);
            q0 = q4;
        }
        // An open curve's end point, where a vector starts in it.
        if n > BLOCK_POINTS && delta < 3u {
            let tail = shifted(vec4<f32>(p16.xyz, next.x), vec4<f32>(next.yz, 0.0, 0.0), delta);
            store_vector(v0 + 12u, tail, tangent);
        }
    } else {
        store_vector(v0, p0, tangent);
        for (var m = 1u; m < 16u; m++) {
            store_vector(v0 + m, sample(s, j0 + m, tangent), tangent);
        }
        if n > BLOCK_POINTS {
            store_vector(v0 + 16u, p16, tangent);
        }
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn tessellate(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let index = dispatch_index(group.x, group.z, params.groups_x, local);
    if index >= params.record_count {
        return;
    }
    let record = params.record_base + index * params.record_stride;
    let s = load_segment(record);
    // The same in the whole workgroup: the block of samples.
    let j0 = (params.block_base + group.y) * BLOCK_POINTS;
    // A segment's last block runs to its end (S + 1 samples on an open curve's last segment).
    let segment_last = j0 + BLOCK_POINTS >= params.samples;
    let n = select(BLOCK_POINTS, s.count - j0, segment_last);
    let first = (s.out_start - params.out_base + j0) * DIMS;
    let tangents = (params.flags & FLAG_TANGENTS) != 0u;
    if WHOLE_BLOCKS {
        write_block(s, record, j0, n, output.float_offset + first, segment_last, false);
        if tangents {
            write_block(s, record, j0, n, output.tangent_float_offset + first, segment_last, true);
        }
    } else {
        write_points(s, record, j0, n, output.float_offset + first, segment_last, false);
        if tangents {
            write_points(s, record, j0, n, output.tangent_float_offset + first, segment_last, true);
        }
    }
}
