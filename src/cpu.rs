//! The CPU paths: the f64 reference and the fast f32 path with the same output layout.
//!
//! The reference evaluates every point with [`sample_point`] and [`sample_tangent`], which mirror
//! shaders/shared/cardinal.wgsl function by function with the same order of arithmetic, so it tests the
//! shader's method and not just its result. The fast f32 path ([`tessellate`],
//! [`Prepared::evaluate_into`]) is a private SIMD optimisation of the same arithmetic, tested to
//! give the scalar functions' bits.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::error::{Error, Result};
use crate::gpu_types::SegmentRecord;
use crate::layout::{self, Layout};
use crate::output::{Tessellation, sample_u};
use crate::spline::{CurveBatch, Dims, TessellateOptions};

mod bounds;
pub mod spacing;
pub(crate) mod tolerance;
pub use bounds::segment_point_bounds;
pub use spacing::SpacingReal;
pub use tolerance::{tolerance_samples, tolerance_scale};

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
fn weighted_inputs<T: Real, const D: usize>(q: &Window<T, D>, basis: [T; 4]) -> [T; D] {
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
fn unsigned_zeros<T: Real>(values: &mut [T]) {
    for v in values {
        if *v == T::default() {
            *v = T::default();
        }
    }
}

/// The per-segment step: the window of `record` and, for alpha > 0, its tangents (zero
/// otherwise, unused). Mirrors `load_segment` in shaders/points/tessellate.wgsl.
fn segment_step<T: Real, const D: usize>(
    windows: &[T],
    record: &SegmentRecord,
    k: T,
    alpha: T,
) -> (Window<T, D>, [[T; D]; 2]) {
    let first = record.first_point as usize * D;
    let window = &windows[first..first + 4 * D];
    let w: Window<T, D> = std::array::from_fn(|r| std::array::from_fn(|c| window[r * D + c]));
    let t = if alpha == T::default() { [[T::default(); D]; 2] } else { nonuniform_tangents(&w, k, alpha) };
    (w, t)
}

/// Basis weights of every sample j = 0..=S for positions and derivatives, for the SIMD path.
/// They depend only on u, k and alpha (not on the segment), so they are computed once per batch.
/// At j = 0 and j = S the position is the control point itself (bit for bit), set after the
/// weighted sum.
struct SampleTable<T> {
    points: Weights<T>,
    derivatives: Weights<T>,
}

/// The four weights of each sample, and the same per pair of samples in 2D lanes
/// (w_j, w_j, w_j+1, w_j+1), so two 2D points are one four-wide weighted sum.
struct Weights<T> {
    per_sample: Vec<[T; 4]>,
    pairs: Vec<[[T; 4]; 4]>,
}

impl<T: Real> Weights<T> {
    fn new(per_sample: Vec<[T; 4]>) -> Self {
        let pairs =
            per_sample.chunks_exact(2).map(|w| std::array::from_fn(|r| [w[0][r], w[0][r], w[1][r], w[1][r]])).collect();
        Weights { per_sample, pairs }
    }
}

impl<T: Real> SampleTable<T> {
    /// The weights of the branches of [`sample_point`] and [`sample_tangent`]: the cardinal
    /// basis for alpha = 0, the Hermite basis otherwise.
    fn new(options: &TessellateOptions) -> Self {
        let (k, s) = (T::from(options.tension), options.samples);
        let uniform = options.alpha == 0.0;
        let u = |j| T::from(sample_u(j, s));
        let (points, derivatives) = if uniform {
            (
                (0..=s).map(|j| cardinal_basis(u(j), k)).collect(),
                (0..=s).map(|j| cardinal_basis_derivative(u(j), k)).collect(),
            )
        } else {
            ((0..=s).map(|j| hermite_basis(u(j))).collect(), (0..=s).map(|j| hermite_basis_derivative(u(j))).collect())
        };
        SampleTable { points: Weights::new(points), derivatives: Weights::new(derivatives) }
    }
}

/// `out[j] = sum_r w_r(j) q[r]` for the first `out.len() / D` samples (`D` components each),
/// in the same order of arithmetic as `weighted` per component.
#[inline(always)]
fn weighted_points<T: Real, const D: usize>(q: &Window<T, D>, weights: &Weights<T>, out: &mut [T]) {
    let mut first = 0;
    if D == 2 {
        let lanes: [[T; 4]; 4] = std::array::from_fn(|r| [q[r][0], q[r][1 % D], q[r][0], q[r][1 % D]]);
        let pairs = out.len() / 4;
        T::weighted_pairs(&lanes, &weights.pairs[..pairs], &mut out[..pairs * 4]);
        first = pairs * 2;
    } else if D == 4 {
        let lanes: [[T; 4]; 4] = std::array::from_fn(|r| std::array::from_fn(|c| q[r][c % D]));
        T::weighted_quads(&lanes, &weights.per_sample, out);
        return;
    }
    // Every point for 3D; an odd last point for 2D.
    for (point, w) in out[first * D..].chunks_exact_mut(D).zip(&weights.per_sample[first..]) {
        for c in 0..D {
            point[c] = w[0] * q[0][c] + w[1] * q[1][c] + w[2] * q[2][c] + w[3] * q[3][c];
        }
    }
}

/// How a job evaluates its points: the scalar mirror, or the SIMD path with its weights.
enum Kernel<T> {
    Scalar,
    Simd(SampleTable<T>),
}

impl<T: Real> Kernel<T> {
    /// The SIMD path when asked for and every segment has the same S (its weights are per S);
    /// tolerance mode's per-segment counts run the scalar mirror, which gives the same bits.
    fn new(options: &TessellateOptions, simd: bool) -> Self {
        match simd && options.tolerance.is_none() && options.spacing.is_none() {
            true => Kernel::Simd(SampleTable::new(options)),
            false => Kernel::Scalar,
        }
    }
}

/// One evaluation: the window points and records it reads, the options, and how it runs.
struct Job<'a, T> {
    windows: &'a [T],
    records: &'a [SegmentRecord],
    /// Each record's samples in tolerance mode (beside `records`); None: `options.samples`.
    samples: Option<&'a [u32]>,
    /// Spacing mode: the u of every output point (in place of j / n).
    point_u: Option<&'a [T]>,
    options: &'a TessellateOptions,
    kernel: Kernel<T>,
    /// On all cores (read only with the `parallel` feature).
    #[cfg_attr(not(feature = "parallel"), allow(dead_code))]
    parallel: bool,
}

