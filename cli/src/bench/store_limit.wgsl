// Entry point: the store limit of the tessellate kernel's output layout, for the benchmark. It
// writes the same bytes as a tessellation, in the same contiguous 16-byte vectors, with no
// arithmetic: the fastest a kernel writing that output can go on this adapter.

struct Params {
    // 16-byte vectors to write.
    vectors: u32,
    // Invocations per row of the 2D dispatch.
    row_width: u32,
    _pad0: u32,
    _pad1: u32,
}

// The shape, set when the pipeline is created: the benchmark tries several and keeps the fastest.
override WORKGROUP_SIZE: u32 = 64u;
override VECTORS_PER_INVOCATION: u32 = 8u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn store_limit(@builtin(global_invocation_id) gid: vec3<u32>) {
    let first = (gid.y * params.row_width + gid.x) * VECTORS_PER_INVOCATION;
    let end = min(first + VECTORS_PER_INVOCATION, params.vectors);
    for (var v = first; v < end; v++) {
        out[v] = vec4<f32>(1.0);
    }
}
