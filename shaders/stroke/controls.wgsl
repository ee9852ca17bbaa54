// #import shared/cardinal
// #import stroke/segment
// #import shared/window_points
// #import shared/dispatch

// Entry point: each stroke segment's Bézier B0..B3 from its window of control points, in f32,
// one segment per invocation and no loop (src/gpu/stroke/engine.rs). Mirrors `controls_of` in
// src/bezier.rs: B0 = P_i and B3 = P_{i+1} bit for bit, B1 = P_i + T_i / 3,
// B2 = P_{i+1} - T_{i+1} / 3 with the segment's own tangents (`segment_tangents` in src/cpu.rs).

struct ControlParams {
    tension: f32,
    alpha: f32,
    segments: u32,
    groups_x: u32,
}

const DIMS: u32 = 2u;

@group(0) @binding(0) var<uniform> controls: ControlParams;
// Every curve's window points (src/layout.rs `windows`), curve after curve.
@group(0) @binding(1) var<storage, read> points: array<f32>;
// The topology (curve, first, last, flags) is uploaded; this pass writes b01 and b23.
@group(0) @binding(2) var<storage, read_write> segments: array<Segment>;

// The segment's own end tangents. Mirrors `segment_tangents` in src/cpu.rs.
fn segment_tangents(w: Window, k: f32, alpha: f32) -> array<vec4<f32>, 2> {
    if alpha == 0.0 {
        return array<vec4<f32>, 2>(k * (w.p2 - w.p0), k * (w.p3 - w.p1));
    }
    return nonuniform_tangents(w, k, alpha);
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn stroke_controls(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let s = dispatch_index(group.x, group.z, controls.groups_x, local);
    if s >= controls.segments {
        return;
    }
    // A curve's window holds three points more than it has segments, whatever its end mode,
    // so segment s of curve c reads window points s + 3c .. s + 3c + 4.
    let w = load_window(s + 3u * segments[s].curve);
    let t = segment_tangents(w, controls.tension, controls.alpha);
    let b1 = w.p1 + t[0] / 3.0;
    let b2 = w.p2 - t[1] / 3.0;
    segments[s].b01 = vec4<f32>(w.p1.xy, b1.xy);
    segments[s].b23 = vec4<f32>(b2.xy, w.p2.xy);
}
