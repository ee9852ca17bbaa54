//! The GPU path: adapter and device choice, the compute pipelines, chunking and the headless
//! tessellator that runs a whole batch and reads it back.

mod chunks;
mod context;
mod errors;
mod headless;
mod pipeline;

pub use chunks::{Chunk, plan_chunks};
pub use context::{GpuContext, adapter_candidates, create_instance, preferred_backends};
pub use headless::GpuTessellator;
pub use pipeline::{SHADER_SOURCE, TessellatePipelines};
