// #import points/flags

// The segment records of an adaptive batch (tolerance or spacing mode in the embedding engine),
// shared by their passes. Kept in sync with `AdaptiveRecord` in src/gpu_types.rs.

struct AdaptiveRecord {
    // Index of the segment's first window point P_{i-1} (it reads four).
    first_point: u32,
    // Added to an output point's index to place it in the line-strip indices: its curve's index
    // plus the closed curves before it (one restart each, one closing index each).
    index_base: u32,
    // RECORD_END_POINT, RECORD_CURVE_LAST, RECORD_CLOSED (points/flags.wgsl).
    flags: u32,
    // The batch's index of the first segment of the segment's curve.
    curve_first_segment: u32,
}

// Where an adaptive output's points go (owned by the output).
struct AdaptiveTarget {
    // f32 index in the binding of the batch's output point `first_point`.
    float_offset: u32,
    // Output points the output holds, from `first_point`.
    capacity: u32,
    // The batch's index of the output's first point: 0 for an output of the whole batch, further
    // on for a window of it (the headless tessellator reads a large batch back window by window).
    first_point: u32,
    _pad: u32,
}
