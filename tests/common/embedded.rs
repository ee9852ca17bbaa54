//! Recording an adaptive (tolerance or spacing) batch through the embedding API and reading
//! everything back: positions, tangents, status, draw arguments and line-strip indices.

use cardinal_tess::gpu::{GpuContext, GpuPoints, PRIMITIVE_RESTART, PreparedPoints, Status, Tessellator};
use cardinal_tess::internals::read_mapped;
use cardinal_tess::{CurveBatch, Ends, TessellateOptions, Tessellation};

/// What an embedded record left: positions and tangents (the capacity's worth), the status,
/// the draw arguments and the line-strip indices they cover.
pub struct Embedded {
    pub positions: Vec<f32>,
    pub tangents: Option<Vec<f32>>,
    pub status: Status,
    /// DrawIndexedIndirectArgs then DrawIndirectArgs.
    pub args: [u32; 9],
    pub indices: Vec<u32>,
}

/// Copies `size` bytes of `buffer` (COPY_SRC) out.
pub fn read_bytes(context: &GpuContext, buffer: &wgpu::Buffer, size: u64) -> Vec<u8> {
    let device = context.device();
    let size = size.next_multiple_of(4).max(4);
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("test readback"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &readback, 0, size);
    context.queue().submit([encoder.finish()]);
    read_mapped(device, &readback).unwrap()[..size as usize].to_vec()
}

/// Records `prepared`, submits, and reads everything back.
pub fn record_and_read(context: &GpuContext, prepared: &PreparedPoints) -> Embedded {
    let (device, queue) = (context.device(), context.queue());
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    let status = prepared.read_status(device, queue).unwrap();
    let draw = prepared.draw_parts().unwrap();
    let args: [u32; 9] = bytemuck::pod_read_unaligned(&read_bytes(context, draw.indirect, 36)[..36]);
    let index_buffer = draw.indices.buffer().clone();
    let indices: Vec<u32> = bytemuck::pod_collect_to_vec(&read_bytes(context, &index_buffer, u64::from(args[0]) * 4));
    let output = prepared.output();
    let size = u64::from(output.capacity(prepared.dims())) * prepared.dims().count() as u64 * 4;
    let floats = |buffer: &wgpu::Buffer, offset: u64| {
        bytemuck::pod_collect_to_vec(&read_bytes(context, buffer, offset + size)[offset as usize..])
    };
    Embedded {
        positions: floats(output.buffer(), output.offset()),
        tangents: prepared.tangent_buffer().map(|t| floats(t, 0)),
        status,
        args,
        indices: indices[..args[0] as usize].to_vec(),
    }
}

/// Prepares `batch` (tolerance or spacing mode) into an output of `capacity` points, records it
/// and reads back.
pub fn embedded(
    t: &Tessellator,
    context: &GpuContext,
    batch: &CurveBatch,
    options: &TessellateOptions,
    capacity: usize,
) -> Embedded {
    let (device, queue) = (context.device(), context.queue());
    let output = GpuPoints::new(device, batch.dims(), capacity as u32).unwrap();
    assert_eq!(output.capacity(batch.dims()) as usize, capacity);
    let prepared = t.prepare_points(device, queue, batch, options, &output).unwrap();
    assert!(prepared.is_adaptive(), "the batch's counts are made on the GPU");
    record_and_read(context, &prepared)
}

/// The status of a record that drew all of `expected` (the points of `batch`).
pub fn complete_status(expected: &Tessellation, batch: &CurveBatch) -> Status {
    let (n, indices) = (expected.len() as u32, expected_indices(expected, batch, batch.len()).len() as u32);
    Status {
        vertices_needed: n,
        indices_needed: indices,
        vertices_drawn: n,
        indices_drawn: indices,
        curves_drawn: batch.len() as u32,
        ..Status::default()
    }
}

/// The line-strip indices of the first `curves` curves of `expected` (built here, independently
/// of the GPU's): each curve's points, its first again if closed, a restart.
pub fn expected_indices(expected: &Tessellation, batch: &CurveBatch, curves: usize) -> Vec<u32> {
    let mut indices = Vec::new();
    for c in 0..curves {
        let (start, end) = (expected.curve_offsets()[c] as u32, expected.curve_offsets()[c + 1] as u32);
        indices.extend(start..end);
        if batch.ends()[c] == Ends::Closed {
            indices.push(start);
        }
        indices.push(PRIMITIVE_RESTART);
    }
    indices
}
