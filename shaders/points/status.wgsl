// An adaptive output's status buffer as the passes write it (STATUS_BUFFER_SIZE bytes): the
// public `AdaptiveStatus` of src/gpu_types.rs, then a word private to the passes and padding.
// tests/cpu/shader_layout.rs checks the layout against Rust's.
struct AdaptiveStatus {
    // Output points the whole batch needs (saturated at 0xffffffff).
    needed_points: atomic<u32>,
    // Points the draw arguments cover: those of the whole curves that fit the capacity.
    drawn_points: atomic<u32>,
    // Curves the draw arguments cover (the first ones, in order).
    drawn_curves: atomic<u32>,
    // Tolerance mode: segments whose count was clamped to MAX_SAMPLES (adaptive_count.wgsl).
    // Spacing mode: curves written with no points (spacing_marks.wgsl).
    clamped_segments: atomic<u32>,
    // The most points a segment emits, which sizes the per-segment passes' blocks
    // (adaptive_draw.wgsl's write_dispatch_args).
    largest_segment: atomic<u32>,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}
