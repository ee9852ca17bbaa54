//! The output layout of a batch: per-curve and per-segment output offsets, and the padded
//! control-point windows (phantom and wrapped points) that every backend reads.

use crate::error::{Error, Result};
use crate::gpu_types::SegmentRecord;
use crate::spline::{CurveBatch, Ends, TessellateOptions};

/// Where each curve's and segment's points go, shared by the GPU and the CPU paths. Made only by
/// [`Layout::new`], so its tables always agree with the batch they were made from.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// S, or in tolerance mode the largest n_i (spacing mode: the most marks, at least 1).
    pub(crate) samples: u32,
    pub(crate) segment_samples: Option<Vec<u32>>,
    pub(crate) clamped: usize,
    pub(crate) curve_out: Vec<usize>,
    pub(crate) curve_segments: Vec<usize>,
    pub(crate) segments: Vec<SegmentRecord>,
    pub(crate) window_points: usize,
}

impl Layout {
    /// The layout of `batch` sampled as `options` say (options are validated here): S samples
    /// per segment, or in tolerance mode each segment's own n_i.
    ///
    /// Spacing mode is refused with [`Error::NotOnGpu`]: its counts come from arc lengths in the
    /// precision of the path that runs it ([`crate::cpu::spacing`] makes the CPU's, and from the
    /// GPU's arc lengths the headless path's); the embedding engine makes them on the GPU at
    /// each record (`gpu::points::spacing`) and never lays spacing out here.
    pub fn new(batch: &CurveBatch, options: &TessellateOptions) -> Result<Self> {
        options.validate()?;
        if options.spacing.is_some() {
            return Err(Error::NotOnGpu("equal arc-length spacing"));
        }
        let (counts, clamped) = match options.tolerance {
            Some(t) => {
                let (counts, clamped) = crate::cpu::tolerance::segment_counts(batch, options, t);
                (Some(counts), clamped)
            }
            None => (None, 0),
        };
        Self::with_counts(batch, options.samples, counts, clamped)
    }

    /// The layout of `batch` with `samples` per segment, or each segment's own count from
    /// `counts` (tolerance mode's n_i, spacing mode's marks; one per segment, curve after curve).
    pub(crate) fn with_counts(
        batch: &CurveBatch,
        samples: u32,
        counts: Option<Vec<u32>>,
        clamped: usize,
    ) -> Result<Self> {
        // Segment g (over the batch) emits n(g) samples, plus the end point of an open curve.
        let n = |g: usize| counts.as_ref().map_or(samples, |c| c[g]);
        // Counted in u64 and checked against the u32 indices the records hold.
        let (mut out, mut segs, mut window_points) = (0u64, 0usize, 0u64);
        for (c, &ends) in batch.ends().iter().enumerate() {
            let points = batch.offsets()[c + 1] - batch.offsets()[c];
            let k = ends.segments(points);
            out += match &counts {
                Some(counts) => counts[segs..segs + k].iter().map(|&n| u64::from(n)).sum::<u64>(),
                None => k as u64 * u64::from(samples),
            } + u64::from(ends.is_open());
            segs += k;
            window_points += window_len(ends, points) as u64;
        }
        let max = u64::from(u32::MAX);
        let largest = out.max(window_points);
        if largest > max {
            return Err(Error::BatchTooLarge { points: largest, max });
        }
        let mut curve_out = Vec::with_capacity(batch.len() + 1);
        let mut curve_segments = Vec::with_capacity(batch.len() + 1);
        let mut segments = Vec::with_capacity(segs);
        let (mut first_out, mut window_start) = (0u32, 0u32);
        curve_out.push(0);
        curve_segments.push(0);
        for (c, &ends) in batch.ends().iter().enumerate() {
            let points = batch.offsets()[c + 1] - batch.offsets()[c];
            let k = ends.segments(points) as u32;
            for i in 0..k {
                let last_open = ends.is_open() && i + 1 == k;
                let samples = n(segments.len());
                segments.push(SegmentRecord {
                    first_point: window_start + i,
                    out_offset: first_out,
                    count: samples + u32::from(last_open),
                });
                first_out += samples;
            }
            first_out += u32::from(ends.is_open());
            window_start += window_len(ends, points) as u32;
            curve_out.push(first_out as usize);
            curve_segments.push(segments.len());
        }
        let samples = counts.as_ref().map_or(samples, |c| c.iter().copied().max().unwrap_or(1).max(1));
        Ok(Layout {
            samples,
            segment_samples: counts,
            clamped,
            curve_out,
            curve_segments,
            segments,
            window_points: window_points as usize,
        })
    }

