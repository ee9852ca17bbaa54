// #import tube/blocks
// #import tube/math

// Passes 5 and 6: rotation-minimizing frames by double reflection, in parallel. A
// double-reflection step is an orientation-preserving orthogonal map M with M t0 = t1, so a frame
// turned by theta about t0 comes out turned by theta about t1. Each segment therefore runs its
// own frames from perpendicular(t) (segment_frames) and is turned by the composed rotations of
// the earlier segments (curve_frames).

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

// The first sample of the segment after s along its curve (a closed curve's last goes round).
fn next_first_sample(g: SegmentRecord) -> u32 {
    let curve = curve_record(g.curve);
    if g.in_curve + 1u < curve.segments {
        return g.first_sample + g.count;
    }
    return curve.first_sample;
}

// Pass 5, a segment per invocation. Sample words SAMPLE_FRAME: (frame from perpendicular(t) at
// the segment's first sample, arc from it); segment word SEGMENT_FRAME: (the rotation by which
// the frame carried to the next segment's first sample is off that sample's perpendicular,
// chord length to it, -).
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
    store_work(sample_word(g.first_sample, SAMPLE_FRAME), vec4<f32>(r, 0.0));
    for (var j = 1u; j < g.count; j++) {
        let i = g.first_sample + j;
        let x1 = sample_position(i);
        let t1 = sample_tangent_unit(i);
        r = rmf_step(x, t, r, x1, t1);
        arc += safe_length(x1 - x);
        store_work(sample_word(i, SAMPLE_FRAME), vec4<f32>(r, arc));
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
    store_work(segment_word(s, SEGMENT_FRAME), vec4<f32>(delta, arc, 0.0));
}

// Pass 6, forward (a curve walk: tube/blocks.wgsl): the prefix products of those rotations and
// sums of those lengths. Segment word SEGMENT_FRAME becomes (the rotation at its start, the arc
// length at its start, -); curve words: the running rotation in CURVE_STATE and the length so
// far in CURVE_TOTALS while walking, then CURVE_TOTALS (the seam angle phi spread along a closed
// curve, its length).
@compute @workgroup_size(64)
fn curve_frames(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let c = item(id, groups);
    if c >= params.curves || curve_is_degenerate(c) {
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
        z = curve_rotation(c);
        arc = curve_length(c);
    }
    let range = block_segments(curve, b);
    for (var s = range.x; s < range.y; s++) {
        let w = load_work(segment_word(s, SEGMENT_FRAME));
        store_work(segment_word(s, SEGMENT_FRAME), vec4<f32>(z, arc, 0.0));
        z = compose(z, w.xy);
        arc += w.z;
    }
    set_curve_rotation(c, z);
    // Carried round a closed curve the frame is z off its first; phi turns it back, in
    // (-pi, pi] as the CPU's atan2 gives it.
    set_curve_totals(c, atan2(-z.y, z.x), arc);
}
