//! Tolerance mode's per-segment sample count: a pure function of the segment's window, the one
//! place it is defined (shaders must mirror [`tolerance_samples`] operation for operation).
//!
//! A segment is the cubic F(u) = C0 + C1 u + C2 u^2 + C3 u^3 with F(0) = P_i, F(1) = P_{i+1},
//! F'(0) = T_i, F'(1) = T_{i+1} (the cardinal tangents k (P_{i+1} - P_{i-1}) for alpha = 0, the
//! non-uniform ones otherwise), so with D = P_{i+1} - P_i:
//! F''(0) = 2 C2 = 6D - 4T_i - 2T_{i+1} and F''(1) = 2 C2 + 6 C3 = -6D + 2T_i + 4T_{i+1}.
//! F'' is linear in u, so M = max(|F''(0)|, |F''(1)|) is the largest |F''| on the segment, and a
//! chord over a step h strays at most M h^2 / 8 from the curve: n = ceil(sqrt(M / (8T))) steps of
//! 1 / n keep it within T.

use super::{Real, Window, segment_tangents};
use crate::spline::TessellateOptions;

/// Samples n_i of one segment in tolerance mode, and whether it was clamped to
/// [`TessellateOptions::MAX_SAMPLES`]: the least n >= 1 with n * n >= x (products in `T`), where
/// x is an upper bound on M / (8T) computed in `T` from the window `w` with `scale` = 1 / (8T)
/// rounded up ([`tolerance_scale`]).
///
/// Conservative in f32: each component of F''(0) and F''(1) is bounded by its computed value
/// plus `8 eps` times the sum of its terms' magnitudes (the rounding of D, the tangents and their
/// sums is below `5 eps` of that), and the norm, its scaling by 1 / (8T) and the products n * n
/// by a further factor of `1 + 32 eps`, which also absorbs a GPU's few-ulp `sqrt`. For alpha > 0
/// the tangents' own rounding (powers, quotients) is relative to their terms and is not bounded
/// here; in practice it is far below the margin (tests/tolerance.rs measures the bound).
///
/// To mirror it a shader must do the same operations in the same order: the branch-free sum
/// `(D * 6 - T0 * 4) - T1 * 2`, the magnitude sum, the norm of the components scaled by 2^-64
/// when the largest exceeds 2^60 (as `knot_interval`), the product by the `scale` uniform (never
/// a division, which WGSL does not round exactly) and the same binary search. With IEEE
/// products, sums and comparisons (no fused multiply-add) its counts then equal these; where a
/// compiler fuses or a `sqrt` differs by an ulp, a count can differ by one at a ceiling, and the
/// margin keeps both above the bound.
pub fn tolerance_samples<T: Real, const D: usize>(w: &Window<T, D>, k: T, alpha: T, scale: T) -> (u32, bool) {
    let t = segment_tangents(w, k, alpha);
    let (two, four, six) = (T::from(2.0), T::from(4.0), T::from(6.0));
    let margin = T::from(8.0) * T::EPSILON;
    let (mut start, mut end) = ([T::default(); D], [T::default(); D]);
    for c in 0..D {
        let d = w[2][c] - w[1][c];
        let (dm, t0, t1) = (d.abs() * six, t[0][c].abs(), t[1][c].abs());
        start[c] = ((d * six - t[0][c] * four) - t[1][c] * two).abs() + margin * ((dm + t0 * four) + t1 * two);
        end[c] = ((t[0][c] * two + t[1][c] * four) - d * six).abs() + margin * ((dm + t0 * two) + t1 * four);
    }
    let m = norm(&start).max(norm(&end));
    // A straight segment needs one sample whatever the scale (0 * inf would be NaN).
    let x = if m > T::default() { m * scale * (T::from(1.0) + T::from(32.0) * T::EPSILON) } else { m };
    least_square_root(x)
}

/// |v| of nonnegative components, scaled by 2^-64 when the largest exceeds 2^60 so that the
/// squares do not overflow f32 (the batch's coordinate bound keeps |v| itself finite), and by
/// 2^64 when it is below 2^-60 so that they do not underflow (curves of extent 1e-25 once
/// counted as straight: one sample a segment, 105 times the tolerance off).
fn norm<T: Real, const D: usize>(v: &[T; D]) -> T {
    let largest = v.iter().fold(T::default(), |m, &c| m.max(c));
    let (up, down) = (T::from(18446744073709551616.0), T::from(1.0 / 18446744073709551616.0));
    let (scale, back) = if largest > T::from((1u64 << 60) as f32) {
        (down, up)
    } else if largest < down * T::from(16.0) {
        (up, down)
    } else {
        (T::from(1.0), T::from(1.0))
    };
    let squared = v.iter().fold(T::default(), |s, &c| s + (c * scale) * (c * scale));
    // Scaled back by a product, exact for a power of two (a shader's division may not be).
    squared.sqrt() * back
}

/// The least n in 1..=MAX_SAMPLES with n * n >= x (in `T`), by bisection (17 steps, no sqrt to
/// round differently); MAX_SAMPLES and `true` when none is (x too large, or infinite or NaN).
fn least_square_root<T: Real>(x: T) -> (u32, bool) {
    let max = TessellateOptions::MAX_SAMPLES;
    let fits = |n: u32| {
        let n = T::from(n as f32);
        n * n >= x
    };
    if !fits(max) {
        return (max, true);
    }
    let (mut lo, mut hi) = (0u32, max);
    // Invariant: fits(hi), and lo == 0 or !fits(lo).
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if fits(mid) { hi = mid } else { lo = mid }
    }
    (hi.max(1), false)
}

/// 1 / (8T) as an f32 rounded up (never below the exact value), the `scale` of
/// [`tolerance_samples`] in f32; `t` is finite and positive (see [`TessellateOptions::validate`]).
pub fn tolerance_scale(t: f32) -> f32 {
    let exact = 1.0 / (8.0 * f64::from(t));
    let rounded = exact as f32;
    // Rounded down: the next f32 up (the bits of a positive float count up with it).
    if f64::from(rounded) < exact { f32::from_bits(rounded.to_bits() + 1) } else { rounded }
}

/// The samples n_i of every segment of `batch` (curve after curve) at tolerance `t`, from the
/// f32 windows every backend reads, and how many segments were clamped.
pub(crate) fn segment_counts(
    batch: &crate::spline::CurveBatch,
    options: &TessellateOptions,
    t: f32,
) -> (Vec<u32>, usize) {
    use crate::spline::Dims;
    match batch.dims() {
        Dims::D2 => counts_in::<2>(batch, options, t),
        Dims::D3 => counts_in::<3>(batch, options, t),
        Dims::D4 => counts_in::<4>(batch, options, t),
    }
}

fn counts_in<const D: usize>(
    batch: &crate::spline::CurveBatch,
    options: &TessellateOptions,
    t: f32,
) -> (Vec<u32>, usize) {
    let (k, alpha, scale) = (options.tension, options.alpha, tolerance_scale(t));
    let (mut counts, mut clamped, mut window) = (Vec::new(), 0, Vec::<f32>::new());
    for (coords, ends) in batch.curves() {
        window.clear();
        crate::layout::push_window(coords, D, ends, &mut window);
        for i in 0..ends.segments(coords.len() / D) {
            let w: Window<f32, D> = std::array::from_fn(|r| std::array::from_fn(|c| window[(i + r) * D + c]));
            let (n, was_clamped) = tolerance_samples(&w, k, alpha, scale);
            counts.push(n);
            clamped += usize::from(was_clamped);
        }
    }
    (counts, clamped)
}
