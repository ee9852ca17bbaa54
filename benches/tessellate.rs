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

criterion_group!(benches, tessellate, adaptive);
criterion_main!(benches);
