// Vector helpers of the tube passes, and rotations about a tangent as unit complex numbers.

fn is_zero(v: vec3<f32>) -> bool {
    return all(v == vec3<f32>(0.0));
}

// v / |v|, scaled by its largest component first so that tiny tangents do not underflow; zero
// for a zero vector.
fn unit(v: vec3<f32>) -> vec3<f32> {
    let m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if m == 0.0 {
        return vec3<f32>(0.0);
    }
    let w = v / m;
    return w / sqrt(dot(w, w));
}

// |v| without overflow or underflow in f32 (coordinates up to 1e30).
fn safe_length(v: vec3<f32>) -> f32 {
    let m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if m == 0.0 {
        return 0.0;
    }
    return m * length(v / m);
}

// Rotations about a tangent are unit complex numbers (cos, sin): summed as products, they keep
// their rounding at f32's epsilon a step where an angle summed over thousands of segments grows
// and loses bits.

// r (perpendicular to t) turned by z = (cos, sin) about t.
fn rotate(r: vec3<f32>, t: vec3<f32>, z: vec2<f32>) -> vec3<f32> {
    return r * z.x + cross(t, r) * z.y;
}

// The rotation about t from a to b (both unit and perpendicular to t).
fn rotation_about(a: vec3<f32>, b: vec3<f32>, t: vec3<f32>) -> vec2<f32> {
    let z = vec2<f32>(dot(a, b), dot(t, cross(a, b)));
    return z / length(z);
}

// The product of two rotations, renormalized.
fn compose(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let z = vec2<f32>(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
    return z / length(z);
}
