//! # cardinal-tess
//!
//! Tessellates Cardinal splines (Catmull-Rom is tension k = 1/2) on the GPU with a WGSL compute
//! shader through wgpu, and on the CPU with an f64 reference the GPU is tested against.
//!
//! The curve, its tension convention (bevy's `CubicCardinalSpline::tension` and three.js's
//! `CatmullRomCurve3.tension`), end modes ([`Ends`]), parameterizations, coordinate range
//! ([`MAX_COORDINATE`]) and the sampling rules of uniform, tolerance
//! ([`TessellateOptions::with_tolerance`]) and spacing ([`TessellateOptions::with_spacing`]) mode
//! are defined once, in the repository's `docs/CURVES.md`. In short: segment i between P_i and
//! P_{i+1} is a cubic in its own u in [0, 1] with the tangent k (P_{i+1} - P_{i-1}) at P_i; a
//! sample at u = 0 equals its control point bit for bit. Every mode runs on the CPU, headless on
//! the GPU ([`gpu::GpuTessellator`]) and in the caller's encoder ([`gpu::Tessellator`]).
//!
//! ## Example
//!
//! ```
//! use cardinal_tess::{CurveBatch, Ends, TessellateOptions, cpu};
//! use glam::Vec2;
//!
//! let curve = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 3.0), Vec2::new(2.0, 1.0), Vec2::new(3.0, 3.0)];
//! let batch = CurveBatch::from_curves([curve], Ends::Reflect)?;
//! let options = TessellateOptions::DEFAULT.with_tension(0.5).with_samples(4);
//! let points = cpu::tessellate(&batch, &options)?;
//! assert_eq!(points.len(), 3 * 4 + 1);
//! assert_eq!(points.point(2), Some(&[0.5, 2.25][..]));
//!
//! // The same on the GPU, when there is an adapter:
//! if let Ok(context) = cardinal_tess::gpu::GpuContext::new() {
//!     let mut gpu = cardinal_tess::gpu::GpuTessellator::new(&context)?;
//!     let on_gpu = gpu.tessellate(&batch, &options)?;
//!     assert_eq!(on_gpu.len(), points.len());
//! }
//! # Ok::<(), cardinal_tess::Error>(())
//! ```

//!
//! ## Embedding in a wgpu renderer
//!
//! The caller owns the device, queue, encoder and passes. Create a [`gpu::Tessellator`] once,
//! `prepare` a batch (uploads), make an output (the crate's buffer, or a range of yours with
//! STORAGE and VERTEX usage), then each frame `update` (same topology: no new GPU buffers),
//! `record` into your encoder (it only records) and draw straight from the output:
//!
//! ```no_run
//! # fn frame(device: &wgpu::Device, queue: &wgpu::Queue, batch: &cardinal_tess::CurveBatch,
//! #          pass_for: impl Fn(&mut wgpu::CommandEncoder) -> wgpu::RenderPass<'_>) -> cardinal_tess::Result<()> {
//! use cardinal_tess::{TessellateOptions, gpu::{Tessellator, draw_line_strips}};
//! let options = TessellateOptions::DEFAULT;
//! let tessellator = Tessellator::new(device)?;
//! let mut prepared = tessellator.prepare(device, queue, batch, &options)?;
//! let output = tessellator.create_output(device, queue, &prepared)?;
//! loop {
//!     tessellator.update(device, queue, &mut prepared, batch, &options)?; // new positions
//!     let mut encoder = device.create_command_encoder(&Default::default());
//!     tessellator.record(&mut encoder, &prepared, &output)?;
//!     {
//!         let mut pass = pass_for(&mut encoder); // your pass, with a LineStrip pipeline using
//!                                                // gpu::vertex_buffer_layout and strip_index_format Uint32
//!         draw_line_strips(&mut pass, &prepared, &output)?; // one indirect draw, args written on the GPU
//!     }
//!     queue.submit([encoder.finish()]);
//! #   break;
//! }
//! # Ok(()) }
//! ```

