// #import tube/work

// The curve walks (tube/tangents.wgsl's find_tangents, tangents_before and tangents_after,
// tube/frames.wgsl's curve_frames) go over a curve's segments in order, in blocks of
// CURVE_BLOCK segments: one dispatch a block, every curve's block `block()` at once (lavapipe
// ends an invocation after 65535 loop iterations), carrying their state between blocks in the
// curve's words (CURVE_* in tube/work.wgsl). The block walked is the status word WORK_BLOCK,
// stepped by these entry points between dispatches.
const CURVE_BLOCK: u32 = 4096u;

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
