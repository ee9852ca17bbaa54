// The tessellate kernel's output as f32s: for an output whose buffer ends inside the last
// 16-byte vector its points touch, which a vector binding could not cover.

@group(1) @binding(0) var<storage, read_write> positions: array<f32>;
@group(1) @binding(2) var<storage, read_write> tangents: array<f32>;

// Binding floats 4 v .. 4 v + 3.
fn store_vector(v: u32, value: vec4<f32>, tangent: bool) {
    for (var i = 0u; i < 4u; i++) {
        store_float(4u * v + i, value[i], tangent);
    }
}

// Binding float f.
fn store_float(f: u32, value: f32, tangent: bool) {
    if tangent {
        tangents[f] = value;
    } else {
        positions[f] = value;
    }
}
