//! The scalar curve math every CPU path shares, function by function the mirror of
//! shaders/shared/cardinal.wgsl (same order of arithmetic): the bases, the tangents of
//! non-uniform parameterizations, and a point or tangent of one segment. Not public: tests reach
//! it through `internals`.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::output::sample_u;

/// The float types the CPU paths run in: `f32` (fast path) and `f64` (reference).
pub trait Real:
    Copy
    + Default
    + PartialOrd
    + From<f32>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The gap between 1 and the next value: tolerance mode's rounding margins are multiples of it.
    const EPSILON: Self;
    /// `self` to the power `e`.
    fn powf(self, e: Self) -> Self;
    /// The square root.
    fn sqrt(self) -> Self;
    /// The magnitude.
    fn abs(self) -> Self;
    /// The larger of `self` and `other` (neither is NaN here).
    fn max(self, other: Self) -> Self;
    /// As an f64, exactly.
    fn to_f64(self) -> f64;

    /// Two 2D points per step: `out[4m + l] = sum_r pairs[m][r][l] q[r][l]`, lanes
    /// (x_j, y_j, x_j+1, y_j+1), left to right as `weighted`. f32 runs it four-wide in SIMD.
    fn weighted_pairs(q: &[[Self; 4]; 4], pairs: &[[[Self; 4]; 4]], out: &mut [Self]) {
        for (dst, w) in out.chunks_exact_mut(4).zip(pairs) {
            for l in 0..4 {
                dst[l] = w[0][l] * q[0][l] + w[1][l] * q[1][l] + w[2][l] * q[2][l] + w[3][l] * q[3][l];
            }
        }
    }

    /// 4D points: `out[4j + c] = sum_r weights[j][r] q[r][c]`, left to right as `weighted`.
    /// f32 runs it four-wide in SIMD.
    fn weighted_quads(q: &[[Self; 4]; 4], weights: &[[Self; 4]], out: &mut [Self]) {
        for (dst, w) in out.chunks_exact_mut(4).zip(weights) {
            for c in 0..4 {
                dst[c] = w[0] * q[0][c] + w[1] * q[1][c] + w[2] * q[2][c] + w[3] * q[3][c];
            }
        }
    }
}
/// The methods both floats take from std, word for word.
macro_rules! std_float_methods {
    ($t:ty) => {
        const EPSILON: Self = <$t>::EPSILON;
        fn powf(self, e: Self) -> Self {
            <$t>::powf(self, e)
        }
        fn sqrt(self) -> Self {
            <$t>::sqrt(self)
        }
        fn abs(self) -> Self {
            <$t>::abs(self)
        }
        fn max(self, other: Self) -> Self {
            <$t>::max(self, other)
        }
        fn to_f64(self) -> f64 {
            f64::from(self)
        }
    };
}

impl Real for f32 {
    std_float_methods!(f32);

    fn weighted_pairs(q: &[[f32; 4]; 4], pairs: &[[[f32; 4]; 4]], out: &mut [f32]) {
        use glam::Vec4;
        let q = q.map(Vec4::from_array);
        for (dst, w) in out.chunks_exact_mut(4).zip(pairs) {
            let w = w.map(Vec4::from_array);
            let v = w[0] * q[0] + w[1] * q[1] + w[2] * q[2] + w[3] * q[3];
            dst.copy_from_slice(&v.to_array());
        }
    }

    fn weighted_quads(q: &[[f32; 4]; 4], weights: &[[f32; 4]], out: &mut [f32]) {
        use glam::Vec4;
        let q = q.map(Vec4::from_array);
        for (dst, w) in out.chunks_exact_mut(4).zip(weights) {
            let v = Vec4::splat(w[0]) * q[0]
                + Vec4::splat(w[1]) * q[1]
                + Vec4::splat(w[2]) * q[2]
                + Vec4::splat(w[3]) * q[3];
            dst.copy_from_slice(&v.to_array());
        }
    }
}
impl Real for f64 {
    std_float_methods!(f64);
}

/// The four control points a segment reads, `D` components each: P_{i-1}, P_i, P_{i+1}, P_{i+2}.
pub type Window<T, const D: usize> = [[T; D]; 4];

/// The cardinal basis eta(u) for tension k: weights of P_{i-1}, P_i, P_{i+1}, P_{i+2}.
/// Mirrors `cardinal_basis` in shaders/shared/cardinal.wgsl.
pub fn cardinal_basis<T: Real>(u: T, k: T) -> [T; 4] {
    let (one, two, three) = (T::from(1.0), T::from(2.0), T::from(3.0));
    let u2 = u * u;
    let u3 = u2 * u;
    [
        -k * u + two * k * u2 - k * u3,
        one + (k - three) * u2 + (two - k) * u3,
        k * u + (three - two * k) * u2 + (k - two) * u3,
        -k * u2 + k * u3,
    ]
}

