//! The GPU path: adapter and device choice; the [`Tessellator`] engine, which records into the
//! caller's encoder (the embedding API); and the headless [`GpuTessellator`], a client of it
//! that runs a whole batch and reads it back.

mod adaptive;
pub(crate) mod adaptive_pipelines;
pub(crate) mod adaptive_spacing;
pub(crate) mod chunks;
mod context;
pub(crate) mod errors;
mod grow_buffer;
mod headless;
pub(crate) mod mesh_buffers;
mod output;
pub(crate) mod pipeline;
mod prepared;
pub mod preview;
mod readback;
pub mod requirements;
pub(crate) mod spacing;
mod spacing_plan;
pub(crate) mod store_limit;
pub mod stroke_draw;
mod stroke_engine;
mod stroke_mesh;
mod stroke_output;
pub(crate) mod stroke_types;
mod tessellator;
pub mod tube_mesh;
mod tube_output;

pub use crate::gpu_types::{
    ADAPTIVE_STATUS_SIZE, AdaptiveStatus, DRAW_ARGS_BUFFER_SIZE, DRAW_ARGS_OFFSET, DRAW_INDEXED_ARGS_OFFSET,
};
pub use context::{GpuContext, adapter_candidates, create_instance, preferred_backends};
pub use headless::{GpuTessellator, Pending};
pub use output::GpuOutput;
pub use prepared::{PRIMITIVE_RESTART, PreparedBatch};
pub use stroke_draw::{StrokeCanvas, StrokeRenderer, stroke_vertex_buffer_layout};
pub use stroke_mesh::{GpuStroker, PreparedStroke, STROKE_CONTROLS_SOURCE, STROKE_SOURCE};
pub use stroke_output::{GpuStrokeMesh, StrokeStatus};
pub use tessellator::{
    LineStripDraw, Tessellator, draw_line_strips, line_strip_draw, vertex_buffer_layout, vertex_buffer_layout_xy,
};
pub use tube_mesh::{PreparedTube, TUBE_SOURCE};
pub use tube_output::{GpuTubeMesh, TubeStatus, TubeVertex, tube_vertex_buffer_layout};