impl<T: Real + Send + Sync> Job<'_, T> {
    /// Evaluates the job's records from `first` on (`len` of them) into `out` (and
    /// `tangents_out`), whose first point is output point `out_base`.
    fn records_into<const D: usize>(
        &self,
        (first, len): (usize, usize),
        out_base: usize,
        out: &mut [T],
        mut tangents_out: Option<&mut [T]>,
    ) {
        let (k, alpha) = (T::from(self.options.tension), T::from(self.options.alpha));
        for (g, record) in self.records.iter().enumerate().skip(first).take(len) {
            let s = self.samples.map_or(self.options.samples, |n| n[g]);
            let (w, t) = segment_step::<T, D>(self.windows, record, k, alpha);
            let count = record.count as usize;
            let start = (record.out_offset as usize - out_base) * D;
            let points = &mut out[start..start + count * D];
            if let Some(us) = self.point_u {
                let us = &us[record.out_offset as usize..record.out_offset as usize + count];
                for (point, &u) in points.chunks_exact_mut(D).zip(us) {
                    point.copy_from_slice(&point_at(&w, &t, u, k, alpha));
                }
                if let Some(tangents) = tangents_out.as_deref_mut() {
                    let tangents = &mut tangents[start..start + count * D];
                    for (tangent, &u) in tangents.chunks_exact_mut(D).zip(us) {
                        tangent.copy_from_slice(&tangent_at(&w, &t, u, k, alpha));
                    }
                }
                continue;
            }
            match &self.kernel {
                Kernel::Scalar => {
                    for (j, point) in points.chunks_exact_mut(D).enumerate() {
                        point.copy_from_slice(&sample_point(&w, &t, j as u32, s, k, alpha));
                    }
                    if let Some(tangents) = tangents_out.as_deref_mut() {
                        let tangents = &mut tangents[start..start + count * D];
                        for (j, tangent) in tangents.chunks_exact_mut(D).enumerate() {
                            tangent.copy_from_slice(&sample_tangent(&w, &t, j as u32, s, k, alpha));
                        }
                    }
                }
                Kernel::Simd(table) => {
                    let q = basis_inputs(&w, &t, alpha);
                    weighted_points(&q, &table.points, points);
                    points[..D].copy_from_slice(&w[1]);
                    if count > s as usize {
                        points[s as usize * D..].copy_from_slice(&w[2]);
                    }
                    if let Some(tangents) = tangents_out.as_deref_mut() {
                        let tangents = &mut tangents[start..start + count * D];
                        weighted_points(&q, &table.derivatives, tangents);
                        unsigned_zeros(tangents);
                    }
                }
            }
        }
    }

    /// Evaluates all the job's records into `out` (from output point 0), on one thread or all cores.
    fn run<const D: usize>(&self, out: &mut [T], tangents: Option<&mut [T]>) {
        #[cfg(feature = "parallel")]
        if self.parallel && self.records.len() > SEGMENTS_PER_TASK {
            use rayon::prelude::*;
            // Consecutive segments write consecutive output ranges: split the output to match.
            let mut tasks = Vec::with_capacity(self.records.len().div_ceil(SEGMENTS_PER_TASK));
            let (mut rest, mut rest_tangents) = (out, tangents);
            for (g, group) in self.records.chunks(SEGMENTS_PER_TASK).enumerate() {
                let last = &group[group.len() - 1];
                let points = (last.out_offset + last.count - group[0].out_offset) as usize * D;
                let (head, tail) = std::mem::take(&mut rest).split_at_mut(points);
                rest = tail;
                let head_tangents = rest_tangents.take().map(|t| {
                    let (h, tail) = t.split_at_mut(points);
                    rest_tangents = Some(tail);
                    h
                });
                tasks.push((g * SEGMENTS_PER_TASK, group, head, head_tangents));
            }
            tasks.into_par_iter().for_each(|(first, group, points, tangents)| {
                self.records_into::<D>((first, group.len()), group[0].out_offset as usize, points, tangents)
            });
            return;
        }
        self.records_into::<D>((0, self.records.len()), 0, out, tangents);
    }

    /// [`Job::run`] for the batch's dimension.
    fn run_dims(&self, dims: Dims, out: &mut [T], tangents: Option<&mut [T]>) {
        match dims {
            Dims::D2 => self.run::<2>(out, tangents),
            Dims::D3 => self.run::<3>(out, tangents),
            Dims::D4 => self.run::<4>(out, tangents),
        }
    }
}

