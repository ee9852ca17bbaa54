//! The points product of the embedding API: [`GpuPoints`], where the points go (a buffer of
//! the crate's with a capacity, or a range of the caller's), and [`PreparedPoints`], a batch
//! prepared into one, with the lifecycle strokes and tubes share (`update`, `update_points`,
//! `record`, `record_in_pass`, `draw`, `read_status`).

use crate::error::{Error, Result};
use crate::gpu::device::draw::DrawParts;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::read_prefix;
use crate::gpu::device::status::Status;
use crate::gpu::points::output::GpuOutput;
use crate::gpu::points::prepared::PreparedBatch;
use crate::gpu::tessellator::Tessellator;
use crate::gpu_types::{ADAPTIVE_STATUS_SIZE, AdaptiveStatus, DRAW_INDEXED_ARGS_OFFSET};
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};

/// Where a points product writes its positions: a buffer of the crate's made for a capacity
/// ([`GpuPoints::new`]), or a range of the caller's ([`GpuPoints::in_buffer`]). Clones share the
/// buffer.
#[derive(Clone, Debug)]
pub struct GpuPoints {
    buffer: wgpu::Buffer,
    offset: u64,
    /// Bytes the points may take from `offset`.
    size: u64,
}

impl GpuPoints {
    /// A new buffer (STORAGE | VERTEX | COPY_SRC) for `capacity` points of `dims`, up to the
    /// device's `max_buffer_size` ([`Error::OutputTooLarge`]). Tolerance and spacing mode write an
    /// output larger than one storage binding window by window.
    pub fn new(device: &wgpu::Device, dims: Dims, capacity: u32) -> Result<Self> {
        use wgpu::BufferUsages as U;
        let size = u64::from(capacity) * (dims.count() * 4) as u64;
        let max = device.limits().max_buffer_size;
        if size.next_multiple_of(16) > max {
            return Err(Error::OutputTooLarge { what: "points", bytes: size, max });
        }
        let buffer = scoped(device, Probe::Always, || {
            Ok(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cardinal-tess points"),
                size: size.next_multiple_of(16).max(16),
                usage: U::STORAGE | U::VERTEX | U::COPY_SRC,
                mapped_at_creation: false,
            }))
        })?;
        Ok(GpuPoints { buffer, offset: 0, size })
    }

    /// The caller's `buffer` from byte `offset` (a multiple of 4) to its end: STORAGE usage, and
    /// VERTEX to draw from it. The kernel writes whole 16-byte vectors (of the points' own bytes
    /// only): where the buffer ends inside the last vector the points touch, that last chunk
    /// falls back to slower f32 stores, so leave up to 12 bytes of room past the points for full
    /// speed.
    pub fn in_buffer(buffer: &wgpu::Buffer, offset: u64) -> Result<Self> {
        if !buffer.usage().contains(wgpu::BufferUsages::STORAGE) {
            return Err(Error::OutputUsage("STORAGE"));
        }
        if offset % 4 != 0 {
            return Err(Error::OutputMisaligned(offset));
        }
        let size = buffer.size().saturating_sub(offset);
        Ok(GpuPoints { buffer: buffer.clone(), offset, size })
    }

    /// The buffer the points are written to.
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }
    /// Byte offset of the first point in the buffer.
    pub fn offset(&self) -> u64 {
        self.offset
    }
    /// Bytes the points may take from the offset.
    pub fn size(&self) -> u64 {
        self.size
    }
    /// Points of `dims` it holds.
    pub fn capacity(&self, dims: Dims) -> u32 {
        (self.size / (dims.count() * 4) as u64).min(u64::from(u32::MAX)) as u32
    }

    fn is(&self, other: &GpuPoints) -> bool {
        self.buffer == other.buffer && self.offset == other.offset && self.size == other.size
    }
}

/// A batch prepared for recording its points into one [`GpuPoints`], made by
/// [`Tessellator::prepare_points`]. Uniform mode writes every point (the output must hold
/// [`PreparedPoints::point_count`], else [`Error::OutputTooSmall`]); tolerance and spacing mode
/// find their counts on the GPU at each record and write the whole curves that fit, the
/// [status](PreparedPoints::read_status) telling what the batch needs.
#[derive(Debug)]
pub struct PreparedPoints {
    engine: Tessellator,
    batch: PreparedBatch,
    /// The batch bound into `output`: `None` until bound, and after an update that failed.
    bound: Option<GpuOutput>,
    output: GpuPoints,
}

