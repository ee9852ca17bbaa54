//! Tessellated output: positions, per-curve output offsets, and each point's curve, segment and u.

use crate::layout::Layout;
use crate::spline::Dims;

/// Where an output point comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointInfo {
    /// Index of the curve in the batch.
    pub curve: usize,
    /// Segment within the curve, counting from 0.
    pub segment: usize,
    /// The segment's own parameter, `j as f32 / n as f32` with n the segment's samples (S, or
    /// n_i in tolerance mode), or in spacing mode the inverted arc-length parameter of the
    /// point's mark; 1 for an open curve's last point.
    pub u: f32,
}

/// The points of a tessellated batch: `dims` components per point, curve after curve.
///
/// `T` is `f32` for the GPU and fast CPU paths and `f64` for the CPU reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Tessellation<T = f32> {
    dims: Dims,
    samples: u32,
    positions: Vec<T>,
    tangents: Option<Vec<T>>,
    curve_out: Vec<usize>,
    curve_segments: Vec<usize>,
    /// The first output point of every segment (the layout's table, not `segment * S`).
    segment_out: Vec<u32>,
    /// Tolerance mode: every segment's samples n_i; spacing mode: every segment's marks
    /// (None: all have `samples`).
    segment_samples: Option<Vec<u32>>,
    /// Spacing mode: the u of every point (not j / n).
    point_u: Option<Vec<f32>>,
    clamped: usize,
}

impl<T> Tessellation<T> {
    /// Wraps positions computed for `layout` (`dims` per point, in layout order).
    pub(crate) fn from_layout(dims: Dims, layout: Layout, positions: Vec<T>, tangents: Option<Vec<T>>) -> Self {
        debug_assert_eq!(positions.len(), layout.point_count() * dims.count());
        Tessellation {
            dims,
            samples: layout.samples,
            positions,
            tangents,
            segment_out: layout.segments.iter().map(|r| r.out_offset).collect(),
            segment_samples: layout.segment_samples,
            point_u: None,
            clamped: layout.clamped,
            curve_out: layout.curve_out,
            curve_segments: layout.curve_segments,
        }
    }

    /// The same with every point's u given (spacing mode), one per point.
    pub(crate) fn with_point_u(mut self, point_u: Option<Vec<f32>>) -> Self {
        debug_assert!(point_u.as_ref().is_none_or(|u| u.len() == self.len()));
        self.point_u = point_u;
        self
    }

    /// Spacing mode: the u of every output point, in order (None in the other modes, where
    /// point `j` of a segment of n samples has u = j / n).
    pub fn point_u(&self) -> Option<&[f32]> {
        self.point_u.as_deref()
    }

    /// Components per point.
    pub fn dims(&self) -> Dims {
        self.dims
    }
    /// Samples per segment used: S, or in tolerance mode the largest n_i, in spacing mode the
    /// most marks a segment holds (at least 1; see [`Tessellation::segment_samples`]).
    pub fn samples(&self) -> u32 {
        self.samples
    }
    /// Tolerance mode: the samples n_i of every segment, curve after curve (per curve:
    /// [`Tessellation::curve_segment_samples`]); spacing mode: the marks of every segment (whose
    /// u are [`Tessellation::point_u`], not j / n); None in uniform mode, where every segment has
    /// [`Tessellation::samples`].
    pub fn segment_samples(&self) -> Option<&[u32]> {
        self.segment_samples.as_deref()
    }
    /// Tolerance mode: the samples n_i of curve `c`'s segments (None in uniform mode or past
    /// the last curve).
    pub fn curve_segment_samples(&self, c: usize) -> Option<&[u32]> {
        let all = self.segment_samples.as_deref()?;
        all.get(*self.curve_segments.get(c)?..*self.curve_segments.get(c + 1)?)
    }
    /// Segments whose tolerance count was clamped to [`crate::TessellateOptions::MAX_SAMPLES`]
    /// (the tolerance does not hold on them); 0 in uniform mode.
    pub fn clamped_segments(&self) -> usize {
        self.clamped
    }
    /// Number of output points.
    pub fn len(&self) -> usize {
        self.positions.len() / self.dims.count()
    }
    /// Whether there is no output point.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
    /// Number of curves.
    pub fn curve_count(&self) -> usize {
        self.curve_out.len() - 1
    }
    /// All positions, `dims` per point.
    pub fn positions(&self) -> &[T] {
        &self.positions
    }
    /// dF/du at every point (`dims` per point), when tangents were asked for.
    pub fn tangents(&self) -> Option<&[T]> {
        self.tangents.as_deref()
    }
    /// dF/du at output point `i`, when tangents were asked for and `i` is in range.
    pub fn tangent(&self, i: usize) -> Option<&[T]> {
        let d = self.dims.count();
        self.tangents.as_ref()?.get(i * d..(i + 1) * d)
    }
    /// Removes the last output point (its position, and its tangent) from the last curve: for a
    /// caller that tessellates a long curve in pieces, where a piece's end point is the next
    /// piece's first.
    #[doc(hidden)]
    pub fn drop_last_point(&mut self) {
        let d = self.dims.count();
        let n = self.curve_out.len();
        if n >= 2 && self.curve_out[n - 1] > self.curve_out[n - 2] {
            self.curve_out[n - 1] -= 1;
            self.positions.truncate(self.positions.len() - d);
            if let Some(tangents) = &mut self.tangents {
                tangents.truncate(tangents.len() - d);
            }
            if let Some(u) = &mut self.point_u {
                u.pop();
            }
        }
    }

