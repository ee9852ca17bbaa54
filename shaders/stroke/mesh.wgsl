// #import stroke/segment
// #import shared/dispatch
// #import shared/mesh_draw

// Entry points: the stroke mesh on the GPU (src/gpu/stroke/mesh.rs), one Bézier segment per
// invocation, counted, scanned (scan.wgsl) and written with nothing read back.
//
// 1. count_stroke: each segment's vertex and index counts, into offsets[s] and
//    offsets[index_table + s];
// 2. scan.wgsl turns both tables into exclusive offsets (the totals after them);
// 3. write_stroke: each segment writes its block: its ribbon, the join before it, and for its
//    curve's last stroked segment the closing join or both caps;
// 4. finish_stroke: the status and DrawIndexedIndirectArgs over the whole curves that fit.
//
// The walk mirrors `Stroker` in src/stroke/mesh.rs operation for operation (same f32 constants,
// same halving, same order of vertices), so the counts and the vertex order equal the CPU mesh's.
// Structs are kept in sync with src/gpu/stroke/types.rs; Segment is in stroke/segment.wgsl.

struct StrokeParams {
    h: f32,
    wang_scale: f32,
    cos_half_turn: f32,
    round_step: f32,
    join_sine: f32,
    miter_limit: f32,
    // 0 miter, 1 bevel, 2 round; caps 0 butt, 1 square, 2 round.
    join: u32,
    start_cap: u32,
    end_cap: u32,
    segments: u32,
    // Where the index counts start in `offsets` (a multiple of 64, for a 256-byte offset).
    index_table: u32,
    groups_x: u32,
    vertex_capacity: u32,
    index_capacity: u32,
    _pad0: u32,
    _pad1: u32,
}

const MAX_DEPTH: u32 = 14u;
const STACK: u32 = 17u;
const PI: f32 = 3.14159265358979323846;

@group(0) @binding(0) var<uniform> params: StrokeParams;
@group(0) @binding(1) var<storage, read> segments: array<Segment>;
// Vertex counts then offsets at [0, segments]; index ones at index_table + [0, segments].
@group(0) @binding(2) var<storage, read_write> offsets: array<u32>;
// StrokeVertex as three vec2<u32>: (x, y) and (distance, u) as f32 bits, (segment, curve).
@group(0) @binding(3) var<storage, read_write> vertices: array<vec2<u32>>;
@group(0) @binding(4) var<storage, read_write> indices: array<u32>;
// finish_stroke only: [0, 5) DrawIndexedIndirectArgs, [8, 16) the status (shared/mesh_draw.wgsl).
@group(0) @binding(5) var<storage, read_write> draw: array<u32>;

// The emitter: counts in both passes, writes below `v_end` / `i_end` in write_stroke only.
var<private> writing: bool;
var<private> v_cursor: u32;
var<private> i_cursor: u32;
var<private> v_end: u32;
var<private> i_end: u32;
var<private> seg_id: u32;
var<private> curve_id: u32;
// Set when a loop ended before its condition did: lavapipe leaves loops after 65535 iterations
// of an invocation (a segment of some 30 000 vertices) and goes on.
var<private> cut: bool;

fn push_vertex(p: vec2<f32>, distance: f32, u: f32) -> u32 {
    let index = v_cursor;
    if writing && index < v_end {
        // Three 8-byte stores: fewer and wider than six 4-byte ones.
        let o = index * 3u;
        vertices[o] = bitcast<vec2<u32>>(p);
        vertices[o + 1u] = bitcast<vec2<u32>>(vec2<f32>(distance, u));
        vertices[o + 2u] = vec2<u32>(seg_id, curve_id);
    }
    v_cursor = index + 1u;
    return index;
}

fn push_triangle(a: u32, b: u32, c: u32) {
    if writing && i_cursor + 3u <= i_end {
        indices[i_cursor] = a;
        indices[i_cursor + 1u] = b;
        indices[i_cursor + 2u] = c;
    }
    i_cursor = i_cursor + 3u;
}

