//! The curves a prepared batch, stroke or tube was made for: how many, each how long, their end
//! modes and dimension. It answers every update's "the same curves?" (the same curves keep their
//! segment records and buffers; only points or parameters are written) and says where each
//! curve's window points start.

use crate::error::Result;
use crate::layout::{fill_windows, window_starts};
use crate::spline::{CurveBatch, Dims, Ends, check_moved};

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Curves {
    pub dims: Dims,
    pub offsets: Vec<usize>,
    pub ends: Vec<Ends>,
    /// Derived: each curve's first window point, and the total (see `layout::window_starts`).
    pub window_starts: Vec<usize>,
}

impl Curves {
    pub fn of(batch: &CurveBatch) -> Self {
        Curves {
            dims: batch.dims(),
            offsets: batch.offsets().to_vec(),
            ends: batch.ends().to_vec(),
            window_starts: window_starts(batch.offsets(), batch.ends()),
        }
    }

    /// None yet (a tube before its first upload).
    pub fn none() -> Self {
        Curves { dims: Dims::D2, offsets: Vec::new(), ends: Vec::new(), window_starts: Vec::new() }
    }

    /// The same dimension and curves: as many, each as long, with the same ends (compared in
    /// place, no allocation).
    pub fn matches(&self, batch: &CurveBatch) -> bool {
        self.dims == batch.dims() && self.offsets == batch.offsets() && self.ends == batch.ends()
    }

    /// Window points of the whole batch.
    pub fn window_points(&self) -> usize {
        self.window_starts.last().copied().unwrap_or(0)
    }

    /// Checks moved coordinates as a batch's are: as many as the curves hold, finite and within
    /// range.
    pub fn check_moved(&self, coords: &[f32]) -> Result<()> {
        let d = self.dims.count();
        check_moved(&self.offsets, d, self.offsets.last().copied().unwrap_or(0) * d, coords)
    }

    /// Writes the window points `points` of `coords` into `out` (`points.len() * d` floats).
    pub fn fill_windows(&self, coords: &[f32], points: std::ops::Range<usize>, out: &mut [f32]) {
        let curves = (self.offsets.as_slice(), self.ends.as_slice(), self.window_starts.as_slice());
        fill_windows(coords, self.dims.count(), curves, points, out);
    }
}
