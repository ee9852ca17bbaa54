//! The CPU paths: the f64 reference and the fast f32 path with the same output layout.
//!
//! The reference evaluates every point with [`sample_point`] and [`sample_tangent`], which mirror
//! shaders/shared/cardinal.wgsl function by function with the same order of arithmetic, so it tests the
//! shader's method and not just its result. The fast f32 path ([`tessellate`],
//! [`Prepared::evaluate_into`]) is a private SIMD optimisation of the same arithmetic, tested to
//! give the scalar functions' bits.

use crate::error::{Error, Result};
use crate::gpu_types::SegmentRecord;
use crate::layout::{self, Layout};
use crate::output::{Tessellation, sample_u};
use crate::spline::{CurveBatch, Dims, TessellateOptions};

pub(crate) mod basis;
mod bounds;
pub(crate) mod spacing;
pub(crate) mod tolerance;
pub(crate) use basis::*;
pub use bounds::segment_point_bounds;
pub use spacing::MAX_SPACING_POINTS;
pub(crate) use spacing::SpacingReal;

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
    /// The weights of the branches of [`sample_point`] and [`sample_tangent`] for `s` samples a
    /// segment: the cardinal basis for alpha = 0, the Hermite basis otherwise.
    fn new(options: &TessellateOptions, s: u32) -> Self {
        let k = T::from(options.tension);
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

/// How a job evaluates its points: the scalar mirror, or the SIMD path with its weights (the
/// same bits).
enum Kernel<T> {
    Scalar,
    Simd(SampleTable<T>),
    /// Tolerance mode: a table per count that its segments use, `tables[n]` for n samples.
    SimdPerCount(Vec<Option<SampleTable<T>>>),
}

/// Sample weights tolerance mode may tabulate in all (its counts' n + 1 summed); past it, the
/// scalar mirror (a batch whose segments use thousands of different counts).
const MAX_TABLED_SAMPLES: usize = 1 << 18;

impl<T: Real> Kernel<T> {
    /// The SIMD path when asked for, but in spacing mode (each point its own u): one table of
    /// weights for uniform S, a table per count for tolerance mode's per-segment counts
    /// (`samples`).
    fn new(options: &TessellateOptions, simd: bool, samples: Option<&[u32]>) -> Self {
        if !simd || options.spacing.is_some() {
            return Kernel::Scalar;
        }
        let Some(counts) = samples.filter(|_| options.tolerance.is_some()) else {
            return Kernel::Simd(SampleTable::new(options, options.samples));
        };
        let mut used = vec![false; counts.iter().copied().max().map_or(0, |n| n as usize + 1)];
        counts.iter().for_each(|&n| used[n as usize] = true);
        let tabled: usize = used.iter().enumerate().filter(|&(_, &u)| u).map(|(n, _)| n + 1).sum();
        if tabled > MAX_TABLED_SAMPLES {
            return Kernel::Scalar;
        }
        let tables = used.iter().enumerate().map(|(n, &u)| u.then(|| SampleTable::new(options, n as u32))).collect();
        Kernel::SimdPerCount(tables)
    }

    /// The weights for segments of `s` samples, if this kernel has them.
    fn table(&self, s: u32) -> Option<&SampleTable<T>> {
        match self {
            Kernel::Scalar => None,
            Kernel::Simd(table) => Some(table),
            Kernel::SimdPerCount(tables) => tables.get(s as usize).and_then(Option::as_ref),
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
            match self.kernel.table(s) {
                None => {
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
                Some(table) => {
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
        let (layout, point_u) = cpu_layout::<f32>(batch, options, &windows, true)?;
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
            kernel: Kernel::new(&self.options, true, self.layout.segment_samples()),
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
    parallel: bool,
) -> Result<(Layout, Option<Vec<T>>)> {
    options.validate()?;
    if let Some(t) = options.tolerance {
        // The counts on this job's threads (Layout::new counts on all cores).
        let (counts, clamped) = tolerance::segment_counts_on(batch, options, t, parallel);
        return Ok((Layout::with_counts(batch, options.samples, Some(counts), clamped)?, None));
    }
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
    let (layout, point_u) = cpu_layout(batch, options, &windows, parallel)?;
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
        kernel: Kernel::new(options, simd, layout.segment_samples()),
        parallel,
    };
    job.run_dims(batch.dims(), &mut out, tangents.as_deref_mut());
    let reported = point_u.map(|us| us.into_iter().map(T::to_f32).collect());
    Tessellation::from_layout(batch.dims(), layout, out, tangents).with_point_u(reported)
}

/// Where a piece of a long curve ended in spacing mode: the arc length (as a two-float sum,
/// so that it stays exact along curves of millions of spacings) its next piece starts from.
/// Made by [`tessellate_spacing_piece`] and
/// [`GpuTessellator::start_spacing_piece`](crate::gpu::GpuTessellator::start_spacing_piece),
/// which give the same carry for the same piece.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpacingCarry(pub(crate) spacing::TwoFloat);

impl SpacingCarry {
    /// The arc length from the curve's start, rounded to f32.
    pub fn arc_length(&self) -> f32 {
        self.0.to_f32()
    }
}

/// Spacing mode for a piece of a long curve (see [`CurveBatch::window_points`] for cutting one
/// into pieces): as [`tessellate_parallel`], with the batch's first curve starting at the arc
/// length `start` where the piece before it ended (`None`: at 0), and also the carry at the end
/// of its last curve, for the piece after it. Pieces so tessellated give the points of the whole
/// curve, bit for bit.
pub fn tessellate_spacing_piece(
    batch: &CurveBatch,
    options: &TessellateOptions,
    start: Option<SpacingCarry>,
) -> Result<(Tessellation<f32>, SpacingCarry)> {
    options.validate()?;
    if options.spacing.is_none() {
        return Err(Error::InvalidSpacing(f32::NAN));
    }
    let windows: Vec<f32> = layout::windows(batch);
    let (layout, u, end) = spacing::layout::<f32>(batch, options, &windows, start.map(|s| s.0))?;
    Ok((evaluate(batch, options, layout, &windows, Some(u), (false, true)), SpacingCarry(end)))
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