// glam's dot, length and normalize (v * (1 / |v|)), spelled out to keep the CPU's roundings.
fn dot2(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.x + a.y * b.y;
}
fn perp_dot(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.y - a.y * b.x;
}
fn length2(v: vec2<f32>) -> f32 {
    return sqrt(dot2(v, v));
}
fn normalize2(v: vec2<f32>) -> vec2<f32> {
    return v * (1.0 / length2(v));
}
fn left(d: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(-d.y, d.x);
}

struct Cubic {
    a: vec2<f32>,
    b: vec2<f32>,
    c: vec2<f32>,
    d: vec2<f32>,
    end: vec2<f32>,
    d0: vec2<f32>,
    d1: vec2<f32>,
    d2: vec2<f32>,
    s1: vec2<f32>,
    s2: vec2<f32>,
    e1: vec2<f32>,
    e2: vec2<f32>,
    // The differences d*, s*, e* are kept times 2^k (`unit_exponent`).
    k: i32,
}

// src/stroke/mesh.rs `unit_exponent`: the power of two k that brings a segment's largest
// |difference| to [0.5, 1) where squares of such differences would leave f32's normal range
// (past 2^±40), else 0; scaling by 2^k is exact, so directions and lengths are the unscaled ones
// wherever those stay in range, and the same at every scale.
fn unit_exponent(largest: f32) -> i32 {
    if largest < 1.1754944e-38 || (largest >= 9.094947e-13 && largest <= 1.0995116e12) {
        return 0;
    }
    return -frexp(largest).exp;
}

// |v| of a vector of the cubic's scale, without leaving f32's range in its square.
fn scaled_length(k: Cubic, v: vec2<f32>) -> f32 {
    return ldexp(length2(ldexp(v, vec2<i32>(k.k))), -k.k);
}

fn cubic(s: u32) -> Cubic {
    let g = segments[s];
    let p0 = g.b01.xy;
    let p1 = g.b01.zw;
    let p2 = g.b23.xy;
    let p3 = g.b23.zw;
    let d0 = p1 - p0;
    let d1 = p2 - p1;
    let d2 = p3 - p2;
    let s1 = p2 - p0;
    let s2 = p3 - p0;
    let e1 = p3 - p1;
    let top = max(max(max(abs(d0), abs(d1)), max(abs(d2), abs(s1))), max(max(abs(s2), abs(e1)), abs(d2)));
    let k = unit_exponent(max(top.x, top.y));
    let x = vec2<i32>(k);
    return Cubic(p0, 3.0 * (p1 - p0), 3.0 * (p2 - 2.0 * p1 + p0), p3 - 3.0 * p2 + 3.0 * p1 - p0, p3,
        ldexp(d0, x), ldexp(d1, x), ldexp(d2, x), ldexp(s1, x), ldexp(s2, x), ldexp(e1, x), ldexp(s2, x), k);
}

fn is_point(k: Cubic) -> bool {
    return all(k.s2 == vec2<f32>(0.0)) && all(k.d0 == vec2<f32>(0.0)) && all(k.d2 == vec2<f32>(0.0));
}

fn point_at(k: Cubic, u: f32) -> vec2<f32> {
    if u >= 1.0 {
        return k.end;
    }
    return k.a + u * (k.b + u * (k.c + u * k.d));
}

// The first nonzero of three candidates, normalized (zero when none: only for points).
fn pick(v0: vec2<f32>, v1: vec2<f32>, v2: vec2<f32>) -> vec2<f32> {
    if any(v0 != vec2<f32>(0.0)) {
        return normalize2(v0);
    }
    if any(v1 != vec2<f32>(0.0)) {
        return normalize2(v1);
    }
    if any(v2 != vec2<f32>(0.0)) {
        return normalize2(v2);
    }
    return vec2<f32>(0.0);
}

// `Cubic::direction`: exact at the ends, F' inside, F'' at a cusp.
fn direction(k: Cubic, u: f32) -> vec2<f32> {
    if u <= 0.0 {
        return pick(k.d0, k.s1, k.s2);
    }
    if u >= 1.0 {
        return pick(k.d2, k.e1, k.e2);
    }
    let v = 1.0 - u;
    let velocity = (v * v) * k.d0 + (2.0 * u * v) * k.d1 + (u * u) * k.d2;
    let scale = max(max(dot2(k.d0, k.d0), dot2(k.d1, k.d1)), dot2(k.d2, k.d2));
    if dot2(velocity, velocity) > scale * 1e-12 {
        return normalize2(velocity);
    }
    let second = v * (k.d1 - k.d0) + u * (k.d2 - k.d1);
    if dot2(second, second) > scale * 1e-12 {
        return normalize2(second);
    }
    return pick(k.d0, k.s1, k.s2);
}