/// d eta / du. Mirrors `cardinal_basis_derivative`.
pub fn cardinal_basis_derivative<T: Real>(u: T, k: T) -> [T; 4] {
    let (two, three, four) = (T::from(2.0), T::from(3.0), T::from(4.0));
    let u2 = u * u;
    [
        -k + four * k * u - three * k * u2,
        two * (k - three) * u + three * (two - k) * u2,
        k + two * (three - two * k) * u + three * (k - two) * u2,
        -two * k * u + three * k * u2,
    ]
}

/// The cubic Hermite basis: weights of P_i, T_i, P_{i+1}, T_{i+1}. Mirrors `hermite_basis`.
pub fn hermite_basis<T: Real>(u: T) -> [T; 4] {
    let (one, two, three) = (T::from(1.0), T::from(2.0), T::from(3.0));
    let u2 = u * u;
    let u3 = u2 * u;
    [two * u3 - three * u2 + one, u3 - two * u2 + u, -two * u3 + three * u2, u3 - u2]
}

/// d hermite_basis / du. Mirrors `hermite_basis_derivative`.
pub fn hermite_basis_derivative<T: Real>(u: T) -> [T; 4] {
    let (one, two, three, four, six) = (T::from(1.0), T::from(2.0), T::from(3.0), T::from(4.0), T::from(6.0));
    let u2 = u * u;
    [six * u2 - six * u, three * u2 - four * u + one, -six * u2 + six * u, three * u2 - two * u]
}

/// One component of sum w_j q_j. Mirrors `weighted` in shaders/shared/cardinal.wgsl.
#[inline(always)]
pub fn weighted<T: Real>(q: [T; 4], w: [T; 4]) -> T {
    w[0] * q[0] + w[1] * q[1] + w[2] * q[2] + w[3] * q[3]
}

/// A knot interval |b - a|^alpha. Mirrors `knot_interval`: |d|^2 would overflow f32 for
/// differences near 1e19 and underflow near 1e-19, so outside [2^-60, 2^60] the length is taken
/// of d scaled exactly by 2^-64 (2^64) and scaled back.
fn knot_interval<T: Real, const D: usize>(a: &[T; D], b: &[T; D], alpha: T) -> T {
    let d: [T; D] = std::array::from_fn(|c| b[c] - a[c]);
    let m = d.iter().fold(T::default(), |m, &v| m.max(v.abs()));
    let (big, small) = (T::from(KNOT_SCALE_THRESHOLD), T::from(1.0 / KNOT_SCALE_THRESHOLD));
    if m > big || m < small {
        let scale = T::from(if m > T::from(1.0) { 1.0 / KNOT_SCALE } else { KNOT_SCALE });
        let squared = (0..D).fold(T::default(), |s, c| s + (d[c] * scale) * (d[c] * scale));
        return (squared.sqrt() / scale).powf(alpha);
    }
    let squared = (0..D).fold(T::default(), |s, c| s + d[c] * d[c]);
    squared.powf(T::from(0.5) * alpha)
}

/// Beyond this largest |component| (or below its inverse) [`knot_interval`] scales: 2^60.
const KNOT_SCALE_THRESHOLD: f32 = (1u64 << 60) as f32;
/// The exact power of two it scales by: 2^64.
const KNOT_SCALE: f32 = 18446744073709551616.0;

/// The segment's tangents T_i, T_{i+1} for u in [0, 1] with non-uniform knots (alpha > 0), as
/// three.js's `initNonuniformCatmullRom`, times 2k. Mirrors `nonuniform_tangents`.
pub fn nonuniform_tangents<T: Real, const D: usize>(w: &Window<T, D>, k: T, alpha: T) -> [[T; D]; 2] {
    let guard = T::from(1e-4);
    let mut dt0 = knot_interval(&w[0], &w[1], alpha);
    let mut dt1 = knot_interval(&w[1], &w[2], alpha);
    let mut dt2 = knot_interval(&w[2], &w[3], alpha);
    if dt1 < guard {
        dt1 = T::from(1.0);
    }
    if dt0 < guard {
        dt0 = dt1;
    }
    if dt2 < guard {
        dt2 = dt1;
    }
    let scale = dt1 * T::from(2.0) * k;
    let t1 = std::array::from_fn(|c| {
        ((w[1][c] - w[0][c]) / dt0 - (w[2][c] - w[0][c]) / (dt0 + dt1) + (w[2][c] - w[1][c]) / dt1) * scale
    });
    let t2 = std::array::from_fn(|c| {
        ((w[2][c] - w[1][c]) / dt1 - (w[3][c] - w[1][c]) / (dt1 + dt2) + (w[3][c] - w[2][c]) / dt2) * scale
    });
    [t1, t2]
}

