//! What every GPU pass shares: choosing an adapter and making a device (and where "auto" runs), the curves a product was
//! prepared for, what the engine requires
//! of it, wgpu errors as values, mapping buffers for reading, buffers that grow, splitting work
//! into chunks that fit one binding, and the buffers of a GPU-made mesh.

pub(crate) mod auto;
pub(crate) mod chunks;
pub(crate) mod context;
pub(crate) mod curves;
pub(crate) mod draw;
pub(crate) mod errors;
pub(crate) mod grow_buffer;
pub(crate) mod mesh_buffers;
pub(crate) mod readback;
pub mod requirements;
pub(crate) mod status;
