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
/// a division, which WGSL does not round exactly) and the least n with n * n >= x (a binary
/// search). With IEEE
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

/// The least n in 1..=MAX_SAMPLES with n * n >= x (in `T`); MAX_SAMPLES and `true` when none is
/// (x too large, or infinite or NaN). Shaders find it by bisection (17 steps, no sqrt to round
/// differently); here a square root in f64 gives a guess a step or so away, and the same test
/// walks to the same n (n * n only grows with n, so the least n that passes is one number).
fn least_square_root<T: Real>(x: T) -> (u32, bool) {
    let max = TessellateOptions::MAX_SAMPLES;
    let fits = |n: u32| {
        let n = T::from(n as f32);
        n * n >= x
    };
    if !fits(max) {
        return (max, true);
    }
    let root = T::to_f64(x).max(0.0).sqrt().ceil();
    let mut n = if root.is_finite() { (root as u32).clamp(1, max) } else { max };
    while n > 1 && fits(n - 1) {
        n -= 1;
    }
    while !fits(n) {
        n += 1;
    }
    (n, false)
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
    segment_counts_on(batch, options, t, true)
}

/// [`segment_counts`] on all cores (with the `parallel` feature) or, `parallel` false, on this
/// thread.
pub(crate) fn segment_counts_on(
    batch: &crate::spline::CurveBatch,
    options: &TessellateOptions,
    t: f32,
    parallel: bool,
) -> (Vec<u32>, usize) {
    use crate::spline::Dims;
    match batch.dims() {
        Dims::D2 => counts_in::<2>(batch, options, t, parallel),
        Dims::D3 => counts_in::<3>(batch, options, t, parallel),
        Dims::D4 => counts_in::<4>(batch, options, t, parallel),
    }
}

fn counts_in<const D: usize>(
    batch: &crate::spline::CurveBatch,
    options: &TessellateOptions,
    t: f32,
    parallel: bool,
) -> (Vec<u32>, usize) {
    let curves: Vec<_> = batch.curves().collect();
    #[cfg(feature = "parallel")]
    if parallel && batch.point_count() > PARALLEL_POINTS {
        use rayon::prelude::*;
        // Groups of curves on all cores, joined in order (each count depends on its window only).
        let groups: Vec<(Vec<u32>, usize)> =
            curves.par_chunks(CURVES_PER_TASK).map(|group| curve_counts::<D>(group, options, t)).collect();
        let mut counts = Vec::with_capacity(groups.iter().map(|g| g.0.len()).sum());
        let mut clamped = 0;
        for (c, k) in groups {
            counts.extend_from_slice(&c);
            clamped += k;
        }
        return (counts, clamped);
    }
    let _ = parallel;
    curve_counts::<D>(&curves, options, t)
}

/// Batches with more control points than this count on all cores.
#[cfg(feature = "parallel")]
const PARALLEL_POINTS: usize = 1 << 16;
/// Curves a parallel task counts.
#[cfg(feature = "parallel")]
const CURVES_PER_TASK: usize = 64;

/// The counts of `curves`' segments, in order, and how many were clamped.
fn curve_counts<const D: usize>(
    curves: &[(&[f32], crate::spline::Ends)],
    options: &TessellateOptions,
    t: f32,
) -> (Vec<u32>, usize) {
    let (k, alpha, scale) = (options.tension, options.alpha, tolerance_scale(t));
    let (mut counts, mut clamped, mut window) = (Vec::new(), 0, Vec::<f32>::new());
    for &(coords, ends) in curves {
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

#[cfg(test)]
mod tests {
    use super::least_square_root;
    use crate::spline::TessellateOptions;

    /// The bisection shaders run: the least n in 1..=MAX with n * n >= x in f32.
    fn bisection(x: f32) -> (u32, bool) {
        let max = TessellateOptions::MAX_SAMPLES;
        let fits = |n: u32| (n as f32) * (n as f32) >= x;
        if !fits(max) {
            return (max, true);
        }
        let (mut lo, mut hi) = (0u32, max);
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if fits(mid) { hi = mid } else { lo = mid }
        }
        (hi.max(1), false)
    }

    #[test]
    fn the_square_root_walk_finds_the_bisections_count() {
        let mut xs =
            vec![0.0, -1.0, -0.0, 1e-30, 0.25, 1.0, 2.0, f32::NAN, f32::INFINITY, f32::MAX, 4.2949673e9, 4.294967e9];
        for n in 1..=TessellateOptions::MAX_SAMPLES {
            let square = (n as f32) * (n as f32);
            xs.extend([square, f32::from_bits(square.to_bits() + 1), f32::from_bits(square.to_bits() - 1)]);
        }
        let mut state = 7u32;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            xs.push(f32::from_bits(state & 0x7fff_ffff));
        }
        for x in xs {
            assert_eq!(least_square_root(x), bisection(x), "x = {x:e}");
        }
    }
}
