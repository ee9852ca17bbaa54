// Entry point: tessellate a chunk of segments. Helpers come from cardinal.wgsl and the output's
// stores from stores_vec4.wgsl or stores_f32.wgsl (prepended). Structs are kept in sync with
// src/gpu_types.rs; tests/shader_layout.rs checks them.
//
// An invocation evaluates one block of BLOCK_POINTS consecutive samples of one segment. The
// block index is the workgroup's y, so every invocation of a workgroup evaluates the same
// samples j and the basis weights are computed once for all of them; the invocation then writes
// its points as whole 16-byte vectors (2D: two points per vec4; 3D: four points in three; 4D:
// one), which is what lets the kernel run near the adapter's store rate: scalar f32 stores were
// the limit. Where a block starts or ends inside a vector (its neighbour's points share it),
// those few floats are stored one by one.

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
    segment_count: u32,
    // Workgroups in x: segment = (z * groups_x + x) * WORKGROUP_SIZE + the local index.
    groups_x: u32,
    // The block of workgroup y = 0 (the whole-block and the general dispatch split the blocks).
    block_base: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

const FLAG_TANGENTS: u32 = 1u;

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
// Keep in sync with WORKGROUP_SIZE and BLOCK_POINTS in src/gpu_types.rs.
const WORKGROUP_SIZE: u32 = 64u;
const BLOCK_POINTS: u32 = 16u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> points: array<f32>;
// The chunk's segment records: first_point, out_offset, count (three u32 each).
@group(0) @binding(2) var<storage, read> records: array<u32>;
// The positions (binding 0), the tangents (binding 2) and `store_vector` / `store_float`, which
// write them, come from stores_vec4.wgsl or stores_f32.wgsl.
@group(1) @binding(1) var<uniform> output: OutputParams;

fn load_point(i: u32) -> vec4<f32> {
    let b = i * DIMS;
    var p = vec4<f32>(points[b], points[b + 1u], 0.0, 0.0);
    if DIMS > 2u {
        p.z = points[b + 2u];
    }
    if DIMS > 3u {
        p.w = points[b + 3u];
    }
    return p;
}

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
    let r = record * 3u;
    let first = records[r] - params.point_base;
    let w = Window(load_point(first), load_point(first + 1u), load_point(first + 2u), load_point(first + 3u));
    var t = array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
    if params.alpha != 0.0 {
        t = nonuniform_tangents(w, params.tension, params.alpha);
    }
    return Segment(basis_inputs(w, t, params.alpha), w.p1, w.p2, records[r + 1u], records[r + 2u]);
}

// F (or dF/du) at sample j of segment s: sample_point (sample_tangent) with the segment's part
// made once.
fn sample(s: Segment, j: u32, tangent: bool) -> vec4<f32> {
    if tangent {
        return sample_tangent_from(s.q, j, params.samples, params.tension, params.alpha);
    }
    return sample_point_from(s.q, s.p1, s.p2, j, params.samples, params.tension, params.alpha);
}

// The floats of vector v that lie in [lo, hi), one by one.
fn store_some(v: u32, value: vec4<f32>, lo: u32, hi: u32, tangent: bool) {
    for (var i = 0u; i < 4u; i++) {
        let f = 4u * v + i;
        if f >= lo && f < hi {
            store_float(f, value[i], tangent);
        }
    }
}

// Floats delta..delta + 3 of the eight floats (a, b).
fn shifted(a: vec4<f32>, b: vec4<f32>, delta: u32) -> vec4<f32> {
    let one = vec4<f32>(a.yzw, b.x);
    let two = vec4<f32>(a.zw, b.xy);
    let three = vec4<f32>(a.w, b.xyz);
    return select(select(select(a, one, delta == 1u), two, delta == 2u), three, delta == 3u);
}

// Writes samples j0 .. j0 + n of segment s from binding float f0 on, point by point.
fn write_points(s: Segment, j0: u32, n: u32, f0: u32, tangent: bool) {
    for (var m = 0u; m < n; m++) {
        let p = sample(s, j0 + m, tangent);
        for (var i = 0u; i < DIMS; i++) {
            store_float(f0 + m * DIMS + i, p[i], tangent);
        }
    }
}

