//! Equal arc-length spacing in the embedding engine (`Tessellator::prepare_points` + `record`, counts,
//! scan and inversion all on the GPU, nothing read back): the headless GPU path's points bit for
//! bit, and through it the CPU's within the documented bound (tests/gpu_spacing.rs); its status,
//! indices and draw arguments; undersized outputs; moved points; a long curve; small chunk caps;
//! a curve past the point cap; mode switches on one prepared batch.

use crate::common::embedded::{Embedded, complete_status, embedded, expected_indices, read_bytes, record_and_read};
use crate::common::spacing::{LONG_RING_SPACING, Lcg, assert_paths_agree, check_batch, long_ring, random_batch};
use cardinal_tess::gpu::{GpuPoints, Tessellator};
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions, Tessellation, cpu};

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The first float whose bits differ, and how many do: (index, got, expected, count).
fn difference(got: &[f32], expected: &[f32]) -> Option<(usize, f32, f32, usize)> {
    if got.len() != expected.len() {
        return Some((got.len().min(expected.len()), f32::NAN, f32::NAN, usize::MAX));
    }
    let differ = |(_, (a, b)): &(usize, (&f32, &f32))| a.to_bits() != b.to_bits();
    let count = got.iter().zip(expected).enumerate().filter(differ).count();
    got.iter().zip(expected).enumerate().find(differ).map(|(i, (&a, &b))| (i, a, b, count))
}

