// #import tube/rings

// Pass 9: a closed curve's seam ring (ring 0 copied), an open curve's flat caps or round caps'
// latitude rings and poles. Vertex order and counts are the CPU mesh's (src/tube/mesh.rs).

// Triangles fanning from `hub` to ring `ring` from index `at`: (hub, b, a) at the start cap,
// (hub, a, b) at the end (a disc's centre comes first), or (b, a, hub), (a, b, hub) (a pole last).
fn put_fan(at: u32, hub: u32, ring: u32, at_end: bool, hub_first: bool) {
    for (var j = 0u; j < params.radial; j++) {
        let o = at + 3u * j;
        let a = ring + j;
        let b = ring + j + 1u;
        var tri = vec3<u32>(b, a, hub);
        if at_end {
            tri = vec3<u32>(a, b, hub);
        }
        if hub_first {
            tri = vec3<u32>(hub, tri.x, tri.y);
        }
        indices[o] = tri.x;
        indices[o + 1u] = tri.y;
        indices[o + 2u] = tri.z;
    }
}

// Where an open curve's cap goes: its end sample, the tube's ring there, the cap's first vertex
// and first index (caps of `cap_vertices` and `cap_indices` each, the start cap's first).
struct CapPlace {
    sample: u32,
    ring_start: u32,
    vertex: u32,
    index: u32,
}

fn cap_place(curve: CurveRecord, at_end: bool, cap_vertices: u32, cap_indices: u32) -> CapPlace {
    let ring = params.radial + 1u;
    let last = curve.samples - 1u;
    let place = CapPlace(curve.first_sample, curve.vertex_base, curve.vertex_base + curve.samples * ring,
        curve.index_base + last * 6u * params.radial);
    if !at_end {
        return place;
    }
    return CapPlace(place.sample + last, place.ring_start + last * ring, place.vertex + cap_vertices,
        place.index + cap_indices);
}

// A disc: a centre vertex and the end ring's positions again, the outward tangent as normal.
fn put_flat_cap(curve: CurveRecord, c: u32, at_end: bool) {
    let n = params.radial;
    let place = cap_place(curve, at_end, n + 2u, 3u * n);
    let f = frame_at(place.sample, curve, c);
    let outward = select(-f.t, f.t, at_end);
    put_vertex(place.vertex, f.x, outward, vec2<f32>(0.5, f.v));
    for (var j = 0u; j <= n; j++) {
        let p = vertices[2u * (place.ring_start + j)];
        let q = vertices[2u * (place.ring_start + j) + 1u];
        put_vertex(place.vertex + 1u + j, p.xyz, outward, q.zw);
    }
    put_fan(place.index, place.vertex, place.vertex + 1u, at_end, true);
}

// Latitude ring k (1..m - 1) of a round cap and the quads to the ring before, or its pole
// (k = m) and the triangles to the last latitude ring.
fn put_round_cap(curve: CurveRecord, c: u32, at_end: bool, k: u32) {
    let ring = params.radial + 1u;
    let n = params.radial;
    let m = params.latitudes;
    let place = cap_place(curve, at_end, (m - 1u) * ring + 1u, (m - 1u) * 6u * n + 3u * n);
    let f = frame_at(place.sample, curve, c);
    let outward = select(-f.t, f.t, at_end);
    let phi = (1.5707963267948966 / f32(m)) * f32(k);
    var v = f.v;
    if params.along == 0u {
        v = select(f.v - params.radius * phi, f.v + params.radius * phi, at_end);
    }
    var previous = place.ring_start;
    if k > 1u {
        previous = place.vertex + (k - 2u) * ring;
    }
    let start = place.vertex + (k - 1u) * ring;
    let at = place.index + (k - 1u) * 6u * n;
    if k < m {
        put_ring(start, f, cos(phi), sin(phi), outward, v);
        if at_end {
            put_quads(at, previous, start);
        } else {
            put_quads(at, start, previous);
        }
        return;
    }
    put_vertex(start, f.x + outward * params.radius, outward, vec2<f32>(0.5, v));
    put_fan(at, start, previous, at_end, false);
}

// Pass 9, a curve drawn and a job per invocation (the dispatch's y is the job).
@compute @workgroup_size(64)
fn write_ends(@builtin(global_invocation_id) id: vec3<u32>) {
    let c = id.x;
    let job = id.y;
    if c >= curves_drawn() {
        return;
    }
    let curve = curve_record(c);
    let ring = params.radial + 1u;
    if (curve.flags & CURVE_CLOSED) != 0u {
        if job != 0u {
            return;
        }
        // The seam: ring 0 again, bit for bit, with the along coordinate of a full turn.
        let seam = curve.vertex_base + curve.samples * ring;
        var v = curve_length(c);
        if params.along == 1u {
            v = f32(curve.segments);
        }
        for (var j = 0u; j < ring; j++) {
            let p = vertices[2u * (curve.vertex_base + j)];
            let q = vertices[2u * (curve.vertex_base + j) + 1u];
            vertices[2u * (seam + j)] = p;
            vertices[2u * (seam + j) + 1u] = vec4<f32>(q.xyz, v);
        }
        return;
    }
    if params.caps == 1u && job < 2u {
        put_flat_cap(curve, c, job == 1u);
    } else if params.caps == 2u && job < 2u * params.latitudes {
        let at_end = job >= params.latitudes;
        put_round_cap(curve, c, at_end, job % params.latitudes + 1u);
    }
}
