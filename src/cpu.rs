//! The CPU paths: the f64 reference and the fast f32 path with the same output layout.
//!
//! Both mirror shaders/cardinal.wgsl and shaders/tessellate.wgsl function by function, with the
//! same order of arithmetic, so the reference tests the shader's method and not just its result.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::error::Result;
use crate::gpu_types::SegmentRecord;
use crate::layout::{self, Layout};
use crate::output::{Tessellation, sample_u};
use crate::spline::{CurveBatch, TessellateOptions};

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
    /// `self` to the power `e`.
    fn powf(self, e: Self) -> Self;
}
impl Real for f32 {
    fn powf(self, e: Self) -> Self {
        f32::powf(self, e)
    }
}
impl Real for f64 {
    fn powf(self, e: Self) -> Self {
        f64::powf(self, e)
    }
}

/// The four control points a segment reads, `D` components each: P_{i-1}, P_i, P_{i+1}, P_{i+2}.
pub type Window<T, const D: usize> = [[T; D]; 4];

/// The cardinal basis eta(u) for tension k: weights of P_{i-1}, P_i, P_{i+1}, P_{i+2}.
/// Mirrors `cardinal_basis` in shaders/cardinal.wgsl.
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

/// One component of sum w_j q_j. Mirrors `weighted` in shaders/cardinal.wgsl.
#[inline(always)]
pub fn weighted<T: Real>(q: [T; 4], w: [T; 4]) -> T {
    w[0] * q[0] + w[1] * q[1] + w[2] * q[2] + w[3] * q[3]
}

/// A knot interval |b - a|^alpha. Mirrors `knot_interval`.
fn knot_interval<T: Real, const D: usize>(a: &[T; D], b: &[T; D], alpha: T) -> T {
    let squared = (0..D).fold(T::default(), |s, c| s + (b[c] - a[c]) * (b[c] - a[c]));
    squared.powf(T::from(0.5) * alpha)
}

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

/// How a sample is evaluated; depends only on j, S, k and alpha, so it is computed once per j.
#[derive(Clone, Copy)]
enum SampleWeights<T> {
    /// u = 0: P_i itself.
    Start,
    /// u = 1: P_{i+1} itself.
    End,
    /// The cardinal basis over the window (alpha = 0).
    Cardinal([T; 4]),
    /// The Hermite basis over P_i, T_i, P_{i+1}, T_{i+1} (alpha > 0).
    Hermite([T; 4]),
}

/// Mirrors the branches of `sample_point` in shaders/cardinal.wgsl.
fn point_weights<T: Real>(j: u32, samples: u32, k: T, uniform: bool) -> SampleWeights<T> {
    let u = T::from(sample_u(j, samples));
    match () {
        _ if j == 0 => SampleWeights::Start,
        _ if j == samples => SampleWeights::End,
        _ if uniform => SampleWeights::Cardinal(cardinal_basis(u, k)),
        _ => SampleWeights::Hermite(hermite_basis(u)),
    }
}

/// Mirrors `sample_tangent` in shaders/cardinal.wgsl.
fn tangent_weights<T: Real>(j: u32, samples: u32, k: T, uniform: bool) -> SampleWeights<T> {
    let u = T::from(sample_u(j, samples));
    if uniform {
        SampleWeights::Cardinal(cardinal_basis_derivative(u, k))
    } else {
        SampleWeights::Hermite(hermite_basis_derivative(u))
    }
}

/// Component c of a sample of the segment with window `w` and tangents `t`.
#[inline(always)]
fn apply<T: Real, const D: usize>(weights: SampleWeights<T>, w: &Window<T, D>, t: &[[T; D]; 2], c: usize) -> T {
    match weights {
        SampleWeights::Start => w[1][c],
        SampleWeights::End => w[2][c],
        SampleWeights::Cardinal(e) => weighted([w[0][c], w[1][c], w[2][c], w[3][c]], e),
        SampleWeights::Hermite(h) => weighted([w[1][c], t[0][c], w[2][c], t[1][c]], h),
    }
}

/// Evaluates every record into `out` (and `tangents_out`), `D` components per point. Mirrors
/// the `tessellate` entry point.
fn tessellate_records<T: Real, const D: usize>(
    windows: &[T],
    records: &[SegmentRecord],
    options: &TessellateOptions,
    out: &mut [T],
    mut tangents_out: Option<&mut [T]>,
) {
    let (k, alpha, s) = (T::from(options.tension), T::from(options.alpha), options.samples);
    let uniform = options.alpha == 0.0;
    let points: Vec<SampleWeights<T>> = (0..=s).map(|j| point_weights(j, s, k, uniform)).collect();
    let derivatives: Vec<SampleWeights<T>> = (0..=s).map(|j| tangent_weights(j, s, k, uniform)).collect();
    for record in records {
        let first = record.first_point as usize * D;
        let w: Window<T, D> = std::array::from_fn(|r| std::array::from_fn(|c| windows[first + r * D + c]));
        // The per-segment step: tangents for non-uniform knots.
        let t = if uniform { [[T::default(); D]; 2] } else { nonuniform_tangents(&w, k, alpha) };
        let range = record.out_offset as usize * D..(record.out_offset + record.count) as usize * D;
        for (point, &weights) in out[range.clone()].chunks_exact_mut(D).zip(&points) {
            for (c, v) in point.iter_mut().enumerate() {
                *v = apply(weights, &w, &t, c);
            }
        }
        if let Some(tangents) = tangents_out.as_deref_mut() {
            for (tangent, &weights) in tangents[range].chunks_exact_mut(D).zip(&derivatives) {
                for (c, v) in tangent.iter_mut().enumerate() {
                    *v = apply(weights, &w, &t, c);
                }
            }
        }
    }
}

/// Tessellates `batch` in `T` precision (windows built in `T` too).
fn tessellate_in<T: Real>(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<T>> {
    let layout = Layout::new(batch, options)?;
    let windows: Vec<T> = layout::windows(batch);
    let dims = batch.dims();
    let len = layout.point_count() * dims.count();
    let mut out = vec![T::default(); len];
    let mut tangents = options.tangents.then(|| vec![T::default(); len]);
    let t = tangents.as_deref_mut();
    match dims.count() {
        2 => tessellate_records::<T, 2>(&windows, &layout.segments, options, &mut out, t),
        3 => tessellate_records::<T, 3>(&windows, &layout.segments, options, &mut out, t),
        _ => tessellate_records::<T, 4>(&windows, &layout.segments, options, &mut out, t),
    }
    Ok(Tessellation::from_layout(dims, layout, out, tangents))
}

/// Tessellates on the CPU in f32, with the GPU's output layout (the CPU side of GPU-vs-CPU).
pub fn tessellate(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f32>> {
    tessellate_in::<f32>(batch, options)
}

/// The reference: the same method in f64 (u itself is the contract's f32 `j / S`).
pub fn reference(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f64>> {
    tessellate_in::<f64>(batch, options)
}
