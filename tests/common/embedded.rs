//! Recording an adaptive (tolerance or spacing) batch through the embedding API and reading
//! everything back: positions, tangents, status, draw arguments and line-strip indices.

use cardinal_tess::gpu::{AdaptiveStatus, GpuContext, GpuOutput, PRIMITIVE_RESTART, PreparedBatch, Tessellator};
use cardinal_tess::internals::read_mapped;
use cardinal_tess::{CurveBatch, Ends, TessellateOptions, Tessellation};

/// What an embedded record left: positions and tangents (the capacity's worth), the status,
/// the draw arguments and the line-strip indices they cover.
pub struct Embedded {
    pub positions: Vec<f32>,
    pub tangents: Option<Vec<f32>>,
    pub status: AdaptiveStatus,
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

/// Records `prepared` into `output`, submits, and reads everything back.
pub fn record_and_read(
    t: &Tessellator,
    context: &GpuContext,
    prepared: &PreparedBatch,
    output: &GpuOutput,
) -> Embedded {
    let (device, queue) = (context.device(), context.queue());
    let mut encoder = device.create_command_encoder(&Default::default());
    t.record(&mut encoder, prepared, output).unwrap();
    queue.submit([encoder.finish()]);
    let status = t.read_status(device, queue, output).unwrap();
    let args: [u32; 9] =
        bytemuck::pod_read_unaligned(&read_bytes(context, output.indirect_buffer().unwrap(), 36)[..36]);
    let indices: Vec<u32> =
        bytemuck::pod_collect_to_vec(&read_bytes(context, output.index_buffer().unwrap(), u64::from(args[0]) * 4));
    let floats = |buffer: &wgpu::Buffer| bytemuck::pod_collect_to_vec(&read_bytes(context, buffer, output.size()));
    Embedded {
        positions: floats(output.buffer()),
        tangents: output.tangent_buffer().map(floats),
        status,
        args,
        indices: indices[..args[0] as usize].to_vec(),
    }
}

/// Prepares `batch` (tolerance or spacing mode), records it into an output of `capacity`
/// points, reads back.
pub fn embedded(
    t: &Tessellator,
    context: &GpuContext,
    batch: &CurveBatch,
    options: &TessellateOptions,
    capacity: usize,
) -> Embedded {
    let (device, queue) = (context.device(), context.queue());
    let prepared = t.prepare(device, queue, batch, options).unwrap();
    assert!(prepared.is_adaptive(), "the batch's counts are made on the GPU");
    let output = t.create_output_with_capacity(device, queue, &prepared, capacity).unwrap();
    assert_eq!(output.capacity(), capacity);
    record_and_read(t, context, &prepared, &output)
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
