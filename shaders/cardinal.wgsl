// Cardinal-spline math shared by the entry points. Mirrored function by function in src/cpu.rs.

// The parameter of sample j of S. Mirrors `sample_u` in src/output.rs.
fn sample_u(j: u32, samples: u32) -> f32 {
    return f32(j) / f32(samples);
}

// The cardinal basis eta(u) for tension k: weights of P_{i-1}, P_i, P_{i+1}, P_{i+2}.
// Mirrors `cardinal_basis` in src/cpu.rs.
fn cardinal_basis(u: f32, k: f32) -> vec4<f32> {
    let u2 = u * u;
    let u3 = u2 * u;
    return vec4<f32>(
        -k * u + 2.0 * k * u2 - k * u3,
        1.0 + (k - 3.0) * u2 + (2.0 - k) * u3,
        k * u + (3.0 - 2.0 * k) * u2 + (k - 2.0) * u3,
        -k * u2 + k * u3,
    );
}

// The point of a segment with window p0..p3 and basis weights w. Mirrors `evaluate_window`.
fn evaluate_window(p0: vec4<f32>, p1: vec4<f32>, p2: vec4<f32>, p3: vec4<f32>, w: vec4<f32>) -> vec4<f32> {
    return w.x * p0 + w.y * p1 + w.z * p2 + w.w * p3;
}

// Sample j of a segment: the control points themselves at u = 0 and u = 1 (bit for bit),
// the basis in between. Mirrors `sample_segment` in src/cpu.rs.
fn sample_segment(p0: vec4<f32>, p1: vec4<f32>, p2: vec4<f32>, p3: vec4<f32>, j: u32, samples: u32, k: f32) -> vec4<f32> {
    if j == 0u {
        return p1;
    }
    if j == samples {
        return p2;
    }
    return evaluate_window(p0, p1, p2, p3, cardinal_basis(sample_u(j, samples), k));
}
