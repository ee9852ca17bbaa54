// The shape of the compute dispatches, shared by every product's passes. The Rust side's copies
// are in src/gpu_types.rs; tests/cpu/shader_layout.rs checks them against every composed shader.

// Invocations of a workgroup of the per-item passes (one item each; the engine's required
// workgroup size).
const WORKGROUP_SIZE: u32 = 64u;

// Points one invocation of the per-segment passes takes (evaluate, spacing_evaluate,
// write_indices): a segment of more (up to 65537 in tolerance mode, 2^24 in
// spacing mode) takes several, one per block (the dispatch's y), because lavapipe ends an
// invocation after 65535 loop iterations in all. adaptive_draw.wgsl sizes the dispatches by it.
const SEGMENT_BLOCK: u32 = 512u;

// The invocation's item in a dispatch of `groups_x` workgroups in x and rows of them in `row`
// (the workgroup's y or z: a dispatch of more than 65535 workgroups spans rows).
fn dispatch_index(group_x: u32, row: u32, groups_x: u32, local: u32) -> u32 {
    return (row * groups_x + group_x) * WORKGROUP_SIZE + local;
}
