//! Rotation-minimizing frames by double reflection (Wang, Jüttler, Zheng and Liu, "Computation
//! of rotation minimizing frames", ACM TOG 27(1), 2008), in f64.
//!
//! From frame (t_i, r_i) at x_i to x_{i+1} with unit tangent t_{i+1}: reflect r_i and t_i in the
//! plane bisecting x_i x_{i+1}, then reflect again in the plane that takes the reflected tangent
//! onto t_{i+1}. Fourth-order accurate in the step, and exact where the curve is straight (both
//! reflections then cancel), so a frame neither twists nor flips where the curvature vanishes.

/// A 3-vector in f64.
pub type V3 = [f64; 3];

pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
/// `a / |a|`, or `None` for a zero (or non-finite) vector.
pub(crate) fn unit(a: V3) -> Option<V3> {
    let n = norm(a);
    (n > 0.0 && n.is_finite()).then(|| scale(a, 1.0 / n))
}

/// A unit vector perpendicular to the unit vector `t`: t crossed with the axis it is least
/// aligned with (never near-parallel, so well conditioned).
pub fn perpendicular(t: V3) -> V3 {
    let a = t.map(f64::abs);
    let axis = if a[0] <= a[1] && a[0] <= a[2] {
        [1.0, 0.0, 0.0]
    } else if a[1] <= a[2] {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    unit(cross(t, axis)).expect("t is a unit vector, not parallel to its least aligned axis")
}

/// One double-reflection step: the reference vector at (`x1`, `t1`) from `r0` at (`x0`, `t0`).
/// Tangents are unit; the result is unit and perpendicular to `t1` (re-orthogonalized, so
/// rounding does not build up along long curves).
pub fn step(x0: V3, t0: V3, r0: V3, x1: V3, t1: V3) -> V3 {
    let v1 = sub(x1, x0);
    let c1 = dot(v1, v1);
    // Always two reflections, so the step is a rotation (the GPU's parallel frames rely on it:
    // a frame turned by theta about t0 comes out turned by theta about t1, not by -theta).
    // Coincident samples have no chord to reflect in: the plane normal to t0 stands in for it.
    let (r_l, t_l) = if c1 > 0.0 {
        (sub(r0, scale(v1, 2.0 / c1 * dot(v1, r0))), sub(t0, scale(v1, 2.0 / c1 * dot(v1, t0))))
    } else {
        (r0, scale(t0, -1.0))
    };
    let mut v2 = sub(t1, t_l);
    let mut c2 = dot(v2, v2);
    if c2 == 0.0 {
        // The first reflection already took t0 onto t1: the second is across a plane through t1,
        // the one normal to the chord's part across t1 (where v2 tends to), else any.
        v2 = sub(v1, scale(t1, dot(v1, t1)));
        c2 = dot(v2, v2);
        if c2 == 0.0 {
            v2 = perpendicular(t1);
            c2 = 1.0;
        }
    }
    let r1 = sub(r_l, scale(v2, 2.0 / c2 * dot(v2, r_l)));
    unit(sub(r1, scale(t1, dot(r1, t1)))).unwrap_or_else(|| perpendicular(t1))
}

/// `r` (perpendicular to the unit `t`) turned by `theta` about `t`.
pub fn rotate(r: V3, t: V3, theta: f64) -> V3 {
    let (sin, cos) = theta.sin_cos();
    add(scale(r, cos), scale(cross(t, r), sin))
}
