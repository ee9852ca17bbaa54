// Entry point: write the indirect draw arguments of a prepared batch on the GPU, so a renderer
// draws the tessellated output without reading anything back. Structs are kept in sync with
// src/gpu_types.rs (DrawCounts) and wgpu's DrawIndexedIndirectArgs / DrawIndirectArgs.

struct DrawCounts {
    // Indices of the line-strip index buffer (points, restarts and closing indices).
    index_count: u32,
    // Output points.
    vertex_count: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(0) var<uniform> counts: DrawCounts;
// [0..5): DrawIndexedIndirectArgs; [5..9): DrawIndirectArgs.
@group(0) @binding(1) var<storage, read_write> args: array<u32, 9>;

@compute @workgroup_size(1)
fn write_draw_args() {
    args[0] = counts.index_count;
    args[1] = 1u;
    args[2] = 0u;
    args[3] = 0u;
    args[4] = 0u;
    args[5] = counts.vertex_count;
    args[6] = 1u;
    args[7] = 0u;
    args[8] = 0u;
}