    /// The positions, writable: for tests of what handles a corrupted output (not a stable API).
    #[doc(hidden)]
    pub fn positions_mut(&mut self) -> &mut [T] {
        &mut self.positions
    }
    /// Takes the positions out.
    pub fn into_positions(self) -> Vec<T> {
        self.positions
    }
    /// Takes the positions and tangents out: for the Python bindings, which hand both to NumPy
    /// without a copy (not a stable API).
    #[doc(hidden)]
    pub fn into_parts(self) -> (Vec<T>, Option<Vec<T>>) {
        (self.positions, self.tangents)
    }
    /// Output offsets: curve `c` emits points `curve_offsets()[c]..curve_offsets()[c + 1]`.
    pub fn curve_offsets(&self) -> &[usize] {
        &self.curve_out
    }
    /// Segments of curve `c`, or `None` past the last curve.
    pub fn segment_count(&self, c: usize) -> Option<usize> {
        Some(self.curve_segments.get(c + 1)? - self.curve_segments[c])
    }
    /// The position of output point `i`, or `None` past the last point.
    pub fn point(&self, i: usize) -> Option<&[T]> {
        let d = self.dims.count();
        self.positions.get(i * d..(i + 1) * d)
    }

    /// The curve, segment and u of output point `i` (derived, not stored), or `None` past the end.
    pub fn point_info(&self, i: usize) -> Option<PointInfo> {
        if i >= self.len() {
            return None;
        }
        let curve = self.curve_out.partition_point(|&o| o <= i) - 1;
        let (segment, j, n) = self.segment_and_sample(curve, i - self.curve_out[curve]);
        Some(PointInfo { curve, segment, u: self.u_of(i, j, n) })
    }

    /// The points of curve `c` with their segment and u, in order (none past the last curve).
    pub fn curve_points(&self, c: usize) -> impl Iterator<Item = (usize, f32, &[T])> + '_ {
        let d = self.dims.count();
        let (end, segments) = match (self.curve_out.get(c..c + 2), self.curve_segments.get(c..c + 2)) {
            (Some(&[_, end]), Some(&[first, last])) => (end, first..last),
            _ => (0, 0..0),
        };
        let first_segment = segments.start;
        // Segment by segment (an open curve's end point is its last segment's, j = n).
        segments.clone().flat_map(move |s| {
            let start = self.segment_out[s] as usize;
            let stop = if s + 1 < segments.end { self.segment_out[s + 1] as usize } else { end };
            let n = self.segment_samples.as_ref().map_or(self.samples, |n| n[s]);
            (start..stop).map(move |i| {
                (s - first_segment, self.u_of(i, (i - start) as u32, n), &self.positions[i * d..(i + 1) * d])
            })
        })
    }

    /// Curve `c`'s segments: each one's first output point (global indices) and sample count.
    pub(crate) fn segment_starts(&self, c: usize) -> impl Iterator<Item = (usize, u32)> + '_ {
        (self.curve_segments[c]..self.curve_segments[c + 1])
            .map(|s| (self.segment_out[s] as usize, self.segment_samples.as_ref().map_or(self.samples, |n| n[s])))
    }

    /// The u of output point `i`, sample j of n in its segment: its own in spacing mode.
    pub(crate) fn u_of(&self, i: usize, j: u32, n: u32) -> f32 {
        self.point_u.as_ref().map_or_else(|| sample_u(j, n), |u| u[i])
    }

    /// Segment, sample index j and the segment's samples n of the `local`-th point of curve `c`
    /// (both in range), from the per-segment output offsets. An open curve's end point belongs
    /// to its last segment (j = n).
    fn segment_and_sample(&self, c: usize, local: usize) -> (usize, u32, u32) {
        let i = self.curve_out[c] + local;
        let first_segment = self.curve_segments[c];
        let firsts = &self.segment_out[first_segment..self.curve_segments[c + 1]];
        let segment = firsts.partition_point(|&o| o as usize <= i) - 1;
        let n = self.segment_samples.as_ref().map_or(self.samples, |n| n[first_segment + segment]);
        (segment, (i - firsts[segment] as usize) as u32, n)
    }
}

/// The parameter of sample j of S: `j as f32 / S as f32`, as every backend computes it.
pub fn sample_u(j: u32, samples: u32) -> f32 {
    j as f32 / samples as f32
}
