// The flag words of the points passes, each bit named for its word (the stroke's and the tube's
// flags are stroke/segment.wgsl's and tube/common.wgsl's). The Rust side's values are in
// src/gpu_types.rs; tests/cpu/shader_layout.rs checks them.

// `Params::flags` (tessellate.wgsl) and `SpacingParams::flags` (spacing_common.wgsl): also write
// dF/du.
const FLAG_TANGENTS: u32 = 1u;

// `AdaptiveRecord::flags` (adaptive_records.wgsl): the segment emits its curve's end point after
// its samples (the last segment of an open curve).
const RECORD_END_POINT: u32 = 1u;
// The last segment of its curve.
const RECORD_CURVE_LAST: u32 = 2u;
// Its curve is closed.
const RECORD_CLOSED: u32 = 4u;
