// Entry point: tessellate a chunk of output points. Helpers come from cardinal.wgsl and the
// output's stores from stores_vec4.wgsl or stores_f32.wgsl (prepended).
// Structs are kept in sync with src/gpu_types.rs; tests/shader_layout.rs checks them.
//
// Each invocation writes one tile of TILE_POINTS consecutive output points as whole 16-byte
// vectors (2D: two points per vec4; 3D: four points in three; 4D: one), which is what lets the
// kernel run at the adapter's store rate: scalar f32 stores were the limit. A tile may cross
// segment boundaries; the chunk's tile table gives the segment of each tile's first point.

struct Params {
    tension: f32,
    samples: u32,
    alpha: f32,
    // FLAG_TANGENTS: also write dF/du.
    flags: u32,
    // Subtracted from a record's first_point: the window point at index 0 of the points binding.
    point_base: u32,
    // The batch's output point at index 0 of this chunk.
    out_base: u32,
    // Output points in this chunk.
    out_count: u32,
    // Tiles in this chunk, ceil(out_count / TILE_POINTS).
    tile_count: u32,
    // Invocations per row of the 2D dispatch.
    row_width: u32,
    // u32 index in `tables` of the chunk's tile table (its records come first).
    tile_table: u32,
    // Records in this chunk.
    segment_count: u32,
    _pad0: u32,
}

const FLAG_TANGENTS: u32 = 1u;

// Where this chunk's points go in the bound output (owned by the output, not the batch).
struct OutputParams {
    // f32 index in the binding of the chunk's first point's first coordinate.
    float_offset: u32,
    // The same in the tangents binding.
    tangent_float_offset: u32,
    _pad0: u32,
    _pad1: u32,
}

// Components per point (2, 3 or 4), set when the pipeline is created.
override DIMS: u32 = 2u;
// Keep in sync with WORKGROUP_SIZE and TILE_POINTS in src/gpu_types.rs.
const WORKGROUP_SIZE: u32 = 64u;
const TILE_POINTS: u32 = 16u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> points: array<f32>;
// The chunk's segment records (first_point, out_offset, count: three u32 each), then its tile
// table (one record index per tile). One binding for both keeps the kernel at four storage
// buffers, the downlevel limit.
@group(0) @binding(2) var<storage, read> tables: array<u32>;
// The positions (binding 0) and tangents (binding 2) and `store`, which writes to them, come
// from stores_vec4.wgsl (16-byte stores) or stores_f32.wgsl (where the output's buffer ends
// inside its last 16-byte vector), prepended.
@group(1) @binding(1) var<uniform> output: OutputParams;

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

// The segment being evaluated: its record, window and (alpha > 0) end tangents.
struct Cursor {
    record: u32,
    // The batch's output points [out_start, out_end) are this segment's samples.
    out_start: u32,
    out_end: u32,
    w: Window,
    t: array<vec4<f32>, 2>,
}

// The per-segment step: the window and, for non-uniform knots, its tangents.
fn cursor_at(record: u32) -> Cursor {
    let r = record * 3u;
    let first = tables[r] - params.point_base;
    let w = Window(load_point(first), load_point(first + 1u), load_point(first + 2u), load_point(first + 3u));
    var t = array<vec4<f32>, 2>(vec4<f32>(), vec4<f32>());
    if params.alpha != 0.0 {
        t = nonuniform_tangents(w, params.tension, params.alpha);
    }
    return Cursor(record, tables[r + 1u], tables[r + 1u] + tables[r + 2u], w, t);
}

// dF/du (tangent) or F at the batch's output point q, moving the cursor on to q's segment.
fn evaluate(c: ptr<function, Cursor>, q: u32, tangent: bool) -> vec4<f32> {
    while q >= (*c).out_end && (*c).record + 1u < params.segment_count {
        *c = cursor_at((*c).record + 1u);
    }
    let j = q - (*c).out_start;
    if tangent {
        return sample_tangent((*c).w, (*c).t, j, params.samples, params.tension, params.alpha);
    }
    return sample_point((*c).w, (*c).t, j, params.samples, params.tension, params.alpha);
}

// Writes chunk points [first, end) of positions or tangents, a whole number of vec4s at a time.
fn write_tile(first: u32, end: u32, tangent: bool) {
    var c = cursor_at(tables[params.tile_table + first / TILE_POINTS]);
    let base = params.out_base;
    let last = end - 1u;
    let limit = end * DIMS;
    if DIMS == 2u {
        for (var p = first; p < end; p += 2u) {
            let a = evaluate(&c, base + p, tangent);
            let b = evaluate(&c, base + min(p + 1u, last), tangent);
            store(p * 2u, vec4<f32>(a.xy, b.xy), limit, tangent);
        }
    } else if DIMS == 3u {
        for (var p = first; p < end; p += 4u) {
            let a = evaluate(&c, base + p, tangent);
            let b = evaluate(&c, base + min(p + 1u, last), tangent);
            let d = evaluate(&c, base + min(p + 2u, last), tangent);
            let e = evaluate(&c, base + min(p + 3u, last), tangent);
            store(p * 3u, vec4<f32>(a.xyz, b.x), limit, tangent);
            store(p * 3u + 4u, vec4<f32>(b.yz, d.xy), limit, tangent);
            store(p * 3u + 8u, vec4<f32>(d.z, e.xyz), limit, tangent);
        }
    } else {
        for (var p = first; p < end; p++) {
            store(p * 4u, evaluate(&c, base + p, tangent), limit, tangent);
        }
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn tessellate(@builtin(global_invocation_id) gid: vec3<u32>) {
    let tile = gid.y * params.row_width + gid.x;
    if tile >= params.tile_count {
        return;
    }
    let first = tile * TILE_POINTS;
    let end = min(first + TILE_POINTS, params.out_count);
    write_tile(first, end, false);
    if (params.flags & FLAG_TANGENTS) != 0u {
        write_tile(first, end, true);
    }
}
