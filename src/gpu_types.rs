//! Structs shared byte for byte between Rust and WGSL.
//!
//! Keep in sync with `shaders/points/tessellate.wgsl`; `tests/cpu/shader_layout.rs` checks sizes and
//! offsets against naga's layouter.

use bytemuck::{Pod, Zeroable};

/// One segment to tessellate. Keep in sync with `SegmentRecord` in shaders/points/tessellate.wgsl.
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

/// Per-chunk parameters (a uniform). Keep in sync with `Params` in shaders/points/tessellate.wgsl.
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

/// `Params::flags` bit: write tangents. `FLAG_TANGENTS` in shaders/points/flags.wgsl
/// (tests/cpu/shader_layout.rs checks the shaders' constants against these).
pub const FLAG_TANGENTS: u32 = 1;

/// Where a chunk's points go in the bound output. Keep in sync with `OutputParams` in
/// shaders/points/tessellate.wgsl.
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
/// shaders/points/draw_args.wgsl.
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

/// Workgroup size of the per-item passes: `WORKGROUP_SIZE` in shaders/shared/dispatch.wgsl.
pub const WORKGROUP_SIZE: u32 = 64;
/// Consecutive samples of one segment that one invocation evaluates (a block; the workgroup's y
/// picks it, so the whole workgroup shares its samples). Keep in sync with the shader.
pub const BLOCK_POINTS: u32 = 16;

/// Per-chunk parameters of an adaptive batch's passes (a uniform). Keep in sync with
/// `AdaptiveParams` in shaders/points/adaptive_common.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct AdaptiveParams {
    /// The tension k.
    pub tension: f32,
    /// The parameterization exponent alpha.
    pub alpha: f32,
    /// 1 / (8 T) rounded up (`tolerance_scale`).
    pub scale: f32,
    /// Pads to the next field's 16 bytes.
    pub _pad: u32,
    /// Subtracted from `first_point`: the window point at index 0 of this chunk's points binding.
    pub point_base: u32,
    /// The batch's index of the chunk's first segment.
    pub segment_base: u32,
    /// Records in this chunk.
    pub records: u32,
    /// Workgroups in x of the per-record dispatches.
    pub groups_x: u32,
}

/// One segment of an adaptive batch. Keep in sync with `AdaptiveRecord` in
/// shaders/points/adaptive_common.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct AdaptiveRecord {
    /// Index of the segment's first window point P_{i-1}.
    pub first_point: u32,
    /// Its curve's index plus the closed curves before it: an output point's index plus this is
    /// its place in the line-strip indices.
    pub index_base: u32,
    /// [`RECORD_END_POINT`], [`RECORD_CURVE_LAST`], [`RECORD_CLOSED`].
    pub flags: u32,
    /// The batch's index of the first segment of its curve.
    pub curve_first_segment: u32,
}

/// [`AdaptiveRecord::flags`]: the segment emits its open curve's end point after its samples.
/// These flags are shaders/points/flags.wgsl's.
pub const RECORD_END_POINT: u32 = 1;
/// [`AdaptiveRecord::flags`]: the last segment of its curve.
pub const RECORD_CURVE_LAST: u32 = 2;
/// [`AdaptiveRecord::flags`]: its curve is closed.
pub const RECORD_CLOSED: u32 = 4;

/// Where an adaptive output's line-strip indices go (a uniform, one per index window). Keep in
/// sync with `IndexTarget` in shaders/points/adaptive_indices.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct IndexTarget {
    /// Output points the output holds: the whole curves below it are indexed.
    pub capacity: u32,
    /// The index position at word 0 of the binding.
    pub first_index: u32,
    /// Index positions the binding holds from `first_index`.
    pub count: u32,
    /// Pads the uniform to 16 bytes.
    pub _pad: u32,
}

