//! The vertex buffer layouts of every product's output, for the caller's render pipeline: the
//! layout at the slot a prepared product's `draw` binds its vertices to.

use crate::gpu::tube::output::TubeVertex;
use crate::spline::Dims;
use crate::stroke::StrokeVertex;

const POINT_ATTRIBUTES: [[wgpu::VertexAttribute; 1]; 3] = [
    wgpu::vertex_attr_array![0 => Float32x2],
    wgpu::vertex_attr_array![0 => Float32x3],
    wgpu::vertex_attr_array![0 => Float32x4],
];
const XY_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x2];
const STROKE_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32, 2 => Float32, 3 => Uint32, 4 => Uint32
];
const TUBE_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];

/// Points ([`PreparedPoints`](crate::gpu::PreparedPoints)): one `Float32x{dims}` position at
/// location 0. Draw as line strips with `strip_index_format: Some(Uint32)` (primitive restart
/// between curves).
pub fn points(dims: Dims) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: (dims.count() * 4) as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &POINT_ATTRIBUTES[dims.count() - 2],
    }
}

/// Points read as (x, y) only, `Float32x2` at location 0, whatever their dimension.
pub fn points_xy(dims: Dims) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout { attributes: &XY_ATTRIBUTES, ..points(dims) }
}

/// Strokes ([`PreparedStroke`](crate::gpu::PreparedStroke)), [`StrokeVertex`]es: location 0 the
/// position (`vec2<f32>`), 1 the signed distance across (`f32`), 2 u (`f32`), 3 the segment
/// (`u32`), 4 the curve (`u32`); a shader takes the locations it uses. Draw as a triangle list.
pub fn stroke() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<StrokeVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &STROKE_ATTRIBUTES,
    }
}

/// Tubes ([`PreparedTube`](crate::gpu::PreparedTube)), [`TubeVertex`]es: position at location 0,
/// normal at 1, texture coordinate at 2 (32 bytes a vertex). Draw as a triangle list, front faces
/// counter-clockwise seen from outside.
pub fn tube() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<TubeVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &TUBE_ATTRIBUTES,
    }
}