fn continues(a: vec2<f32>, b: vec2<f32>) -> bool {
    return dot2(a, b) > 0.0 && abs(perp_dot(a, b)) <= params.join_sine;
}

// A vertex pair across `dir`; returns the left one's index.
fn push_pair(p: vec2<f32>, dir: vec2<f32>, u: f32) -> u32 {
    let offset = left(dir) * params.h;
    let l = push_vertex(p + offset, params.h, u);
    push_vertex(p - offset, -params.h, u);
    return l;
}

fn strip_quad(from_left: u32, to_left: u32) {
    push_triangle(from_left, from_left + 1u, to_left);
    push_triangle(from_left + 1u, to_left + 1u, to_left);
}

fn fan(at: vec2<f32>, start: vec2<f32>, angle: f32, distance: f32, u: f32) {
    let m = u32(max(ceil(abs(angle) / params.round_step), 1.0));
    let step = angle / f32(m);
    let s = sin(step);
    let c = cos(step);
    let base = push_vertex(at, 0.0, u);
    var r = start;
    var k = 0u;
    for (; k <= m; k++) {
        if k == m {
            // glam's Vec2::from_angle(angle).rotate(from).
            let e = vec2<f32>(cos(angle), sin(angle));
            r = vec2<f32>(e.x * start.x - e.y * start.y, e.y * start.x + e.x * start.y);
        }
        push_vertex(at + r * params.h, distance, u);
        r = vec2<f32>(c * r.x - s * r.y, s * r.x + c * r.y);
        if k > 0u {
            push_triangle(base, base + k, base + k + 1u);
        }
    }
    if k != m + 1u {
        cut = true;
    }
}

// The sign of the outer side of a turn from d0 to d1 (a left turn opens on the right; within the
// join sine of a reversal, the left). Mirrors `Stroker::outer`.
fn outer_sign(d0: vec2<f32>, d1: vec2<f32>) -> f32 {
    let s = perp_dot(d0, d1);
    let left_turn = s > 0.0 && !(dot2(d0, d1) < 0.0 && s <= params.join_sine);
    return select(1.0, -1.0, left_turn);
}

fn round_join(at: vec2<f32>, d0: vec2<f32>, d1: vec2<f32>, u: f32) {
    let sign = outer_sign(d0, d1);
    let angle = atan2(abs(perp_dot(d0, d1)), dot2(d0, d1));
    fan(at, sign * left(d0), -sign * angle, sign * params.h, u);
}

fn join(at: vec2<f32>, d0: vec2<f32>, d1: vec2<f32>, u: f32) {
    if params.join == 2u {
        round_join(at, d0, d1, u);
        return;
    }
    let sign = outer_sign(d0, d1);
    let o0 = sign * left(d0);
    let o1 = sign * left(d1);
    let base = push_vertex(at, 0.0, u);
    push_vertex(at + o0 * params.h, sign * params.h, u);
    push_vertex(at + o1 * params.h, sign * params.h, u);
    let cos_phi = dot2(d0, d1);
    let half_cos = sqrt(max(0.5 * (1.0 + cos_phi), 0.0));
    if params.join == 0u && half_cos * params.miter_limit >= 1.0 && half_cos > 0.0 {
        push_vertex(at + (o0 + o1) * (params.h / (1.0 + cos_phi)), sign * params.h, u);
        push_triangle(base, base + 1u, base + 3u);
        push_triangle(base, base + 3u, base + 2u);
    } else {
        push_triangle(base, base + 1u, base + 2u);
    }
}