/// The segment's own end tangents T_i, T_{i+1} (dF/du at u = 0 and 1): k (P_{i+1} - P_{i-1}) and
/// k (P_{i+2} - P_i) for alpha = 0, else [`nonuniform_tangents`].
pub fn segment_tangents<T: Real, const D: usize>(w: &Window<T, D>, k: T, alpha: T) -> [[T; D]; 2] {
    if alpha == T::default() {
        [std::array::from_fn(|c| k * (w[2][c] - w[0][c])), std::array::from_fn(|c| k * (w[3][c] - w[1][c]))]
    } else {
        nonuniform_tangents(w, k, alpha)
    }
}

/// What a segment's basis weights multiply: its window for the cardinal basis (alpha = 0), else
/// P_i, T_i, P_{i+1}, T_{i+1} for the Hermite basis. Mirrors `basis_inputs` in shaders/shared/cardinal.wgsl.
pub fn basis_inputs<T: Real, const D: usize>(w: &Window<T, D>, t: &[[T; D]; 2], alpha: T) -> Window<T, D> {
    if alpha == T::default() { *w } else { [w[1], t[0], w[2], t[1]] }
}

/// `sum_r basis[r] q[r]`, per component: [`weighted`] over a segment's basis inputs.
pub(crate) fn weighted_inputs<T: Real, const D: usize>(q: &Window<T, D>, basis: [T; 4]) -> [T; D] {
    std::array::from_fn(|c| weighted([q[0][c], q[1][c], q[2][c], q[3][c]], basis))
}

/// Sample j of a segment: the control points themselves at u = 0 and u = 1 (bit for bit); in
/// between the cardinal basis over the window (alpha = 0) or the Hermite cubic with the
/// segment's tangents `t` (alpha > 0). Mirrors `sample_point` in shaders/shared/cardinal.wgsl.
pub fn sample_point<T: Real, const D: usize>(
    w: &Window<T, D>,
    t: &[[T; D]; 2],
    j: u32,
    samples: u32,
    k: T,
    alpha: T,
) -> [T; D] {
    if j == 0 {
        return w[1];
    }
    if j == samples {
        return w[2];
    }
    let u = T::from(sample_u(j, samples));
    let basis = if alpha == T::default() { cardinal_basis(u, k) } else { hermite_basis(u) };
    weighted_inputs(&basis_inputs(w, t, alpha), basis)
}

/// dF/du at sample j, zeros as +0. Mirrors `sample_tangent` in shaders/shared/cardinal.wgsl.
pub fn sample_tangent<T: Real, const D: usize>(
    w: &Window<T, D>,
    t: &[[T; D]; 2],
    j: u32,
    samples: u32,
    k: T,
    alpha: T,
) -> [T; D] {
    let u = T::from(sample_u(j, samples));
    let basis = if alpha == T::default() { cardinal_basis_derivative(u, k) } else { hermite_basis_derivative(u) };
    let mut tangent = weighted_inputs(&basis_inputs(w, t, alpha), basis);
    unsigned_zeros(&mut tangent);
    tangent
}

/// The point at any u in [0, 1] (spacing mode's inverted u): the control points themselves at
/// u = 0 and u = 1 (bit for bit, as [`sample_point`] at j = 0 and j = S), else the basis.
pub fn point_at<T: Real, const D: usize>(w: &Window<T, D>, t: &[[T; D]; 2], u: T, k: T, alpha: T) -> [T; D] {
    if u == T::default() {
        return w[1];
    }
    if u == T::from(1.0) {
        return w[2];
    }
    let basis = if alpha == T::default() { cardinal_basis(u, k) } else { hermite_basis(u) };
    weighted_inputs(&basis_inputs(w, t, alpha), basis)
}

/// dF/du at any u, zeros as +0 (as [`sample_tangent`]).
pub fn tangent_at<T: Real, const D: usize>(w: &Window<T, D>, t: &[[T; D]; 2], u: T, k: T, alpha: T) -> [T; D] {
    let basis = if alpha == T::default() { cardinal_basis_derivative(u, k) } else { hermite_basis_derivative(u) };
    let mut tangent = weighted_inputs(&basis_inputs(w, t, alpha), basis);
    unsigned_zeros(&mut tangent);
    tangent
}

/// Every zero of `values` as +0: a zero tangent's sign is not kept by GPU compilers, so the
/// shader writes +0 (on the bits) and so does the CPU. Mirrors `unsigned_zeros`.
#[inline(always)]
pub(crate) fn unsigned_zeros<T: Real>(values: &mut [T]) {
    for v in values {
        if *v == T::default() {
            *v = T::default();
        }
    }
}
