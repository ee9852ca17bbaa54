// #import shared/cardinal
// #import shared/mesh_draw
// #import tube/work
// #import tube/math

// Pass 1: the degenerate-curve words of the status, which tangents_before fills.
@compute @workgroup_size(1)
fn clear_status() {
    atomicStore(&draw[STATUS_FIRST_DEGENERATE], NONE);
    atomicStore(&draw[STATUS_DEGENERATE], 0u);
}

// Pass 2, a segment per invocation: the centre line. Sample words SAMPLE_POINT and
// SAMPLE_TANGENT (zero where dF/du vanishes); segment words SEGMENT_FIRST_TANGENT and
// SEGMENT_LAST_TANGENT (known tangents), SEGMENT_SAME.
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
        store_work(sample_word(i, SAMPLE_POINT), vec4<f32>(p, param));
        store_sample_tangent(i, d, s);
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
    store_work(segment_word(s, SEGMENT_FIRST_TANGENT), first);
    store_work(segment_word(s, SEGMENT_LAST_TANGENT), last);
    set_segment_same(s, same);
}
