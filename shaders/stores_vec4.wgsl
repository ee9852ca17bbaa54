// The tessellate kernel's output as 16-byte vectors: its fast stores. The bindings cover whole
// vectors; `store` writes only the chunk's own floats.

@group(1) @binding(0) var<storage, read_write> positions: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read_write> tangents: array<vec4<f32>>;

// Stores the 4 floats from chunk float f, none at or past `limit`: one 16-byte store where the
// vector is whole and aligned, else component by component (the output's first and last vectors).
fn store(f: u32, v: vec4<f32>, limit: u32, tangent: bool) {
    var g = output.float_offset + f;
    if tangent {
        g = output.tangent_float_offset + f;
    }
    if (g & 3u) == 0u && f + 4u <= limit {
        if tangent {
            tangents[g >> 2u] = v;
        } else {
            positions[g >> 2u] = v;
        }
        return;
    }
    for (var i = 0u; i < 4u; i++) {
        let h = g + i;
        if f + i < limit {
            if tangent {
                tangents[h >> 2u][h & 3u] = v[i];
            } else {
                positions[h >> 2u][h & 3u] = v[i];
            }
        }
    }
}
