//! The embedding API on lavapipe: prepare points into an output once, record into the caller's
//! encoder, draw from the output; several batches in one encoder; bad use as typed errors.

use crate::common::{assert_control_points_exact, gpu, sample_batch};
use cardinal_tess::gpu::LineRenderer;
use cardinal_tess::gpu::{GpuContext, GpuPoints, PreparedPoints, Tessellator};
use cardinal_tess::internals::gpu_types::{DRAW_ARGS_BUFFER_SIZE, DRAW_ARGS_OFFSET, DRAW_INDEXED_ARGS_OFFSET};
use cardinal_tess::internals::{read_mapped, render_frame};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, Tessellation, cpu};

/// A buffer for a test.
fn buffer(device: &wgpu::Device, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor { label: Some("test buffer"), size, usage, mapped_at_creation: false })
}

/// Copies `size` bytes of `source` from `offset` into a readback buffer and reads them.
fn read_bytes(device: &wgpu::Device, queue: &wgpu::Queue, source: &wgpu::Buffer, offset: u64, size: u64) -> Vec<u8> {
    let readback = buffer(device, size.max(4), wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(source, offset, &readback, 0, size);
    queue.submit([encoder.finish()]);
    read_mapped(device, &readback).unwrap()[..size as usize].to_vec()
}

/// Bytes of a uniform-mode batch's points.
fn points_bytes(prepared: &PreparedPoints) -> u64 {
    (prepared.point_count() * prepared.dims().count() * 4) as u64
}

/// Copies `prepared`'s points out of its output.
fn read_points(device: &wgpu::Device, queue: &wgpu::Queue, prepared: &PreparedPoints) -> Vec<f32> {
    let output = prepared.output();
    bytemuck::pod_collect_to_vec(&read_bytes(device, queue, output.buffer(), output.offset(), points_bytes(prepared)))
}

/// An output of exactly the points of `batch` in uniform mode with `options`.
fn exact_output(device: &wgpu::Device, batch: &CurveBatch, options: &TessellateOptions) -> GpuPoints {
    GpuPoints::new(device, batch.dims(), batch.uniform_point_count(options.samples) as u32).unwrap()
}

/// `batch` prepared into an output of exactly its points.
fn prepare_exact(
    tessellator: &Tessellator,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    batch: &CurveBatch,
    options: &TessellateOptions,
) -> PreparedPoints {
    tessellator.prepare_points(device, queue, batch, options, &exact_output(device, batch, options)).unwrap()
}

/// Records `prepared`, submits and reads its points back as bits.
fn record_and_read(device: &wgpu::Device, queue: &wgpu::Queue, prepared: &PreparedPoints) -> Vec<u32> {
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    read_points(device, queue, prepared).iter().map(|v| v.to_bits()).collect()
}

/// The positions of `batch` tessellated on the CPU in f32 (layout and reference checks).
fn cpu_points(batch: &CurveBatch, options: &TessellateOptions) -> Tessellation {
    cpu::tessellate(batch, options).unwrap()
}

/// Compares GPU positions with the f64 reference within the extent-scaled tolerance.
fn assert_points_match(points: Vec<f32>, batch: &CurveBatch, options: &TessellateOptions) {
    let layout_of = cpu_points(batch, options);
    assert_eq!(points.len(), layout_of.positions().len());
    let reference = cpu::reference(batch, options).unwrap();
    let tolerance = crate::common::RELATIVE_TOLERANCE * crate::common::extent(batch);
    let error = points.iter().zip(reference.positions()).map(|(&a, &b)| (f64::from(a) - b).abs()).fold(0.0, f64::max);
    assert!(error <= tolerance, "max error {error:e} over {tolerance:e}");
    // Control points bit for bit: the f32 CPU path (itself checked exact) gives them.
    let exact: Vec<u32> = layout_of.positions().iter().map(|v| v.to_bits()).collect();
    for i in 0..layout_of.len() {
        let u = layout_of.point_info(i).unwrap().u;
        if u == 0.0 || u == 1.0 {
            let d = batch.dims().count();
            let got: Vec<u32> = points[i * d..(i + 1) * d].iter().map(|v| v.to_bits()).collect();
            assert_eq!(got, exact[i * d..(i + 1) * d], "point {i} at u = {u} is its control point");
        }
    }
    assert_control_points_exact(batch, &layout_of);
}

/// The shared device (see `crate::common::gpu`) and the lock on it: every test here needs the GPU.
fn context() -> (GpuContext, std::sync::MutexGuard<'static, cardinal_tess::gpu::GpuTessellator>) {
    let guard = gpu();
    (guard.context().clone(), guard)
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn several_prepared_batches_in_one_encoder_keep_their_own_parameters() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let a = (sample_batch(40, 2, 1), TessellateOptions::DEFAULT.with_tension(0.0).with_samples(5));
    let b = (sample_batch(70, 2, 2), TessellateOptions::DEFAULT.with_tension(1.0).with_samples(13));
    let c = (sample_batch(30, 3, 3), TessellateOptions::DEFAULT.with_tension(0.5).with_samples(8));
    let prepared: Vec<PreparedPoints> =
        [&a, &b, &c].iter().map(|(batch, o)| prepare_exact(&tessellator, device, queue, batch, o)).collect();
    let mut encoder = device.create_command_encoder(&Default::default());
    for p in &prepared {
        p.record(&mut encoder).unwrap();
    }
    queue.submit([encoder.finish()]);
    for ((batch, options), p) in [a, b, c].iter().zip(&prepared) {
        assert_points_match(read_points(device, queue, p), batch, options);
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn output_in_the_callers_buffer_at_an_offset_across_chunks() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    // Small chunks: each binds the caller's buffer at an aligned-down offset and shifts.
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(3000);
    for dims in 2..=4 {
        let batch = sample_batch(120, dims, 9 + dims as u64);
        let options = TessellateOptions::DEFAULT.with_samples(7);
        let offset = 1028;
        let bytes = (batch.uniform_point_count(options.samples) * dims * 4) as u64;
        let buffer = buffer(
            device,
            offset + bytes + 64,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_SRC,
        );
        let output = GpuPoints::in_buffer(&buffer, offset).unwrap();
        let prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
        assert!(prepared.chunk_count() > 3, "{} chunks", prepared.chunk_count());
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
        queue.submit([encoder.finish()]);
        assert_points_match(read_points(device, queue, &prepared), &batch, &options);
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn draw_args_are_written_on_the_gpu() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let batch = sample_batch(20, 2, 4);
    let options = TessellateOptions::DEFAULT.with_samples(6);
    let prepared = prepare_exact(&tessellator, device, queue, &batch, &options);
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    let draw = prepared.draw_parts().unwrap();
    assert_eq!((draw.indirect_offset, draw.index_format), (DRAW_INDEXED_ARGS_OFFSET, wgpu::IndexFormat::Uint32));
    let args: Vec<u32> =
        bytemuck::pod_collect_to_vec(&read_bytes(device, queue, draw.indirect, 0, DRAW_ARGS_BUFFER_SIZE));
    let closed = batch.ends().iter().filter(|&&e| e == Ends::Closed).count() as u32;
    let points = prepared.point_count() as u32;
    let indexed = DRAW_INDEXED_ARGS_OFFSET as usize / 4;
    let indices = points + closed + batch.len() as u32;
    assert_eq!(args[indexed..indexed + 5], [indices, 1, 0, 0, 0]);
    let plain = DRAW_ARGS_OFFSET as usize / 4;
    assert_eq!(args[plain..plain + 4], [points, 1, 0, 0]);
    // Uniform mode's status is known when prepared: everything, drawn.
    let status = prepared.read_status(device, queue).unwrap();
    assert_eq!((status.vertices_needed, status.indices_needed, status.curves_drawn), (points, indices, 20));
    assert!(status.is_complete());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn update_with_the_same_topology_reuses_buffers_and_outputs() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let batch = sample_batch(50, 2, 5);
    let options = TessellateOptions::DEFAULT.with_samples(9);
    let output = exact_output(device, &batch, &options);
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
    let created = prepared.buffers_created();
    // New positions and tension, same curves: nothing new on the GPU, the output stays bound.
    let moved = CurveBatch::from_flat_per_curve(
        batch.dims(),
        batch.coords().iter().map(|v| v * 0.5 + 3.0).collect(),
        batch.offsets().to_vec(),
        batch.ends().to_vec(),
    )
    .unwrap();
    let options = options.with_tension(0.8);
    for _ in 0..3 {
        prepared.update(device, queue, &moved, &options, &output).unwrap();
    }
    assert_eq!(prepared.buffers_created(), created, "no GPU buffer created by same-topology updates");
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    assert_points_match(read_points(device, queue, &prepared), &moved, &options);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_changed_topology_rebinds_and_an_output_too_small_for_it_leaves_the_points_unprepared() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let options = TessellateOptions::DEFAULT;
    let small = sample_batch(10, 2, 6);
    let old = exact_output(device, &small, &options);
    let mut prepared = tessellator.prepare_points(device, queue, &small, &options, &old).unwrap();
    let bigger = sample_batch(400, 2, 7);
    let error = prepared.update(device, queue, &bigger, &options, &old).unwrap_err();
    assert!(matches!(error, Error::OutputTooSmall { .. }), "{error:?}");
    // Unprepared: every verb but update refuses, the same way.
    let mut encoder = device.create_command_encoder(&Default::default());
    assert!(matches!(prepared.record(&mut encoder), Err(Error::OutputMismatch(_))));
    assert!(matches!(prepared.draw_parts(), Err(Error::OutputMismatch(_))));
    assert!(matches!(prepared.read_status(device, queue), Err(Error::OutputMismatch(_))));
    assert!(matches!(prepared.update_points(queue, bigger.coords()), Err(Error::OutputMismatch(_))));
    let fresh = exact_output(device, &bigger, &options);
    prepared.update(device, queue, &bigger, &options, &fresh).unwrap();
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    assert_points_match(read_points(device, queue, &prepared), &bigger, &options);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn bad_use_is_a_typed_error() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let batch = sample_batch(10, 2, 8);
    let options = TessellateOptions::DEFAULT;
    let buffer = |size, usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("caller's"),
            size,
            usage,
            mapped_at_creation: false,
        })
    };
    use wgpu::BufferUsages as U;
    // Too small, even by one point from the offset.
    let needed = (batch.uniform_point_count(options.samples) * 8) as u64;
    let small = GpuPoints::in_buffer(&buffer(needed, U::STORAGE | U::VERTEX), 8).unwrap();
    assert_eq!(
        tessellator.prepare_points(device, queue, &batch, &options, &small).unwrap_err(),
        Error::OutputTooSmall { needed, available: needed - 8 }
    );
    // Without STORAGE, or misaligned; without VERTEX it tessellates but cannot be drawn.
    let no_storage = buffer(needed, U::VERTEX | U::COPY_DST);
    assert_eq!(GpuPoints::in_buffer(&no_storage, 0).unwrap_err(), Error::OutputUsage("STORAGE"));
    assert_eq!(GpuPoints::in_buffer(&buffer(needed + 8, U::STORAGE), 2).unwrap_err(), Error::OutputMisaligned(2));
    let compute_only = GpuPoints::in_buffer(&buffer(needed, U::STORAGE), 0).unwrap();
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &options, &compute_only).unwrap();
    assert!(matches!(prepared.draw_parts(), Err(Error::OutputUsage("VERTEX"))));
    // Invalid options and batches are caught before anything changes: it still records.
    let bad = prepared.update(device, queue, &batch, &options.with_tension(2.0), &compute_only);
    assert!(matches!(bad, Err(Error::InvalidTension(_))), "{bad:?}");
    prepared.record(&mut device.create_command_encoder(&Default::default())).unwrap();
    let bad = tessellator.prepare_points(device, queue, &batch, &options.with_tension(2.0), &compute_only);
    assert!(matches!(bad, Err(Error::InvalidTension(_))));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_lost_device_is_a_typed_error_for_the_middleware() {
    let (_context, guard) = context();
    drop(guard);
    let context = GpuContext::new().unwrap();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let batch = sample_batch(5, 2, 9);
    let output = exact_output(device, &batch, &TessellateOptions::DEFAULT);
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &TessellateOptions::DEFAULT, &output).unwrap();
    device.destroy();
    // Same topology: only writes into existing buffers.
    let moved = CurveBatch::from_flat_per_curve(
        batch.dims(),
        batch.coords().iter().map(|v| v + 1.0).collect(),
        batch.offsets().to_vec(),
        batch.ends().to_vec(),
    )
    .unwrap();
    // WebGPU makes writes on a lost device no-ops without an error, and this hot path makes no
    // GPU object that could reveal the loss: it must just not panic (the device's own
    // lost callback, the embedder's, reports it).
    let same = prepared.update(device, queue, &moved, &TessellateOptions::DEFAULT, &output);
    assert!(matches!(same, Ok(()) | Err(Error::DeviceLost(_))), "{same:?}");
    let r = GpuPoints::new(device, Dims::D2, 100);
    assert!(matches!(r, Err(Error::DeviceLost(_))), "{r:?}");
    let bigger = sample_batch(500, 2, 10);
    let r = prepared.update(device, queue, &bigger, &TessellateOptions::DEFAULT, &output);
    assert!(matches!(r, Err(Error::DeviceLost(_))), "{r:?}");
    assert!(matches!(Tessellator::new(device), Err(Error::DeviceLost(_))));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn rendered_curve_lights_pixels_on_it_and_not_far_from_it() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    // The golden curve and a closed loop, in a 4 x 4 view on a 256 x 256 target.
    let mut batch = CurveBatch::new(Dims::D2);
    batch.push_curve(&crate::common::GOLDEN_POINTS, Ends::Reflect).unwrap();
    batch.push_curve(&[[0.5f32, 3.4], [1.5, 3.6], [1.0, 3.9]], Ends::Closed).unwrap();
    let options = TessellateOptions::DEFAULT.with_samples(64);
    let prepared = prepare_exact(&tessellator, device, queue, &batch, &options);
    let renderer = LineRenderer::new(device, Dims::D2, wgpu::TextureFormat::Rgba8Unorm).unwrap();
    renderer.set_view(queue, [-0.5, 0.0], [3.5, 4.0], [0.0, 0.0, 0.0, 1.0]);
    let size = 256u32;
    let image = render_frame(device, queue, &renderer, &prepared, [size, size]).unwrap();
    let to_pixel = |p: &[f32]| {
        let x = (p[0] + 0.5) / 4.0 * size as f32;
        let y = (1.0 - p[1] / 4.0) * size as f32;
        (x, y)
    };
    let lit = |x: i64, y: i64| image.pixel(x as u32, y as u32).is_some_and(|p| p[0] < 128);
    let reference = cpu::tessellate(&batch, &options.with_samples(256)).unwrap();
    let samples: Vec<(f32, f32)> = reference.positions().chunks(2).map(to_pixel).collect();
    // Every sample of the curve has a lit pixel within one pixel.
    for &(x, y) in samples.iter().step_by(7) {
        let near = (-1..=1).any(|dx| (-1..=1).any(|dy| lit(x as i64 + dx, y as i64 + dy)));
        assert!(near, "no lit pixel near the curve at ({x}, {y})");
    }
    // No pixel farther than 4 pixels from every sample is lit.
    let mut lit_count = 0;
    for py in 0..size {
        for px in 0..size {
            if !lit(px as i64, py as i64) {
                continue;
            }
            lit_count += 1;
            let (cx, cy) = (px as f32 + 0.5, py as f32 + 0.5);
            let nearest = samples.iter().map(|&(x, y)| (x - cx).hypot(y - cy)).fold(f32::INFINITY, f32::min);
            assert!(nearest < 4.0, "pixel ({px}, {py}) is lit {nearest} pixels from the curve");
        }
    }
    assert!(lit_count > 300, "the curves are drawn ({lit_count} pixels lit)");
}

