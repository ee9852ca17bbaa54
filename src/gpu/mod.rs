//! The GPU path: adapter and device choice; the [`Tessellator`] engine, which records into the
//! caller's encoder (the embedding API); and the headless [`GpuTessellator`], a client of it
//! that runs a whole batch and reads it back.
//!
//! # Embedding: one shape for every product
//!
//! Make the engine once from your device ([`Tessellator::new`] lists what it requires). Each
//! product is then used the same way:
//! 1. make its output, by capacity or in a range of your own buffer (`in_buffer`, `in_buffers`);
//! 2. `tessellator.prepare_*(device, queue, &batch, &options, [&product_options,] &output)`;
//! 3. per frame: `prepared.update_points(queue, coords)` (one queue write, no GPU object) or
//!    `prepared.update(device, queue, &batch, &options, [&product_options,] &output)` (new
//!    options, curves or output: only what changed is rebuilt, buffers only grow);
//! 4. `prepared.record(&mut encoder)` (or `record_in_pass(&mut pass)`), then
//!    `prepared.draw(&mut render_pass, slot)` with your pipeline and the product's
//!    [`vertex_layout`] at `slot`;
//! 5. `prepared.read_status(device, queue)` (blocking) gives a [`Status`]; `is_complete()`
//!    says whether everything fit (else grow the output to what it says is needed, and update).
//!
//! | product | output | prepare | draws | vertex layout |
//! |---|---|---|---|---|
//! | points (uniform, tolerance, spacing) | [`GpuPoints::new`]`(device, dims, points)`, [`GpuPoints::in_buffer`] | [`Tessellator::prepare_points`] → [`PreparedPoints`] | line strips, primitive restart between curves | [`vertex_layout::points`] |
//! | strokes (2D) | [`GpuStrokeMesh::new`]`(device, vertices, indices)`, [`GpuStrokeMesh::in_buffers`] | [`Tessellator::prepare_stroke`] → [`PreparedStroke`] | triangle list of [`StrokeVertex`](crate::stroke::StrokeVertex) | [`vertex_layout::stroke`] |
//! | tubes (2D, 3D) | [`GpuTubeMesh::new`]`(device, vertices, indices)`, [`GpuTubeMesh::in_buffers`] | [`Tessellator::prepare_tube`] → [`PreparedTube`] | triangle list of [`TubeVertex`] | [`vertex_layout::tube`] |
//!
//! ```no_run
//! use cardinal_tess::gpu::{GpuPoints, GpuStrokeMesh, Tessellator};
//! use cardinal_tess::stroke::StrokeOptions;
//! use cardinal_tess::{CurveBatch, Ends, TessellateOptions};
//!
//! # fn run(device: &wgpu::Device, queue: &wgpu::Queue, lines: &wgpu::RenderPipeline,
//! #        triangles: &wgpu::RenderPipeline, target: &wgpu::TextureView) -> cardinal_tess::Result<()> {
//! // `lines`: a LineStrip pipeline with strip_index_format Some(Uint32) and
//! // vertex_layout::points(Dims::D2) at slot 0; `triangles`: a TriangleList one with
//! // vertex_layout::stroke() at slot 0.
//! let curves = [[[0.0f32, 0.0], [0.5, 0.8], [1.0, 0.0], [1.5, 0.6]]];
//! let batch = CurveBatch::from_curves(curves, Ends::Reflect)?;
//! let options = TessellateOptions::DEFAULT.with_tolerance(0.001);
//! let stroke = StrokeOptions::DEFAULT.with_width(0.05);
//!
//! // Once: the engine, the outputs, the prepared products.
//! let tessellator = Tessellator::new(device)?;
//! let points = GpuPoints::new(device, batch.dims(), 4096)?;
//! let mesh = GpuStrokeMesh::new(device, 1 << 16, 1 << 18)?;
//! let mut line = tessellator.prepare_points(device, queue, &batch, &options, &points)?;
//! let mut ribbon = tessellator.prepare_stroke(device, queue, &batch, &options, &stroke, &mesh)?;
//!
//! // Each frame: move the points, record, draw, submit.
//! let mut coords = batch.coords().to_vec();
//! for frame in 0..60 {
//!     coords[3] = (frame as f32 * 0.1).sin() * 0.8;
//!     line.update_points(queue, &coords)?;
//!     ribbon.update_points(queue, &coords)?;
//!     let mut encoder = device.create_command_encoder(&Default::default());
//!     line.record(&mut encoder)?;
//!     ribbon.record(&mut encoder)?;
//!     {
//!         let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
//!             color_attachments: &[Some(wgpu::RenderPassColorAttachment {
//!                 view: target,
//!                 depth_slice: None,
//!                 resolve_target: None,
//!                 ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::WHITE), store: wgpu::StoreOp::Store },
//!             })],
//!             ..Default::default()
//!         });
//!         pass.set_pipeline(triangles);
//!         ribbon.draw(&mut pass, 0)?;
//!         pass.set_pipeline(lines);
//!         line.draw(&mut pass, 0)?;
//!     }
//!     queue.submit([encoder.finish()]);
//! }
//! // Did everything fit? (blocking; not every frame)
//! assert!(line.read_status(device, queue)?.is_complete());
//! # Ok(()) }
//! ```
//!
//! # Headless
//!
//! [`GpuTessellator`] runs a whole batch of points (every mode) through the engine's passes and
//! reads it back, as the CLI's `tessellate` and Python do; [`StrokeCanvas`] draws stroke meshes
//! (CPU- or GPU-made) into an antialiased RGBA [`Image`] chunk after chunk, as `render` does.
//!
//! The modules mirror the CPU side: `device/` (adapter, requirements, errors, readback, buffers,
//! status and drawing shared by every pass), `points/` (uniform, tolerance and spacing points and
//! drawing them as line strips), `stroke/` and `tube/` (the mesh passes and their outputs);
//! `tessellator.rs` is the engine every product is prepared by, `headless.rs` the engine plus a
//! readback.

pub(crate) mod device;
mod headless;
pub(crate) mod points;
pub(crate) mod stroke;
mod tessellator;
pub(crate) mod tube;
pub mod vertex_layout;

pub use device::auto::{AUTO_MIN_CONTROL_POINTS, AUTO_MIN_INPUT_BYTES, AutoChoice, JobSize};
pub use device::context::{GpuContext, adapter_candidates, create_instance, preferred_backends};
pub use device::draw::DrawParts;
pub use device::requirements;
pub use device::status::Status;
pub use headless::{GpuTessellator, Pending};
pub use points::prepared::PRIMITIVE_RESTART;
pub use points::preview::{Image, LineRenderer, begin_clear_pass};
pub use points::product::{GpuPoints, PreparedPoints};
pub use stroke::draw::{StrokeCanvas, StrokeRenderer};
pub use stroke::mesh::{GpuStroker, PreparedStroke};
pub use stroke::output::GpuStrokeMesh;
pub use tessellator::Tessellator;
pub use tube::mesh::{MAX_SEGMENT_SAMPLES as MAX_TUBE_SEGMENT_SAMPLES, PreparedTube};
pub use tube::output::{GpuTubeMesh, TubeVertex};
