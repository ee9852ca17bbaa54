//! Headless use: make a device, tessellate a few curves on the GPU, compare with the CPU.
//!
//! `cargo run --release --example headless`

use cardinal_tess::gpu::{GpuContext, GpuTessellator};
use cardinal_tess::{CurveBatch, Ends, TessellateOptions, cpu};
use glam::Vec3;

fn main() -> Result<(), cardinal_tess::Error> {
    // A helix-like 3D curve and a closed triangle-ish loop, in one batch.
    let helix: Vec<Vec3> = (0..8).map(|i| Vec3::new((i as f32).cos(), (i as f32).sin(), i as f32 * 0.3)).collect();
    let mut batch = CurveBatch::new(cardinal_tess::Dims::D3);
    batch.push_curve(&helix, Ends::Reflect)?;
    batch.push_curve(&[Vec3::ZERO, Vec3::X, Vec3::Y], Ends::Closed)?;

    let options = TessellateOptions::DEFAULT.with_tension(0.5).with_samples(8);
    let context = GpuContext::new()?;
    println!("adapter: {}", context.adapter_info().name);
    let mut gpu = GpuTessellator::new(&context)?;
    let on_gpu = gpu.tessellate(&batch, &options)?;
    let on_cpu = cpu::tessellate(&batch, &options)?;

    for c in 0..on_gpu.curve_count() {
        println!(
            "curve {c}: {} points, {} segments",
            on_gpu.curve_points(c).count(),
            on_gpu.segment_count(c).unwrap_or(0)
        );
    }
    let error = on_gpu.positions().iter().zip(on_cpu.positions()).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
    for (segment, u, p) in on_gpu.curve_points(1).take(4) {
        println!("  closed curve, segment {segment}, u {u}: {p:?}");
    }
    println!("max |GPU - CPU| = {error:e}");
    Ok(())
}
