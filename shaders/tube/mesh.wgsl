// #import shared/cardinal
// #import shared/dispatch
// #import shared/mesh_draw

// Entry points: the tube mesh on the GPU (src/gpu/tube/mesh.rs).
// Every pass is recorded into one compute pass with nothing read back:
//
// 1. clear_status: the degenerate-curve words of the status;
// 2. sample_segments (a segment per invocation): centre-line positions and unit tangents (zero
//    where dF/du vanishes), each segment's first and last non-zero tangent;
// 3. find_tangents, tangents_before, tangents_after (a curve per invocation, over its segments
//    in blocks): the non-zero tangents before and after each segment (wrapping round closed
//    curves); curves with no direction reported;
// 4. fix_tangents (a segment per invocation): a zero tangent takes the bisector of the nearest
//    non-zero ones, as `unit_tangents` in src/tube/mesh.rs;
// 5. segment_frames (a segment per invocation): double-reflection frames from
//    perpendicular(t) at the segment's first sample, the angle by which the frame carried to the
//    next segment's first sample is off that sample's perpendicular, chord lengths;
// 6. curve_frames (a curve per invocation, over its segments in blocks): the prefix sums of those angles
//    and lengths (each segment's starting rotation and arc length), a closed curve's seam angle;
// 7. finish_tube: the whole curves that fit the capacities (and come before the first
//    degenerate one), the status and DrawIndexedIndirectArgs;
// 8. write_rings (a sample per invocation): its ring of N + 1 vertices and the quads to the next;
// 9. write_ends (a curve and job per invocation): a closed curve's seam ring (ring 0 copied),
//    an open curve's flat caps or round caps' latitude rings and poles.
//
// Frames in parallel: a double-reflection step is an orientation-preserving orthogonal map M
// with M t0 = t1, so a frame turned by theta about t0 comes out turned by theta about t1. Each
// segment therefore runs its own frames from perpendicular(t) and is turned by the sum of the
// earlier segments' angles. Vertex order and counts are the CPU mesh's (src/tube/mesh.rs).
// Structs are kept in sync with src/gpu/tube/mesh.rs.

