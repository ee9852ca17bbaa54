//! The GPU path: adapter and device choice, the compute pipelines and chunking; the
//! [`Tessellator`] middleware that records into the caller's encoder; and the headless
//! [`GpuTessellator`] that runs a whole batch and reads it back.

mod chunks;
mod context;
mod errors;
mod grow_buffer;
mod headless;
mod pipeline;
mod prepared;
pub mod preview;
mod readback;
mod tessellator;

pub use chunks::{Chunk, plan_chunks};
pub use context::{GpuContext, adapter_candidates, create_instance, preferred_backends};
pub use headless::{GpuTessellator, Pending};
pub use pipeline::{DRAW_ARGS_SOURCE, SHADER_SOURCE, TessellatePipelines};
pub use prepared::{PRIMITIVE_RESTART, PreparedBatch};
pub use tessellator::{GpuOutput, Tessellator, draw_line_strips, vertex_buffer_layout, vertex_buffer_layout_xy};
