// Equal arc-length spacing: the two passes of src/gpu/spacing.rs, mirroring src/cpu/spacing.rs
// step for step (its module docs; the same order of arithmetic). cardinal.wgsl is prepended and
// window_points.wgsl appended. Structs are kept in sync with src/gpu/spacing.rs.
//
// `arc_lengths`: one segment per invocation, L_i and its panel count (step 1).
// `spacing_points`: one output point per invocation: its segment by binary search over the
// chunk's records, r = m D - start_i in two-float, u by guarded Newton/bisection (step 4), then
// the point (and tangent) at u.

struct SpacingParams {
    // The 8-point Gauss-Legendre nodes (positive half) and weights, rounded to f32 on the host.
    nodes: vec4<f32>,
    weights: vec4<f32>,
    tension: f32,
    alpha: f32,
    // D.
    spacing: f32,
    // refine_tolerance::<f32>().
    refine: f32,
    // Invocations that run: the chunk's segments (arc_lengths) or output points (spacing_points).
    count: u32,
    // Workgroups in x: invocation (y * groups_x + x) * WORKGROUP_SIZE + the local index.
    groups_x: u32,
    // Subtracted from a record's first_point: the window point at index 0 of `points`.
    point_base: u32,
    // The batch's output index of the chunk's first point.
    out_base: u32,
    // Records in the chunk.
    record_count: u32,
    // FLAG_TANGENTS: also write dF/du.
    flags: u32,
    // Always 0: see `opaque`.
    zero: u32,
    // MAX_PANELS and MAX_STEPS of src/cpu/spacing.rs.
    max_panels: u32,
    max_steps: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

const FLAG_TANGENTS: u32 = 1u;
const WORKGROUP_SIZE: u32 = 64u;
// f32::EPSILON.
const EPSILON: f32 = 0x1p-23f;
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

// x, hidden from the compiler (xor with a uniform 0): the two-float sums below are exact only
// as written, so no compiler may reassociate them, fold (a + b) - a to b, or fuse across this.
fn opaque(x: f32) -> f32 {
    return bitcast<f32>(bitcast<u32>(x) ^ params.zero);
}

// A double-f32 value hi + lo. Mirrors `TwoFloat` in src/cpu/spacing.rs.
struct TwoFloat {
    hi: f32,
    lo: f32,
}

// a + b exactly (Knuth's two-sum). Mirrors `TwoFloat::two_sum`.
fn two_sum(a: f32, b: f32) -> TwoFloat {
    let s = opaque(a + b);
    let bb = opaque(s - a);
    let e = opaque(a - opaque(s - bb)) + opaque(b - bb);
    return TwoFloat(s, e);
}

// a + b when |a| >= |b|, normalized. Mirrors `TwoFloat::quick_two_sum`.
fn quick_two_sum(a: f32, b: f32) -> TwoFloat {
    let s = opaque(a + b);
    return TwoFloat(s, b - opaque(s - a));
}

// x + b. Mirrors `TwoFloat::add_f32`.
fn add_f32(x: TwoFloat, b: f32) -> TwoFloat {
    let s = two_sum(x.hi, b);
    return quick_two_sum(s.hi, opaque(s.lo + x.lo));
}

// x - y. Mirrors `TwoFloat::difference`.
fn difference(x: TwoFloat, y: TwoFloat) -> TwoFloat {
    let s = two_sum(x.hi, -y.hi);
    let t = two_sum(x.lo, -y.lo);
    let u = quick_two_sum(s.hi, opaque(s.lo + t.hi));
    return quick_two_sum(u.hi, opaque(u.lo + t.lo));
}

// m D exactly (m < 2^24): both split in 12-bit halves by masks, so each product has at most 24
// significant bits and is exact (a fused multiply-add gives the same). Mirrors `TwoFloat::mark`.
fn mark(m: u32, d: f32) -> TwoFloat {
    let mh = f32(m & ~0xfffu);
    let ml = f32(m & 0xfffu);
    let dh = bitcast<f32>(bitcast<u32>(d) & ~0xfffu);
    let dl = opaque(d - dh);
    return add_f32(add_f32(two_sum(opaque(mh * dh), opaque(mh * dl)), opaque(ml * dh)), opaque(ml * dl));
}

// |v| over DIMS components, scaled by 2^-64 (2^64) past 2^60 (below 2^-60) so the squares
// neither overflow nor underflow. Mirrors `length` in src/cpu/spacing.rs.
fn scaled_length(v: vec4<f32>) -> f32 {
    var m = 0.0;
    for (var i = 0u; i < DIMS; i++) {
        m = max(m, abs(v[i]));
    }
    var scale = 1.0;
    var back = 1.0;
    if m > 0x1p60f {
        scale = 0x1p-64f;
        back = 0x1p64f;
    } else if m < 0x1p-60f && m > 0.0 {
        scale = 0x1p64f;
        back = 0x1p-64f;
    }
    var squared = 0.0;
    for (var i = 0u; i < DIMS; i++) {
        let c = v[i] * scale;
        squared = squared + c * c;
    }
    return sqrt(squared) * back;
}

// A segment's basis inputs relative to P_i (see `relative_inputs` in src/cpu/spacing.rs: the
// derivative weights of the points sum to 0, so F' is the same over the differences).
fn relative_inputs(q: Window, origin: vec4<f32>) -> Window {
    if params.alpha == 0.0 {
        return Window(q.p0 - origin, q.p1 - origin, q.p2 - origin, q.p3 - origin);
    }
    return Window(q.p0 - origin, q.p1, q.p2 - origin, q.p3);
}

// The segment's tangents (zero, unused, for alpha = 0). Mirrors `segment_step` in src/cpu.rs.
fn tangents_of(w: Window) -> array<vec4<f32>, 2> {
    if params.alpha != 0.0 {
        return nonuniform_tangents(w, params.tension, params.alpha);
    }
    return array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
}

// |F'(u)| from the relative inputs. Mirrors `SegmentArc::speed`.
fn speed(q: Window, u: f32) -> f32 {
    var basis: vec4<f32>;
    if params.alpha == 0.0 {
        basis = cardinal_basis_derivative(u, params.tension);
    } else {
        basis = hermite_basis_derivative(u);
    }
    return scaled_length(weighted(q.p0, q.p1, q.p2, q.p3, basis));
}

// GL8 over [a, b]. Mirrors `SegmentArc::gauss`.
fn gauss(q: Window, a: f32, b: f32) -> f32 {
    let half = (b - a) * 0.5;
    let mid = (a + b) * 0.5;
    var sum = 0.0;
    for (var i = 0u; i < 4u; i++) {
        let x = params.nodes[i];
        sum = sum + params.weights[i] * (speed(q, mid - half * x) + speed(q, mid + half * x));
    }
    return sum * half;
}

// Panel p of 2^log2 panels: [p / 2^log2, (p + 1) / 2^log2], exact (ldexp in place of the CPU's
// exact division by a power of two; a GPU's division need not be correctly rounded).
fn panel(p: u32, log2: u32) -> vec2<f32> {
    let e = -i32(log2);
    return vec2<f32>(ldexp(f32(p), e), ldexp(f32(p + 1u), e));
}

// The GL8 sums of 2^log2 equal panels, added left to right. Mirrors `SegmentArc::sum_panels`.
fn sum_panels(q: Window, log2: u32) -> f32 {
    var s = 0.0;
    for (var p = 0u; p < (1u << log2); p++) {
        let ab = panel(p, log2);
        s = s + gauss(q, ab.x, ab.y);
    }
    return s;
}

// L_i and the log2 of its panels. Mirrors `SegmentArc::new`.
fn segment_arc(q: Window) -> vec2<f32> {
    var log2 = 0u;
    var coarse = sum_panels(q, 0u);
    loop {
        let fine = sum_panels(q, log2 + 1u);
        log2 += 1u;
        if (1u << log2) >= params.max_panels || abs(fine - coarse) <= params.refine * fine {
            return vec2<f32>(fine, f32(log2));
        }
        coarse = fine;
    }
    return vec2<f32>();
}

// The u in [0, 1] at arc length r from the segment's start. Mirrors `SegmentArc::invert`.
fn invert(q: Window, log2: u32, r: f32) -> f32 {
    if r <= 0.0 {
        return 0.0;
    }
    let panels = 1u << log2;
    var before = 0.0;
    var p = 0u;
    var sum = 0.0;
    loop {
        if p >= panels {
            break;
        }
        let ab = panel(p, log2);
        sum = gauss(q, ab.x, ab.y);
        if before + sum > r || p + 1u == panels {
            break;
        }
        before = before + sum;
        p += 1u;
    }
    let ab = panel(p, log2);
    var lo = ab.x;
    var hi = ab.y;
    var u = ab.x;
    if sum > 0.0 {
        u = ab.x + (ab.y - ab.x) * ((r - before) / sum);
    }
    if !(u > lo && u < hi) {
        u = (lo + hi) * 0.5;
    }
    for (var i = 0u; i < params.max_steps; i++) {
        let g = before + gauss(q, ab.x, u) - r;
        if g == 0.0 {
            break;
        }
        if g < 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        let v = speed(q, u);
        var next = (lo + hi) * 0.5;
        if v > 0.0 {
            let newton = u - g / v;
            if newton > lo && newton < hi {
                next = newton;
            }
        }
        let step = abs(next - u);
        u = next;
        if step <= EPSILON || hi - lo <= EPSILON {
            break;
        }
    }
    return u;
}

// The invocation's index over the chunk.
fn invocation(group: vec3<u32>, local: u32) -> u32 {
    return (group.y * params.groups_x + group.x) * WORKGROUP_SIZE + local;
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