struct TubeParams {
    radius: f32,
    // N, the vertices of a ring before the seam's repeat.
    radial: u32,
    // Latitude rings of a round cap, pole included: max(ceil(N / 4), 1).
    latitudes: u32,
    // 0 none, 1 flat, 2 round.
    caps: u32,
    // 0 arc length, 1 segment + u.
    along: u32,
    segments: u32,
    curves: u32,
    tension: f32,
    alpha: f32,
    // Where the tables start in `inputs` (in vec4 units).
    segment_table: u32,
    curve_table: u32,
    around_table: u32,
    // Where the per-segment and per-curve words start in `work`, and the status word.
    segment_work: u32,
    curve_work: u32,
    status_work: u32,
    vertex_capacity: u32,
    index_capacity: u32,
    // Centre-line samples of the batch.
    samples: u32,
    // Blocks of CURVE_BLOCK segments of the longest curve (at least 1).
    blocks: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> params: TubeParams;
// Window points (xyzw as f32 bits), then the segment records (two vec4 each), the curve records
// (two vec4 each, one more for the totals) and the ring table (cos, sin of 2 pi j / N).
@group(0) @binding(1) var<storage, read> inputs: array<vec4<u32>>;
// Three vec4 per sample: (position, segment + u), (unit tangent, segment index), (frame, arc
// from the segment's first sample); six per segment, CURVE_WORDS per curve, then the status
// copy and the block walked.
@group(0) @binding(2) var<storage, read_write> work: array<vec4<u32>>;
// A vertex as two vec4: (position, normal.x), (normal.yz, texcoord).
@group(0) @binding(3) var<storage, read_write> vertices: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> indices: array<u32>;
// [0, 5) DrawIndexedIndirectArgs, [8, 16) the status (STATUS_* in shared/mesh_draw.wgsl).
@group(0) @binding(5) var<storage, read_write> draw: array<atomic<u32>>;

const NONE: u32 = 0xffffffffu;
// The host records' flags (src/gpu/tube/mesh.rs): a curve's CURVE_CLOSED (1, which write_rings
// adds to count the seam ring) and CURVE_DEGENERATE, a segment's SEGMENT_LAST_OPEN.
const CURVE_CLOSED: u32 = 1u;
const SEGMENT_LAST_OPEN: u32 = 2u;
const CURVE_DEGENERATE: u32 = 4u;

// The invocation's item: x then z (a dispatch of more than 65535 workgroups).
fn item(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.z * groups.x * WORKGROUP_SIZE + id.x;
}

// Host records.
struct SegmentRecord {
    first_point: u32,
    curve: u32,
    first_sample: u32,
    // Samples written: n_i, plus the end point for an open curve's last segment.
    count: u32,
    // n_i, the u denominator.
    samples: u32,
    in_curve: u32,
    flags: u32,
}

fn segment_record(s: u32) -> SegmentRecord {
    let w = record_words(params.segment_table, s);
    return SegmentRecord(w[0].x, w[0].y, w[0].z, w[0].w, w[1].x, w[1].y, w[1].z);
}

// Record i of a table of two vec4 a record.
fn record_words(table: u32, i: u32) -> array<vec4<u32>, 2> {
    return array<vec4<u32>, 2>(inputs[table + 2u * i], inputs[table + 2u * i + 1u]);
}

struct CurveRecord {
    first_segment: u32,
    segments: u32,
    first_sample: u32,
    samples: u32,
    vertex_base: u32,
    index_base: u32,
    flags: u32,
}

fn curve_record(c: u32) -> CurveRecord {
    let w = record_words(params.curve_table, c);
    return CurveRecord(w[0].x, w[0].y, w[0].z, w[0].w, w[1].x, w[1].y, w[1].z);
}

fn load_point(i: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(inputs[i]);
}

// Work words as floats.
fn load_work(i: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(work[i]);
}
fn store_work(i: u32, v: vec4<f32>) {
    work[i] = bitcast<vec4<u32>>(v);
}
fn sample_position(i: u32) -> vec3<f32> {
    return load_work(3u * i).xyz;
}
fn sample_tangent_unit(i: u32) -> vec3<f32> {
    return load_work(3u * i + 1u).xyz;
}
fn segment_word(s: u32, k: u32) -> u32 {
    return params.segment_work + 6u * s + k;
}

fn is_zero(v: vec3<f32>) -> bool {
    return all(v == vec3<f32>(0.0));
}

// v / |v|, scaled by its largest component first so that tiny tangents do not underflow; zero
// for a zero vector.
fn unit(v: vec3<f32>) -> vec3<f32> {
    let m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if m == 0.0 {
        return vec3<f32>(0.0);
    }
    let w = v / m;
    return w / sqrt(dot(w, w));
}

// `perpendicular` of src/tube/frames.rs: t crossed with the axis it is least aligned with.
fn perpendicular(t: vec3<f32>) -> vec3<f32> {
    let a = abs(t);
    var axis = vec3<f32>(0.0, 0.0, 1.0);
    if a.x <= a.y && a.x <= a.z {
        axis = vec3<f32>(1.0, 0.0, 0.0);
    } else if a.y <= a.z {
        axis = vec3<f32>(0.0, 1.0, 0.0);
    }
    return unit(cross(t, axis));
}

// `step` of src/tube/frames.rs: one double reflection, re-orthogonalized.
fn rmf_step(x0: vec3<f32>, t0: vec3<f32>, r0: vec3<f32>, x1: vec3<f32>, t1: vec3<f32>) -> vec3<f32> {
    // The reflections do not depend on the chord's length: scaled to its largest component so
    // that dot(v1, v1) neither overflows (coordinates up to 1e30) nor underflows in f32.
    let d = x1 - x0;
    let m = max(max(abs(d.x), abs(d.y)), abs(d.z));
    var v1 = vec3<f32>(0.0);
    if m > 0.0 {
        v1 = d / m;
    }
    let c1 = dot(v1, v1);
    // Always two reflections (a rotation), as frames.rs `step`: coincident samples reflect in
    // the plane normal to t0.
    var r_l = r0;
    var t_l = -t0;
    if c1 > 0.0 {
        r_l = r0 - v1 * (2.0 / c1 * dot(v1, r0));
        t_l = t0 - v1 * (2.0 / c1 * dot(v1, t0));
    }
    var v2 = t1 - t_l;
    var c2 = dot(v2, v2);
    if c2 == 0.0 {
        v2 = v1 - t1 * dot(v1, t1);
        c2 = dot(v2, v2);
        if c2 == 0.0 {
            v2 = perpendicular(t1);
            c2 = 1.0;
        }
    }
    let r1 = r_l - v2 * (2.0 / c2 * dot(v2, r_l));
    let r = unit(r1 - t1 * dot(r1, t1));
    if is_zero(r) {
        return perpendicular(t1);
    }
    return r;
}

// |v| without overflow or underflow in f32 (coordinates up to 1e30).
fn safe_length(v: vec3<f32>) -> f32 {
    let m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if m == 0.0 {
        return 0.0;
    }
    return m * length(v / m);
}

// Rotations about a tangent are unit complex numbers (cos, sin): summed as products, they keep
// their rounding at f32's epsilon a step where an angle summed over thousands of segments grows
// and loses bits.

// r (perpendicular to t) turned by z = (cos, sin) about t.
fn rotate(r: vec3<f32>, t: vec3<f32>, z: vec2<f32>) -> vec3<f32> {
    return r * z.x + cross(t, r) * z.y;
}

// The rotation about t from a to b (both unit and perpendicular to t).
fn rotation_about(a: vec3<f32>, b: vec3<f32>, t: vec3<f32>) -> vec2<f32> {
    let z = vec2<f32>(dot(a, b), dot(t, cross(a, b)));
    return z / length(z);
}

// The product of two rotations, renormalized.
fn compose(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let z = vec2<f32>(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
    return z / length(z);
}

@compute @workgroup_size(1)
fn clear_status() {
    atomicStore(&draw[STATUS_FIRST_DEGENERATE], NONE);
    atomicStore(&draw[STATUS_DEGENERATE], 0u);
}

// Pass 2. Segment words 0 and 1: (first non-zero tangent, its sample or NONE), (last non-zero
// tangent, its sample); word 5.x: whether every sample is at the segment's first position.
@compute @workgroup_size(64)
fn sample_segments(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let s = item(id, groups);
    if s >= params.segments {
        return;
    }
    let g = segment_record(s);
    let k = params.tension;
    let alpha = params.alpha;
    let w = Window(load_point(g.first_point), load_point(g.first_point + 1u), load_point(g.first_point + 2u),
        load_point(g.first_point + 3u));
    var t = array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
    if alpha != 0.0 {
        t = nonuniform_tangents(w, k, alpha);
    }
    let q = basis_inputs(w, t, alpha);
    var first = vec4<f32>(0.0, 0.0, 0.0, bitcast<f32>(NONE));
    var last = first;
    var same = 1u;
    let origin = w.p1.xyz;
    for (var j = 0u; j < g.count; j++) {
        let i = g.first_sample + j;
        let p = sample_point_from(q, w.p1, w.p2, j, g.samples, k, alpha).xyz;
        let d = unit(sample_tangent_from(q, j, g.samples, k, alpha).xyz);
        let param = f32(g.in_curve) + sample_u(j, g.samples);
        store_work(3u * i, vec4<f32>(p, param));
        work[3u * i + 1u] = vec4<u32>(bitcast<vec3<u32>>(d), s);
        if any(p != origin) {
            same = 0u;
        }
        if !is_zero(d) {
            last = vec4<f32>(d, bitcast<f32>(i));
            if bitcast<u32>(first.w) == NONE {
                first = last;
            }
        }
    }
    store_work(segment_word(s, 0u), first);
    store_work(segment_word(s, 1u), last);
    work[segment_word(s, 5u)] = vec4<u32>(same, 0u, 0u, 0u);
}

fn has_tangent(v: vec4<f32>) -> bool {
    return bitcast<u32>(v.w) != NONE;
}

// Passes 3 and 6 walk a curve's segments in order, in blocks of CURVE_BLOCK segments (one
// dispatch a block, every curve's block `block` at once: lavapipe ends an invocation after 65535
// loop iterations), carrying their state between blocks in the curve's words:
//   0: first non-zero tangent (w: its sample or NONE), 1: the last one, 2: the tangent carried
//   (w: 1 when there is one), 3: (the rotation so far as (cos, sin), whether every sample so
//   far is at the first sample, whether the curve is degenerate), 4: (phi, length; the length
//   so far while walking).
// The block walked is the work word `status_work + 1`, stepped by block_* between dispatches.
const CURVE_BLOCK: u32 = 4096u;
const CURVE_WORDS: u32 = 5u;

fn curve_word(c: u32, k: u32) -> u32 {
    return params.curve_work + CURVE_WORDS * c + k;
}

fn block() -> u32 {
    return work[params.status_work + 1u].x;
}

fn set_block(b: u32) {
    work[params.status_work + 1u] = vec4<u32>(b, 0u, 0u, 0u);
}

@compute @workgroup_size(1)
fn block_reset_forward() {
    set_block(0u);
}
@compute @workgroup_size(1)
fn block_reset_backward() {
    set_block(params.blocks - 1u);
}
@compute @workgroup_size(1)
fn block_forward() {
    set_block(block() + 1u);
}
@compute @workgroup_size(1)
fn block_backward() {
    set_block(block() - 1u);
}

// The segments of curve c's block b (empty past its last block).
fn block_segments(curve: CurveRecord, b: u32) -> vec2<u32> {
    let end = curve.first_segment + curve.segments;
    let first = min(curve.first_segment + b * CURVE_BLOCK, end);
    return vec2<u32>(first, min(first + CURVE_BLOCK, end));
}

fn last_block(curve: CurveRecord) -> u32 {
    return max((curve.segments + CURVE_BLOCK - 1u) / CURVE_BLOCK, 1u) - 1u;
}

fn is_degenerate(c: u32) -> bool {
    return work[curve_word(c, 3u)].w != 0u;
}

// Pass 3a, forward: the curve's first and last non-zero tangents, and whether all its samples
// coincide.
@compute @workgroup_size(64)
fn find_tangents(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let c = item(id, groups);
    if c >= params.curves {
        return;
    }
    let curve = curve_record(c);
    let b = block();
    if b == 0u {
        let none = vec4<f32>(0.0, 0.0, 0.0, bitcast<f32>(NONE));
        store_work(curve_word(c, 0u), none);
        store_work(curve_word(c, 1u), none);
        work[curve_word(c, 3u)] = vec4<u32>(0u, 0u, 1u, 0u);
    }
    var first_known = load_work(curve_word(c, 0u));
    var last_known = load_work(curve_word(c, 1u));
    var same = work[curve_word(c, 3u)].z == 1u;
    let origin = sample_position(curve.first_sample);
    let range = block_segments(curve, b);
    for (var s = range.x; s < range.y; s++) {
        let g = segment_record(s);
        same = same && work[segment_word(s, 5u)].x == 1u && all(sample_position(g.first_sample) == origin);
        if !has_tangent(first_known) && has_tangent(load_work(segment_word(s, 0u))) {
            first_known = load_work(segment_word(s, 0u));
        }
        if has_tangent(load_work(segment_word(s, 1u))) {
            last_known = load_work(segment_word(s, 1u));
        }
    }
    store_work(curve_word(c, 0u), first_known);
    store_work(curve_word(c, 1u), last_known);
    work[curve_word(c, 3u)] = vec4<u32>(0u, 0u, select(0u, 1u, same), 0u);
}

// One block of carrying the nearest non-zero tangent along curve c: forward, each segment's
// word 2 gets the last one before it (from segment words 1); backward, word 3 the first after
// it (from words 0). The walk starts (its first block) from the curve's other end's tangent
// when it is closed (curve word 1 forward, 0 backward), from none when open.
fn carry_tangents(c: u32, curve: CurveRecord, b: u32, backward: bool) {
    let start = select(0u, last_block(curve), backward);
    if b == start {
        var carried = vec4<f32>(0.0);
        if (curve.flags & CURVE_CLOSED) != 0u {
            carried = vec4<f32>(load_work(curve_word(c, select(1u, 0u, backward))).xyz, 1.0);
        }
        store_work(curve_word(c, 2u), carried);
    }
    var carried = load_work(curve_word(c, 2u));
    let range = block_segments(curve, b);
    for (var k = 0u; k < range.y - range.x; k++) {
        let s = select(range.x + k, range.y - 1u - k, backward);
        store_work(segment_word(s, select(2u, 3u, backward)), carried);
        let known = load_work(segment_word(s, select(1u, 0u, backward)));
        if has_tangent(known) {
            carried = vec4<f32>(known.xyz, 1.0);
        }
    }
    store_work(curve_word(c, 2u), carried);
}

// Pass 3b, forward: segment words 2. A curve whose samples all coincide or whose tangents all
// vanish is degenerate: reported (first block), and left.
@compute @workgroup_size(64)
fn tangents_before(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let c = item(id, groups);
    if c >= params.curves {
        return;
    }
    let curve = curve_record(c);
    let b = block();
    if b == 0u {
        let words = work[curve_word(c, 3u)];
        let degenerate = (curve.flags & CURVE_DEGENERATE) != 0u || curve.segments == 0u || words.z == 1u
            || !has_tangent(load_work(curve_word(c, 0u)));
        if degenerate {
            atomicMin(&draw[STATUS_FIRST_DEGENERATE], c);
            atomicAdd(&draw[STATUS_DEGENERATE], 1u);
            work[curve_word(c, 3u)] = vec4<u32>(0u, 0u, words.z, 1u);
        }
    }
    if !is_degenerate(c) {
        carry_tangents(c, curve, b, false);
    }
}

// Pass 3c, backward: segment words 3.
@compute @workgroup_size(64)
fn tangents_after(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let c = item(id, groups);
    if c >= params.curves || is_degenerate(c) {
        return;
    }
    let curve = curve_record(c);
    let b = block();
    if b <= last_block(curve) {
        carry_tangents(c, curve, b, true);
    }
}

// Pass 4: zero tangents of a segment take the bisector of the nearest non-zero ones, or the
// one that exists (`unit_tangents` of src/tube/mesh.rs). The frame words serve as scratch for
// the tangent after each sample.
@compute @workgroup_size(64)
fn fix_tangents(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let s = item(id, groups);
    if s >= params.segments {
        return;
    }
    let g = segment_record(s);
    if g.count == 0u {
        return;
    }
    // Most segments have no zero tangent: one look, then nothing to do.
    var any_zero = false;
    for (var j = 0u; j < g.count; j++) {
        any_zero = any_zero || is_zero(sample_tangent_unit(g.first_sample + j));
    }
    if !any_zero {
        return;
    }
    var carried = load_work(segment_word(s, 3u));
    for (var j = g.count; j > 0u; j--) {
        let i = g.first_sample + j - 1u;
        let t = sample_tangent_unit(i);
        if is_zero(t) {
            store_work(3u * i + 2u, carried);
        } else {
            carried = vec4<f32>(t, 1.0);
        }
    }
    carried = load_work(segment_word(s, 2u));
    for (var j = 0u; j < g.count; j++) {
        let i = g.first_sample + j;
        let t = sample_tangent_unit(i);
        if !is_zero(t) {
            carried = vec4<f32>(t, 1.0);
            continue;
        }
        let after = load_work(3u * i + 2u);
        var fixed = vec3<f32>(0.0);
        if carried.w == 1.0 && after.w == 1.0 {
            fixed = unit(after.xyz + carried.xyz);
            if is_zero(fixed) {
                fixed = carried.xyz;
            }
        } else if carried.w == 1.0 {
            fixed = carried.xyz;
        } else {
            fixed = after.xyz;
        }
        work[3u * i + 1u] = vec4<u32>(bitcast<vec3<u32>>(fixed), s);
    }
}

// The first sample of the segment after s along its curve (a closed curve's last goes round).
fn next_first_sample(g: SegmentRecord) -> u32 {
    let curve = curve_record(g.curve);
    if g.in_curve + 1u < curve.segments {
        return g.first_sample + g.count;
    }
    return curve.first_sample;
}

// Pass 5. Sample words 2: (frame from perpendicular(t) at the segment's first sample, arc from
// it); segment word 4: (the rotation to carry into the next segment, chord length to it, -).
@compute @workgroup_size(64)
fn segment_frames(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let s = item(id, groups);
    if s >= params.segments {
        return;
    }
    let g = segment_record(s);
    if g.count == 0u {
        return;
    }
    var x = sample_position(g.first_sample);
    var t = sample_tangent_unit(g.first_sample);
    var r = perpendicular(t);
    var arc = 0.0;
    store_work(3u * g.first_sample + 2u, vec4<f32>(r, 0.0));
    for (var j = 1u; j < g.count; j++) {
        let i = g.first_sample + j;
        let x1 = sample_position(i);
        let t1 = sample_tangent_unit(i);
        r = rmf_step(x, t, r, x1, t1);
        arc += safe_length(x1 - x);
        store_work(3u * i + 2u, vec4<f32>(r, arc));
        x = x1;
        t = t1;
    }
    var delta = vec2<f32>(1.0, 0.0);
    if (g.flags & SEGMENT_LAST_OPEN) == 0u {
        let n = next_first_sample(g);
        let x1 = sample_position(n);
        let t1 = sample_tangent_unit(n);
        let carried = rmf_step(x, t, r, x1, t1);
        delta = rotation_about(perpendicular(t1), carried, t1);
        arc += safe_length(x1 - x);
    }
    store_work(segment_word(s, 4u), vec4<f32>(delta, arc, 0.0));
}

// Pass 6, forward. Segment word 4 becomes (the rotation at its start, the arc length at its
// start, -); curve word 4: (the seam angle phi spread along a closed curve, its length), the
// running rotation in curve word 3's xy and the arc length in word 4's y while walking.
@compute @workgroup_size(64)
fn curve_frames(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let c = item(id, groups);
    if c >= params.curves || is_degenerate(c) {
        return;
    }
    let curve = curve_record(c);
    let b = block();
    if b > last_block(curve) {
        return;
    }
    var z = vec2<f32>(1.0, 0.0);
    var arc = 0.0;
    if b > 0u {
        z = load_work(curve_word(c, 3u)).xy;
        arc = load_work(curve_word(c, 4u)).y;
    }
    let range = block_segments(curve, b);
    for (var s = range.x; s < range.y; s++) {
        let w = load_work(segment_word(s, 4u));
        store_work(segment_word(s, 4u), vec4<f32>(z, arc, 0.0));
        z = compose(z, w.xy);
        arc += w.z;
    }
    let words = work[curve_word(c, 3u)];
    work[curve_word(c, 3u)] = vec4<u32>(bitcast<vec2<u32>>(z), words.zw);
    // Carried round a closed curve the frame is z off its first; phi turns it back, in
    // (-pi, pi] as the CPU's atan2 gives it.
    store_work(curve_word(c, 4u), vec4<f32>(atan2(-z.y, z.x), arc, 0.0, 0.0));
}

// Pass 7, one invocation.
@compute @workgroup_size(1)
fn finish_tube() {
    // The most whole curves within both capacities: curve records' bases rise with c.
    var lo = 0u;
    var hi = params.curves;
    while lo < hi {
        let mid = hi - (hi - lo) / 2u;
        let m = curve_record(mid);
        if m.vertex_base <= params.vertex_capacity && m.index_base <= params.index_capacity {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    let drawn = min(lo, atomicLoad(&draw[STATUS_FIRST_DEGENERATE]));
    let totals = curve_record(params.curves);
    let ends = curve_record(drawn);
    atomicStore(&draw[0], ends.index_base);
    atomicStore(&draw[1], 1u);
    atomicStore(&draw[2], 0u);
    atomicStore(&draw[3], 0u);
    atomicStore(&draw[4], 0u);
    atomicStore(&draw[STATUS_VERTICES_NEEDED], totals.vertex_base);
    atomicStore(&draw[STATUS_INDICES_NEEDED], totals.index_base);
    atomicStore(&draw[STATUS_VERTICES_DRAWN], ends.vertex_base);
    atomicStore(&draw[STATUS_INDICES_DRAWN], ends.index_base);
    atomicStore(&draw[STATUS_CURVES_DRAWN], drawn);
    work[params.status_work] = vec4<u32>(drawn, 0u, 0u, 0u);
}

// A sample's frame: position, unit tangent, reference vector, texture coordinate along.
struct Frame {
    x: vec3<f32>,
    t: vec3<f32>,
    r: vec3<f32>,
    v: f32,
}

fn frame_at(i: u32, curve: CurveRecord, curve_index: u32) -> Frame {
    let a = load_work(3u * i);
    let b = load_work(3u * i + 1u);
    let local = load_work(3u * i + 2u);
    let s = bitcast<u32>(b.w);
    let segment = load_work(segment_word(s, 4u));
    let arc = segment.z + local.w;
    var z = segment.xy;
    if (curve.flags & CURVE_CLOSED) != 0u {
        let whole = load_work(curve_word(curve_index, 4u));
        if whole.y > 0.0 {
            let spread = whole.x * (arc / whole.y);
            z = compose(z, vec2<f32>(cos(spread), sin(spread)));
        }
    }
    var v = arc;
    if params.along == 1u {
        v = a.w;
    }
    return Frame(a.xyz, b.xyz, rotate(local.xyz, b.xyz, z), v);
}

fn put_vertex(index: u32, p: vec3<f32>, n: vec3<f32>, uv: vec2<f32>) {
    vertices[2u * index] = vec4<f32>(p, n.x);
    vertices[2u * index + 1u] = vec4<f32>(n.yz, uv);
}

fn around(j: u32) -> vec2<f32> {
    return bitcast<vec2<f32>>(inputs[params.around_table + j % params.radial].xy);
}


// A ring of N + 1 vertices from `base`, its normals the tube's turned by phi towards `outward`
// (cos, sin given; 1, 0 on the tube itself); the last repeats the first with around = 1.
fn put_ring(base: u32, f: Frame, cp: f32, sp: f32, outward: vec3<f32>, v: f32) {
    let n = params.radial;
    let side = cross(f.t, f.r);
    for (var j = 0u; j <= n; j++) {
        // j = N repeats j = 0: the same arithmetic, so the same bits.
        let cs = around(j);
        let normal = (f.r * cs.x + side * cs.y) * cp + outward * sp;
        let u = select(f32(j) / f32(n), 1.0, j == n);
        put_vertex(base + j, f.x + normal * params.radius, normal, vec2<f32>(u, v));
    }
}

// Triangles fanning from `hub` to ring `ring` from index `at`: (hub, b, a) at the start cap,
// (hub, a, b) at the end (a disc's centre comes first), or (b, a, hub), (a, b, hub) (a pole last).
fn put_fan(at: u32, hub: u32, ring: u32, at_end: bool, hub_first: bool) {
    for (var j = 0u; j < params.radial; j++) {
        let o = at + 3u * j;
        let a = ring + j;
        let b = ring + j + 1u;
        var tri = vec3<u32>(b, a, hub);
        if at_end {
            tri = vec3<u32>(a, b, hub);
        }
        if hub_first {
            tri = vec3<u32>(hub, tri.x, tri.y);
        }
        indices[o] = tri.x;
        indices[o + 1u] = tri.y;
        indices[o + 2u] = tri.z;
    }
}

// Two triangles per quad between ring a and the next ring b along +t, from index `at`.
fn put_quads(at: u32, a: u32, b: u32) {
    for (var j = 0u; j < params.radial; j++) {
        let o = at + 6u * j;
        indices[o] = a + j;
        indices[o + 1u] = a + j + 1u;
        indices[o + 2u] = b + j;
        indices[o + 3u] = a + j + 1u;
        indices[o + 4u] = b + j + 1u;
        indices[o + 5u] = b + j;
    }
}

fn curves_drawn() -> u32 {
    return work[params.status_work].x;
}

// Pass 8: a sample per invocation.
@compute @workgroup_size(64)
fn write_rings(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = item(id, groups);
    if i >= params.samples {
        return;
    }
    let s = work[3u * i + 1u].w;
    let g = segment_record(s);
    if g.curve >= curves_drawn() {
        return;
    }
    let curve = curve_record(g.curve);
    let ring = params.radial + 1u;
    let rings = curve.samples + (curve.flags & CURVE_CLOSED);
    let k = i - curve.first_sample;
    let base = curve.vertex_base + k * ring;
    let f = frame_at(i, curve, g.curve);
    put_ring(base, f, 1.0, 0.0, vec3<f32>(0.0), f.v);
    if k + 1u < rings {
        put_quads(curve.index_base + k * 6u * params.radial, base, base + ring);
    }
}

// Where an open curve's cap goes: its end sample, the tube's ring there, the cap's first vertex
// and first index (caps of `cap_vertices` and `cap_indices` each, the start cap's first).
struct CapPlace {
    sample: u32,
    ring_start: u32,
    vertex: u32,
    index: u32,
}

fn cap_place(curve: CurveRecord, at_end: bool, cap_vertices: u32, cap_indices: u32) -> CapPlace {
    let ring = params.radial + 1u;
    let last = curve.samples - 1u;
    let place = CapPlace(curve.first_sample, curve.vertex_base, curve.vertex_base + curve.samples * ring,
        curve.index_base + last * 6u * params.radial);
    if !at_end {
        return place;
    }
    return CapPlace(place.sample + last, place.ring_start + last * ring, place.vertex + cap_vertices,
        place.index + cap_indices);
}

// A disc: a centre vertex and the end ring's positions again, the outward tangent as normal.
fn put_flat_cap(curve: CurveRecord, c: u32, at_end: bool) {
    let n = params.radial;
    let place = cap_place(curve, at_end, n + 2u, 3u * n);
    let f = frame_at(place.sample, curve, c);
    let outward = select(-f.t, f.t, at_end);
    put_vertex(place.vertex, f.x, outward, vec2<f32>(0.5, f.v));
    for (var j = 0u; j <= n; j++) {
        let p = vertices[2u * (place.ring_start + j)];
        let q = vertices[2u * (place.ring_start + j) + 1u];
        put_vertex(place.vertex + 1u + j, p.xyz, outward, q.zw);
    }
    put_fan(place.index, place.vertex, place.vertex + 1u, at_end, true);
}

// Latitude ring k (1..m - 1) of a round cap and the quads to the ring before, or its pole
// (k = m) and the triangles to the last latitude ring.
fn put_round_cap(curve: CurveRecord, c: u32, at_end: bool, k: u32) {
    let ring = params.radial + 1u;
    let n = params.radial;
    let m = params.latitudes;
    let place = cap_place(curve, at_end, (m - 1u) * ring + 1u, (m - 1u) * 6u * n + 3u * n);
    let f = frame_at(place.sample, curve, c);
    let outward = select(-f.t, f.t, at_end);
    let phi = (1.5707963267948966 / f32(m)) * f32(k);
    var v = f.v;
    if params.along == 0u {
        v = select(f.v - params.radius * phi, f.v + params.radius * phi, at_end);
    }
    var previous = place.ring_start;
    if k > 1u {
        previous = place.vertex + (k - 2u) * ring;
    }
    let start = place.vertex + (k - 1u) * ring;
    let at = place.index + (k - 1u) * 6u * n;
    if k < m {
        put_ring(start, f, cos(phi), sin(phi), outward, v);
        if at_end {
            put_quads(at, previous, start);
        } else {
            put_quads(at, start, previous);
        }
        return;
    }
    put_vertex(start, f.x + outward * params.radius, outward, vec2<f32>(0.5, v));
    put_fan(at, start, previous, at_end, false);
}

// Pass 9: the dispatch's y is the job.
@compute @workgroup_size(64)
fn write_ends(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = id.x;
    let job = id.y;
    if c >= curves_drawn() {
        return;
    }
    let curve = curve_record(c);
    let ring = params.radial + 1u;
    if (curve.flags & CURVE_CLOSED) != 0u {
        if job != 0u {
            return;
        }
        // The seam: ring 0 again, bit for bit, with the along coordinate of a full turn.
        let seam = curve.vertex_base + curve.samples * ring;
        var v = load_work(curve_word(c, 4u)).y;
        if params.along == 1u {
            v = f32(curve.segments);
        }
        for (var j = 0u; j < ring; j++) {
            let p = vertices[2u * (curve.vertex_base + j)];
            let q = vertices[2u * (curve.vertex_base + j) + 1u];
            vertices[2u * (seam + j)] = p;
            vertices[2u * (seam + j) + 1u] = vec4<f32>(q.xyz, v);
        }
        return;
    }
    if params.caps == 1u && job < 2u {
        put_flat_cap(curve, c, job == 1u);
    } else if params.caps == 2u && job < 2u * params.latitudes {
        let at_end = job >= params.latitudes;
        put_round_cap(curve, c, at_end, job % params.latitudes + 1u);
    }
}
