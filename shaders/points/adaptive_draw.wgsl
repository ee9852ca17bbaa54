// #import shared/dispatch
// #import points/status

// Entry points of an adaptive batch's record that run on few invocations: clearing the status,
// sizing the per-segment passes' indirect dispatches (blocks of SEGMENT_BLOCK points, by the
// largest segment), and finally the status and the indirect draw arguments, which cover only the
// whole curves that fit the capacity.

struct DrawParams {
    segments: u32,
    curves: u32,
    // Output points the output holds.
    capacity: u32,
    chunks: u32,
}

@group(0) @binding(0) var<uniform> draw: DrawParams;
// The batch's exclusive prefix sums of segment point counts, the total at [segments].
@group(0) @binding(1) var<storage, read> offsets: array<u32>;
// finish: per curve its end segment and the index base of the curve after it (adaptive_common.wgsl's
// index_base). write_dispatch_args: per chunk its per-record workgroups in x and z.
@group(0) @binding(2) var<storage, read> table: array<u32>;
@group(0) @binding(3) var<storage, read_write> status: AdaptiveStatus;
// finish: DrawIndexedIndirectArgs then DrawIndirectArgs. write_dispatch_args: (x, y, z) per chunk.
@group(0) @binding(4) var<storage, read_write> args: array<u32>;

@compute @workgroup_size(1)
fn clear_status() {
    atomicStore(&status.clamped_segments, 0u);
    atomicStore(&status.largest_segment, 0u);
}

// Chunk c's evaluate and indices dispatch: its records in x and z, the blocks of its largest
// segment's points in y.
@compute @workgroup_size(64)
fn write_dispatch_args(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = id.x;
    if c >= draw.chunks {
        return;
    }
    let blocks = max((atomicLoad(&status.largest_segment) + SEGMENT_BLOCK - 1u) / SEGMENT_BLOCK, 1u);
    args[3u * c] = table[2u * c];
    args[3u * c + 1u] = blocks;
    args[3u * c + 2u] = table[2u * c + 1u];
}

@compute @workgroup_size(1)
fn finish() {
    // The most curves f whose points all lie below the capacity (curve ends only grow).
    var lo = 0u;
    var hi = draw.curves;
    while lo < hi {
        let mid = lo + (hi - lo + 1u) / 2u;
        if offsets[table[2u * (mid - 1u)]] <= draw.capacity {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    var points = 0u;
    var indices = 0u;
    if lo > 0u {
        points = offsets[table[2u * (lo - 1u)]];
        indices = points + table[2u * (lo - 1u) + 1u];
    }
    atomicStore(&status.needed_points, offsets[draw.segments]);
    atomicStore(&status.drawn_points, points);
    atomicStore(&status.drawn_curves, lo);
    args[0] = indices;
    args[1] = 1u;
    args[2] = 0u;
    args[3] = 0u;
    args[4] = 0u;
    args[5] = points;
    args[6] = 1u;
    args[7] = 0u;
    args[8] = 0u;
}