fn cap(at: vec2<f32>, out: vec2<f32>, kind: u32, u: f32) {
    if kind == 2u {
        fan(at, left(out), -PI, params.h, u);
    } else if kind == 1u {
        let n = left(out) * params.h;
        let e = out * params.h;
        let base = push_vertex(at + n, params.h, u);
        push_vertex(at - n, -params.h, u);
        push_vertex(at + n + e, params.h, u);
        push_vertex(at - n + e, -params.h, u);
        push_triangle(base, base + 1u, base + 2u);
        push_triangle(base + 1u, base + 3u, base + 2u);
    }
}

// The first non-point segment from `begin` to `to` (inclusive), forward or backward, or NONE.
const NONE: u32 = 0xffffffffu;
fn stroked_from(begin: u32, to: u32, forward: bool) -> u32 {
    if (forward && begin > to) || (!forward && begin < to) {
        return NONE;
    }
    var s = begin;
    loop {
        if !is_point(cubic(s)) {
            return s;
        }
        if s == to {
            return NONE;
        }
        s = select(s - 1u, s + 1u, forward);
    }
    // Only a loop left early gets here.
    cut = true;
    return NONE;
}

// One segment's whole block, as `Stroker::add_run` makes it for that segment.
fn stroke_segment(s: u32) {
    let g = segments[s];
    seg_id = s;
    curve_id = g.curve;
    let closed = (g.flags & SEGMENT_CLOSED) != 0u;
    let k = cubic(s);
    if is_point(k) {
        // A curve of points only: a dot of both caps (open curves), made by its first segment.
        if !closed && s == g.first && stroked_from(g.first, g.last, true) == NONE {
            cap(k.a, vec2<f32>(1.0, 0.0), params.start_cap, 0.0);
            cap(k.a, vec2<f32>(-1.0, 0.0), params.end_cap, 0.0);
        }
        return;
    }
    let d0 = direction(k, 0.0);
    var prev = NONE;
    if s > g.first {
        prev = stroked_from(s - 1u, g.first, false);
    }
    var pair_left: u32;
    var pair_dir = d0;
    if prev == NONE {
        pair_left = push_pair(k.a, d0, 0.0);
    } else {
        let pk = cubic(prev);
        let prev_dir = direction(pk, 1.0);
        if continues(prev_dir, d0) {
            // Goes on from the previous segment's last pair, the two vertices before this block.
            pair_left = v_cursor - 2u;
            pair_dir = prev_dir;
        } else {
            join(pk.end, prev_dir, d0, 0.0);
            pair_left = push_pair(k.a, d0, 0.0);
        }
    }

    // `Stroker::segment`: Wang's count, then halving until the tangent turns little per step.
    let second = max(scaled_length(k, 2.0 * k.c), scaled_length(k, 2.0 * k.c + 6.0 * k.d));
    let n = u32(clamp(ceil(sqrt(second * params.wang_scale)), 1.0, 65536.0));
    let step = 1.0 / f32(n);
    var stack_u: array<f32, STACK>;
    var stack_depth: array<u32, STACK>;
    var top = 0u;
    var u = 0.0;
    for (var j = 0u; j < n; j++) {
        var target_u = f32(j + 1u) * step;
        if j + 1u == n {
            target_u = 1.0;
        }
        stack_u[0] = target_u;
        stack_depth[0] = 0u;
        top = 1u;
        while top > 0u {
            top = top - 1u;
            let ub = stack_u[top];
            let depth = stack_depth[top];
            let um = 0.5 * (u + ub);
            let tm = direction(k, um);
            let tb = direction(k, ub);
            let is_smooth = dot2(pair_dir, tm) >= params.cos_half_turn && dot2(tm, tb) >= params.cos_half_turn;
            if is_smooth || depth >= MAX_DEPTH {
                let p = point_at(k, ub);
                if is_smooth {
                    let l = push_pair(p, tb, ub);
                    strip_quad(pair_left, l);
                    pair_left = l;
                    pair_dir = tb;
                } else {
                    // A cusp: a step along the old direction, a round join, a new pair.
                    let l = push_pair(p, pair_dir, ub);
                    strip_quad(pair_left, l);
                    round_join(p, pair_dir, tb, ub);
                    pair_left = push_pair(p, tb, ub);
                    pair_dir = tb;
                }
                u = ub;
            } else {
                stack_u[top] = ub;
                stack_depth[top] = depth + 1u;
                stack_u[top + 1u] = um;
                stack_depth[top + 1u] = depth + 1u;
                top = top + 2u;
            }
        }
    }

    if !(u == 1.0 && top == 0u) {
        cut = true;
    }
    if stroked_from(s + 1u, g.last, true) != NONE {
        return;
    }
    // The curve's last stroked segment: the closing join or the caps.
    let first = stroked_from(g.first, g.last, true);
    let fk = cubic(first);
    let first_dir = direction(fk, 0.0);
    if closed && continues(pair_dir, first_dir) {
        // Seamless: drop the last pair and end the last quad on the first pair.
        v_cursor = v_cursor - 2u;
        if writing && i_cursor <= i_end {
            let first_left = offsets[first];
            let old_left = pair_left;
            for (var i = i_cursor - 6u; i < i_cursor; i++) {
                let index = indices[i];
                if index == old_left {
                    indices[i] = first_left;
                } else if index == old_left + 1u {
                    indices[i] = first_left + 1u;
                }
            }
        }
    } else if closed {
        join(k.end, pair_dir, first_dir, 1.0);
    } else {
        cap(k.end, pair_dir, params.end_cap, 1.0);
        seg_id = first;
        cap(fk.a, -first_dir, params.start_cap, 0.0);
    }
}

