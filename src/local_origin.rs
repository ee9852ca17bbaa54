//! Curves given in f64 that lie far from the origin (geographic data: a longitude near 100 has
//! an f32 step of 7.6e-6 degrees, a UTM northing near 4.5e6 m one of 0.5 m): each is pushed
//! relative to its first point, taken in f64 ([`CurveBatch::push_curve_f64`]), so that the f32
//! tessellation's error follows the curve's extent, not where it lies, and its points come back
//! in f64 ([`Tessellation::curve_points_f64`]): the input's own points where the output keeps
//! them (the u = 0 samples and an open curve's end point), the origin plus the f32 offset
//! elsewhere. Any backend's tessellation of such a batch works the same.

use crate::error::Result;
use crate::output::Tessellation;
use crate::spline::{CurveBatch, Ends};

impl CurveBatch {
    /// Appends a curve of `coords` (f64, the batch's dims per point) relative to its first
    /// point: the batch holds `coords - coords[0]` in f32. Checks as
    /// [`CurveBatch::push_curve_flat`] does; returns the curve's index.
    pub fn push_curve_f64(&mut self, coords: &[f64], ends: Ends) -> Result<usize> {
        let d = self.dims().count();
        let origin = coords.get(..d).unwrap_or(&[]);
        let relative: Vec<f32> =
            coords.chunks(d).flat_map(|p| p.iter().zip(origin).map(|(v, o)| (v - o) as f32)).collect();
        self.push_curve_flat(&relative, ends)
    }
}

impl Tessellation<f32> {
    /// Curve `c`'s points in f64, appended to `out` (dims per point), where the curve was
    /// pushed by [`CurveBatch::push_curve_f64`] from `coords` with `ends`: `coords`' own points
    /// at u = 0 and at an open curve's end, `coords[0]` plus the f32 offset elsewhere.
    pub fn curve_points_f64(&self, c: usize, coords: &[f64], ends: Ends, out: &mut Vec<f64>) {
        let d = self.dims().count();
        let origin = &coords[..d];
        let (first, end) = (self.curve_offsets()[c], self.curve_offsets()[c + 1]);
        let at = out.len();
        out.resize(at + (end - first) * d, 0.0);
        let offsets = self.positions()[first * d..end * d].chunks_exact(d);
        for (to, p) in out[at..].chunks_exact_mut(d).zip(offsets) {
            for k in 0..d {
                to[k] = origin[k] + f64::from(p[k]);
            }
        }
        // Then the control points themselves, where the output has them: F(0) is P_i and F(1)
        // is P_{i+1}, exactly (the cardinal spline interpolates). Phantom ends read the first
        // point as a phantom: segment i starts at point i + 1.
        let skip = usize::from(ends == Ends::Phantom);
        let mut put = |i: usize, vertex: usize| {
            let to = at + (i - first) * d;
            out[to..to + d].copy_from_slice(&coords[vertex * d..(vertex + 1) * d]);
        };
        let mut last = None;
        for (k, (start, n)) in self.segment_starts(c).enumerate() {
            if start < end && self.u_of(start, 0, n) == 0.0 {
                put(start, k + skip);
            }
            last = Some((k, start, n));
        }
        if let Some((k, start, n)) = last
            && end > start
            && self.u_of(end - 1, (end - 1 - start) as u32, n) == 1.0
        {
            put(end - 1, k + skip + 1);
        }
    }
}
