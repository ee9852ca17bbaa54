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
//! The caller owns the device, queue, encoder and passes. One engine, [`gpu::Tessellator`], made
//! once, prepares every product the same way: points ([`gpu::PreparedPoints`], line strips),
//! strokes ([`gpu::PreparedStroke`], triangle meshes of any width with joins and caps and the
//! signed distance across for antialiasing; 2D) and tubes ([`gpu::PreparedTube`], swept circles
//! with rotation-minimizing frames, normals and texture coordinates). Each is made into an output
//! of some capacity, then moved (`update_points`), changed (`update`), recorded into your encoder
//! (`record`, only records), drawn (`draw`, one indirect draw whose arguments the GPU wrote) and
//! asked what fit (`read_status`). The one shape, a table of what each product outputs and an
//! example are in the [`gpu`] module's documentation. The meshes are the CPU's
//! ([`stroke::tessellate`], [`tube::tessellate`]) vertex for vertex; Béziers of your own (mapped
//! to pixels, say) stroke through [`gpu::GpuStroker::prepare`].

#![warn(missing_docs)]

pub mod bezier;
pub mod cpu;
pub mod error;
pub mod gpu;
pub(crate) mod gpu_types;
pub(crate) mod layout;
mod local_origin;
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
    pub use crate::gpu::points::preview::{PREVIEW_SOURCE, render_frame};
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
