// The tessellate kernel's output as f32s: for an output whose buffer ends inside the last
// 16-byte vector its points touch, which a vector binding could not cover.

@group(1) @binding(0) var<storage, read_write> positions: array<f32>;
@group(1) @binding(2) var<storage, read_write> tangents: array<f32>;

// Stores the 4 floats from chunk float f, none at or past `limit`, one by one.
fn store(f: u32, v: vec4<f32>, limit: u32, tangent: bool) {
    var g = output.float_offset + f;
    if tangent {
        g = output.tangent_float_offset + f;
    }
    for (var i = 0u; i < 4u; i++) {
        if f + i < limit {
            if tangent {
                tangents[g + i] = v[i];
            } else {
                positions[g + i] = v[i];
            }
        }
    }
}
