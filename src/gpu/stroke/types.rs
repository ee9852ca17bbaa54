//! The structs the GPU stroke passes share byte for byte with their WGSL (tests/cpu/shader_layout.rs
//! checks every size and offset).

use bytemuck::{Pod, Zeroable};

/// `StrokeParams` of shaders/stroke/mesh.wgsl: the stroke's constants, the batch's size and the
/// output's capacities.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StrokeParams {
    /// Half the width.
    pub h: f32,
    /// Wang's factor: a segment takes ceil(sqrt(M * wang_scale)) steps, M its largest |F''|.
    pub wang_scale: f32,
    /// The cosine of the largest turn of the tangent over half a step.
    pub cos_half_turn: f32,
    /// The angle of one step of a round join or cap.
    pub round_step: f32,
    /// Below this |sin| of the turn between two pieces they continue with no join.
    pub join_sine: f32,
    /// The miter limit.
    pub miter_limit: f32,
    /// 0 miter, 1 bevel, 2 round.
    pub join: u32,
    /// 0 butt, 1 square, 2 round.
    pub start_cap: u32,
    /// As `start_cap`.
    pub end_cap: u32,
    /// Segments in the batch.
    pub segments: u32,
    /// Where the index counts start in the offsets buffer, in u32s.
    pub index_table: u32,
    /// Workgroups along x of the per-segment dispatches.
    pub groups_x: u32,
    /// The output's vertex capacity.
    pub vertex_capacity: u32,
    /// The output's index capacity.
    pub index_capacity: u32,
    /// Pads the uniform to a multiple of 16 bytes.
    pub _pad: [u32; 2],
}

/// `Segment` of shaders/stroke/segment.wgsl: one cubic Bézier of a stroke and its place.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StrokeSegment {
    /// B0..B3 as (x, y) pairs.
    pub points: [f32; 8],
    /// Its curve.
    pub curve: u32,
    /// Its curve's first segment.
    pub first: u32,
    /// Its curve's last segment.
    pub last: u32,
    /// [`SEGMENT_CLOSED`] for a closed curve's segment.
    pub flags: u32,
}

/// The flag of a closed curve's segment (`SEGMENT_CLOSED` in shaders/stroke/segment.wgsl).
pub const SEGMENT_CLOSED: u32 = 1;

/// `ControlParams` of shaders/stroke/controls.wgsl: the spline's shape and the dispatch.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ControlParams {
    /// The tension k.
    pub tension: f32,
    /// The parameterization's alpha.
    pub alpha: f32,
    /// Segments in the batch.
    pub segments: u32,
    /// Workgroups along x.
    pub groups_x: u32,
}