/// Where an adaptive output's points go (a uniform). Keep in sync with `AdaptiveTarget` in
/// shaders/points/adaptive_records.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct AdaptiveTarget {
    /// f32 index in the binding of output point `first_point`.
    pub float_offset: u32,
    /// Output points the output holds, from `first_point`.
    pub capacity: u32,
    /// The batch's index of the output's first point: 0 for an output of the whole batch, further
    /// on for a window of it (the headless tessellator's readback of a large batch).
    pub first_point: u32,
    /// Pads the uniform to 16 bytes.
    pub _pad: u32,
}

/// The uniform of shaders/points/adaptive_draw.wgsl (`DrawParams`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct AdaptiveDrawParams {
    /// Segments of the batch.
    pub segments: u32,
    /// Curves of the batch.
    pub curves: u32,
    /// Output points the output holds.
    pub capacity: u32,
    /// Chunks of the batch.
    pub chunks: u32,
}

/// Points one invocation of the per-segment passes (`evaluate`, `spacing_evaluate`,
/// `write_indices`) takes: a segment of more (up to 65537 in tolerance
/// mode, 2^24 in spacing mode) takes several, one per block, because lavapipe ends an invocation
/// after 65535 loop iterations in all (a spacing mark costs up to about 70 in its inversion).
/// `SEGMENT_BLOCK` in shaders/shared/dispatch.wgsl.
pub const SEGMENT_BLOCK: u32 = 512;

/// Bytes of an adaptive output's status buffer on the GPU: the public [`AdaptiveStatus`], then
/// the largest point count of a segment (which sizes the per-segment passes' blocks) and padding:
/// `AdaptiveStatus` in shaders/points/status.wgsl.
pub const STATUS_BUFFER_SIZE: u64 = 32;

/// The uniform of shaders/shared/scan.wgsl (`ScanParams`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct ScanParams {
    /// Elements to scan.
    pub n: u32,
    /// The tile of the dispatch's workgroup 0.
    pub tile_base: u32,
    /// Pads the uniform to 16 bytes.
    pub _pad: [u32; 2],
}

/// Counts a scan workgroup sums (a tile): `SCAN_TILE` in shaders/shared/scan.wgsl.
pub const SCAN_TILE: u32 = 1024;
/// Tiles one scan dispatch covers at most: a workgroup per tile, within the 65535 workgroups of
/// one dispatch dimension.
pub const MAX_SCAN_TILES: u32 = 65535;

/// What an adaptive output's record found, as the GPU writes it to the output's
/// status buffer (its first 16 bytes, four `u32` in this
/// order; the buffer holds private words after them).
/// Keep in sync with `AdaptiveStatus` in shaders/points/status.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct AdaptiveStatus {
    /// Output points the whole batch needs (saturated at `u32::MAX`).
    pub needed_points: u32,
    /// Points the draw arguments cover: those of the whole curves that fit the capacity.
    pub drawn_points: u32,
    /// Curves the draw arguments cover (the first ones, in order).
    pub drawn_curves: u32,
    /// Tolerance mode: segments whose count was clamped to `TessellateOptions::MAX_SAMPLES`.
    /// Spacing mode: curves written with no points, as they would pass
    /// [`MAX_SPACING_POINTS`](crate::cpu::MAX_SPACING_POINTS) (which the CPU refuses
    /// with `Error::TooManySpacingPoints`).
    pub clamped_segments: u32,
}

impl AdaptiveStatus {
    /// Whether the whole batch was drawn: every point fit the output and no segment's count (no
    /// curve's marks) was clamped.
    pub fn is_complete(&self) -> bool {
        self.needed_points != u32::MAX && self.drawn_points == self.needed_points && self.clamped_segments == 0
    }

    /// Whether the output held every point (the picture is whole).
    pub fn fits(&self, capacity: usize) -> bool {
        self.needed_points as usize <= capacity && self.needed_points != u32::MAX
    }
}

/// Bytes of an adaptive output's status buffer.
pub const ADAPTIVE_STATUS_SIZE: u64 = size_of::<AdaptiveStatus>() as u64;
