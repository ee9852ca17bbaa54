// #import shared/mesh_draw
// #import tube/blocks
// #import tube/math

// Passes 3 and 4: zero tangents (tension 0 stops at every control point) take the bisector of
// the nearest non-zero ones before and after, wrapping round closed curves, as `unit_tangents`
// in src/tube/mesh.rs. Three curve walks (a curve per invocation, a block a dispatch:
// tube/blocks.wgsl) find each segment's neighbours, then fix_tangents (a segment per invocation)
// fixes its own.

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
        set_curve_tangents(c, none, none);
        reset_curve_state(c, true);
    }
    var first_known = curve_first_tangent(c);
    var last_known = curve_last_tangent(c);
    var same = curve_is_same(c);
    let origin = sample_position(curve.first_sample);
    let range = block_segments(curve, b);
    for (var s = range.x; s < range.y; s++) {
        let g = segment_record(s);
        same = same && segment_is_same(s) && all(sample_position(g.first_sample) == origin);
        if !has_tangent(first_known) && has_tangent(load_work(segment_word(s, SEGMENT_FIRST_TANGENT))) {
            first_known = load_work(segment_word(s, SEGMENT_FIRST_TANGENT));
        }
        if has_tangent(load_work(segment_word(s, SEGMENT_LAST_TANGENT))) {
            last_known = load_work(segment_word(s, SEGMENT_LAST_TANGENT));
        }
    }
    set_curve_tangents(c, first_known, last_known);
    reset_curve_state(c, same);
}

// One block of carrying the nearest non-zero tangent along curve c: forward, each segment's
// SEGMENT_TANGENT_BEFORE gets the last one before it (from the segments' SEGMENT_LAST_TANGENT);
// backward, its SEGMENT_TANGENT_AFTER the first after it (from SEGMENT_FIRST_TANGENT). The walk
// starts (its first block) from the curve's other end's tangent when it is closed (its
// CURVE_LAST_TANGENT forward, CURVE_FIRST_TANGENT backward), from none when open.
fn carry_tangents(c: u32, curve: CurveRecord, b: u32, backward: bool) {
    let start = select(0u, last_block(curve), backward);
    if b == start {
        var carried = vec4<f32>(0.0);
        if (curve.flags & CURVE_CLOSED) != 0u {
            let other_end = select(CURVE_LAST_TANGENT, CURVE_FIRST_TANGENT, backward);
            carried = vec4<f32>(load_work(curve_word(c, other_end)).xyz, 1.0);
        }
        set_curve_carried(c, carried);
    }
    var carried = curve_carried(c);
    let range = block_segments(curve, b);
    let carried_word = select(SEGMENT_TANGENT_BEFORE, SEGMENT_TANGENT_AFTER, backward);
    let known_word = select(SEGMENT_LAST_TANGENT, SEGMENT_FIRST_TANGENT, backward);
    for (var k = 0u; k < range.y - range.x; k++) {
        let s = select(range.x + k, range.y - 1u - k, backward);
        store_work(segment_word(s, carried_word), carried);
        let known = load_work(segment_word(s, known_word));
        if has_tangent(known) {
            carried = vec4<f32>(known.xyz, 1.0);
        }
    }
    set_curve_carried(c, carried);
}

// Pass 3b, forward: segment words SEGMENT_TANGENT_BEFORE. A curve whose samples all coincide or
// whose tangents all vanish is degenerate: reported (first block), and left.
@compute @workgroup_size(64)
fn tangents_before(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let c = item(id, groups);
    if c >= params.curves {
        return;
    }
    let curve = curve_record(c);
    let b = block();
    if b == 0u {
        let degenerate = (curve.flags & CURVE_DEGENERATE) != 0u || curve.segments == 0u || curve_is_same(c)
            || !has_tangent(curve_first_tangent(c));
        if degenerate {
            atomicMin(&draw[STATUS_FIRST_DEGENERATE], c);
            atomicAdd(&draw[STATUS_DEGENERATE], 1u);
            set_curve_degenerate(c);
        }
    }
    if !curve_is_degenerate(c) {
        carry_tangents(c, curve, b, false);
    }
}

// Pass 3c, backward: segment words SEGMENT_TANGENT_AFTER.
@compute @workgroup_size(64)
fn tangents_after(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let c = item(id, groups);
    if c >= params.curves || curve_is_degenerate(c) {
        return;
    }
    let curve = curve_record(c);
    let b = block();
    if b <= last_block(curve) {
        carry_tangents(c, curve, b, true);
    }
}

// Pass 4: zero tangents of a segment take the bisector of the nearest non-zero ones, or the
// one that exists (`unit_tangents` of src/tube/mesh.rs). The SAMPLE_FRAME words serve as scratch
// for the tangent after each sample.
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
    var carried = load_work(segment_word(s, SEGMENT_TANGENT_AFTER));
    for (var j = g.count; j > 0u; j--) {
        let i = g.first_sample + j - 1u;
        let t = sample_tangent_unit(i);
        if is_zero(t) {
            store_work(sample_word(i, SAMPLE_FRAME), carried);
        } else {
            carried = vec4<f32>(t, 1.0);
        }
    }
    carried = load_work(segment_word(s, SEGMENT_TANGENT_BEFORE));
    for (var j = 0u; j < g.count; j++) {
        let i = g.first_sample + j;
        let t = sample_tangent_unit(i);
        if !is_zero(t) {
            carried = vec4<f32>(t, 1.0);
            continue;
        }
        let after = load_work(sample_word(i, SAMPLE_FRAME));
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
        store_sample_tangent(i, fixed, s);
    }
}
