// #import shared/cardinal
// #import points/spacing_common
// #import points/spacing_arc
// #import points/adaptive_records
// #import shared/window_points
// #import shared/dispatch

// Spacing mode in the embedding engine (src/gpu/points/spacing.rs): the group 0 of its
// per-chunk passes (segment_lengths, spacing_evaluate), a chunk of an adaptive batch's window
// points and records with `SpacingParams` read as:
//   count: the chunk's records; groups_x: workgroups in x of its dispatches; point_base: the
//   window point at index 0 of `points`; out_base: the batch's index of the chunk's first
//   segment; info_base: the word of segment 0's spacing data in the segment-data binding.

// Components per point (2, 3 or 4), set when the pipeline is created.
override DIMS: u32 = 2u;

@group(0) @binding(0) var<uniform> params: SpacingParams;
@group(0) @binding(1) var<storage, read> points: array<f32>;
@group(0) @binding(2) var<storage, read> records: array<AdaptiveRecord>;

// The invocation's record in a per-record dispatch (x and z over the records).
fn record_index(group: vec3<u32>, local: u32) -> u32 {
    return dispatch_index(group.x, group.z, params.groups_x, local);
}

// The first word of batch segment s's spacing data (SPACING_WORDS words, see spacing_common.wgsl).
fn spacing_word(s: u32) -> u32 {
    return params.info_base + SPACING_WORDS * s;
}
