// #import points/flags

// Equal arc-length spacing on the GPU, shared by the headless passes (shaders/points/spacing.wgsl) and
// the embedding engine's (shaders/points/spacing_embedded.wgsl, spacing_marks.wgsl): the parameters,
// the two-float sums, exact marks and `first_mark`, mirroring src/cpu/spacing.rs op for op. The
// including file declares `params: SpacingParams` (its `zero` hides the sums from the compiler).
// Structs are kept in sync with src/gpu/points/spacing.rs.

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
    // Invocations that run: the chunk's segments, or the curves (spacing_marks).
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
    // The word of segment 0's spacing data in the segment-data binding
    // (shaders/points/spacing_embedded.wgsl).
    info_base: u32,
    // The arc length curve 0 starts at, hi and lo (spacing_marks and spacing_totals): 0, or where
    // the piece before ended when the headless tessellator is given a long curve in pieces.
    start_hi: f32,
    start_lo: f32,
}

// f32::EPSILON.
const EPSILON: f32 = 0x1p-23f;
// MAX_SPACING_POINTS of src/cpu/spacing.rs: the most points of one curve (mark indices exact).
const MAX_SPACING_POINTS: u32 = 0x1000000u;
// Words of a segment's spacing data in the embedding engine (shaders/points/spacing_embedded.wgsl):
// L_i (f32 bits, replaced by start_i's hi by spacing_marks), start_i's lo, its first mark, and
// the log2 of its panels.
const SPACING_WORDS: u32 = 4u;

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

// self >= other, exactly (both normalized). Mirrors `TwoFloat::at_least`.
fn at_least(x: TwoFloat, y: TwoFloat) -> bool {
    return x.hi > y.hi || (x.hi == y.hi && x.lo >= y.lo);
}

// The least m with m D >= s (s >= 0 and s / D below MAX_SPACING_POINTS, which the caller checks
// first: past it the loops below would not end soon). Mirrors `first_mark::<f32>`: the estimate
// only starts the exact search, so a division that is not correctly rounded changes nothing.
fn first_mark(s: TwoFloat, d: f32) -> u32 {
    let estimate = opaque(s.hi + s.lo) / d;
    let top = f32(MAX_SPACING_POINTS);
    var m = 0u;
    if estimate > 0.0 {
        m = u32(min(estimate, top));
    }
    while m > 0u && at_least(mark(m - 1u, d), s) {
        m -= 1u;
    }
    while !at_least(mark(m, d), s) {
        m += 1u;
    }
    return m;
}