fn segment_index(group: vec3<u32>, local: u32) -> u32 {
    return dispatch_index(group.x, group.z, params.groups_x, local);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn count_stroke(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let s = segment_index(group, local);
    if s >= params.segments {
        return;
    }
    writing = false;
    cut = false;
    v_cursor = 0u;
    i_cursor = 0u;
    stroke_segment(s);
    // A walk cut short reads as "needs more than u32 holds" (the scan saturates), so its curve
    // and the ones after it are not drawn and the status says u32::MAX.
    offsets[s] = select(v_cursor, 0xffffffffu, cut);
    offsets[params.index_table + s] = select(i_cursor, 0xffffffffu, cut);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn write_stroke(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let s = segment_index(group, local);
    if s >= params.segments {
        return;
    }
    // Only blocks that fit whole are written: nothing past the capacities.
    v_end = offsets[s + 1u];
    i_end = offsets[params.index_table + s + 1u];
    writing = v_end <= params.vertex_capacity && i_end <= params.index_capacity;
    cut = false;
    v_cursor = offsets[s];
    i_cursor = offsets[params.index_table + s];
    stroke_segment(s);
}

// Whether segments 0..=s fit the output.
fn fits(s: u32) -> bool {
    return offsets[s + 1u] <= params.vertex_capacity && offsets[params.index_table + s + 1u] <= params.index_capacity;
}

@compute @workgroup_size(1)
fn finish_stroke() {
    let n = params.segments;
    // The segments drawn: those of the whole curves that fit (fits is monotone in s).
    var drawn = 0u;
    if n > 0u && fits(0u) {
        var lo = 0u;
        var hi = n - 1u;
        while lo < hi {
            let mid = hi - (hi - lo) / 2u;
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid - 1u;
            }
        }
        let g = segments[lo];
        drawn = select(g.first, lo + 1u, lo == g.last);
    }
    var curves = 0u;
    if drawn > 0u {
        curves = segments[drawn - 1u].curve + 1u;
    }
    let index_count = offsets[params.index_table + drawn];
    draw[0] = index_count;
    draw[1] = 1u;
    draw[2] = 0u;
    draw[3] = 0u;
    draw[4] = 0u;
    draw[STATUS_VERTICES_NEEDED] = offsets[n];
    draw[STATUS_INDICES_NEEDED] = offsets[params.index_table + n];
    draw[STATUS_VERTICES_DRAWN] = offsets[drawn];
    draw[STATUS_INDICES_DRAWN] = index_count;
    draw[STATUS_CURVES_DRAWN] = curves;
    draw[STATUS_FIRST_DEGENERATE] = 0u;
    draw[STATUS_DEGENERATE] = 0u;
    draw[STATUS_UNUSED] = 0u;
}
