//! Structs shared byte for byte between Rust and WGSL.
//!
//! Keep in sync with `shaders/tessellate.wgsl`; `tests/shader_layout.rs` checks sizes and
//! offsets against naga's layouter.

use bytemuck::{Pod, Zeroable};

/// One segment to tessellate. Keep in sync with `SegmentRecord` in shaders/tessellate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct SegmentRecord {
    /// Index of the segment's first window point P_{i-1}; it reads four consecutive points.
    pub first_point: u32,
    /// Index of the segment's first output point.
    pub out_offset: u32,
    /// Points the segment emits: S, or S + 1 for the last segment of an open curve.
    pub count: u32,
}

/// Per-chunk parameters (a uniform). Keep in sync with `Params` in shaders/tessellate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Params {
    /// The tension k.
    pub tension: f32,
    /// Samples per segment S.
    pub samples: u32,
    /// The parameterization exponent alpha (0: the cardinal basis).
    pub alpha: f32,
    /// [`FLAG_TANGENTS`]: also write dF/du.
    pub flags: u32,
    /// Subtracted from `first_point`: the window point at index 0 of this chunk's points binding.
    pub point_base: u32,
    /// Subtracted from `out_offset`: the output point at the start of this chunk.
    pub out_base: u32,
    /// Segment records in this chunk.
    pub chunk_records: u32,
    /// Workgroups of the dispatch in x (invocations run over x, then z).
    pub groups_x: u32,
    /// Invocation i runs record `record_base + i * record_stride`, for i < `record_count`.
    pub record_base: u32,
    /// See `record_base`.
    pub record_stride: u32,
    /// See `record_base`.
    pub record_count: u32,
    /// The block of samples of workgroup y = 0.
    pub block_base: u32,
    /// Point by point beside whole blocks: 1 to follow their rule for shared vectors.
    pub owned: u32,
    /// Pads the uniform to a multiple of 16 bytes.
    pub _pad: [u32; 3],
}

/// `Params::flags` bit: write tangents. Keep in sync with the shader.
pub const FLAG_TANGENTS: u32 = 1;

/// Where a chunk's points go in the bound output. Keep in sync with `OutputParams` in
/// shaders/tessellate.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct OutputParams {
    /// f32 index in the binding of the chunk's first point's first coordinate.
    pub float_offset: u32,
    /// The same in the tangents binding.
    pub tangent_float_offset: u32,
    /// Pads the uniform to 16 bytes.
    pub _pad: [u32; 2],
}

/// Counts the draw arguments are written from. Keep in sync with `DrawCounts` in
/// shaders/draw_args.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct DrawCounts {
    /// Indices of the line-strip index buffer.
    pub index_count: u32,
    /// Output points.
    pub vertex_count: u32,
    /// Pads the uniform to 16 bytes.
    pub _pad: [u32; 2],
}

/// Byte offset of the `wgpu::util::DrawIndexedIndirectArgs` in a prepared batch's indirect buffer.
pub const DRAW_INDEXED_ARGS_OFFSET: u64 = 0;
/// Byte offset of the `wgpu::util::DrawIndirectArgs` in a prepared batch's indirect buffer.
pub const DRAW_ARGS_OFFSET: u64 = 20;
/// Size of a prepared batch's indirect buffer.
pub const DRAW_ARGS_BUFFER_SIZE: u64 = 36;

/// Workgroup size of the tessellate entry point. Keep in sync with shaders/tessellate.wgsl.
pub const WORKGROUP_SIZE: u32 = 64;
/// Consecutive samples of one segment that one invocation evaluates (a block; the workgroup's y
/// picks it, so the whole workgroup shares its samples). Keep in sync with the shader.
pub const BLOCK_POINTS: u32 = 16;
