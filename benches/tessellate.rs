//! GPU end to end against the CPU paths on the same 2D batch, at a few output sizes; and tolerance
//! mode against uniform mode at the same bound on the CPU.
//!
//! `cargo bench --bench tessellate`. Without an adapter the GPU case is left out and says so.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

use cardinal_tess::gpu::{GpuContext, GpuTessellator};
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions, cpu};

/// `curves` open curves of 9 points (8 segments) on a wavy path.
fn batch(curves: usize) -> CurveBatch {
    let mut batch = CurveBatch::new(Dims::D2);
    for c in 0..curves {
        let points: Vec<[f32; 2]> = (0..9).map(|i| [i as f32, ((c * 7 + i * 3) % 11) as f32]).collect();
        batch.push_curve(&points, Ends::Reflect).unwrap();
    }
    batch
}

fn tessellate(c: &mut Criterion) {
    let options = TessellateOptions::DEFAULT.with_samples(16);
    let mut gpu = GpuContext::new().and_then(|context| GpuTessellator::new(&context));
    if let Err(e) = &gpu {
        eprintln!("no GPU case: {e}");
    }
    let mut group = c.benchmark_group("tessellate_2d");
    group.sample_size(20);
    for curves in [1_000, 10_000, 100_000] {
        let batch = batch(curves);
        let points = cpu::tessellate(&batch, &options).unwrap().len() as u64;
        group.throughput(Throughput::Elements(points));
        group.bench_with_input(BenchmarkId::new("cpu_f32_1t", points), &batch, |b, batch| {
            b.iter(|| cpu::tessellate(batch, &options).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("cpu_reference_f64", points), &batch, |b, batch| {
            b.iter(|| cpu::reference(batch, &options).unwrap())
        });
        if let Ok(gpu) = gpu.as_mut() {
            group.bench_with_input(BenchmarkId::new("gpu_end_to_end", points), &batch, |b, batch| {
                b.iter(|| gpu.tessellate(batch, &options).unwrap())
            });
        }
    }
    group.finish();
}

/// `cpu::tessellate` end to end (tolerance mode's counting included) in tolerance mode at T, and
/// in uniform mode with S = the largest n_i, the one S that keeps the same bound; T is 1e-4 of
/// the batch's extent (about 1e-4 of its diagonal). Throughput in each mode's own points.
fn adaptive(c: &mut Criterion) {
    let batch = batch(10_000);
    let extent = batch.coords().iter().fold(0.0f32, |m, v| m.max(v.abs()));
    let adaptive = TessellateOptions::DEFAULT.with_tolerance(1e-4 * extent);
    let adaptive_points = cpu::tessellate(&batch, &adaptive).unwrap();
    let uniform = TessellateOptions::DEFAULT.with_samples(adaptive_points.samples());
    let uniform_points = cpu::tessellate(&batch, &uniform).unwrap().len() as u64;
    let mut group = c.benchmark_group("adaptive_2d");
    group.sample_size(20);
    for (name, options, points) in [
        ("cpu_tolerance_1t", adaptive, adaptive_points.len() as u64),
        ("cpu_uniform_same_bound_1t", uniform, uniform_points),
    ] {
        group.throughput(Throughput::Elements(points));
        group.bench_with_input(BenchmarkId::new(name, points), &batch, |b, batch| {
            b.iter(|| cpu::tessellate(batch, &options).unwrap())
        });
    }
    group.finish();
}

/// Points per second of tolerance mode against uniform mode at the same point count (issue 23's
/// "tolerance mode at uniform speed"), on 2000 random walks of 129 points: uniform S = 16, and
/// the tolerance whose counts sum to about as many points; one thread and all cores.
fn same_count(c: &mut Criterion) {
    let mut batch = CurveBatch::new(Dims::D2);
    let mut state = 12345u64;
    let mut step = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 40) as f32 / (1u64 << 24) as f32) - 0.5
    };
    for _ in 0..2000 {
        let (mut x, mut y) = (0.0f32, 0.0f32);
        let walk: Vec<[f32; 2]> = (0..129)
            .map(|_| {
                [
                    {
                        x += step();
                        x
                    },
                    {
                        y += step();
                        y
                    },
                ]
            })
            .collect();
        batch.push_curve(&walk, Ends::Reflect).unwrap();
    }
    let uniform = TessellateOptions::DEFAULT.with_samples(16);
    let target = cpu::tessellate(&batch, &uniform).unwrap().len();
    let (mut lo, mut hi) = (1e-6f32, 1.0f32);
    for _ in 0..40 {
        let mid = (lo * hi).sqrt();
        let n = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tolerance(mid)).unwrap().len();
        if n > target { lo = mid } else { hi = mid }
    }
    let tolerance = TessellateOptions::DEFAULT.with_tolerance(hi);
    let mut group = c.benchmark_group("same_count_2d");
    group.sample_size(20);
    for (name, options) in [("uniform", uniform), ("tolerance", tolerance)] {
        let points = cpu::tessellate(&batch, &options).unwrap().len() as u64;
        group.throughput(Throughput::Elements(points));
        group.bench_with_input(BenchmarkId::new(format!("{name}_1t"), points), &batch, |b, batch| {
            b.iter(|| cpu::tessellate(batch, &options).unwrap())
        });
        group.bench_with_input(BenchmarkId::new(format!("{name}_all_cores"), points), &batch, |b, batch| {
            b.iter(|| cpu::tessellate_parallel(batch, &options).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, tessellate, adaptive, same_count);
criterion_main!(benches);
