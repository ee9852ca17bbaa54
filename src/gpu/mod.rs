//! The GPU path: adapter and device choice; the [`Tessellator`] engine, which records into the
//! caller's encoder (the embedding API); and the headless [`GpuTessellator`], a client of it
//! that runs a whole batch and reads it back.
//!
//! The modules mirror the CPU side: `device/` (adapter, requirements, errors, readback, buffers
//! and chunking shared by every pass), `points/` (uniform, tolerance and spacing points and
//! drawing them as line strips), `stroke/` and `tube/` (the mesh passes and their outputs);
//! `tessellator.rs` is the engine every product records through, `headless.rs` the engine plus
//! a readback.

pub(crate) mod device;
mod headless;
pub(crate) mod points;
pub(crate) mod stroke;
mod tessellator;
pub(crate) mod tube;

pub use crate::gpu_types::{
    ADAPTIVE_STATUS_SIZE, AdaptiveStatus, DRAW_ARGS_BUFFER_SIZE, DRAW_ARGS_OFFSET, DRAW_INDEXED_ARGS_OFFSET,
};
pub use device::auto::{AUTO_MIN_CONTROL_POINTS, AUTO_MIN_INPUT_BYTES, AutoChoice, JobSize};
pub use device::context::{GpuContext, adapter_candidates, create_instance, preferred_backends};
pub use device::mesh_buffers::MeshStatus;
pub use device::requirements;
pub use headless::{GpuTessellator, Pending};
pub use points::output::GpuOutput;
pub use points::prepared::{PRIMITIVE_RESTART, PreparedBatch};
pub use points::preview::{LineRenderer, begin_clear_pass};
pub use stroke::draw::{StrokeRenderer, stroke_vertex_buffer_layout};
pub use stroke::mesh::{GpuStroker, PreparedStroke};
pub use stroke::output::GpuStrokeMesh;
pub use tessellator::{
    LineStripDraw, Tessellator, draw_line_strips, line_strip_draw, vertex_buffer_layout, vertex_buffer_layout_xy,
};
pub use tube::mesh::{MAX_SEGMENT_SAMPLES as MAX_TUBE_SEGMENT_SAMPLES, PreparedTube};
pub use tube::output::{GpuTubeMesh, TubeVertex, tube_vertex_buffer_layout};