/// Segments per parallel task: enough work to amortize scheduling, small enough to balance.
#[cfg(feature = "parallel")]
const SEGMENTS_PER_TASK: usize = 2048;

/// A batch prepared for the CPU kernel: its layout and f32 windows, made once, so repeated
/// evaluations (a benchmark, a frame loop) only compute. In spacing mode the marks' u are part
/// of the layout, made here too.
#[derive(Clone, Debug)]
pub struct Prepared {
    dims: Dims,
    options: TessellateOptions,
    layout: Layout,
    windows: Vec<f32>,
    point_u: Option<Vec<f32>>,
}

impl Prepared {
    /// Lays out `batch` under `options` (validated here) and builds its windows.
    pub fn new(batch: &CurveBatch, options: &TessellateOptions) -> Result<Self> {
        let windows = layout::windows(batch);
        let (layout, point_u) = cpu_layout::<f32>(batch, options, &windows)?;
        Ok(Prepared { dims: batch.dims(), options: *options, layout, windows, point_u })
    }

    /// Components per point.
    pub fn dims(&self) -> Dims {
        self.dims
    }
    /// Output points an evaluation writes.
    pub fn point_count(&self) -> usize {
        self.layout.point_count()
    }

    /// Evaluates the batch into `positions` (and `tangents`, when the options ask for them),
    /// `dims` f32 per point, on one thread or (with the `parallel` feature) all cores. The
    /// buffers are the caller's, so repeated runs reuse them; lengths that do not fit are an error.
    pub fn evaluate_into(&self, positions: &mut [f32], tangents: Option<&mut [f32]>, parallel: bool) -> Result<()> {
        let len = self.point_count() * self.dims.count();
        let fits = |what, found: usize| match len == found {
            true => Ok(()),
            false => Err(Error::LengthMismatch { what, expected: len, found }),
        };
        fits("position coordinates", positions.len())?;
        if let Some(t) = &tangents {
            fits("tangent coordinates", t.len())?;
        }
        let job = Job {
            windows: &self.windows,
            records: self.layout.segments(),
            samples: self.layout.segment_samples(),
            point_u: self.point_u.as_deref(),
            options: &self.options,
            kernel: Kernel::new(&self.options, true),
            parallel,
        };
        job.run_dims(self.dims, positions, tangents);
        Ok(())
    }
}

