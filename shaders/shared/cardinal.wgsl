// Cardinal-spline math shared by the entry points. Mirrored function by function in src/cpu.rs.

// The four control points a segment reads: P_{i-1}, P_i, P_{i+1}, P_{i+2}.
struct Window {
    p0: vec4<f32>,
    p1: vec4<f32>,
    p2: vec4<f32>,
    p3: vec4<f32>,
}

// The parameter of sample j of S. Mirrors `sample_u` in src/output.rs.
fn sample_u(j: u32, samples: u32) -> f32 {
    return f32(j) / f32(samples);
}

// The cardinal basis eta(u) for tension k: weights of P_{i-1}, P_i, P_{i+1}, P_{i+2}.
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

// d eta / du.
fn cardinal_basis_derivative(u: f32, k: f32) -> vec4<f32> {
    let u2 = u * u;
    return vec4<f32>(
        -k + 4.0 * k * u - 3.0 * k * u2,
        2.0 * (k - 3.0) * u + 3.0 * (2.0 - k) * u2,
        k + 2.0 * (3.0 - 2.0 * k) * u + 3.0 * (k - 2.0) * u2,
        -2.0 * k * u + 3.0 * k * u2,
    );
}

// The cubic Hermite basis: weights of P_i, T_i, P_{i+1}, T_{i+1}.
fn hermite_basis(u: f32) -> vec4<f32> {
    let u2 = u * u;
    let u3 = u2 * u;
    return vec4<f32>(2.0 * u3 - 3.0 * u2 + 1.0, u3 - 2.0 * u2 + u, -2.0 * u3 + 3.0 * u2, u3 - u2);
}

// d hermite_basis / du.
fn hermite_basis_derivative(u: f32) -> vec4<f32> {
    let u2 = u * u;
    return vec4<f32>(6.0 * u2 - 6.0 * u, 3.0 * u2 - 4.0 * u + 1.0, -6.0 * u2 + 6.0 * u, 3.0 * u2 - 2.0 * u);
}

// sum of w_j q_j. Mirrors `weighted` in src/cpu.rs.
fn weighted(q0: vec4<f32>, q1: vec4<f32>, q2: vec4<f32>, q3: vec4<f32>, w: vec4<f32>) -> vec4<f32> {
    return w.x * q0 + w.y * q1 + w.z * q2 + w.w * q3;
}

// A knot interval |b - a|^alpha (three.js: pow(distanceSquared, alpha / 2)). Mirrors
// `knot_interval` in src/cpu.rs.
fn knot_interval(a: vec4<f32>, b: vec4<f32>, alpha: f32) -> f32 {
    let d = b - a;
    let m = max(max(abs(d.x), abs(d.y)), max(abs(d.z), abs(d.w)));
    // |d|^2 overflows f32 once m nears 2^64 and underflows below 2^-63: outside [2^-60, 2^60]
    // the length is taken of d scaled by 2^-64 (2^64), exactly, and scaled back.
    if m > 0x1p60f || m < 0x1p-60f {
        let scale = select(0x1p64f, 0x1p-64f, m > 1.0);
        let s = d * scale;
        return pow(sqrt(dot(s, s)) / scale, alpha);
    }
    return pow(dot(d, d), 0.5 * alpha);
}

// The segment's tangents T_i, T_{i+1} for u in [0, 1] with non-uniform knots (alpha > 0),
// as three.js's initNonuniformCatmullRom, times 2k. Mirrors `nonuniform_tangents` in src/cpu.rs.
fn nonuniform_tangents(w: Window, k: f32, alpha: f32) -> array<vec4<f32>, 2> {
    var dt0 = knot_interval(w.p0, w.p1, alpha);
    var dt1 = knot_interval(w.p1, w.p2, alpha);
    var dt2 = knot_interval(w.p2, w.p3, alpha);
    // three.js's guard for repeated points.
    if dt1 < 1e-4 {
        dt1 = 1.0;
    }
    if dt0 < 1e-4 {
        dt0 = dt1;
    }
    if dt2 < 1e-4 {
        dt2 = dt1;
    }
    let t1 = (w.p1 - w.p0) / dt0 - (w.p2 - w.p0) / (dt0 + dt1) + (w.p2 - w.p1) / dt1;
    let t2 = (w.p2 - w.p1) / dt1 - (w.p3 - w.p1) / (dt1 + dt2) + (w.p3 - w.p2) / dt2;
    return array<vec4<f32>, 2>(t1 * (dt1 * 2.0 * k), t2 * (dt1 * 2.0 * k));
}

// What a segment's basis weights multiply: its window for the cardinal basis (alpha = 0), else
// P_i, T_i, P_{i+1}, T_{i+1} for the Hermite basis. A per-segment choice, made once per segment.
fn basis_inputs(w: Window, t: array<vec4<f32>, 2>, alpha: f32) -> Window {
    if alpha == 0.0 {
        return w;
    }
    return Window(w.p1, t[0], w.p2, t[1]);
}

// Sample j of a segment from its basis inputs q and end points p1, p2: the control points
// themselves at u = 0 and u = 1 (bit for bit), in between the weighted sum of the cardinal basis
// (alpha = 0) or the Hermite basis. Branch-free, so that invocations evaluating the same j
// share the basis whatever their segment.
fn sample_point_from(q: Window, p1: vec4<f32>, p2: vec4<f32>, j: u32, samples: u32, k: f32, alpha: f32) -> vec4<f32> {
    let u = sample_u(j, samples);
    let basis = select(hermite_basis(u), cardinal_basis(u, k), alpha == 0.0);
    let v = weighted(q.p0, q.p1, q.p2, q.p3, basis);
    return select(select(v, p2, j == samples), p1, j == 0u);
}

// v with +0 for every zero. A zero tangent (tension 0) is a sum of zero products whose sign GPU
// compilers need not keep (they may reorder or fuse it, or fold x + 0.0), so both backends
// write +0. Done on the bits, which no float optimisation touches. Mirrors `unsigned_zeros` in
// src/cpu.rs.
fn unsigned_zeros(v: vec4<f32>) -> vec4<f32> {
    let bits = bitcast<vec4<u32>>(v);
    let zero = (bits & vec4<u32>(0x7fffffffu)) == vec4<u32>(0u);
    return bitcast<vec4<f32>>(select(bits, vec4<u32>(0u), zero));
}

// dF/du at sample j from the segment's basis inputs q, zeros as +0.
fn sample_tangent_from(q: Window, j: u32, samples: u32, k: f32, alpha: f32) -> vec4<f32> {
    let u = sample_u(j, samples);
    let basis = select(hermite_basis_derivative(u), cardinal_basis_derivative(u, k), alpha == 0.0);
    return unsigned_zeros(weighted(q.p0, q.p1, q.p2, q.p3, basis));
}

// Sample j of a segment: the control points themselves at u = 0 and u = 1 (bit for bit);
// in between the cardinal basis over the window (alpha = 0) or the Hermite cubic with tangents
// t (alpha > 0). Mirrors `sample_point` in src/cpu.rs.
fn sample_point(w: Window, t: array<vec4<f32>, 2>, j: u32, samples: u32, k: f32, alpha: f32) -> vec4<f32> {
    return sample_point_from(basis_inputs(w, t, alpha), w.p1, w.p2, j, samples, k, alpha);
}

// dF/du at sample j. Mirrors `sample_tangent` in src/cpu.rs.
fn sample_tangent(w: Window, t: array<vec4<f32>, 2>, j: u32, samples: u32, k: f32, alpha: f32) -> vec4<f32> {
    return sample_tangent_from(basis_inputs(w, t, alpha), j, samples, k, alpha);
}
