//! The CPU paths: the f64 reference and the fast f32 path with the same output layout.
//!
//! Both mirror shaders/cardinal.wgsl and shaders/tessellate.wgsl function by function, with the
//! same order of arithmetic, so the reference tests the shader's method and not just its result.

use std::ops::{Add, Mul, Neg, Sub};

use crate::error::Result;
use crate::gpu_types::SegmentRecord;
use crate::layout::{self, Layout};
use crate::output::{Tessellation, sample_u};
use crate::spline::{CurveBatch, TessellateOptions};

/// The float types the CPU paths run in: `f32` (fast path) and `f64` (reference).
pub trait Real:
    Copy + From<f32> + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
}
impl<T> Real for T where T: Copy + From<f32> + Add<Output = T> + Sub<Output = T> + Mul<Output = T> + Neg<Output = T> {}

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

/// One component of a segment's point from its window p and weights w.
/// Mirrors `evaluate_window` in shaders/cardinal.wgsl.
#[inline(always)]
pub fn evaluate_window<T: Real>(p: [T; 4], w: [T; 4]) -> T {
    w[0] * p[0] + w[1] * p[1] + w[2] * p[2] + w[3] * p[3]
}

/// Basis weights of sample j, or `None` where the sample is a control point itself (j = 0 is
/// P_i, j = S is P_{i+1}, copied bit for bit). Mirrors `sample_segment` in shaders/cardinal.wgsl.
fn sample_weights<T: Real>(j: u32, samples: u32, k: T) -> SampleWeights<T> {
    if j == 0 {
        SampleWeights::Start
    } else if j == samples {
        SampleWeights::End
    } else {
        SampleWeights::Basis(cardinal_basis(T::from(sample_u(j, samples)), k))
    }
}

#[derive(Clone, Copy)]
enum SampleWeights<T> {
    Start,
    End,
    Basis([T; 4]),
}

/// Evaluates every record into `out` (`D` components per point). Mirrors the `tessellate`
/// entry point; the weights of each j are computed once since they do not depend on the segment.
fn tessellate_records<T: Real, const D: usize>(
    windows: &[T],
    records: &[SegmentRecord],
    samples: u32,
    k: T,
    out: &mut [T],
) {
    let weights: Vec<SampleWeights<T>> = (0..=samples).map(|j| sample_weights(j, samples, k)).collect();
    for record in records {
        let first = record.first_point as usize * D;
        let window: [[T; D]; 4] = std::array::from_fn(|r| std::array::from_fn(|c| windows[first + r * D + c]));
        let base = record.out_offset as usize * D;
        let dst = &mut out[base..base + record.count as usize * D];
        for (point, w) in dst.chunks_exact_mut(D).zip(&weights) {
            for c in 0..D {
                let p = [window[0][c], window[1][c], window[2][c], window[3][c]];
                point[c] = match *w {
                    SampleWeights::Start => p[1],
                    SampleWeights::End => p[2],
                    SampleWeights::Basis(w) => evaluate_window(p, w),
                };
            }
        }
    }
}

/// Tessellates `batch` in `T` precision (windows built in `T` too).
fn tessellate_in<T: Real + Default>(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<T>> {
    let layout = Layout::new(batch, options)?;
    let windows: Vec<T> = layout::windows(batch);
    let dims = batch.dims();
    let mut out = vec![T::default(); layout.point_count() * dims.count()];
    let k = T::from(options.tension);
    let s = options.samples;
    match dims.count() {
        2 => tessellate_records::<T, 2>(&windows, &layout.segments, s, k, &mut out),
        3 => tessellate_records::<T, 3>(&windows, &layout.segments, s, k, &mut out),
        _ => tessellate_records::<T, 4>(&windows, &layout.segments, s, k, &mut out),
    }
    Ok(Tessellation::from_layout(dims, layout, out))
}

/// Tessellates on the CPU in f32, with the GPU's output layout (the CPU side of GPU-vs-CPU).
pub fn tessellate(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f32>> {
    tessellate_in::<f32>(batch, options)
}

/// The reference: the same method in f64 (u itself is the contract's f32 `j / S`).
pub fn reference(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f64>> {
    tessellate_in::<f64>(batch, options)
}
