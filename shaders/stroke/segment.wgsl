// A stroke's cubic Bézier segment, shared by stroke/controls.wgsl (which writes B0..B3 from the
// control points) and stroke/mesh.wgsl (which strokes it). `StrokeSegment` in
// src/gpu/stroke/types.rs.
struct Segment {
    b01: vec4<f32>,
    b23: vec4<f32>,
    // The curve, its first and last segment, flags (SEGMENT_CLOSED).
    curve: u32,
    first: u32,
    last: u32,
    flags: u32,
}

// `Segment::flags`: its curve is closed. `SEGMENT_CLOSED` in src/gpu/stroke/types.rs.
const SEGMENT_CLOSED: u32 = 1u;