/// The layout of `batch` on the CPU in `T`: [`Layout::new`]'s in uniform and tolerance mode; in
/// spacing mode the marks computed in `T` from `windows` (the batch's, in `T`), with every
/// output point's u.
fn cpu_layout<T: SpacingReal>(
    batch: &CurveBatch,
    options: &TessellateOptions,
    windows: &[T],
) -> Result<(Layout, Option<Vec<T>>)> {
    options.validate()?;
    if options.spacing.is_none() {
        return Ok((Layout::new(batch, options)?, None));
    }
    let (layout, u, _) = spacing::layout::<T>(batch, options, windows, None)?;
    Ok((layout, Some(u)))
}

/// Tessellates `batch` in `T` precision (windows built in `T` too), with the scalar mirror or
/// the SIMD path.
fn tessellate_in<T: SpacingReal + Send + Sync>(
    batch: &CurveBatch,
    options: &TessellateOptions,
    simd: bool,
    parallel: bool,
) -> Result<Tessellation<T>> {
    options.validate()?;
    let windows: Vec<T> = layout::windows(batch);
    let (layout, point_u) = cpu_layout(batch, options, &windows)?;
    Ok(evaluate(batch, options, layout, &windows, point_u, (simd, parallel)))
}

/// Evaluates every point of `layout` (at `point_u` in spacing mode) into a tessellation.
fn evaluate<T: SpacingReal + Send + Sync>(
    batch: &CurveBatch,
    options: &TessellateOptions,
    layout: Layout,
    windows: &[T],
    point_u: Option<Vec<T>>,
    (simd, parallel): (bool, bool),
) -> Tessellation<T> {
    let len = layout.point_count() * batch.dims().count();
    let mut out = vec![T::default(); len];
    let mut tangents = options.tangents.then(|| vec![T::default(); len]);
    let job = Job {
        windows,
        records: layout.segments(),
        samples: layout.segment_samples(),
        point_u: point_u.as_deref(),
        options,
        kernel: Kernel::new(options, simd),
        parallel,
    };
    job.run_dims(batch.dims(), &mut out, tangents.as_deref_mut());
    let reported = point_u.map(|us| us.into_iter().map(T::to_f32).collect());
    Tessellation::from_layout(batch.dims(), layout, out, tangents).with_point_u(reported)
}

/// A piece of a long curve in spacing mode, for a caller that cuts curves (the CLI): as
/// [`tessellate_parallel`], with the batch's first curve starting at arc length `start` (the
/// `end` of the piece before it) instead of 0, and the arc length at the end of its last curve.
/// Pieces so tessellated give the points of the whole curve, bit for bit.
#[doc(hidden)]
pub fn tessellate_spacing_piece(
    batch: &CurveBatch,
    options: &TessellateOptions,
    start: Option<spacing::TwoFloat>,
) -> Result<(Tessellation<f32>, spacing::TwoFloat)> {
    options.validate()?;
    if options.spacing.is_none() {
        return Err(Error::InvalidSpacing(f32::NAN));
    }
    let windows: Vec<f32> = layout::windows(batch);
    let (layout, u, end) = spacing::layout::<f32>(batch, options, &windows, start)?;
    Ok((evaluate(batch, options, layout, &windows, Some(u), (false, true)), end))
}

/// Tessellates on the CPU in f32 on one thread, with the GPU's output layout (the CPU side of
/// GPU-vs-CPU).
pub fn tessellate(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f32>> {
    tessellate_in::<f32>(batch, options, true, false)
}

/// As [`tessellate`], on all cores (with the `parallel` feature; one thread without it).
pub fn tessellate_parallel(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f32>> {
    tessellate_in::<f32>(batch, options, true, true)
}

/// The reference: [`sample_point`] and [`sample_tangent`] at every point, in f64 (u itself is
/// the contract's f32 `j / S`).
pub fn reference(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f64>> {
    tessellate_in::<f64>(batch, options, false, true)
}

/// The scalar mirror in f32 (what the SIMD path must equal bit for bit); for tests.
#[doc(hidden)]
pub fn scalar_tessellate(batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation<f32>> {
    tessellate_in::<f32>(batch, options, false, true)
}
