// #import tube/work
// #import tube/math

// Pass 8 and what the caps (tube/ends.wgsl) share with it: a sample's frame, its ring of
// vertices, the quads between rings. Vertex order and counts are the CPU mesh's
// (src/tube/mesh.rs).

// A sample's frame: position, unit tangent, reference vector, texture coordinate along.
struct Frame {
    x: vec3<f32>,
    t: vec3<f32>,
    r: vec3<f32>,
    v: f32,
}

// Sample i's frame: its segment's frame (SAMPLE_FRAME) turned by the segment's starting rotation
// (SEGMENT_FRAME) and, round a closed curve, by the seam angle spread in proportion to arc length.
fn frame_at(i: u32, curve: CurveRecord, curve_index: u32) -> Frame {
    let a = load_work(sample_word(i, SAMPLE_POINT));
    let b = load_work(sample_word(i, SAMPLE_TANGENT));
    let local = load_work(sample_word(i, SAMPLE_FRAME));
    let s = bitcast<u32>(b.w);
    let segment = load_work(segment_word(s, SEGMENT_FRAME));
    let arc = segment.z + local.w;
    var z = segment.xy;
    if (curve.flags & CURVE_CLOSED) != 0u {
        let whole = curve_length(curve_index);
        if whole > 0.0 {
            let spread = curve_seam_angle(curve_index) * (arc / whole);
            z = compose(z, vec2<f32>(cos(spread), sin(spread)));
        }
    }
    var v = arc;
    if params.along == 1u {
        v = a.w;
    }
    return Frame(a.xyz, b.xyz, rotate(local.xyz, b.xyz, z), v);
}

fn put_vertex(index: u32, p: vec3<f32>, n: vec3<f32>, uv: vec2<f32>) {
    vertices[2u * index] = vec4<f32>(p, n.x);
    vertices[2u * index + 1u] = vec4<f32>(n.yz, uv);
}

fn around(j: u32) -> vec2<f32> {
    return bitcast<vec2<f32>>(inputs[params.around_table + j % params.radial].xy);
}

// A ring of N + 1 vertices from `base`, its normals the tube's turned by phi towards `outward`
// (cos, sin given; 1, 0 on the tube itself); the last repeats the first with around = 1.
fn put_ring(base: u32, f: Frame, cp: f32, sp: f32, outward: vec3<f32>, v: f32) {
    let n = params.radial;
    let side = cross(f.t, f.r);
    for (var j = 0u; j <= n; j++) {
        // j = N repeats j = 0: the same arithmetic, so the same bits.
        let cs = around(j);
        let normal = (f.r * cs.x + side * cs.y) * cp + outward * sp;
        let u = select(f32(j) / f32(n), 1.0, j == n);
        put_vertex(base + j, f.x + normal * params.radius, normal, vec2<f32>(u, v));
    }
}

// Two triangles per quad between ring a and the next ring b along +t, from index `at`.
fn put_quads(at: u32, a: u32, b: u32) {
    for (var j = 0u; j < params.radial; j++) {
        let o = at + 6u * j;
        indices[o] = a + j;
        indices[o + 1u] = a + j + 1u;
        indices[o + 2u] = b + j;
        indices[o + 3u] = a + j + 1u;
        indices[o + 4u] = b + j + 1u;
        indices[o + 5u] = b + j;
    }
}

// Pass 8, a sample per invocation of the curves drawn: its ring of N + 1 vertices and the quads
// to the next.
@compute @workgroup_size(64)
fn write_rings(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = item(id, groups);
    if i >= params.samples {
        return;
    }
    let s = sample_segment(i);
    let g = segment_record(s);
    if g.curve >= curves_drawn() {
        return;
    }
    let curve = curve_record(g.curve);
    let ring = params.radial + 1u;
    let rings = curve.samples + (curve.flags & CURVE_CLOSED);
    let k = i - curve.first_sample;
    let base = curve.vertex_base + k * ring;
    let f = frame_at(i, curve, g.curve);
    put_ring(base, f, 1.0, 0.0, vec3<f32>(0.0), f.v);
    if k + 1u < rings {
        put_quads(curve.index_base + k * 6u * params.radial, base, base + ring);
    }
}