//!
//! ## Strokes
//!
//! [`stroke`] makes curves of any width as triangle meshes: joins, caps, the outline on both
//! sides within a tolerance, and per vertex the signed distance across the stroke (for
//! antialiasing in a fragment shader) and (segment, u) along it. [`stroke::tessellate`] strokes
//! a 2D batch on the CPU. On the GPU the engine does it in the caller's encoder, as it does
//! points: [`gpu::Tessellator::prepare_stroke`] uploads the control points, and each
//! [`gpu::PreparedStroke::record`] makes every segment's Bézier from them (f32, one segment per
//! invocation), then counts, scans and writes the mesh into a [`gpu::GpuStrokeMesh`] with its
//! `DrawIndexedIndirectArgs`: the CPU's mesh, vertex for vertex. Moving points each frame is
//! [`gpu::PreparedStroke::update_points`] (one queue write, no GPU object); draw with your own
//! pipeline and [`gpu::stroke_vertex_buffer_layout`]. Béziers of your own (mapped to pixels, say)
//! stroke through [`gpu::GpuStroker::prepare`].
//!
//! ## Tubes
//!
//! [`tube`] sweeps a circle along 3D curves (2D ones at z = 0) into a lit, indexed triangle mesh
//! with rotation-minimizing frames: [`tube::tessellate`] on the CPU, and on the GPU
//! [`gpu::Tessellator::prepare_tube`] (and [`gpu::Tessellator::update_tube`]) and
//! [`gpu::PreparedTube::record`] into a
//! [`gpu::GpuTubeMesh`] (positions, normals, texture coordinates, indices and
//! `DrawIndexedIndirectArgs`), the CPU's mesh vertex for vertex; draw it with your own pipeline
//! and [`gpu::tube_vertex_buffer_layout`].

#![warn(missing_docs)]

pub mod bezier;
pub mod cpu;
pub mod error;
pub mod gpu;
pub(crate) mod gpu_types;
pub(crate) mod layout;
pub mod output;
pub(crate) mod shaders;
pub mod spline;
pub mod stroke;
pub mod tube;

/// Internals for this crate's tests, benches and command line (shader sources, the byte layouts
/// shared with WGSL, chunk planning, the CPU's scalar math, readback, the headless canvases):
/// not a stable API.
#[doc(hidden)]
pub mod internals {
    pub use crate::cpu::basis::*;
    pub use crate::cpu::scalar_tessellate;
    pub use crate::cpu::tolerance::{tolerance_samples, tolerance_scale};
    pub use crate::gpu::device::readback::{read_mapped, read_prefix};
    pub use crate::gpu::points::preview::{Image, PREVIEW_SOURCE, render_frame};
    pub use crate::gpu::stroke::draw::StrokeCanvas;
    pub use crate::gpu::stroke::mesh::{STROKE_CONTROLS_SOURCE, STROKE_SOURCE};
    pub use crate::gpu::tube::mesh::{SAMPLE_WORDS, SEGMENT_WORDS, TUBE_SOURCE};
    /// Rotation-minimizing frames of the tube sweep.
    pub mod frames {
        pub use crate::tube::frames::*;
    }
    /// Spacing mode's arc lengths, marks and long sums on the CPU.
    pub mod spacing {
        pub use crate::cpu::spacing::*;
    }
    pub use crate::gpu::device::chunks::{Chunk, dispatch_size, plan_chunks};
    pub use crate::gpu::device::mesh_buffers::{DRAW_BYTES, STATUS_OFFSET};
    pub use crate::gpu::points::adaptive_pipelines::{
        COUNT_SOURCE, DRAW_SOURCE, EVALUATE_SOURCE, INDICES_SOURCE, SCAN_SOURCE,
    };
    pub use crate::gpu::points::pipeline::{
        DRAW_ARGS_SOURCE, SCALAR_STORES_SHADER_SOURCE, SHADER_SOURCE, TessellatePipelines,
    };
    pub use crate::gpu::points::spacing::{
        LENGTHS_SOURCE, MARK_BLOCK, MARKS_SOURCE, SPACING_EVALUATE_SOURCE, SPACING_WORDS,
    };
    pub use crate::gpu::tube::mesh::{
        CURVE_BLOCK, CURVE_CLOSED, CURVE_DEGENERATE, CURVE_WORDS, SEGMENT_LAST_OPEN, TubeParams,
    };
    /// Every composed shader (its `*_SOURCE` const's name, its WGSL), for tests that check them all.
    pub use crate::shaders::ALL as SHADER_SOURCES;
    /// Structs shared byte for byte between Rust and WGSL.
    pub mod gpu_types {
        pub use crate::gpu::stroke::types::*;
        pub use crate::gpu_types::*;
    }
    /// Output layouts and control-point windows.
    pub mod layout {
        pub use crate::layout::*;
    }
}

pub use error::{Error, Result, WgpuError};
pub use output::{PointInfo, Tessellation, sample_u};
pub use spline::{ControlPoint, CurveBatch, Dims, Ends, MAX_COORDINATE, Parameterization, TessellateOptions};

/// README.md's and docs/EMBEDDING.md's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
#[doc = include_str!("../docs/EMBEDDING.md")]
struct DocumentationExamples;