    /// Samples n_i of every segment in tolerance mode (None in uniform mode, where every
    /// segment has [`Layout::samples`]).
    pub fn segment_samples(&self) -> Option<&[u32]> {
        self.segment_samples.as_deref()
    }
    /// Segments whose tolerance count was clamped to [`TessellateOptions::MAX_SAMPLES`].
    pub fn clamped_segments(&self) -> usize {
        self.clamped
    }
    /// Samples per segment S (in tolerance mode the largest n_i).
    pub fn samples(&self) -> u32 {
        self.samples
    }
    /// Total output points.
    pub fn point_count(&self) -> usize {
        *self.curve_out.last().unwrap_or(&0)
    }
    /// Curve `c` emits output points `curve_out()[c]..curve_out()[c + 1]`.
    pub fn curve_out(&self) -> &[usize] {
        &self.curve_out
    }
    /// Curve `c` owns segments `curve_segments()[c]..curve_segments()[c + 1]`.
    pub fn curve_segments(&self) -> &[usize] {
        &self.curve_segments
    }
    /// One record per segment, curve after curve: its window and output offsets and count.
    pub fn segments(&self) -> &[SegmentRecord] {
        &self.segments
    }
    /// Window points (see [`windows`]) the records read.
    pub fn window_points(&self) -> usize {
        self.window_points
    }
}

/// Window points of a curve of `n` points: its points plus the phantom or wrapped ones, so that
/// segment i reads window points i..i + 4.
pub const fn window_len(ends: Ends, n: usize) -> usize {
    match ends {
        Ends::Reflect | Ends::Clamp => n + 2,
        Ends::Phantom => n,
        Ends::Closed => n + 3,
    }
}

/// Appends the window of one curve (`dims` components per point) to `out`, converting to `T`.
///
/// Reflect: [2P0 - P1, P0..Pn-1, 2Pn-1 - Pn-2]; clamp: [P0, P0..Pn-1, Pn-1]; phantom: the points;
/// closed: [Pn-1, P0..Pn-1, P0, P1]. Generic so the f64 reference builds its own in f64.
pub(crate) fn push_window<T>(coords: &[f32], dims: usize, ends: Ends, out: &mut Vec<T>)
where
    T: Copy + From<f32> + std::ops::Sub<Output = T> + std::ops::Mul<Output = T>,
{
    let n = coords.len() / dims;
    let point = |i: usize| coords[i * dims..(i + 1) * dims].iter().map(|&v| T::from(v));
    let reflected = |a: usize, b: usize| point(a).zip(point(b)).map(|(pa, pb)| T::from(2.0) * pa - pb);
    match ends {
        Ends::Reflect => out.extend(reflected(0, 1)),
        Ends::Clamp => out.extend(point(0)),
        Ends::Phantom => {}
        Ends::Closed => out.extend(point(n - 1)),
    }
    out.extend(coords.iter().map(|&v| T::from(v)));
    match ends {
        Ends::Reflect => out.extend(reflected(n - 1, n - 2)),
        Ends::Clamp => out.extend(point(n - 1)),
        Ends::Phantom => {}
        Ends::Closed => {
            out.extend(point(0));
            out.extend(point(1));
        }
    }
}

/// The windows of every curve of `batch`, in the order of the layout's records.
pub fn windows<T>(batch: &CurveBatch) -> Vec<T>
where
    T: Copy + From<f32> + std::ops::Sub<Output = T> + std::ops::Mul<Output = T>,
{
    let mut out = Vec::new();
    windows_into(batch, &mut out);
    out
}

/// As [`windows`], into `out` (cleared first), so a caller updating every frame reuses it.
pub fn windows_into<T>(batch: &CurveBatch, out: &mut Vec<T>)
where
    T: Copy + From<f32> + std::ops::Sub<Output = T> + std::ops::Mul<Output = T>,
{
    let d = batch.dims().count();
    let total: usize =
        (0..batch.len()).map(|c| window_len(batch.ends()[c], batch.offsets()[c + 1] - batch.offsets()[c])).sum();
    out.clear();
    out.reserve(total * d);
    for (coords, ends) in batch.curves() {
        push_window(coords, d, ends, out);
    }
}

