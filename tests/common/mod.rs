//! Shared by the integration tests: one GPU device per test binary, and GPU-vs-CPU comparison.
#![allow(dead_code)]

pub mod embedded;
pub mod spacing;
pub mod tube;

use std::cell::RefCell;
use std::sync::{Mutex, MutexGuard, OnceLock};

use cardinal_tess::gpu::{GpuContext, GpuTessellator};
use cardinal_tess::{CurveBatch, Ends, TessellateOptions, Tessellation, cpu};
use proptest::strategy::Strategy;
use proptest::test_runner::{Config, TestCaseResult, TestRunner};

/// The golden control points of docs/GOLDEN.md.
pub const GOLDEN_POINTS: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 3.0], [2.0, 1.0], [3.0, 3.0]];

/// The shared GPU tessellator: one device per test binary.
///
/// Every GPU test is marked `#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]` (build.rs
/// sets `skip_gpu`) and calls this first, outside any proptest closure: without an adapter it
/// panics naming the fix, and a missing adapter never reaches proptest's failure persistence.
pub fn gpu() -> MutexGuard<'static, GpuTessellator> {
    static SHARED: OnceLock<Mutex<GpuTessellator>> = OnceLock::new();
    let shared = SHARED.get_or_init(|| {
        let context = GpuContext::new().unwrap_or_else(|e| {
            panic!("this GPU test needs a GPU adapter: {e}; or set CARDINAL_TESS_SKIP_GPU=1 to skip the GPU tests")
        });
        eprintln!("GPU tests run on: {} ({:?})", context.adapter_info().name, context.adapter_info().backend);
        Mutex::new(GpuTessellator::new(&context).expect("pipelines compile"))
    });
    // A failed test must not poison the device for the others.
    shared.lock().unwrap_or_else(|e| e.into_inner())
}

/// A GPU proptest: `cases` cases of `strategy`, each run by `test` on the shared tessellator.
///
/// The tessellator is taken before the first case, so a missing adapter fails the test here and
/// never becomes a "failing case" that proptest would shrink and save as a regression seed.
/// Real failures are saved as usual, beside `source_file` (pass `file!()`).
pub fn gpu_proptest<S: Strategy>(
    source_file: &'static str,
    cases: u32,
    strategy: S,
    test: impl Fn(&mut GpuTessellator, S::Value) -> TestCaseResult,
) {
    let gpu = RefCell::new(gpu());
    let mut config = Config::with_cases(cases);
    config.source_file = Some(source_file);
    let mut runner = TestRunner::new(config);
    if let Err(e) = runner.run(&strategy, |value| test(&mut gpu.borrow_mut(), value)) {
        panic!("{e}\n{runner}");
    }
}

/// Largest |coordinate| of a batch, at least 1: the scale of the GPU-vs-CPU tolerance.
pub fn extent(batch: &CurveBatch) -> f64 {
    batch.coords().iter().fold(1.0f64, |m, &v| m.max(f64::from(v.abs())))
}

/// Relative tolerance of GPU (f32) against the f64 reference, times the batch's extent.
pub const RELATIVE_TOLERANCE: f64 = 4e-6;

/// Largest |f32 - f64| over all coordinates; panics if layouts differ.
pub fn max_error(got: &Tessellation<f32>, reference: &Tessellation<f64>) -> f64 {
    assert_eq!(got.curve_offsets(), reference.curve_offsets(), "same per-curve output offsets");
    assert_eq!(got.positions().len(), reference.positions().len(), "same number of coordinates");
    got.positions().iter().zip(reference.positions()).map(|(&a, &b)| (f64::from(a) - b).abs()).fold(0.0, f64::max)
}

/// Asserts that `got` matches the reference of `batch` within the extent-scaled tolerance.
pub fn assert_matches_reference(got: &Tessellation<f32>, batch: &CurveBatch, options: &TessellateOptions) -> f64 {
    let reference = cpu::reference(batch, options).expect("reference");
    let error = max_error(got, &reference);
    let tolerance = RELATIVE_TOLERANCE * extent(batch);
    assert!(
        error <= tolerance,
        "max error {error:e} exceeds {tolerance:e} (k = {}, S = {})",
        options.tension,
        options.samples
    );
    error
}

/// The golden curve as a one-curve batch with `ends`.
pub fn golden_batch(ends: Ends) -> CurveBatch {
    CurveBatch::from_curves([GOLDEN_POINTS], ends).expect("golden batch")
}

/// A deterministic pseudo-random batch: `curves` curves of `dims` components, all end modes.
pub fn sample_batch(curves: usize, dims: usize, seed: u64) -> CurveBatch {
    let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 33) as f64 / (1u64 << 31) as f64) as f32
    };
    let mut batch = CurveBatch::new(cardinal_tess::Dims::from_count(dims).unwrap());
    for c in 0..curves {
        let ends = Ends::ALL[c % 4];
        let n = ends.min_points() + (next() * 9.0) as usize;
        let coords: Vec<f32> = (0..n * dims).map(|_| next() * 200.0 - 100.0).collect();
        batch.push_curve_flat(&coords, ends).unwrap();
    }
    batch
}

/// Asserts that every u = 0 sample and every open curve's last point equal their control points
/// bit for bit.
pub fn assert_control_points_exact(batch: &CurveBatch, t: &Tessellation<f32>) {
    let d = batch.dims().count();
    for c in 0..batch.len() {
        let points: Vec<&[f32]> = batch.curve(c).unwrap().chunks(d).collect();
        let ends = batch.ends()[c];
        let first = if ends == Ends::Phantom { 1 } else { 0 };
        let mut last_index = None;
        for (i, (segment, u, p)) in t.curve_points(c).enumerate() {
            let expected = if u == 0.0 {
                points[(first + segment) % points.len()]
            } else if u == 1.0 {
                points[first + segment + 1]
            } else {
                continue;
            };
            let (got, want): (Vec<u32>, Vec<u32>) =
                (p.iter().map(|v| v.to_bits()).collect(), expected.iter().map(|v| v.to_bits()).collect());
            assert_eq!(got, want, "curve {c} ({ends}) segment {segment} u {u}");
            last_index = Some(i);
        }
        if ends.is_open() {
            assert_eq!(
                last_index,
                Some(t.curve_offsets()[c + 1] - t.curve_offsets()[c] - 1),
                "curve {c} ends on its end point"
            );
        }
    }
}

/// The largest |GPU tangent - f64 reference tangent| of `got`, and the scale it is judged
/// against: the largest reference tangent or the batch's extent, whichever is larger.
pub fn tangent_error(got: &[f32], batch: &CurveBatch, options: &TessellateOptions) -> (f64, f64) {
    let reference = cpu::reference(batch, options).expect("reference");
    let expected = reference.tangents().expect("the options ask for tangents");
    let scale = expected.iter().fold(extent(batch), |m, v| m.max(v.abs()));
    let error = got.iter().zip(expected).map(|(&a, &b)| (f64::from(a) - b).abs()).fold(0.0, f64::max);
    (error, scale)
}
