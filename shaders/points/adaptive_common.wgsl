// #import shared/cardinal
// #import points/adaptive_records
// #import shared/window_points
// #import shared/dispatch

// Tolerance mode with the sample counts made on the GPU (the embedding engine's adaptive
// batches): the parameters and segment records the count, evaluate and index passes share.
// Structs are kept in sync with src/gpu_types.rs.

struct AdaptiveParams {
    tension: f32,
    alpha: f32,
    // 1 / (8 T) rounded up: `tolerance_scale` in src/cpu/tolerance.rs.
    scale: f32,
    _pad0: u32,
    // Subtracted from a record's first_point: the window point at index 0 of the points binding.
    point_base: u32,
    // The batch's index of the chunk's first segment (in the batch-wide offsets).
    segment_base: u32,
    // Records in this chunk.
    records: u32,
    // Workgroups in x of the per-record dispatches (count, indices).
    groups_x: u32,
}

// Components per point (2, 3 or 4), set when the pipeline is created.
override DIMS: u32 = 2u;

@group(0) @binding(0) var<uniform> params: AdaptiveParams;
@group(0) @binding(1) var<storage, read> points: array<f32>;
@group(0) @binding(2) var<storage, read> records: array<AdaptiveRecord>;

// The invocation's record in a per-record dispatch (x and z over the records).
fn record_index(group: vec3<u32>, local: u32) -> u32 {
    return dispatch_index(group.x, group.z, params.groups_x, local);
}

// The segment's window and its tangents.
fn record_window(r: AdaptiveRecord) -> Window {
    return load_window(r.first_point - params.point_base);
}
