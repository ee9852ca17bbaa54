// #import shared/dispatch

// What every tube pass reads: the parameters, the bindings, the host's records and flags.
// Structs are kept in sync with src/gpu/tube/mesh.rs.

struct TubeParams {
    radius: f32,
    // N, the vertices of a ring before the seam's repeat.
    radial: u32,
    // Latitude rings of a round cap, pole included: max(ceil(N / 4), 1).
    latitudes: u32,
    // 0 none, 1 flat, 2 round.
    caps: u32,
    // 0 arc length, 1 segment + u.
    along: u32,
    segments: u32,
    curves: u32,
    tension: f32,
    alpha: f32,
    // Where the tables start in `inputs` (in vec4 units).
    segment_table: u32,
    curve_table: u32,
    around_table: u32,
    // Where the per-segment and per-curve words start in `work`, and the status words
    // (tube/work.wgsl).
    segment_work: u32,
    curve_work: u32,
    status_work: u32,
    vertex_capacity: u32,
    index_capacity: u32,
    // Centre-line samples of the batch.
    samples: u32,
    // Blocks of CURVE_BLOCK segments of the longest curve (at least 1).
    blocks: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> params: TubeParams;
// Window points (xyzw as f32 bits), then the segment records (two vec4 each), the curve records
// (two vec4 each, one more for the totals) and the ring table (cos, sin of 2 pi j / N).
@group(0) @binding(1) var<storage, read> inputs: array<vec4<u32>>;
// The passes' words: SAMPLE_WORDS a sample, SEGMENT_WORDS a segment, CURVE_WORDS a curve, then
// the status copy and the block walked; tube/work.wgsl names them.
@group(0) @binding(2) var<storage, read_write> work: array<vec4<u32>>;
// A vertex as two vec4: (position, normal.x), (normal.yz, texcoord).
@group(0) @binding(3) var<storage, read_write> vertices: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> indices: array<u32>;
// [0, 5) DrawIndexedIndirectArgs, [8, 16) the status (STATUS_* in shared/mesh_draw.wgsl).
@group(0) @binding(5) var<storage, read_write> draw: array<atomic<u32>>;

const NONE: u32 = 0xffffffffu;
// The host records' flags (src/gpu/tube/mesh.rs): a curve's CURVE_CLOSED (1, which write_rings
// adds to count the seam ring) and CURVE_DEGENERATE, a segment's SEGMENT_LAST_OPEN.
const CURVE_CLOSED: u32 = 1u;
const SEGMENT_LAST_OPEN: u32 = 2u;
const CURVE_DEGENERATE: u32 = 4u;

// The invocation's item: x then z (a dispatch of more than 65535 workgroups).
fn item(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.z * groups.x * WORKGROUP_SIZE + id.x;
}

// Host records.
struct SegmentRecord {
    first_point: u32,
    curve: u32,
    first_sample: u32,
    // Samples written: n_i, plus the end point for an open curve's last segment.
    count: u32,
    // n_i, the u denominator.
    samples: u32,
    in_curve: u32,
    flags: u32,
}

fn segment_record(s: u32) -> SegmentRecord {
    let w = record_words(params.segment_table, s);
    return SegmentRecord(w[0].x, w[0].y, w[0].z, w[0].w, w[1].x, w[1].y, w[1].z);
}

// Record i of a table of two vec4 a record.
fn record_words(table: u32, i: u32) -> array<vec4<u32>, 2> {
    return array<vec4<u32>, 2>(inputs[table + 2u * i], inputs[table + 2u * i + 1u]);
}

struct CurveRecord {
    first_segment: u32,
    segments: u32,
    first_sample: u32,
    samples: u32,
    vertex_base: u32,
    index_base: u32,
    flags: u32,
}

// Curve c's record; c = params.curves is the totals (where a curve after the last would start).
fn curve_record(c: u32) -> CurveRecord {
    let w = record_words(params.curve_table, c);
    return CurveRecord(w[0].x, w[0].y, w[0].z, w[0].w, w[1].x, w[1].y, w[1].z);
}

fn load_point(i: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(inputs[i]);
}
