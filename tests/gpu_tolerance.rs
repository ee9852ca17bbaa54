//! Tolerance mode on the GPU: each segment's own n_i, the CPU f32 path's layout and points,
//! through the headless tessellator and the embedding API, in one chunk or many.
//!
//! For alpha = 0 the points and tangents are the CPU's bit for bit. For alpha > 0 they are not,
//! in tolerance mode as in uniform mode: the non-uniform tangents take WGSL's `pow`, which GPUs
//! compute as exp2(y log2 x) to a few ulps, not the correctly rounded `powf` of the CPU; there the
//! GPU is held to the bounds the uniform tests use (the f64 reference, control points exact).

mod common;

use cardinal_tess::gpu::preview::read_buffer;
use cardinal_tess::gpu::{GpuTessellator, Tessellator};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, Tessellation, cpu};
use common::{gpu, sample_batch};

/// Chunk caps: none, and a few hundred bytes (many chunks, some of one segment).
const CAPS: [u64; 3] = [u64::MAX, 4096, 200];

/// Every option combination the parity tests run: alpha 0 and 0.5, tangents off and on, a
/// coarse and a fine tolerance (counts from 1 to dozens), tension 0.5 and 1.
fn option_sets() -> Vec<TessellateOptions> {
    let mut sets = Vec::new();
    for alpha in [0.0, 0.5] {
        for tangents in [false, true] {
            for (k, t) in [(0.5, 0.05), (1.0, 1e-3)] {
                let o = TessellateOptions::DEFAULT.with_tension(k).with_alpha(alpha).with_tangents(tangents);
                sets.push(o.with_tolerance(t));
            }
        }
    }
    sets
}

/// A batch of `dims` with every curve ending `ends`.
fn batch_of(dims: usize, ends: Ends, seed: u64) -> CurveBatch {
    let mixed = sample_batch(12, dims, seed);
    let mut batch = CurveBatch::new(Dims::from_count(dims).unwrap());
    for (coords, _) in mixed.curves() {
        if coords.len() / dims >= ends.min_points() {
            batch.push_curve_flat(coords, ends).unwrap();
        }
    }
    batch
}

/// `got` has the layout of `expected` (the CPU f32 path's), and its points and tangents (see
/// [`assert_same_points`]).
fn assert_same(
    got: &Tessellation,
    expected: &Tessellation,
    batch: &CurveBatch,
    options: &TessellateOptions,
    what: &str,
) {
    assert_eq!(got.segment_samples(), expected.segment_samples(), "{what}: counts");
    assert_eq!(got.curve_offsets(), expected.curve_offsets(), "{what}: offsets");
    for i in 0..expected.len() {
        assert_eq!(got.point_info(i), expected.point_info(i), "{what}: point {i}");
    }
    assert_same_points(got.positions(), got.tangents(), expected, batch, options, what);
    if options.alpha > 0.0 {
        common::assert_control_points_exact(batch, got);
    }
}

/// GPU positions (and tangents) against the CPU f32 path's `expected`: bit for bit for alpha = 0,
/// else within the uniform tests' bounds of the f64 reference (see the module docs).
fn assert_same_points(
    positions: &[f32],
    tangents: Option<&[f32]>,
    expected: &Tessellation,
    batch: &CurveBatch,
    options: &TessellateOptions,
    what: &str,
) {
    assert_eq!(tangents.is_some(), options.tangents, "{what}: tangents or not");
    if options.alpha == 0.0 {
        assert_eq!(first_difference(positions, expected.positions()), None, "{what}: positions");
        if let (Some(got), Some(want)) = (tangents, expected.tangents()) {
            assert_eq!(first_difference(got, want), None, "{what}: tangents");
        }
        return;
    }
    let reference = cpu::reference(batch, options).unwrap();
    assert_eq!(positions.len(), reference.positions().len(), "{what}: length");
    let error =
        positions.iter().zip(reference.positions()).map(|(&a, &b)| (f64::from(a) - b).abs()).fold(0.0, f64::max);
    let bound = common::RELATIVE_TOLERANCE * common::extent(batch);
    assert!(error <= bound, "{what}: positions {error:e} from the reference, over {bound:e}");
    if let Some(got) = tangents {
        let (error, scale) = common::tangent_error(got, batch, options);
        assert!(error <= 1e-5 * scale, "{what}: tangent error {error} of {scale}");
    }
}