impl Tessellator {
    /// Prepares `batch` for recording its points into `output` (see [`PreparedPoints`]). In
    /// tolerance and spacing mode each record makes the counts on the GPU (spacing: every
    /// segment's arc length, each curve's two-float sums and marks, as the CPU's and the headless
    /// [`GpuTessellator`](crate::gpu::GpuTessellator)'s, whose points it gives bit for bit), scans
    /// them and writes the points that fit the output, with nothing read back. In spacing mode a
    /// curve past [`MAX_SPACING_POINTS`](crate::cpu::spacing::MAX_SPACING_POINTS) points, which the
    /// CPU refuses, is drawn empty and counted in the status's `clamped`; a segment's marks are one
    /// invocation's loop (lavapipe ends an invocation after 65535 loop iterations: there a segment
    /// of many thousand marks is cut short).
    pub fn prepare_points(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        output: &GpuPoints,
    ) -> Result<PreparedPoints> {
        let mut prepared =
            PreparedPoints { engine: self.clone(), batch: self.empty_batch(), bound: None, output: output.clone() };
        prepared.update(device, queue, batch, options, output)?;
        Ok(prepared)
    }
}

impl PreparedPoints {
    /// Uploads `batch` with `options` into `output`, growing the buffers only when they are too
    /// small. With the same topology (curve sizes, ends, samples, dimension, tangents) and the same
    /// output only the points and parameters are written: no layout is rebuilt and no GPU object
    /// is made. In tolerance and spacing mode the topology is the curves' alone: a new tolerance
    /// (or spacing D), tension or alpha only writes parameters. A batch prepared in one mode
    /// (uniform, tolerance, spacing) never shares a topology with another. Bad input is refused
    /// before anything changes; an update that fails on the GPU leaves the product unprepared
    /// (records refuse it) until an update succeeds. On a lost device the same-topology path does
    /// nothing and reports nothing (WebGPU raises no error for it): the device's lost callback says
    /// so; every call that makes GPU objects returns [`Error::DeviceLost`].
    pub fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        output: &GpuPoints,
    ) -> Result<()> {
        self.engine.update(device, queue, &mut self.batch, batch, options)?;
        let bound = self.bound.as_ref().is_some_and(|b| b.check_fits(&self.batch).is_ok());
        if bound && self.output.is(output) {
            return Ok(());
        }
        self.bound = None;
        let capacity = output.capacity(self.batch.dims());
        if !self.batch.is_adaptive() && self.batch.output_bytes() > output.size {
            return Err(Error::OutputTooSmall { needed: self.batch.output_bytes(), available: output.size });
        }
        self.bound =
            Some(self.engine.bind_points(device, queue, &self.batch, &output.buffer, output.offset, capacity)?);
        self.output = output.clone();
        Ok(())
    }

    /// Moves the points in place, the per-frame path for moving curves: `coords` are the batch's
    /// coordinates in its order (curve after curve, `dims` per point, as many as it holds), so its
    /// topology stays. They are checked as a batch's are (finite, within
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE); the error names the curve and point) before
    /// anything is written, then written with one queue write per chunk: no GPU object is made and
    /// no heap allocation in this crate once its buffer has grown. Options stay as prepared (change
    /// them with [`PreparedPoints::update`]). In tolerance and spacing mode each record counts the
    /// moved points again on the GPU.
    pub fn update_points(&mut self, queue: &wgpu::Queue, coords: &[f32]) -> Result<()> {
        self.bound()?;
        self.engine.move_points(queue, &mut self.batch, coords)
    }

    /// Records the tessellation and the indirect draw arguments as one compute pass in
    /// `encoder`. Only records: no submit, poll or queue write, and no allocation in this crate
    /// (wgpu's own pass recording allocates a few times per pass). An error only when the product
    /// is unprepared (its last update failed).
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) -> Result<()> {
        self.engine.record(encoder, &self.batch, self.bound()?)
    }

    /// As [`PreparedPoints::record`], into a compute pass the caller already has open (its pipeline
    /// and bind groups are changed).
    pub fn record_in_pass(&self, pass: &mut wgpu::ComputePass<'_>) -> Result<()> {
        self.engine.record_in_pass(pass, &self.batch, self.bound()?)
    }

    /// Draws every curve as line strips in one indexed-indirect draw: binds the points at vertex
    /// `slot` and the line-strip indices (`Uint32`). The pass's pipeline needs
    /// `PrimitiveTopology::LineStrip` with `strip_index_format: Some(Uint32)` and
    /// [`vertex_layout::points`](crate::gpu::vertex_layout::points) at `slot`. It changes that
    /// slot and the index buffer only. The arguments are written by the record: record before
    /// this draw runs, in the same submission or an earlier one. The output needs VERTEX usage.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) -> Result<()> {
        self.draw_parts()?.draw(pass, slot);
        Ok(())
    }

    /// What [`PreparedPoints::draw`] binds and draws, to issue the draw yourself.
    pub fn draw_parts(&self) -> Result<DrawParts<'_>> {
        let output = self.bound()?;
        let ready = (self.batch.index_buffer(), self.batch.indirect_buffer());
        let own = (output.index_buffer(), output.indirect_buffer());
        let (Some(indices), Some(indirect)) = (own.0.or(ready.0), own.1.or(ready.1)) else {
            return Err(NOT_PREPARED);
        };
        Ok(DrawParts {
            vertices: output.vertex_slice()?,
            indices: indices.slice(..),
            index_format: wgpu::IndexFormat::Uint32,
            indirect,
            indirect_offset: DRAW_INDEXED_ARGS_OFFSET,
        })
    }

    /// What the last record made (blocking: it waits for every record submitted so far, then
    /// reads a few bytes back; for tests, tools and sizing, not for every frame). Uniform mode's
    /// counts are known when prepared and read nothing back.
    pub fn read_status(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Status> {
        let output = self.bound()?;
        let Some(ends) = self.batch.ready().map(|r| r.topology.curves.ends.as_slice()) else {
            return Err(NOT_PREPARED);
        };
        let closed = |ends: &[Ends]| ends.iter().filter(|&&e| e == Ends::Closed).count() as u32;
        let Some(status) = output.status_buffer() else {
            let (points, indices) = (self.batch.point_count() as u32, self.batch.index_count());
            let curves = ends.len() as u32;
            return Ok(Status {
                vertices_needed: points,
                indices_needed: indices,
                vertices_drawn: points,
                indices_drawn: indices,
                curves_drawn: curves,
                ..Status::default()
            });
        };
        let bytes = read_prefix::<u8>(device, queue, status, ADAPTIVE_STATUS_SIZE)?;
        let s: AdaptiveStatus = *bytemuck::from_bytes(&bytes);
        // Each curve's indices: its points, its first again if closed, a restart.
        let drawn = (s.drawn_curves as usize).min(ends.len());
        let indices_drawn = s.drawn_points + drawn as u32 + closed(&ends[..drawn]);
        let indices_needed = match s.needed_points {
            u32::MAX => u32::MAX,
            n => n.saturating_add(ends.len() as u32 + closed(ends)),
        };
        Ok(Status {
            vertices_needed: s.needed_points,
            indices_needed,
            vertices_drawn: s.drawn_points,
            indices_drawn,
            curves_drawn: s.drawn_curves,
            clamped: s.clamped_segments,
            ..Status::default()
        })
    }

    /// The output it writes.
    pub fn output(&self) -> &GpuPoints {
        &self.output
    }
    /// The tangents (dF/du, laid out as the points, from offset 0 of a buffer of the crate's),
    /// when the batch was prepared with tangents.
    pub fn tangent_buffer(&self) -> Option<&wgpu::Buffer> {
        self.bound.as_ref().and_then(|b| b.tangent_buffer())
    }
    /// Components per point.
    pub fn dims(&self) -> Dims {
        self.batch.dims()
    }
    /// The options it was prepared with.
    pub fn options(&self) -> TessellateOptions {
        self.batch.options()
    }
    /// Whether the batch was prepared in tolerance or spacing mode, its counts made on the GPU by
    /// each record.
    pub fn is_adaptive(&self) -> bool {
        self.batch.is_adaptive()
    }
    /// Points a record writes in uniform mode (0 in tolerance and spacing mode, whose count the
    /// GPU finds: see [`PreparedPoints::read_status`]).
    pub fn point_count(&self) -> usize {
        self.batch.point_count()
    }
    /// Chunks a record dispatches (more than one beyond a storage binding's size).
    pub fn chunk_count(&self) -> usize {
        self.batch.chunk_count()
    }
    /// GPU buffers created for this batch so far (unchanged by updates that fit its buffers).
    pub fn buffers_created(&self) -> u64 {
        self.batch.buffers_created()
    }

    fn bound(&self) -> Result<&GpuOutput> {
        self.bound.as_ref().filter(|b| b.check_fits(&self.batch).is_ok()).ok_or(NOT_PREPARED)
    }
}

/// What a record, move or draw of points that are not ready says.
const NOT_PREPARED: Error = Error::OutputMismatch("the points were never prepared, or their last update failed");