/// `got` (an output holding all of `expected`) is `expected` (the headless GPU path's) bit for
/// bit, with the status, draw arguments and indices of the whole batch.
fn assert_embedded_is(got: &Embedded, expected: &Tessellation, batch: &CurveBatch, what: &str) {
    assert_eq!(difference(&got.positions, expected.positions()), None, "{what}: positions");
    assert_eq!(got.tangents.is_some(), expected.tangents().is_some(), "{what}: tangents or not");
    if let (Some(got), Some(expected)) = (&got.tangents, expected.tangents()) {
        assert_eq!(difference(got, expected), None, "{what}: tangents");
    }
    let n = expected.len() as u32;
    assert_eq!(got.status, complete_status(expected, batch), "{what}: status");
    assert!(got.status.is_complete(), "{what}");
    let indices = expected_indices(expected, batch, batch.len());
    assert_eq!(got.args, [indices.len() as u32, 1, 0, 0, 0, n, 1, 0, 0], "{what}: draw arguments");
    assert_eq!(got.indices, indices, "{what}: indices");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn embedded_spacing_is_the_headless_paths_bit_for_bit_and_keeps_every_gap() {
    // Held to the end: tests polling one device at once can miss each other's mappings.
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let tessellator = Tessellator::new(context.device()).unwrap();
    let mut rng = Lcg(33);
    let (mut worst, mut points, mut differ) = (0f64, 0, 0);
    for dims in [2, 3, 4] {
        for ends in Ends::ALL {
            for alpha in [0.0, 0.5] {
                let batch = random_batch(&mut rng, dims, ends);
                let spacing = (0.2 + rng.next()) as f32;
                let options = TessellateOptions::DEFAULT
                    .with_tension(if rng.next() < 0.5 { 0.0 } else { 0.5 })
                    .with_alpha(alpha)
                    .with_spacing(spacing)
                    .with_tangents(rng.next() < 0.7);
                let what = format!("{dims}D {ends} {options:?}");
                let expected = headless.tessellate(&batch, &options).unwrap();
                let got = embedded(&tessellator, &context, &batch, &options, expected.len());
                assert_embedded_is(&got, &expected, &batch, &what);
                // So the CPU's bound holds here too (the headless path's own test, restated).
                let m = check_batch(&batch, &options, &expected);
                worst = worst.max(m.worst_gap);
                points += m.points;
                let on_cpu = cpu::tessellate(&batch, &options).unwrap();
                differ += assert_paths_agree(&batch, &expected, &on_cpu, f64::from(spacing));
            }
        }
    }
    eprintln!("embedded: {points} points; worst |gap - D| / D {worst:e}; {differ} curves a point off the CPU");
}

/// A batch whose chunks split curves (one segment holds ~100 marks).
fn chunked_batch() -> CurveBatch {
    let mut batch = crate::common::sample_batch(12, 3, 5);
    batch.push_curve_flat(&[0.0, 0.0, 0.0, 30.0, 0.0, 0.0, 31.0, 1.0, 0.0], Ends::Clamp).unwrap();
    batch
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn small_chunk_caps_give_the_same_points_embedded() {
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let batch = chunked_batch();
    let options = TessellateOptions::DEFAULT.with_alpha(0.5).with_spacing(0.3).with_tangents(true);
    let expected = headless.tessellate(&batch, &options).unwrap();
    assert!(expected.len() > 1000, "{} points", expected.len());
    let mut tessellator = Tessellator::new(context.device()).unwrap();
    for cap in [u64::MAX, 4096, 300, 1] {
        tessellator = tessellator.with_max_chunk_bytes(cap);
        let got = embedded(&tessellator, &context, &batch, &options, expected.len());
        assert_embedded_is(&got, &expected, &batch, &format!("cap {cap}"));
        let output = GpuPoints::new(context.device(), batch.dims(), 16).unwrap();
        let prepared =
            tessellator.prepare_points(context.device(), context.queue(), &batch, &options, &output).unwrap();
        assert!(cap >= 4096 || prepared.chunk_count() > 2, "cap {cap}: {} chunks", prepared.chunk_count());
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn an_undersized_spacing_output_writes_nothing_past_its_capacity_and_draws_whole_curves() {
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(400);
    let mut rng = Lcg(5);
    for ends in [Ends::Clamp, Ends::Closed] {
        let mut batch = random_batch(&mut rng, 3, ends);
        batch.push_curve_flat(random_batch(&mut rng, 3, ends).curve(0).unwrap(), ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_spacing(0.4).with_tangents(true);
        let expected = headless.tessellate(&batch, &options).unwrap();
        let mut prepared = tessellator
            .prepare_points(device, queue, &batch, &options, &GpuPoints::new(device, Dims::D3, 1).unwrap())
            .unwrap();
        for capacity in [0, 1, expected.len() / 3, expected.curve_offsets()[2], expected.len() - 1] {
            let what = format!("{ends} capacity {capacity} of {}", expected.len());
            // The output's points from byte 16 of a buffer of exactly that capacity, filled with a
            // sentinel: every float outside them must stay as it was.
            let offset = 16u64;
            let sentinel = f32::from_bits(0x7fc0_1234);
            let exact = device.create_buffer(&wgpu::BufferDescriptor {
                label: None,
                size: (offset + capacity as u64 * 12).max(offset + 4).next_multiple_of(4),
                usage: wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::VERTEX
                    | wgpu::BufferUsages::COPY_SRC
                    | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            queue.write_buffer(&exact, 0, bytemuck::cast_slice(&vec![sentinel; exact.size() as usize / 4]));
            let output = GpuPoints::in_buffer(&exact, offset).unwrap();
            assert_eq!(output.capacity(Dims::D3) as usize, capacity, "{what}");
            prepared.update(device, queue, &batch, &options, &output).unwrap();
            let got = record_and_read(&context, &prepared);
            let all: Vec<f32> = bytemuck::pod_collect_to_vec(&read_bytes(&context, &exact, exact.size()));
            let (before, points) = all.split_at(offset as usize / 4);
            assert!(before.iter().all(|v| v.to_bits() == sentinel.to_bits()), "{what}: before the offset");
            let (written, after) = points.split_at(capacity * 3);
            assert!(after.iter().all(|v| v.to_bits() == sentinel.to_bits()), "{what}: past the capacity");
            assert_eq!(difference(written, &expected.positions()[..capacity * 3]), None, "{what}: points");
            let tangents = &got.tangents.as_deref().unwrap()[..capacity * 3];
            assert_eq!(difference(tangents, &expected.tangents().unwrap()[..capacity * 3]), None, "{what}: tangents");
            let fitted = (0..=batch.len()).rev().find(|&c| expected.curve_offsets()[c] <= capacity).unwrap();
            let status = got.status;
            assert_eq!(status.vertices_needed as usize, expected.len(), "{what}: needed");
            assert_eq!(status.curves_drawn as usize, fitted, "{what}: curves drawn");
            assert_eq!(status.vertices_drawn as usize, expected.curve_offsets()[fitted], "{what}: points drawn");
            let indices = expected_indices(&expected, &batch, fitted);
            assert_eq!(status.indices_drawn as usize, indices.len(), "{what}: indices drawn");
            let all_indices = expected_indices(&expected, &batch, batch.len()).len();
            assert_eq!(status.indices_needed as usize, all_indices, "{what}: indices needed");
            assert!(!status.is_complete(), "{what}");
            assert_eq!(got.args[0] as usize, indices.len(), "{what}: index count");
            assert_eq!(got.args[5], status.vertices_drawn, "{what}: vertex count");
            assert_eq!(got.indices, indices, "{what}: indices of the whole curves");
            // Grown to the need: everything.
            let grown = GpuPoints::new(device, Dims::D3, status.vertices_needed).unwrap();
            prepared.update(device, queue, &batch, &options, &grown).unwrap();
            assert_embedded_is(&record_and_read(&context, &prepared), &expected, &batch, &what);
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn update_points_moves_a_spacing_batch_and_update_changes_the_spacing() {
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap().with_max_chunk_bytes(512);
    let options = TessellateOptions::DEFAULT.with_alpha(0.5).with_spacing(0.25);
    let mut batch = random_batch(&mut Lcg(8), 2, Ends::Reflect);
    let before = headless.tessellate(&batch, &options).unwrap();
    let output = GpuPoints::new(device, batch.dims(), before.len() as u32).unwrap();
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
    assert_embedded_is(&record_and_read(&context, &prepared), &before, &batch, "before");
    // Stretched threefold: about three times the points, found by the next record.
    let stretched: Vec<f32> = batch.coords().iter().map(|v| v * 3.0).collect();
    let created = prepared.buffers_created();
    prepared.update_points(queue, &stretched).unwrap();
    assert_eq!(prepared.buffers_created(), created, "no new buffer");
    batch.set_coords(&stretched).unwrap();
    let after = headless.tessellate(&batch, &options).unwrap();
    assert!(after.len() > 2 * before.len());
    let got = record_and_read(&context, &prepared);
    assert_eq!(got.status.vertices_needed as usize, after.len(), "the status tells the new need");
    assert!(!got.status.is_complete());
    let grown = GpuPoints::new(device, batch.dims(), after.len() as u32).unwrap();
    prepared.update(device, queue, &batch, &options, &grown).unwrap();
    assert_eq!(prepared.buffers_created(), created, "a new output makes no buffer of the batch's");
    assert_embedded_is(&record_and_read(&context, &prepared), &after, &batch, "after");
    // `update` with another D keeps the topology: the output stays bound, the count follows D.
    let finer = options.with_spacing(0.1);
    prepared.update(device, queue, &batch, &finer, &grown).unwrap();
    assert_eq!(prepared.buffers_created(), created, "no new buffer for a new D");
    let expected = headless.tessellate(&batch, &finer).unwrap();
    let got = record_and_read(&context, &prepared);
    assert_eq!(got.status.vertices_needed as usize, expected.len());
    let grown = GpuPoints::new(device, batch.dims(), expected.len() as u32).unwrap();
    prepared.update(device, queue, &batch, &finer, &grown).unwrap();
    assert_embedded_is(&record_and_read(&context, &prepared), &expected, &batch, "finer");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn spacing_tolerance_and_uniform_never_share_a_topology() {
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device).unwrap();
    let batch = random_batch(&mut Lcg(9), 2, Ends::Closed);
    let spacing = TessellateOptions::DEFAULT.with_spacing(0.3);
    let tolerance = TessellateOptions::DEFAULT.with_tolerance(0.01);
    let uniform = TessellateOptions::DEFAULT.with_samples(5);
    let output = GpuPoints::new(device, batch.dims(), 100_000).unwrap();
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &spacing, &output).unwrap();
    for options in [tolerance, spacing, uniform, spacing] {
        let expected = match options.spacing {
            Some(_) => headless.tessellate(&batch, &options).unwrap(),
            None => cpu::tessellate(&batch, &options).unwrap(),
        };
        let what = format!("{options:?}");
        let output = GpuPoints::new(device, batch.dims(), expected.len() as u32).unwrap();
        prepared.update(device, queue, &batch, &options, &output).unwrap();
        // A new mode is a new topology, uploaded again: the points are the new mode's.
        assert_eq!(prepared.is_adaptive(), options.tolerance.is_some() || options.spacing.is_some(), "{what}");
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
        queue.submit([encoder.finish()]);
        let size = expected.positions().len() as u64 * 4;
        let positions: Vec<f32> = bytemuck::pod_collect_to_vec(&read_bytes(&context, output.buffer(), size));
        assert_eq!(positions.len(), expected.positions().len(), "{what}");
        if options.spacing.is_some() {
            assert_eq!(bits(&positions), bits(expected.positions()), "{what}");
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_curve_past_the_point_cap_is_written_empty_and_reported() {
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let tessellator = Tessellator::new(context.device()).unwrap();
    let mut rng = Lcg(4);
    let fits = random_batch(&mut rng, 2, Ends::Clamp);
    // About 20 / 1e-6 = 2e7 spacings: past 2^24, refused on the CPU.
    let long = [[0.0f32, 0.0], [10.0, 0.0], [20.0, 0.0]];
    let options = TessellateOptions::DEFAULT.with_spacing(1e-6);
    // The other curves scaled down to fit at that D.
    let scale = 1e-5f32;
    let mut scaled = CurveBatch::new(Dims::D2);
    scaled.push_curve_flat(&fits.curve(0).unwrap().iter().map(|v| v * scale).collect::<Vec<_>>(), Ends::Clamp).unwrap();
    scaled.push_curve(&long, Ends::Clamp).unwrap();
    scaled.push_curve_flat(&fits.curve(1).unwrap().iter().map(|v| v * scale).collect::<Vec<_>>(), Ends::Clamp).unwrap();
    assert!(cpu::tessellate(&scaled, &options).is_err(), "the CPU refuses it");
    let mut without = CurveBatch::new(Dims::D2);
    for c in [0, 2] {
        without.push_curve_flat(scaled.curve(c).unwrap(), Ends::Clamp).unwrap();
    }
    let expected = headless.tessellate(&without, &options).unwrap();
    let got = embedded(&tessellator, &context, &scaled, &options, expected.len() + 10);
    assert_eq!(got.status.clamped, 1, "one curve refused");
    assert!(!got.status.is_complete(), "a refused curve is not drawn");
    assert_eq!(got.status.vertices_needed as usize, expected.len(), "and none of its points");
    assert_eq!(bits(&got.positions[..expected.positions().len()]), bits(expected.positions()));
    assert_eq!(got.status.curves_drawn, 3);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_curve_of_100000_spacings_keeps_every_gap_embedded() {
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let tessellator = Tessellator::new(context.device()).unwrap();
    let points = long_ring();
    for ends in [Ends::Reflect, Ends::Closed] {
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_spacing(LONG_RING_SPACING);
        // Both timed warm (pipelines compiled, buffers grown): the headless path with its
        // readbacks, the embedded one as a record and its status read back.
        let expected = headless.tessellate(&batch, &options).unwrap();
        let started = std::time::Instant::now();
        headless.tessellate(&batch, &options).unwrap();
        let headless_time = started.elapsed();
        let (device, queue) = (context.device(), context.queue());
        let output = GpuPoints::new(device, batch.dims(), expected.len() as u32).unwrap();
        let prepared = tessellator.prepare_points(device, queue, &batch, &options, &output).unwrap();
        let got = record_and_read(&context, &prepared);
        let started = std::time::Instant::now();
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
        queue.submit([encoder.finish()]);
        prepared.read_status(device, queue).unwrap();
        let record_time = started.elapsed();
        assert_embedded_is(&got, &expected, &batch, &format!("{ends}"));
        assert!(expected.len() > 100_000, "{} points", expected.len());
        // Every gap measured independently, on the embedded points (the same bits).
        let m = check_batch(&batch, &options, &expected);
        eprintln!(
            "{ends}: {} points; worst |gap - D| / D {:e}; embedded record {record_time:?}, headless {headless_time:?}",
            expected.len(),
            m.worst_gap
        );
    }
}

/// Marks on segment boundaries and curve lengths on multiples of D (lines whose segments are
/// whole multiples of D, some with a wiggle of about an ulp), where an L_i an ulp off would move
/// a mark: the embedded counts and points are still the headless path's, in one chunk or many.
#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn counts_on_boundaries_are_the_headless_paths() {
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let spacing = 0.25f32;
    let mut batch = CurveBatch::new(Dims::D3);
    for c in 0..120usize {
        let step = (1 + c % 4) as f32 * spacing;
        let wiggle = [0.0, 1e-5, 3e-5, 1e-4, 3e-4][c % 5];
        let coords: Vec<f32> =
            (0..4 + c % 9).flat_map(|i| [(c * 3) as f32 + step * i as f32, 0.0, wiggle * (i % 2) as f32]).collect();
        batch.push_curve_flat(&coords, Ends::ALL[c % 4]).unwrap();
    }
    for cap in [u64::MAX, 1000] {
        let tessellator = Tessellator::new(context.device()).unwrap().with_max_chunk_bytes(cap);
        for tension in [0.5, 0.0] {
            let options = TessellateOptions::DEFAULT.with_tension(tension).with_spacing(spacing);
            let expected = headless.tessellate(&batch, &options).unwrap();
            let got = embedded(&tessellator, &context, &batch, &options, expected.len());
            assert_embedded_is(&got, &expected, &batch, &format!("cap {cap} tension {tension}"));
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_segment_of_30000_marks_is_whole_embedded() {
    // lavapipe ends an invocation after 65535 loop iterations: a segment's marks are inverted in
    // blocks (the dispatch's y), or the later marks of a long one were never written.
    let mut headless = crate::common::gpu();
    let context = headless.context().clone();
    let tessellator = Tessellator::new(context.device()).unwrap();
    for ends in [Ends::Clamp, Ends::Closed] {
        let mut batch = CurveBatch::new(Dims::D2);
        batch.push_curve(&[[0.0f32, 0.0], [3.0, 0.4], [6.0, 0.0]], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_spacing(1e-4).with_tangents(true);
        let expected = headless.tessellate(&batch, &options).unwrap();
        assert!(expected.len() > 60_000, "{ends}: {} points", expected.len());
        let got = embedded(&tessellator, &context, &batch, &options, expected.len());
        assert_embedded_is(&got, &expected, &batch, &format!("{ends}"));
        // And the CPU's within the documented bound (D here is too small beside the coordinates
        // for f32 to hold every gap to 1e-4 D: the bit-for-bit match above is the point).
        let on_cpu = cpu::tessellate(&batch, &options).unwrap();
        assert_paths_agree(&batch, &expected, &on_cpu, 1e-4);
    }
}