// Writes the whole block of samples j0 .. j0 + n (n = BLOCK_POINTS, or one more for an open
// curve's end point) of segment s from binding float f0 on: the floats before its first whole
// vector (delta of them) one by one, then whole vectors, then the floats after them.
fn write_block(s: Segment, j0: u32, n: u32, f0: u32, tangent: bool) {
    let delta = (4u - (f0 & 3u)) & 3u;
    let v0 = (f0 + delta) >> 2u;
    let end = f0 + n * DIMS;
    let p0 = sample(s, j0, tangent);
    if DIMS == 2u {
        // Vectors of (P_2t, P_2t+1), or past a 2-float head of (P_2t+1, P_2t+2).
        let odd = delta != 0u;
        if odd {
            store_some(v0 - 1u, vec4<f32>(0.0, 0.0, p0.xy), f0, end, tangent);
        }
        var previous = p0;
        for (var t = 0u; t < 7u; t++) {
            let a = sample(s, j0 + 2u * t + 1u, tangent);
            let b = sample(s, j0 + 2u * t + 2u, tangent);
            store_vector(v0 + t, select(vec4<f32>(previous.xy, a.xy), vec4<f32>(a.xy, b.xy), odd), tangent);
            previous = b;
        }
        // Points 14 to 16: vectors 7 and 8, whole where the block fills them.
        let p15 = sample(s, j0 + 15u, tangent);
        let p16 = sample(s, j0 + 16u, tangent);
        let last = select(vec4<f32>(previous.xy, p15.xy), vec4<f32>(p15.xy, p16.xy), odd);
        if 4u * v0 + 32u <= end {
            store_vector(v0 + 7u, last, tangent);
        } else {
            store_some(v0 + 7u, last, f0, end, tangent);
        }
        // An open curve's end point after whole pairs.
        if n > BLOCK_POINTS && !odd {
            store_some(v0 + 8u, vec4<f32>(p16.xy, 0.0, 0.0), f0, end, tangent);
        }
    } else if DIMS == 3u {
        // Groups of four points, twelve floats: three vectors, shifted past the head.
        if delta != 0u {
            store_some(v0 - 1u, shifted(vec4<f32>(), vec4<f32>(p0.xyz, 0.0), delta), f0, end, tangent);
        }
        var q0 = p0;
        for (var g = 0u; g < 4u; g++) {
            let base = j0 + 4u * g;
            let q1 = sample(s, base + 1u, tangent);
            let q2 = sample(s, base + 2u, tangent);
            let q3 = sample(s, base + 3u, tangent);
            let q4 = sample(s, base + 4u, tangent);
            let f = array<vec4<f32>, 4>(
                vec4<f32>(q0.xyz, q1.x),
                vec4<f32>(q1.yz, q2.xy),
                vec4<f32>(q2.z, q3.xyz),
                vec4<f32>(q4.xyz, 0.0),
            );
            store_vector(v0 + 3u * g, shifted(f[0], f[1], delta), tangent);
            store_vector(v0 + 3u * g + 1u, shifted(f[1], f[2], delta), tangent);
            let third = shifted(f[2], f[3], delta);
            if g < 3u || 4u * v0 + 48u <= end {
                store_vector(v0 + 3u * g + 2u, third, tangent);
            } else {
                store_some(v0 + 3u * g + 2u, third, f0, end, tangent);
            }
            q0 = q4;
        }
        // Point 16 (an open curve's end point) past the groups.
        if n > BLOCK_POINTS {
            store_some(v0 + 12u, shifted(vec4<f32>(q0.xyz, 0.0), vec4<f32>(), delta), f0, end, tangent);
        }
    } else {
        store_vector(v0, p0, tangent);
        for (var m = 1u; m < 16u; m++) {
            store_vector(v0 + m, sample(s, j0 + m, tangent), tangent);
        }
        if n > BLOCK_POINTS {
            store_vector(v0 + 16u, sample(s, j0 + 16u, tangent), tangent);
        }
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn tessellate(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let record = (group.z * params.groups_x + group.x) * WORKGROUP_SIZE + local;
    if record >= params.segment_count {
        return;
    }
    let s = load_segment(record);
    // The same in the whole workgroup: the block of samples.
    let j0 = (params.block_base + group.y) * BLOCK_POINTS;
    // A segment's last block runs to its end (S + 1 samples on an open curve's last segment).
    let n = select(BLOCK_POINTS, s.count - j0, j0 + BLOCK_POINTS >= params.samples);
    let first = (s.out_start - params.out_base + j0) * DIMS;
    let tangents = (params.flags & FLAG_TANGENTS) != 0u;
    if WHOLE_BLOCKS {
        write_block(s, j0, n, output.float_offset + first, false);
        if tangents {
            write_block(s, j0, n, output.tangent_float_offset + first, true);
        }
    } else {
        write_points(s, j0, n, output.float_offset + first, false);
        if tangents {
            write_points(s, j0, n, output.tangent_float_offset + first, true);
        }
    }
}