/// The first window point of every curve, and the total: curve `c`'s window is
/// `window_starts[c]..window_starts[c + 1]` of the batch's windows.
pub(crate) fn window_starts(offsets: &[usize], ends: &[Ends]) -> Vec<usize> {
    let mut starts = Vec::with_capacity(ends.len() + 1);
    starts.push(0);
    for (c, &e) in ends.iter().enumerate() {
        starts.push(starts[c] + window_len(e, offsets[c + 1] - offsets[c]));
    }
    starts
}

/// Writes the batch's window points `range` into `out` (`d` floats each, exactly its length),
/// as [`push_window`] computes them in f32 (bit for bit): each curve's own points in one copy,
/// its phantom or wrapped points one by one. Allocates nothing, so a per-frame update builds the
/// windows of moved points into a buffer it keeps.
pub(crate) fn fill_windows(
    coords: &[f32],
    d: usize,
    (offsets, ends, window_starts): (&[usize], &[Ends], &[usize]),
    range: std::ops::Range<usize>,
    out: &mut [f32],
) {
    let mut c = window_starts.partition_point(|&s| s <= range.start).saturating_sub(1);
    let (mut w, mut at) = (range.start, 0);
    while w < range.end {
        let (start, end) = (window_starts[c], window_starts[c + 1].min(range.end));
        let curve = &coords[offsets[c] * d..offsets[c + 1] * d];
        let n = offsets[c + 1] - offsets[c];
        // The window index of P0: after the one phantom or wrapped point, if any.
        let lead = usize::from(ends[c] != Ends::Phantom);
        let mut i = w - start;
        while i < end - start {
            if (lead..lead + n).contains(&i) {
                let run_end = (end - start).min(lead + n);
                let run = &curve[(i - lead) * d..(run_end - lead) * d];
                out[at..at + run.len()].copy_from_slice(run);
                at += run.len();
                i = run_end;
            } else {
                extra_window_point(curve, d, ends[c], i, &mut out[at..at + d]);
                at += d;
                i += 1;
            }
        }
        w = end;
        c += 1;
    }
}

/// Window point `i` of a curve that is not one of its own points: reflect's 2P0 - P1 and
/// 2Pn-1 - Pn-2, clamp's repeated ends, closed's wrapped Pn-1, P0 and P1.
fn extra_window_point(coords: &[f32], d: usize, ends: Ends, i: usize, out: &mut [f32]) {
    let n = coords.len() / d;
    // A few floats: element by element (a copy call per point costs more).
    let (a, b) = match (ends, i) {
        (Ends::Reflect, 0) => (0, Some(1)),
        (Ends::Reflect, _) => (n - 1, Some(n - 2)),
        (Ends::Clamp, 0) => (0, None),
        (Ends::Clamp, _) => (n - 1, None),
        (Ends::Closed, 0) => (n - 1, None),
        (Ends::Closed, _) => (i - n - 1, None),
        (Ends::Phantom, _) => (i, None),
    };
    for (k, o) in out.iter_mut().enumerate() {
        let pa = coords[a * d + k];
        *o = match b {
            Some(b) => 2.0 * pa - coords[b * d + k],
            None => pa,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filled_windows_are_the_same_as_push_window() {
        let mut batch = CurveBatch::new(crate::spline::Dims::D3);
        for (c, ends) in Ends::ALL.into_iter().cycle().take(9).enumerate() {
            let coords: Vec<f32> = (0..3 * (4 + c)).map(|v| (v as f32 * 0.37 + c as f32).sin() * 1e3).collect();
            batch.push_curve_flat(&coords, ends).unwrap();
        }
        let all: Vec<f32> = windows(&batch);
        let starts = window_starts(batch.offsets(), batch.ends());
        let total = *starts.last().unwrap();
        for range in [0..total, 1..total - 1, 5..6, 17..40, total - 3..total] {
            let mut found = vec![0.0; range.len() * 3];
            fill_windows(batch.coords(), 3, (batch.offsets(), batch.ends(), &starts), range.clone(), &mut found);
            let expected: Vec<u32> = all[range.start * 3..range.end * 3].iter().map(|v| v.to_bits()).collect();
            assert_eq!(found.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), expected, "{range:?}");
        }
    }
}
