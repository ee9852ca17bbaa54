//! GPU end to end against the CPU paths on the same 2D batch, at a few output sizes.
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

criterion_group!(benches, tessellate);
criterion_main!(benches);
