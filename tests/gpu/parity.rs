//! The GPU (lavapipe in CI) against the CPU reference: every end mode, dimension and a spread
//! of tensions, exactness, chunking beyond one binding and one dispatch, random batches, errors.

use crate::common::{assert_control_points_exact, assert_matches_reference, gpu, sample_batch};
use cardinal_tess::gpu::{GpuContext, GpuTessellator};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, cpu};
use proptest::prelude::*;

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn every_end_mode_dimension_and_tension_matches_the_reference() {
    let mut gpu = gpu();
    let mut worst = 0.0f64;
    for dims in 2..=4 {
        let batch = sample_batch(80, dims, dims as u64);
        for k in [0.0, 0.1, 0.25, 0.5, 0.75, 1.0] {
            for s in [1, 2, 7, 8, 9, 16, 100] {
                let options = TessellateOptions::DEFAULT.with_tension(k).with_samples(s);
                let t = gpu.tessellate(&batch, &options).unwrap();
                worst = worst.max(assert_matches_reference(&t, &batch, &options) / crate::common::extent(&batch));
            }
        }
    }
    eprintln!("worst GPU-vs-f64 error relative to extent: {worst:e}");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn gpu_reproduces_control_points_bit_for_bit() {
    let mut gpu = gpu();
    for dims in 2..=4 {
        let batch = sample_batch(200, dims, 40 + dims as u64);
        for (k, s) in [(0.5, 16), (0.0, 1), (1.0, 9), (0.3, 8)] {
            let t = gpu.tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(k).with_samples(s)).unwrap();
            assert_control_points_exact(&batch, &t);
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn gpu_and_cpu_f32_share_the_layout() {
    let mut gpu = gpu();
    let batch = sample_batch(50, 3, 8);
    let options = TessellateOptions::DEFAULT.with_samples(12);
    let (g, c) = (gpu.tessellate(&batch, &options).unwrap(), cpu::tessellate(&batch, &options).unwrap());
    assert_eq!(g.curve_offsets(), c.curve_offsets());
    assert_eq!(g.len(), c.len());
    assert!((0..g.len()).all(|i| g.point_info(i) == c.point_info(i)));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn small_chunks_give_the_same_points_as_one_chunk() {
    let mut gpu = gpu();
    let batch = sample_batch(300, 2, 77);
    let options = TessellateOptions::DEFAULT.with_samples(13);
    let whole = gpu.tessellate(&batch, &options).unwrap();
    let mut chunked = GpuTessellator::new(gpu.context()).unwrap().with_max_chunk_bytes(1000);
    let pieces = chunked.tessellate(&batch, &options).unwrap();
    assert_eq!(whole, pieces, "chunk boundaries do not change any point");
    assert_matches_reference(&pieces, &batch, &options);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn batches_started_before_the_previous_finishes_give_the_same_points() {
    let gpu = gpu();
    let options = TessellateOptions::DEFAULT.with_samples(9).with_tangents(true);
    let batches: Vec<_> = (0..5).map(|i| sample_batch(40 + 30 * i, 2 + i % 3, 5 + i as u64)).collect();
    // Small chunks: every batch spans several chunks, each read back while the next runs.
    let mut streaming = GpuTessellator::new(gpu.context()).unwrap().with_max_chunk_bytes(4096);
    let mut whole = GpuTessellator::new(gpu.context()).unwrap();
    let mut started = std::collections::VecDeque::new();
    let mut check = |k: usize, done: cardinal_tess::Tessellation| {
        assert_eq!(done, whole.tessellate(&batches[k], &options).unwrap(), "batch {k}");
        assert_matches_reference(&done, &batches[k], &options);
    };
    for (i, batch) in batches.iter().enumerate() {
        started.push_back((i, streaming.start(batch, &options).unwrap()));
        if started.len() == 2 {
            let (k, pending) = started.pop_front().unwrap();
            check(k, streaming.finish(pending).unwrap());
        }
    }
    let (k, pending) = started.pop_front().unwrap();
    check(k, streaming.finish(pending).unwrap());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn output_beyond_one_binding_is_chunked_transparently() {
    let mut gpu = gpu();
    // 4D: 1000 curves x 9 segments x 1024 samples = 9.2M points = 147 MB of output.
    let mut batch = CurveBatch::new(Dims::D4);
    for c in 0..1000 {
        let curve: Vec<glam::Vec4> = (0..10)
            .map(|i| glam::Vec4::new(i as f32, (c + i) as f32 % 7.0, c as f32 * 0.01, (i * c) as f32 % 3.0))
            .collect();
        batch.push_curve(&curve, Ends::ALL[c % 4]).unwrap();
    }
    let options = TessellateOptions::DEFAULT.with_samples(1024);
    let t = gpu.tessellate(&batch, &options).unwrap();
    let bytes = (t.positions().len() * 4) as u64;
    let binding = gpu.context().device().limits().max_storage_buffer_binding_size;
    assert!(bytes > binding && bytes > 128 << 20, "{bytes} bytes of output exceed one {binding}-byte binding");
    let error = assert_matches_reference(&t, &batch, &options);
    assert_control_points_exact(&batch, &t);
    eprintln!("{} points ({bytes} bytes) in chunks, max error {error:e}", t.len());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn more_than_65535_workgroups_use_a_2d_dispatch() {
    let mut gpu = gpu();
    // S = 1: one invocation per segment; 4.5M segments need 70k workgroups of 64.
    let n = 4_500_000;
    let coords: Vec<f32> = (0..n * 2).map(|i| ((i * 7919) % 1000) as f32 * 0.5).collect();
    let batch = CurveBatch::from_flat(Dims::D2, coords, vec![0, n], Ends::Clamp).unwrap();
    let options = TessellateOptions::DEFAULT.with_samples(1);
    let t = gpu.tessellate(&batch, &options).unwrap();
    assert_eq!(t.len(), n);
    // With S = 1 every output point is a control point: all bit for bit.
    assert_eq!(t.positions(), batch.coords());
    let options = TessellateOptions::DEFAULT.with_samples(2);
    assert_matches_reference(&gpu.tessellate(&batch, &options).unwrap(), &batch, &options);
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn empty_batch_gives_empty_output_on_gpu() {
    let mut gpu = gpu();
    let t = gpu.tessellate(&CurveBatch::new(Dims::D2), &TessellateOptions::DEFAULT).unwrap();
    assert!(t.is_empty());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn invalid_options_are_typed_errors_on_gpu() {
    let mut gpu = gpu();
    let batch = crate::common::golden_batch(Ends::Reflect);
    assert!(matches!(
        gpu.tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(f32::NAN)),
        Err(Error::InvalidTension(_))
    ));
    assert!(matches!(
        gpu.tessellate(&batch, &TessellateOptions::DEFAULT.with_samples(0)),
        Err(Error::InvalidSamples(0))
    ));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_lost_device_is_an_error_not_a_panic() {
    let gpu = gpu();
    drop(gpu);
    let context = GpuContext::new().unwrap();
    let mut tessellator = GpuTessellator::new(&context).unwrap();
    context.device().destroy();
    let r = tessellator.tessellate(&crate::common::golden_batch(Ends::Reflect), &TessellateOptions::DEFAULT);
    eprintln!("lost device gives {r:?}");
    assert!(matches!(r, Err(Error::DeviceLost(_))), "{r:?}");
}

/// A random batch: dimension, curves with random end modes and points, scaled by `scale`.
fn arbitrary_batch() -> impl Strategy<Value = CurveBatch> {
    (2usize..=4, 0.001f32..1e4).prop_flat_map(|(dims, scale)| {
        let curve = (prop::sample::select(Ends::ALL.to_vec()), 0usize..12).prop_flat_map(move |(ends, extra)| {
            let n = ends.min_points() + extra;
            (Just(ends), prop::collection::vec(-1.0f32..1.0, n * dims))
        });
        prop::collection::vec(curve, 0..20).prop_map(move |curves| {
            let mut batch = CurveBatch::new(Dims::from_count(dims).unwrap());
            for (ends, coords) in curves {
                let scaled: Vec<f32> = coords.iter().map(|v| v * scale).collect();
                batch.push_curve_flat(&scaled, ends).unwrap();
            }
            batch
        })
    })
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn random_batches_match_the_reference() {
    let strategy = (arbitrary_batch(), 0.0f32..=1.0, 1u32..40);
    crate::common::gpu_proptest(file!(), 64, strategy, |gpu, (batch, k, s)| {
        let options = TessellateOptions::DEFAULT.with_tension(k).with_samples(s);
        let t = gpu.tessellate(&batch, &options).unwrap();
        assert_matches_reference(&t, &batch, &options);
        assert_control_points_exact(&batch, &t);
        Ok(())
    });
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn whole_blocks_across_chunks_give_the_same_bits_as_one_chunk() {
    // Whole blocks share each 16-byte vector with their neighbours (the block holding its first
    // float writes it whole): cut into small chunks, every chunk's first and last records and the
    // partial blocks run point by point, and all of it must give the same bits as one chunk.
    let gpu = gpu();
    let mut chunked = GpuTessellator::new(gpu.context()).unwrap().with_max_chunk_bytes(3000);
    let mut whole = GpuTessellator::new(gpu.context()).unwrap();
    for dims in 2..=4 {
        let batch = sample_batch(60, dims, 70 + dims as u64);
        for (samples, alpha) in [(16, 0.0), (20, 0.5), (33, 0.0), (32, 1.0), (17, 0.0)] {
            let options = TessellateOptions::DEFAULT.with_samples(samples).with_alpha(alpha).with_tangents(true);
            let one = whole.tessellate(&batch, &options).unwrap();
            let many = chunked.tessellate(&batch, &options).unwrap();
            assert_eq!(many, one, "dims {dims}, S = {samples}, alpha {alpha}");
            assert_matches_reference(&one, &batch, &options);
            assert_control_points_exact(&batch, &one);
            let (error, scale) = crate::common::tangent_error(one.tangents().unwrap(), &batch, &options);
            assert!(error <= 1e-5 * scale, "tangent error {error} of {scale}, dims {dims}, S = {samples}");
        }
    }
}
