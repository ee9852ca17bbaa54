//! Exact conversion of every segment to a cubic Bézier: B0 = P_i, B1 = P_i + T_i / 3,
//! B2 = P_{i+1} - T_{i+1} / 3, B3 = P_{i+1}, with the segment's own end tangents, so curves go
//! losslessly into SVG, lyon, kurbo or any Bézier tool.

use crate::cpu::{Window, segment_tangents};
use crate::error::Result;
use crate::layout::{self, Layout};
use crate::spline::{CurveBatch, Dims, TessellateOptions};

/// The Bézier control points of every segment of a batch, curve after curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Beziers {
    dims: Dims,
    /// 4 points of `dims` f32 per segment.
    controls: Vec<f32>,
    /// Curve `c` owns segments `curve_segments[c]..curve_segments[c + 1]`.
    curve_segments: Vec<usize>,
}

impl Beziers {
    /// Components per point.
    pub fn dims(&self) -> Dims {
        self.dims
    }
    /// Number of segments over all curves.
    pub fn len(&self) -> usize {
        self.controls.len() / (4 * self.dims.count())
    }
    /// Whether there is no segment.
    pub fn is_empty(&self) -> bool {
        self.controls.is_empty()
    }
    /// Number of curves.
    pub fn curve_count(&self) -> usize {
        self.curve_segments.len() - 1
    }
    /// Segment offsets: curve `c` owns segments `curve_segments()[c]..curve_segments()[c + 1]`.
    pub fn curve_segments(&self) -> &[usize] {
        &self.curve_segments
    }
    /// The control points (4 points of `dims` per segment) and segment offsets: for the Python
    /// bindings, which hand them to NumPy without a copy (not a stable API).
    #[doc(hidden)]
    pub fn into_parts(self) -> (Vec<f32>, Vec<usize>) {
        (self.controls, self.curve_segments)
    }
    /// Moves every control point of a 2D set through `f` (an affine map keeps each segment
    /// exact: a cubic Bézier's image is the Bézier of the mapped points); nothing for 3D or 4D.
    pub fn map_2d(&mut self, f: impl Fn([f32; 2]) -> [f32; 2]) {
        if self.dims == Dims::D2 {
            for p in self.controls.chunks_exact_mut(2) {
                let [x, y] = f([p[0], p[1]]);
                p[0] = x;
                p[1] = y;
            }
        }
    }
    /// B0..B3 of segment `s` (counted over all curves), or `None` past the last.
    pub fn segment(&self, s: usize) -> Option<[&[f32]; 4]> {
        let d = self.dims.count();
        let all = self.controls.get(s * 4 * d..(s + 1) * 4 * d)?;
        Some(std::array::from_fn(|b| &all[b * d..(b + 1) * d]))
    }
}

/// Converts every segment of `batch` (tension, alpha and end modes as for tessellation) to its
/// cubic Bézier. Computed in f64 and rounded once; B0 and B3 are the control points bit for bit.
pub fn to_bezier(batch: &CurveBatch, options: &TessellateOptions) -> Result<Beziers> {
    // The Bézier form is per segment, whatever the sampling: spacing mode's too.
    let layout = Layout::new(batch, &TessellateOptions { spacing: None, ..*options })?;
    let windows: Vec<f64> = layout::windows(batch);
    let dims = batch.dims();
    let controls = match dims {
        Dims::D2 => controls_of::<2>(&windows, &layout, options),
        Dims::D3 => controls_of::<3>(&windows, &layout, options),
        Dims::D4 => controls_of::<4>(&windows, &layout, options),
    };
    Ok(Beziers { dims, controls, curve_segments: layout.curve_segments })
}

fn controls_of<const D: usize>(windows: &[f64], layout: &Layout, options: &TessellateOptions) -> Vec<f32> {
    let (k, alpha) = (f64::from(options.tension), f64::from(options.alpha));
    let mut controls = Vec::with_capacity(layout.segments.len() * 4 * D);
    for record in &layout.segments {
        let first = record.first_point as usize * D;
        let w: Window<f64, D> = std::array::from_fn(|r| std::array::from_fn(|c| windows[first + r * D + c]));
        let [t1, t2] = segment_tangents(&w, k, alpha);
        let b1: [f64; D] = std::array::from_fn(|c| w[1][c] + t1[c] / 3.0);
        let b2: [f64; D] = std::array::from_fn(|c| w[2][c] - t2[c] / 3.0);
        for point in [&w[1], &b1, &b2, &w[2]] {
            controls.extend(point.iter().map(|&v| v as f32));
        }
    }
    controls
}
