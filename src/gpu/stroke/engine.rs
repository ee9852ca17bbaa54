//! The engine's strokes, from the control points: [`PreparedStroke::update`] uploads a 2D
//! batch's window points (src/layout.rs `windows`, as the engine uploads a batch's) and each
//! segment's topology (curve, first, last, flags); every record then makes the segments' Béziers
//! on the GPU (shaders/stroke/controls.wgsl, one segment per invocation, no loop) before stroking
//! them (`gpu::stroke::mesh`). Moving the points writes only the window points; a new tension,
//! alpha, stroke or output on the same curves writes only parameters (a new output: two bind
//! groups too).

use crate::error::{Error, Result};
use crate::gpu::device::curves::Curves;
use crate::gpu::device::errors::{Probe, scoped};
#[cfg(doc)]
use crate::gpu::stroke::mesh::GpuStroker;
use crate::gpu::stroke::mesh::{NEVER_PREPARED, PreparedStroke, segment_topology};
use crate::gpu::stroke::output::GpuStrokeMesh;
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};
use crate::stroke::StrokeOptions;

/// The curves a stroke was prepared for, which moving points keeps.
#[derive(Debug)]
pub(crate) struct ControlTopology {
    curves: Curves,
    /// The window points, rebuilt by each move (kept to reuse the allocation).
    windows: Vec<f32>,
}

impl ControlTopology {
    fn of(batch: &CurveBatch) -> Self {
        ControlTopology { curves: Curves::of(batch), windows: Vec::new() }
    }
}

impl PreparedStroke {
    /// Uploads `batch` (shaped by `options`' tension, alpha and end modes; its sampling fields
    /// are not used: the stroke samples for its own tolerance) with `stroke` into `output`, as
    /// [`PreparedPoints::update`](crate::gpu::PreparedPoints::update) does points. With the same
    /// curves (as many, each as long, the same ends) only the points and parameters are written:
    /// a new tension, alpha or stroke makes no GPU object, and a new `output` only two bind
    /// groups. New curves rebuild the stroke, growing its buffers only when they are too small.
    /// Bad input (3D or 4D points, bad options) is refused before anything changes; a rebuild
    /// that fails on the GPU leaves the stroke unprepared (records refuse it) until an update
    /// succeeds. A stroke of the caller's Béziers ([`GpuStroker::prepare`]) has no curves to
    /// update ([`Error::StrokeFromBeziers`]).
    pub fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        stroke: &StrokeOptions,
        output: &GpuStrokeMesh,
    ) -> Result<()> {
        let Some(engine) = self.engine.clone() else { return Err(Error::StrokeFromBeziers) };
        if batch.dims() != Dims::D2 {
            return Err(Error::StrokeNeeds2d(batch.dims().count()));
        }
        options.validate()?;
        stroke.validate()?;
        let stroker = engine.stroker(device)?;
        let same = self.is_ready() && self.controls.as_ref().is_some_and(|t| t.curves.matches(batch));
        if same {
            stroker.bind_output(device, self, output)?;
        } else {
            let mut segment_offsets = Vec::with_capacity(batch.len() + 1);
            segment_offsets.push(0);
            for (c, &ends) in batch.ends().iter().enumerate() {
                let points = batch.offsets()[c + 1] - batch.offsets()[c];
                segment_offsets.push(segment_offsets[c] + ends.segments(points));
            }
            let closed = |c: usize| batch.ends()[c] == Ends::Closed;
            // The controls pass writes the points.
            let segments = segment_topology(&segment_offsets, closed, |_| [0.0; 8]);
            let topology = ControlTopology::of(batch);
            self.controls = None;
            stroker.rebuild(device, queue, self, &segments, Some(topology.curves.window_points()), output)?;
            self.controls = Some(topology);
        }
        scoped(device, Probe::OnError, || {
            self.write_params(queue, stroke, Some(options))?;
            self.write_points(queue, batch.coords());
            Ok(())
        })
    }

    /// Moves the points of an engine stroke in place, the per-frame path: `coords` are the
    /// batch's coordinates in its order (curve after curve, x and y per point, as many as it
    /// holds), checked as a batch's are (finite, within [`MAX_COORDINATE`](crate::MAX_COORDINATE))
    /// before anything is written. Only the window points are written (one queue write, built in
    /// a buffer the stroke keeps): no GPU object is made. Tension, alpha, stroke and output stay.
    pub fn update_points(&mut self, queue: &wgpu::Queue, coords: &[f32]) -> Result<()> {
        let Some(topology) = self.controls.as_ref() else {
            return Err(if self.is_ready() { Error::StrokeFromBeziers } else { NEVER_PREPARED });
        };
        topology.curves.check_moved(coords)?;
        self.write_points(queue, coords);
        Ok(())
    }

    /// Builds the window points of `coords` and writes them (an engine stroke's).
    fn write_points(&mut self, queue: &wgpu::Queue, coords: &[f32]) {
        let (Some(t), Some(buffer)) = (self.controls.as_mut(), self.buffers.points.buffer()) else { return };
        let points = t.curves.window_points();
        t.windows.resize(points * 2, 0.0);
        t.curves.fill_windows(coords, 0..points, &mut t.windows);
        let len = t.windows.len();
        if len > 0 {
            queue.write_buffer(buffer, 0, bytemuck::cast_slice(&t.windows));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Layout;

    /// The controls pass reads segment s of curve c at window point s + 3c: every end mode's
    /// window holds three points more than its segments (src/layout.rs `window_len`).
    #[test]
    fn a_segments_window_starts_three_points_per_curve_past_it() {
        let mut batch = CurveBatch::new(Dims::D2);
        for (c, ends) in Ends::ALL.into_iter().cycle().take(12).enumerate() {
            let n = ends.min_points() + c % 3;
            let coords: Vec<f32> = (0..2 * n).map(|v| (v as f32 * 0.7 + c as f32).sin()).collect();
            batch.push_curve_flat(&coords, ends).unwrap();
        }
        let layout = Layout::new(&batch, &TessellateOptions::DEFAULT).unwrap();
        let segments = layout.curve_segments();
        for c in 0..batch.len() {
            for s in segments[c]..segments[c + 1] {
                assert_eq!(layout.segments()[s].first_point as usize, s + 3 * c, "curve {c}, segment {s}");
            }
        }
    }
}
