// Entry point: tessellate a chunk of segments. Helpers come from cardinal.wgsl (prepended).
// Structs are kept in sync with src/gpu_types.rs; tests/shader_layout.rs checks them.

struct Params {
    tension: f32,
    samples: u32,
    segment_count: u32,
    blocks_per_segment: u32,
    point_base: u32,
    out_base: u32,
    row_width: u32,
    alpha: f32,
    // FLAG_TANGENTS: also write dF/du.
    flags: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

const FLAG_TANGENTS: u32 = 1u;

// Where this chunk's points go in the bound output (owned by the output, not the batch).
struct OutputParams {
    // f32 index in the binding of output point `out_base`'s first coordinate.
    float_offset: u32,
    // The same in the tangents binding.
    tangent_float_offset: u32,
    _pad0: u32,
    _pad1: u32,
}

struct SegmentRecord {
    first_point: u32,
    out_offset: u32,
    count: u32,
}

// Components per point (2, 3 or 4), set when the pipeline is created.
override DIMS: u32 = 2u;
// Keep in sync with WORKGROUP_SIZE and SAMPLES_PER_INVOCATION in src/gpu_types.rs.
const WORKGROUP_SIZE: u32 = 64u;
const SAMPLES_PER_INVOCATION: u32 = 16u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> points: array<f32>;
@group(0) @binding(2) var<storage, read> segments: array<SegmentRecord>;
@group(1) @binding(0) var<storage, read_write> positions: array<f32>;
@group(1) @binding(1) var<uniform> output: OutputParams;
@group(1) @binding(2) var<storage, read_write> tangents: array<f32>;

fn load_point(i: u32) -> vec4<f32> {
    let b = i * DIMS;
    var p = vec4<f32>(points[b], points[b + 1u], 0.0, 0.0);
    if DIMS > 2u {
        p.z = points[b + 2u];
    }
    if DIMS > 3u {
        p.w = points[b + 3u];
    }
    return p;
}

fn store_point(i: u32, p: vec4<f32>) {
    let b = output.float_offset + i * DIMS;
    positions[b] = p.x;
    positions[b + 1u] = p.y;
    if DIMS > 2u {
        positions[b + 2u] = p.z;
    }
    if DIMS > 3u {
        positions[b + 3u] = p.w;
    }
}

fn store_tangent(i: u32, t: vec4<f32>) {
    let b = output.tangent_float_offset + i * DIMS;
    tangents[b] = t.x;
    tangents[b + 1u] = t.y;
    if DIMS > 2u {
        tangents[b + 2u] = t.z;
    }
    if DIMS > 3u {
        tangents[b + 3u] = t.w;
    }
}

// One invocation evaluates up to SAMPLES_PER_INVOCATION consecutive samples of one segment;
// the last block of a segment also covers its end point (count = S + 1 on open curves).
@compute @workgroup_size(WORKGROUP_SIZE)
fn tessellate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let invocation = gid.y * params.row_width + gid.x;
    let segment = invocation / params.blocks_per_segment;
    if segment >= params.segment_count {
        return;
    }
    let block = invocation % params.blocks_per_segment;
    let record = segments[segment];
    let first = record.first_point - params.point_base;
    let w = Window(load_point(first), load_point(first + 1u), load_point(first + 2u), load_point(first + 3u));
    let k = params.tension;
    let alpha = params.alpha;
    // The per-segment step: tangents for non-uniform knots (unused when alpha = 0).
    var t = array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
    if alpha != 0.0 {
        t = nonuniform_tangents(w, k, alpha);
    }
    let with_tangents = (params.flags & FLAG_TANGENTS) != 0u;
    let start = block * SAMPLES_PER_INVOCATION;
    var end = min(start + SAMPLES_PER_INVOCATION, params.samples);
    if block + 1u == params.blocks_per_segment {
        end = record.count;
    }
    let out = record.out_offset - params.out_base;
    for (var j = start; j < end; j++) {
        store_point(out + j, sample_point(w, t, j, params.samples, k, alpha));
        if with_tangents {
            store_tangent(out + j, sample_tangent(w, t, j, params.samples, k, alpha));
        }
    }
}