/// The first float whose bits differ: (index, got, expected).
fn first_difference(got: &[f32], expected: &[f32]) -> Option<(usize, f32, f32)> {
    if got.len() != expected.len() {
        return Some((got.len().min(expected.len()), f32::NAN, f32::NAN));
    }
    got.iter().zip(expected).enumerate().find(|(_, (a, b))| a.to_bits() != b.to_bits()).map(|(i, (&a, &b))| (i, a, b))
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn headless_tolerance_mode_gives_the_cpu_f32_paths_points() {
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let shared = gpu();
    let context = shared.context().clone();
    for cap in CAPS {
        let mut tessellator = GpuTessellator::new(&context).unwrap().with_max_chunk_bytes(cap);
        for dims in 2..=4 {
            for ends in Ends::ALL {
                let batch = batch_of(dims, ends, dims as u64 * 7 + cap % 5);
                for options in option_sets() {
                    let what = format!("{dims}D {ends} cap {cap} {options:?}");
                    let expected = cpu::tessellate(&batch, &options).unwrap();
                    assert!(expected.segment_samples().unwrap().iter().any(|&n| n > 1), "{what}: counts vary");
                    let got = tessellator.tessellate(&batch, &options).unwrap_or_else(|e| panic!("{what}: {e}"));
                    assert_same(&got, &expected, &batch, &options, &what);
                }
            }
        }
    }
}

/// Prepares, makes an output, records, submits and reads back positions (and tangents).
fn embedded(
    tessellator: &Tessellator,
    context: &cardinal_tess::gpu::GpuContext,
    batch: &CurveBatch,
    options: &TessellateOptions,
) -> (Vec<f32>, Option<Vec<f32>>, u32) {
    let (device, queue) = (context.device(), context.queue());
    let prepared = tessellator.prepare(device, queue, batch, options).unwrap();
    let output = tessellator.create_output(device, queue, &prepared).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    tessellator.record(&mut encoder, &prepared, &output).unwrap();
    queue.submit([encoder.finish()]);
    let read = |buffer: &wgpu::Buffer, size: u64| -> Vec<f32> {
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("test readback"),
            size: size.max(4),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(buffer, 0, &readback, 0, size);
        queue.submit([encoder.finish()]);
        bytemuck::pod_collect_to_vec(&read_buffer(device, &readback).unwrap()[..size as usize])
    };
    let positions = read(output.buffer(), output.size());
    let tangents = output.tangent_buffer().map(|t| read(t, output.size()));
    (positions, tangents, prepared.index_count())
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn embedded_tolerance_mode_gives_the_cpu_f32_paths_points() {
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let shared = gpu();
    let context = shared.context().clone();
    for cap in CAPS {
        let tessellator = Tessellator::new(context.device()).unwrap().with_max_chunk_bytes(cap);
        for dims in 2..=4 {
            for ends in Ends::ALL {
                let batch = batch_of(dims, ends, 100 + dims as u64);
                for options in option_sets() {
                    let what = format!("{dims}D {ends} cap {cap} {options:?}");
                    let expected = cpu::tessellate(&batch, &options).unwrap();
                    let (positions, tangents, indices) = embedded(&tessellator, &context, &batch, &options);
                    assert_same_points(&positions, tangents.as_deref(), &expected, &batch, &options, &what);
                    // One index per point, one restart per curve, closed curves repeat their first.
                    let closing = usize::from(ends == Ends::Closed) * batch.len();
                    assert_eq!(indices as usize, expected.len() + batch.len() + closing, "{what}: indices");
                }
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn update_recounts_and_update_points_refuses_tolerance_mode() {
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let shared = gpu();
    let context = shared.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(512);
    let options = TessellateOptions::DEFAULT.with_tolerance(0.01);
    let mut batch = batch_of(2, Ends::Reflect, 3);
    let mut prepared = tessellator.prepare(device, queue, &batch, &options).unwrap();
    let before = prepared.point_count();
    assert_eq!(
        tessellator.update_points(device, queue, &mut prepared, batch.coords()).err(),
        Some(Error::ToleranceNeedsUpdate)
    );
    // Stretched tenfold: more samples on every curved segment.
    let stretched: Vec<f32> = batch.coords().iter().map(|v| v * 10.0).collect();
    batch.set_coords(&stretched).unwrap();
    tessellator.update(device, queue, &mut prepared, &batch, &options).unwrap();
    let expected = cpu::tessellate(&batch, &options).unwrap();
    assert!(prepared.point_count() > before);
    assert_eq!(prepared.point_count(), expected.len());
    let output = tessellator.create_output(device, queue, &prepared).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    tessellator.record(&mut encoder, &prepared, &output).unwrap();
    queue.submit([encoder.finish()]);
    let (positions, _, _) = embedded(&tessellator, &context, &batch, &options);
    assert_eq!(first_difference(&positions, expected.positions()), None);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn uniform_after_tolerance_on_one_prepared_batch_rebuilds() {
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let shared = gpu();
    let context = shared.context().clone();
    let mut tessellator = GpuTessellator::new(&context).unwrap().with_max_chunk_bytes(1024);
    let batch = batch_of(3, Ends::Closed, 9);
    let tolerance = TessellateOptions::DEFAULT.with_tolerance(0.02);
    let uniform = TessellateOptions::DEFAULT.with_samples(7);
    for options in [tolerance, uniform, tolerance, uniform] {
        let got = tessellator.tessellate(&batch, &options).unwrap();
        assert_same(&got, &cpu::tessellate(&batch, &options).unwrap(), &batch, &options, &format!("{options:?}"));
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn tolerance_mode_into_a_tight_buffer_at_an_offset_stores_float_by_float() {
    let shared = gpu();
    let context = shared.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(300);
    for dims in 2..=4 {
        let batch = batch_of(dims, Ends::Clamp, 40 + dims as u64);
        let options = TessellateOptions::DEFAULT.with_tolerance(0.01);
        let expected = cpu::tessellate(&batch, &options).unwrap();
        let prepared = tessellator.prepare(device, queue, &batch, &options).unwrap();
        assert!(prepared.chunk_count() > 10, "{dims}D: {} chunks", prepared.chunk_count());
        // Ends exactly on the points, 4 bytes in: the last chunk takes f32 stores, and every
        // chunk's first point sits inside a 16-byte vector.
        let size = 4 + prepared.output_bytes();
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        let buffer =
            device.create_buffer(&wgpu::BufferDescriptor { label: None, size, usage, mapped_at_creation: false });
        let output = tessellator.output_in(device, queue, &prepared, &buffer, 4).unwrap();
        let mut encoder = device.create_command_encoder(&Default::default());
        tessellator.record(&mut encoder, &prepared, &output).unwrap();
        queue.submit([encoder.finish()]);
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&buffer, 0, &readback, 0, size);
        queue.submit([encoder.finish()]);
        let floats: Vec<f32> = bytemuck::pod_collect_to_vec(&read_buffer(device, &readback).unwrap());
        assert_eq!(floats[0], 0.0, "{dims}D: nothing before the offset");
        assert_eq!(first_difference(&floats[1..], expected.positions()), None, "{dims}D");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn one_sample_segments_fill_whole_workgroups_with_records() {
    // Straight, evenly spaced: n_i = 1, so a workgroup's 64 points span 64 records (the most its
    // search covers), beside curved segments of many samples.
    let shared = gpu();
    let line: Vec<[f32; 2]> = (0..300).map(|i| [i as f32, 2.0 * i as f32]).collect();
    let curve: Vec<[f32; 2]> = (0..40).map(|i| [i as f32, (i as f32 * 0.9).sin() * 30.0]).collect();
    let mut batch = CurveBatch::new(Dims::D2);
    for (c, ends) in Ends::ALL.into_iter().enumerate() {
        batch.push_curve(if c % 2 == 0 { &line } else { &curve }, ends).unwrap();
    }
    let options = TessellateOptions::DEFAULT.with_tolerance(1e-3).with_tangents(true);
    let expected = cpu::tessellate(&batch, &options).unwrap();
    assert!(expected.segment_samples().unwrap().iter().filter(|&&n| n == 1).count() > 500);
    for cap in CAPS {
        let mut tessellator = GpuTessellator::new(shared.context()).unwrap().with_max_chunk_bytes(cap);
        let got = tessellator.tessellate(&batch, &options).unwrap();
        assert_same(&got, &expected, &batch, &options, &format!("cap {cap}"));
    }
}