/// A closed ring in the top left corner of a [-1, 1] view, an open arc in the top right and a
/// closed ring in the bottom right.
fn corner_curves() -> CurveBatch {
    let mut batch = CurveBatch::new(Dims::D2);
    let ring = |cx: f32, cy: f32| [[cx - 0.15, cy], [cx, cy + 0.15], [cx + 0.15, cy], [cx, cy - 0.15]];
    batch.push_curve(&ring(-0.6, 0.6), Ends::Closed).unwrap();
    batch.push_curve(&[[0.45f32, 0.5], [0.6, 0.7], [0.75, 0.5]], Ends::Reflect).unwrap();
    batch.push_curve(&ring(0.6, -0.6), Ends::Closed).unwrap();
    batch
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn separate_curves_stay_separate_strips_in_one_draw() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    // Three small curves in three corners of a [-1, 1] view, none near the origin or each other:
    // a strip restart that does not work joins them (or runs to (0, 0), as on GL without it).
    let batch = corner_curves();
    let options = TessellateOptions::DEFAULT.with_samples(32);
    let prepared = prepare_exact(&tessellator, device, queue, &batch, &options);
    let renderer = LineRenderer::new(device, Dims::D2, wgpu::TextureFormat::Rgba8Unorm).unwrap();
    renderer.set_view(queue, [-1.0, -1.0], [1.0, 1.0], [0.0, 0.0, 0.0, 1.0]);
    let size = 128u32;
    let image = render_frame(device, queue, &renderer, &prepared, [size, size]).unwrap();
    let to_pixel = |p: &[f32]| ((p[0] + 1.0) / 2.0 * size as f32, (1.0 - p[1]) / 2.0 * size as f32);
    let reference = cpu::tessellate(&batch, &options.with_samples(128)).unwrap();
    let samples: Vec<(f32, f32)> = reference.positions().chunks(2).map(to_pixel).collect();
    let mut lit_count = 0;
    for py in 0..size {
        for px in 0..size {
            if image.pixel(px, py).is_some_and(|p| p[0] < 128) {
                lit_count += 1;
                let (cx, cy) = (px as f32 + 0.5, py as f32 + 0.5);
                let nearest = samples.iter().map(|&(x, y)| (x - cx).hypot(y - cy)).fold(f32::INFINITY, f32::min);
                assert!(
                    nearest < 3.0,
                    "pixel ({px}, {py}) is lit {nearest} pixels from every curve on {:?}: the line strips are \
                     joined, so the restart index did not end a strip",
                    context.adapter_info().backend
                );
            }
        }
    }
    assert!(lit_count > 100, "the curves are drawn ({lit_count} pixels lit)");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn an_adaptive_batch_draws_the_whole_curves_that_fit_from_gpu_written_indices() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    // Two rings and an arc far apart in a [-1, 1] view, counted, indexed and drawn by the GPU.
    let batch = corner_curves();
    let options = TessellateOptions::DEFAULT.with_tolerance(1e-4);
    let expected = cpu_points(&batch, &options);
    let output = GpuPoints::new(device, Dims::D2, 1).unwrap();
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
    let renderer = LineRenderer::new(device, Dims::D2, wgpu::TextureFormat::Rgba8Unorm).unwrap();
    renderer.set_view(queue, [-1.0, -1.0], [1.0, 1.0], [0.0, 0.0, 0.0, 1.0]);
    let size = 128u32;
    let to_pixel = |p: &[f32]| ((p[0] + 1.0) / 2.0 * size as f32, (1.0 - p[1]) / 2.0 * size as f32);
    // Room for the first two curves and half the third: the third is not drawn at all.
    let fits_two = expected.curve_offsets()[2] + (expected.curve_offsets()[3] - expected.curve_offsets()[2]) / 2;
    for (capacity, drawn) in [(expected.len(), 3), (fits_two, 2)] {
        let output = GpuPoints::new(device, Dims::D2, capacity as u32).unwrap();
        prepared.update(device, queue, &batch, &options, &output).unwrap();
        let image = render_frame(device, queue, &renderer, &prepared, [size, size]).unwrap();
        let status = prepared.read_status(device, queue).unwrap();
        assert_eq!((status.vertices_needed as usize, status.curves_drawn), (expected.len(), drawn as u32));
        assert_eq!(status.is_complete(), drawn == 3);
        for c in 0..3 {
            let points = &expected.positions()[expected.curve_offsets()[c] * 2..expected.curve_offsets()[c + 1] * 2];
            let lit = points.chunks(2).map(to_pixel).filter(|&(x, y)| {
                (-1..=1).any(|dx| {
                    (-1..=1).any(|dy| {
                        image.pixel((x as i64 + dx) as u32, (y as i64 + dy) as u32).is_some_and(|p| p[0] < 128)
                    })
                })
            });
            let (lit, all) = (lit.count(), points.len() / 2);
            if c < drawn {
                assert_eq!(lit, all, "capacity {capacity}: curve {c} is drawn whole");
            } else {
                assert_eq!(lit, 0, "capacity {capacity}: curve {c} does not fit and is not drawn");
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn tangents_go_to_the_outputs_tangent_buffer_across_chunks() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(2000);
    let batch = sample_batch(80, 3, 21);
    let options = TessellateOptions::DEFAULT.with_alpha(0.5).with_samples(6).with_tangents(true);
    let offset = 36;
    let bytes = (batch.uniform_point_count(options.samples) * 12) as u64;
    let buffer = buffer(device, offset + bytes, wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
    let output = GpuPoints::in_buffer(&buffer, offset).unwrap();
    let prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
    assert!(prepared.chunk_count() > 3);
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    assert_points_match(read_points(device, queue, &prepared), &batch, &options);
    let tangents = prepared.tangent_buffer().expect("a tangents buffer for a batch with tangents");
    let got: Vec<f32> = bytemuck::pod_collect_to_vec(&read_bytes(device, queue, tangents, 0, bytes));
    let (error, scale) = crate::common::tangent_error(&got, &batch, &options);
    assert!(error <= 1e-5 * scale, "tangent error {error} of {scale}");
    // Without tangents, no tangents buffer.
    let plain = tessellator.prepare_points(device, queue, &batch, &options.with_tangents(false), &output).unwrap();
    assert!(plain.tangent_buffer().is_none());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_new_dimension_or_ends_rebind_the_output_even_with_the_same_offsets() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let options = TessellateOptions::DEFAULT.with_samples(4);
    let output = GpuPoints::new(device, Dims::D4, 64).unwrap();
    let flat = CurveBatch::from_flat(Dims::D2, vec![0.0, 0.0, 1.0, 1.0, 2.0, 0.0], vec![0, 3], Ends::Reflect).unwrap();
    let mut prepared = tessellator.prepare_points(device, queue, &flat, &options, &output).unwrap();
    let deep = CurveBatch::from_flat(Dims::D3, vec![0.5; 9], vec![0, 3], Ends::Reflect).unwrap();
    let closed = CurveBatch::from_flat(Dims::D3, vec![1.0; 9], vec![0, 3], Ends::Closed).unwrap();
    for batch in [&deep, &closed, &flat] {
        prepared.update(device, queue, batch, &options, &output).unwrap();
        let got = record_and_read(device, queue, &prepared);
        let expected = cpu_points(batch, &options);
        let bits: Vec<u32> = expected.positions().iter().map(|v| v.to_bits()).collect();
        assert_eq!(got, bits, "{}D {:?}", batch.dims().count(), batch.ends());
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn an_empty_batch_records_and_draws_nothing() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let empty = CurveBatch::new(Dims::D2);
    for capacity in [0, 1] {
        let output = GpuPoints::new(device, Dims::D2, capacity).unwrap();
        let prepared = tessellator.prepare_points(device, queue, &empty, &TessellateOptions::DEFAULT, &output).unwrap();
        assert_eq!((prepared.point_count(), prepared.chunk_count()), (0, 0));
        assert!(prepared.draw_parts().is_ok());
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
        queue.submit([encoder.finish()]);
        let status = prepared.read_status(device, queue).unwrap();
        assert!(status.is_complete() && status.vertices_needed == 0, "{status:?}");
    }
    let buffer = buffer(device, 64, wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::VERTEX);
    let at_end = GpuPoints::in_buffer(&buffer, 64).unwrap();
    let prepared = tessellator.prepare_points(device, queue, &empty, &TessellateOptions::DEFAULT, &at_end);
    assert!(matches!(prepared, Err(Error::OutputTooSmall { .. })), "no room at all: {prepared:?}");
    let at = GpuPoints::in_buffer(&buffer, 60).unwrap();
    let prepared = tessellator.prepare_points(device, queue, &empty, &TessellateOptions::DEFAULT, &at).unwrap();
    assert!(prepared.draw_parts().is_ok());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn outputs_at_any_offset_write_their_points_and_nothing_else() {
    // The kernel stores 16-byte vectors: at offsets that are not multiples of 16 its first and
    // last vectors are written component by component, and a buffer ending inside the last
    // vector falls back to f32 stores. Every other byte of the caller's buffer stays as it was.
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let cases =
        [(2, u64::MAX, 7), (3, 1000, 7), (4, 2000, 7), (2, 700, 7), (2, 2500, 20), (3, 4000, 16), (4, 6000, 17)];
    for (dims, max_chunk_bytes, samples) in cases {
        let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(max_chunk_bytes);
        let batch = sample_batch(23, dims, 40 + dims as u64);
        let options = TessellateOptions::DEFAULT.with_samples(samples);
        let bytes = (batch.uniform_point_count(samples) * dims * 4) as u64;
        let mut chunks = 0;
        for offset in [0u64, 4, 8, 12, 36] {
            for room in [0u64, 4, 12, 16] {
                let size = offset + bytes + room;
                use wgpu::BufferUsages as U;
                let target = buffer(device, size, U::STORAGE | U::COPY_SRC | U::COPY_DST);
                // NaN bytes: a float the kernel leaves unwritten cannot pass for a point.
                queue.write_buffer(&target, 0, &vec![0xFF; size as usize]);
                let output = GpuPoints::in_buffer(&target, offset).unwrap();
                let prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
                chunks = prepared.chunk_count();
                let mut encoder = device.create_command_encoder(&Default::default());
                prepared.record(&mut encoder).unwrap();
                queue.submit([encoder.finish()]);
                let all = read_bytes(device, queue, &target, 0, size);
                let (before, rest) = all.split_at(offset as usize);
                let (points, after) = rest.split_at(bytes as usize);
                let untouched = |b: &[u8]| b.iter().all(|&v| v == 0xFF);
                assert!(untouched(before) && untouched(after), "dims {dims} S {samples} offset {offset} room {room}");
                let points: Vec<f32> = bytemuck::pod_collect_to_vec(points);
                assert!(
                    points.iter().all(|v| v.is_finite()),
                    "every float written: dims {dims} S {samples} offset {offset}"
                );
                assert_points_match(points, &batch, &options);
            }
        }
        assert!(max_chunk_bytes == u64::MAX || chunks > 2, "several chunks");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn moving_points_in_place_keeps_buffers_and_outputs_and_refuses_bad_values() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    // Small chunks: the windows of every chunk are built into staging memory on their own.
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(4000);
    for (dims, options) in [(2, TessellateOptions::DEFAULT), (3, TessellateOptions::DEFAULT.with_alpha(0.5))] {
        let batch = sample_batch(60, dims, 21 + dims as u64);
        let options = options.with_samples(5);
        let mut prepared = prepare_exact(&tessellator, device, queue, &batch, &options);
        assert!(prepared.chunk_count() > 3, "{} chunks", prepared.chunk_count());
        let created = prepared.buffers_created();
        let coords: Vec<f32> = batch.coords().iter().enumerate().map(|(i, v)| v + (i as f32 * 0.3).sin()).collect();
        let mut moved = batch.clone();
        moved.set_coords(&coords).unwrap();
        prepared.update_points(queue, &coords).unwrap();
        assert_eq!(prepared.buffers_created(), created, "moving points makes no GPU buffer");
        let in_place = record_and_read(device, queue, &prepared);
        // The same bits as a batch prepared afresh from the moved points.
        let fresh = prepare_exact(&tessellator, device, queue, &moved, &options);
        assert_eq!(in_place, record_and_read(device, queue, &fresh));
        assert_points_match(bytemuck::cast_slice(&in_place).to_vec(), &moved, &options);

        // Bad values are refused naming curve and point, and nothing is written.
        let point = moved.offsets()[7] + 2;
        let mut bad = coords.clone();
        bad[point * dims + 1] = f32::NAN;
        let error = prepared.update_points(queue, &bad).unwrap_err();
        assert!(matches!(error, Error::NonFinitePoint { curve: 7, point: 2, .. }), "{error:?}");
        assert!(matches!(moved.set_coords(&bad), Err(Error::NonFinitePoint { curve: 7, point: 2, .. })));
        bad[point * dims + 1] = 2e30;
        let error = prepared.update_points(queue, &bad).unwrap_err();
        assert!(matches!(error, Error::CoordinateOutOfRange { curve: 7, point: 2, .. }), "{error:?}");
        let short = &coords[..coords.len() - dims];
        let error = prepared.update_points(queue, short).unwrap_err();
        assert_eq!(error, Error::CoordinateCountChanged { expected: coords.len(), found: coords.len() - dims });
        assert_eq!(moved.coords(), coords.as_slice(), "a refused set_coords changes nothing");
        assert_eq!(record_and_read(device, queue, &prepared), in_place, "nothing written");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn one_batch_prepared_into_two_outputs_fills_and_draws_both() {
    let (context, _guard) = context();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let batch = sample_batch(30, 2, 77);
    let options = TessellateOptions::DEFAULT.with_samples(6);
    let own = prepare_exact(&tessellator, device, queue, &batch, &options);
    let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_SRC;
    let theirs_buffer = buffer(device, 40 + points_bytes(&own) + 16, usage);
    let theirs_output = GpuPoints::in_buffer(&theirs_buffer, 40).unwrap();
    let theirs = tessellator.prepare_points(device, queue, &batch, &options, &theirs_output).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    own.record(&mut encoder).unwrap();
    theirs.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    let (a, b) = (read_points(device, queue, &own), read_points(device, queue, &theirs));
    assert_eq!(a, b);
    assert_points_match(a, &batch, &options);
    for prepared in [&own, &theirs] {
        let draw = prepared.draw_parts().unwrap();
        let args: Vec<u32> =
            bytemuck::pod_collect_to_vec(&read_bytes(device, queue, draw.indirect, 0, DRAW_ARGS_BUFFER_SIZE));
        let status = prepared.read_status(device, queue).unwrap();
        assert_eq!(args[DRAW_INDEXED_ARGS_OFFSET as usize / 4], status.indices_drawn);
        assert_eq!(draw.vertices.size(), points_bytes(prepared));
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_device_without_compute_is_refused_naming_the_limit() {
    use cardinal_tess::gpu::requirements::{check_adapter, check_limits, required_limits};
    let _guard = gpu();
    let instance = cardinal_tess::gpu::create_instance();
    let adapter = cardinal_tess::gpu::adapter_candidates(&instance).into_iter().next().expect("an adapter");
    check_adapter(&adapter).unwrap();
    for limits in [required_limits(), wgpu::Limits::downlevel_defaults(), wgpu::Limits::defaults()] {
        check_limits(&limits).unwrap();
    }
    // WebGL2's limits have no storage buffers: a device made with them cannot tessellate.
    let (device, _queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        required_limits: wgpu::Limits::downlevel_webgl2_defaults(),
        ..Default::default()
    }))
    .unwrap();
    let error = Tessellator::new(&device).unwrap_err();
    assert_eq!(
        error,
        Error::DeviceTooLimited { limit: "max_storage_buffers_per_shader_stage", needed: 4, available: 0 }
    );
    assert!(error.to_string().contains("required_limits"), "{error}");
    // A device with the required limits works.
    let (device, queue) = pollster::block_on(
        adapter.request_device(&wgpu::DeviceDescriptor { required_limits: required_limits(), ..Default::default() }),
    )
    .unwrap();
    let tessellator = Tessellator::new(&device).unwrap();
    let batch = sample_batch(5, 2, 3);
    let prepared = prepare_exact(&tessellator, &device, &queue, &batch, &TessellateOptions::DEFAULT);
    let points = record_and_read(&device, &queue, &prepared);
    assert_points_match(bytemuck::cast_slice(&points).to_vec(), &batch, &TessellateOptions::DEFAULT);
    // Tolerance and spacing mode's passes fit those limits too (4 storage and 2 uniform buffers
    // a stage, 64-invocation workgroups): a record with tangents validates and counts what the
    // CPU does.
    for options in [TessellateOptions::DEFAULT.with_tolerance(0.01), TessellateOptions::DEFAULT.with_spacing(0.2)] {
        let options = options.with_tangents(true);
        let output = GpuPoints::new(&device, batch.dims(), 100_000).unwrap();
        let prepared = tessellator.prepare_points(&device, &queue, &batch, &options, &output).unwrap();
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
        queue.submit([encoder.finish()]);
        let status = prepared.read_status(&device, &queue).unwrap();
        let expected = cardinal_tess::cpu::tessellate(&batch, &options).unwrap().len() as u32;
        let needed = status.vertices_needed;
        assert!(needed.abs_diff(expected) <= batch.len() as u32, "{options:?}: {status:?} vs {expected}");
    }
}
