//! Tolerance mode on the GPU: each segment's own n_i, the CPU f32 path's layout and points,
//! through the headless tessellator and the embedding API, in one chunk or many; the embedding
//! API's GPU counts, scan, indices, draw arguments and status, and its undersized outputs.
//!
//! For alpha = 0 the points and tangents are the CPU's bit for bit. For alpha > 0 they are not,
//! in tolerance mode as in uniform mode: the non-uniform tangents take WGSL's `pow`, which GPUs
//! compute as exp2(y log2 x) to a few ulps, not the correctly rounded `powf` of the CPU; there the
//! GPU is held to the bounds the uniform tests use (the f64 reference, control points exact).

use crate::common::embedded::{complete_status, embedded, expected_indices, read_bytes, record_and_read};
use crate::common::{gpu, sample_batch};
use cardinal_tess::gpu::{GpuPoints, GpuTessellator, Tessellator};
use cardinal_tess::internals::read_mapped;
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, Tessellation, cpu};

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
        crate::common::assert_control_points_exact(batch, got);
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
    let bound = crate::common::RELATIVE_TOLERANCE * crate::common::extent(batch);
    assert!(error <= bound, "{what}: positions {error:e} from the reference, over {bound:e}");
    if let Some(got) = tangents {
        let (error, scale) = crate::common::tangent_error(got, batch, options);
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

/// The GPU's counts follow the curve's scale as the CPU's do: batches scaled by powers of two
/// from 2^-100 to 2^80 with their tolerance get the unscaled batch's counts and the CPU's
/// points.
#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn headless_counts_are_the_same_at_every_scale() {
    let shared = gpu();
    let mut tessellator = GpuTessellator::new(shared.context()).unwrap();
    for dims in 2..=4 {
        let batch = batch_of(dims, Ends::Reflect, 91 + dims as u64);
        let options = TessellateOptions::DEFAULT.with_tolerance(0.01);
        let want = cpu::tessellate(&batch, &options).unwrap();
        for exponent in [-100, -60, 60, 80] {
            let (scaled, t) = crate::tolerance_counts::scaled_by(&batch, exponent, 0.01);
            let options = options.with_tolerance(t);
            let got = tessellator.tessellate(&scaled, &options).unwrap();
            assert_eq!(got.segment_samples(), want.segment_samples(), "{dims}D 2^{exponent}");
            assert_same(&got, &cpu::tessellate(&scaled, &options).unwrap(), &scaled, &options, "scaled");
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn embedded_tolerance_mode_counts_scans_and_draws_on_the_gpu_as_the_cpu_f32_path() {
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
                    let got = embedded(&tessellator, &context, &batch, &options, expected.len());
                    assert_same_points(&got.positions, got.tangents.as_deref(), &expected, &batch, &options, &what);
                    let n = expected.len() as u32;
                    assert_eq!(got.status, complete_status(&expected, &batch), "{what}: status");
                    assert!(got.status.is_complete(), "{what}");
                    let indices = expected_indices(&expected, &batch, batch.len());
                    assert_eq!(got.args, [indices.len() as u32, 1, 0, 0, 0, n, 1, 0, 0], "{what}: draw arguments");
                    assert_eq!(got.indices, indices, "{what}: indices");
                }
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn update_points_moves_an_adaptive_batch_and_each_record_recounts() {
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let shared = gpu();
    let context = shared.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(512);
    let options = TessellateOptions::DEFAULT.with_tolerance(0.01);
    let mut batch = batch_of(2, Ends::Reflect, 3);
    let before = cpu::tessellate(&batch, &options).unwrap();
    let output = GpuPoints::new(device, batch.dims(), before.len() as u32).unwrap();
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
    let got = record_and_read(&context, &prepared);
    assert_eq!(first_difference(&got.positions, before.positions()), None);
    // Stretched tenfold: more samples on every curved segment, found by the next record.
    let stretched: Vec<f32> = batch.coords().iter().map(|v| v * 10.0).collect();
    let created = prepared.buffers_created();
    prepared.update_points(queue, &stretched).unwrap();
    assert_eq!(prepared.buffers_created(), created, "no new buffer");
    batch.set_coords(&stretched).unwrap();
    let after = cpu::tessellate(&batch, &options).unwrap();
    assert!(after.len() > before.len());
    let got = record_and_read(&context, &prepared);
    assert_eq!(got.status.vertices_needed as usize, after.len(), "the status tells the new need");
    assert!((got.status.vertices_needed as usize) > before.len() && !got.status.is_complete());
    // Grown to the need: the whole picture.
    let grown = GpuPoints::new(device, batch.dims(), after.len() as u32).unwrap();
    prepared.update(device, queue, &batch, &options, &grown).unwrap();
    let got = record_and_read(&context, &prepared);
    assert_eq!(first_difference(&got.positions, after.positions()), None);
    // `update` with new options keeps the topology (the counts are the GPU's): no new buffer.
    let finer = options.with_tolerance(0.001);
    prepared.update(device, queue, &batch, &finer, &grown).unwrap();
    assert_eq!(prepared.buffers_created(), created, "no new buffer for a new tolerance");
    let got = record_and_read(&context, &prepared);
    assert_eq!(got.status.vertices_needed as usize, cpu::tessellate(&batch, &finer).unwrap().len());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn an_undersized_adaptive_output_writes_nothing_past_its_capacity_and_draws_whole_curves() {
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let shared = gpu();
    let context = shared.context().clone();
    let (device, queue) = (context.device(), context.queue());
    for cap in [u64::MAX, 300] {
        let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(cap);
        for ends in [Ends::Clamp, Ends::Closed] {
            let batch = batch_of(3, ends, 77);
            let options = TessellateOptions::DEFAULT.with_tolerance(2e-3).with_tangents(true);
            let expected = cpu::tessellate(&batch, &options).unwrap();
            let mut prepared = tessellator
                .prepare_points(device, queue, &batch, &options, &GpuPoints::new(device, Dims::D3, 1).unwrap())
                .unwrap();
            for capacity in [0, 1, expected.len() / 3, expected.curve_offsets()[2], expected.len() - 1] {
                let what = format!("{ends} cap {cap} capacity {capacity} of {}", expected.len());
                // The output's points from byte 16 of a buffer filled with a sentinel: every
                // float outside them must stay as it was.
                let (offset, total) = (16u64, 16 + expected.len() as u64 * 12 + 64);
                let sentinel = f32::from_bits(0x7fc0_1234);
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: None,
                    size: total,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                queue.write_buffer(&buffer, 0, bytemuck::cast_slice(&vec![sentinel; total as usize / 4]));
                let view = device.create_buffer(&wgpu::BufferDescriptor {
                    label: None,
                    size: offset + capacity as u64 * 12,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                });
                drop(view);
                // A capacity that ends before the buffer does: bind a buffer of exactly that size.
                let exact = device.create_buffer(&wgpu::BufferDescriptor {
                    label: None,
                    size: (offset + capacity as u64 * 12).max(offset + 4).next_multiple_of(4),
                    usage: wgpu::BufferUsages::STORAGE
                        | wgpu::BufferUsages::VERTEX
                        | wgpu::BufferUsages::COPY_SRC
                        | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let sentinels = vec![sentinel; exact.size() as usize / 4];
                queue.write_buffer(&exact, 0, bytemuck::cast_slice(&sentinels));
                let output = GpuPoints::in_buffer(&exact, offset).unwrap();
                assert_eq!(output.capacity(Dims::D3) as usize, capacity, "{what}");
                prepared.update(device, queue, &batch, &options, &output).unwrap();
                let got = record_and_read(&context, &prepared);
                let all: Vec<f32> = bytemuck::pod_collect_to_vec(&read_bytes(&context, &exact, exact.size()));
                let (before, points) = all.split_at(offset as usize / 4);
                assert!(before.iter().all(|v| v.to_bits() == sentinel.to_bits()), "{what}: before the offset");
                let (written, after) = points.split_at(capacity * 3);
                assert!(after.iter().all(|v| v.to_bits() == sentinel.to_bits()), "{what}: past the capacity");
                assert_eq!(first_difference(written, &expected.positions()[..capacity * 3]), None, "{what}: points");
                let fitted = (0..=batch.len()).rev().find(|&c| expected.curve_offsets()[c] <= capacity).unwrap();
                let status = got.status;
                assert_eq!(status.vertices_needed as usize, expected.len(), "{what}: needed");
                assert_eq!(status.curves_drawn as usize, fitted, "{what}: curves drawn");
                assert_eq!(status.vertices_drawn as usize, expected.curve_offsets()[fitted], "{what}: points drawn");
                let indices = expected_indices(&expected, &batch, fitted);
                assert_eq!(status.indices_drawn as usize, indices.len(), "{what}: indices drawn");
                assert!(!status.is_complete(), "{what}");
                assert_eq!(got.args[0] as usize, indices.len(), "{what}: index count");
                assert_eq!(got.args[5], status.vertices_drawn, "{what}: vertex count");
                assert_eq!(got.indices, indices, "{what}: indices of the whole curves");
                // Grown to the need: everything.
                let grown = GpuPoints::new(device, Dims::D3, status.vertices_needed).unwrap();
                prepared.update(device, queue, &batch, &options, &grown).unwrap();
                let full = record_and_read(&context, &prepared);
                assert_eq!(first_difference(&full.positions, expected.positions()), None, "{what}: grown");
                assert_eq!(first_difference(full.tangents.as_deref().unwrap(), expected.tangents().unwrap()), None);
                assert_eq!(full.status, complete_status(&expected, &batch), "{what}: grown");
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_scan_is_right_across_tiles_dispatches_and_chunks() {
    // 300 000 segments: 293 scan tiles of 1024; a 4 KiB cap makes every scan dispatch one tile
    // and the chunks a few hundred segments each; no cap runs them in one dispatch each.
    let shared = gpu();
    let context = shared.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let mut batch = CurveBatch::new(Dims::D2);
    let mut seed = 1u64;
    let mut next = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    while batch.offsets().last().unwrap() - batch.len() < 300_000 {
        let n = 4 + (next() * 200.0) as usize;
        let points: Vec<[f32; 2]> = (0..n).map(|i| [i as f32 + next(), next() * 3.0]).collect();
        batch.push_curve(&points, Ends::ALL[batch.len() % 4]).unwrap();
    }
    let options = TessellateOptions::DEFAULT.with_tolerance(0.01);
    let expected = cpu::tessellate(&batch, &options).unwrap();
    for cap in [u64::MAX, 4096] {
        let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(cap);
        let got = embedded(&tessellator, &context, &batch, &options, expected.len());
        assert_eq!(got.status.vertices_needed as usize, expected.len(), "cap {cap}");
        assert_eq!(first_difference(&got.positions, expected.positions()), None, "cap {cap}");
        assert_eq!(got.indices, expected_indices(&expected, &batch, batch.len()), "cap {cap}");
        let output = GpuPoints::new(device, batch.dims(), 1).unwrap();
        let prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
        assert!(cap == u64::MAX || prepared.chunk_count() > 100, "cap {cap}: {} chunks", prepared.chunk_count());
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_uniform_batch_needs_room_for_all_its_points_and_an_adaptive_one_draws_what_fits() {
    let shared = gpu();
    let context = shared.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let batch = batch_of(2, Ends::Clamp, 5);
    let uniform = TessellateOptions::DEFAULT;
    let needed = batch.uniform_point_count(uniform.samples);
    assert_eq!(needed, cpu::tessellate(&batch, &uniform).unwrap().len());
    let small = GpuPoints::new(device, batch.dims(), needed as u32 - 1).unwrap();
    let refused = tessellator.prepare_points(device, queue, &batch, &uniform, &small).err();
    let (needed_bytes, available) = ((needed * 8) as u64, ((needed - 1) * 8) as u64);
    assert_eq!(refused, Some(Error::OutputTooSmall { needed: needed_bytes, available }));
    let tolerance = TessellateOptions::DEFAULT.with_tolerance(0.1);
    let prepared = tessellator.prepare_points(device, queue, &batch, &tolerance, &small).unwrap();
    let got = record_and_read(&context, &prepared);
    assert!(got.status.vertices_drawn < needed as u32);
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
fn tolerance_mode_into_a_tight_buffer_at_an_offset() {
    let shared = gpu();
    let context = shared.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(300);
    for dims in 2..=4 {
        let batch = batch_of(dims, Ends::Clamp, 40 + dims as u64);
        let options = TessellateOptions::DEFAULT.with_tolerance(0.01);
        let expected = cpu::tessellate(&batch, &options).unwrap();
        // Ends exactly on the points, 4 bytes in.
        let size = 4 + (expected.len() * dims * 4) as u64;
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        let buffer =
            device.create_buffer(&wgpu::BufferDescriptor { label: None, size, usage, mapped_at_creation: false });
        let output = GpuPoints::in_buffer(&buffer, 4).unwrap();
        let prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
        assert!(prepared.chunk_count() > 3, "{dims}D: {} chunks", prepared.chunk_count());
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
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
        let floats: Vec<f32> = bytemuck::pod_collect_to_vec(&read_mapped(device, &readback).unwrap());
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

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn clamped_segments_of_65536_samples_are_whole_on_the_gpu() {
    // lavapipe ends an invocation after 65535 loop iterations, so a segment of 65537 points is
    // evaluated and indexed in blocks; every point must still come out (headless and embedded).
    let shared = gpu();
    let context = shared.context().clone();
    for ends in [Ends::Clamp, Ends::Closed] {
        let mut batch = CurveBatch::new(Dims::D2);
        batch.push_curve(&[[0.0f32, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]], ends).unwrap();
        batch.push_curve(&[[0.0f32, 5.0], [1.0, 5.5], [2.0, 5.0]], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_tolerance(1e-30).with_tangents(true);
        let expected = cpu::tessellate(&batch, &options).unwrap();
        assert!(expected.clamped_segments() > 0 && expected.len() > 4 * 65536, "{ends}: {}", expected.len());
        let mut headless = GpuTessellator::new(&context).unwrap();
        assert_same(&headless.tessellate(&batch, &options).unwrap(), &expected, &batch, &options, &format!("{ends}"));
        let tessellator = Tessellator::new(context.device()).unwrap();
        let got = embedded(&tessellator, &context, &batch, &options, expected.len());
        assert_same_points(&got.positions, got.tangents.as_deref(), &expected, &batch, &options, &format!("{ends}"));
        assert_eq!(got.indices, expected_indices(&expected, &batch, batch.len()), "{ends}: indices");
        assert_eq!(got.status.clamped as usize, expected.clamped_segments(), "{ends}: clamped");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn outputs_past_one_storage_binding_are_written_window_by_window() {
    use cardinal_tess::gpu::requirements::required_limits;
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let mut headless = gpu();
    let instance = cardinal_tess::gpu::create_instance();
    let adapter = cardinal_tess::gpu::adapter_candidates(&instance).into_iter().next().expect("an adapter");
    // A device whose storage bindings hold 2 MiB: 131 072 4D points, 524 288 indices.
    let descriptor = wgpu::DeviceDescriptor { required_limits: required_limits(), ..Default::default() };
    let (device, queue) = pollster::block_on(adapter.request_device(&descriptor)).unwrap();
    let small = cardinal_tess::gpu::GpuContext::from_device(adapter.get_info(), device, queue);
    let binding = small.device().limits().max_storage_buffer_binding_size as usize;
    let tessellator = Tessellator::new(small.device()).unwrap();
    let batch = batch_of(4, Ends::Closed, 91);
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let tolerance = |t: f32| TessellateOptions::DEFAULT.with_tolerance(t).with_tangents(true);
    let spacing = |d: f32| TessellateOptions::DEFAULT.with_spacing(d).with_tangents(true);
    let modes = [("tolerance", tolerance as fn(f32) -> TessellateOptions, 1e-6), ("spacing", spacing, 0.015)];
    for (mode, options, start) in modes {
        // Finer until the points span five bindings and the indices two.
        let mut step: f32 = start;
        let expected = loop {
            let expected = headless.tessellate(&batch, &options(step)).unwrap();
            if expected.len() * 16 > 5 * binding && expected.len() * 4 > binding {
                break expected;
            }
            step /= 4.0;
        };
        let what = format!("{mode} {step:e}: {} points", expected.len());
        let got = embedded(&tessellator, &small, &batch, &options(step), expected.len());
        assert!(bits(&got.positions) == bits(expected.positions()), "{what}: positions");
        assert!(bits(got.tangents.as_deref().unwrap()) == bits(expected.tangents().unwrap()), "{what}: tangents");
        assert_eq!(got.status, complete_status(&expected, &batch), "{what}: status");
        assert!(got.indices == expected_indices(&expected, &batch, batch.len()), "{what}: indices");
    }
}
