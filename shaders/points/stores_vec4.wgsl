// The tessellate kernel's output as 16-byte vectors: its fast stores. The bindings cover whole
// vectors; the kernel writes only its own floats.

@group(1) @binding(0) var<storage, read_write> positions: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read_write> tangents: array<vec4<f32>>;

// Binding floats 4 v .. 4 v + 3.
fn store_vector(v: u32, value: vec4<f32>, tangent: bool) {
    if tangent {
        tangents[v] = value;
    } else {
        positions[v] = value;
    }
}

// Binding float f alone (the other floats of its vector may be another invocation's). This
// relies on a store to one component of a storage vector writing only that component, which
// naga's SPIR-V, GLSL and HLSL output do; WGSL's memory model allows an implementation to
// rewrite the whole vector. Untested on Metal.
fn store_float(f: u32, value: f32, tangent: bool) {
    if tangent {
        tangents[f >> 2u][f & 3u] = value;
    } else {
        positions[f >> 2u][f & 3u] = value;
    }
}
