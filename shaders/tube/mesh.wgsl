// #import tube/centre_line
// #import tube/tangents
// #import tube/frames
// #import tube/finish
// #import tube/rings
// #import tube/ends

// TUBE_SOURCE: the tube mesh on the GPU (src/gpu/tube/mesh.rs), composed from the modules
// imported above, whose entry points come in the order below. Every pass is recorded into one
// compute pass with nothing read back:
//
// 1. clear_status (tube/centre_line.wgsl): the degenerate-curve words of the status;
// 2. sample_segments (tube/centre_line.wgsl, a segment per invocation): centre-line positions
//    and unit tangents (zero where dF/du vanishes), each segment's first and last non-zero
//    tangent;
// 3. find_tangents, tangents_before, tangents_after (tube/tangents.wgsl, a curve per invocation,
//    over its segments in blocks: tube/blocks.wgsl): the non-zero tangents before and after each
//    segment (wrapping round closed curves); curves with no direction reported;
// 4. fix_tangents (tube/tangents.wgsl, a segment per invocation): a zero tangent takes the
//    bisector of the nearest non-zero ones, as `unit_tangents` in src/tube/mesh.rs;
// 5. segment_frames (tube/frames.wgsl, a segment per invocation): double-reflection frames from
//    perpendicular(t) at the segment's first sample, the angle by which the frame carried to the
//    next segment's first sample is off that sample's perpendicular, chord lengths;
// 6. curve_frames (tube/frames.wgsl, a curve per invocation, over its segments in blocks): the
//    prefix sums of those angles and lengths (each segment's starting rotation and arc length),
//    a closed curve's seam angle;
// 7. finish_tube (tube/finish.wgsl): the whole curves that fit the capacities (and come before
//    the first degenerate one), the status and DrawIndexedIndirectArgs;
// 8. write_rings (tube/rings.wgsl, a sample per invocation): its ring of N + 1 vertices and the
//    quads to the next;
// 9. write_ends (tube/ends.wgsl, a curve and job per invocation): a closed curve's seam ring
//    (ring 0 copied), an open curve's flat caps or round caps' latitude rings and poles.
//
// block_reset_forward, block_reset_backward, block_forward and block_backward
// (tube/blocks.wgsl) step the block the curve walks (3 and 6) are at between their dispatches.
// What the passes share: tube/common.wgsl (parameters, bindings, host records and flags),
// tube/work.wgsl (the words they hand on, each named), tube/math.wgsl (vectors and rotations).
// Vertex order and counts are the CPU mesh's (src/tube/mesh.rs).
