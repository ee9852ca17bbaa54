//! Embedding in a renderer's frame loop: create the tessellator once, prepare once, then each
//! frame move the points in place (`update_points`: no heap allocation in the crate, no new GPU
//! buffer), record the tessellation and the draw into one encoder, and submit once. Headless
//! here (a texture), a window works the same.
//!
//! `cargo run --release --example embed`

use cardinal_tess::gpu::{GpuContext, GpuPoints, Tessellator};
use cardinal_tess::gpu::{LineRenderer, begin_clear_pass};
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions};

/// Waving strands at time t, written into `coords` (curve c's point i at 16 c + 2 i).
fn wave(t: f32, coords: &mut [f32]) {
    for (k, point) in coords.chunks_exact_mut(2).enumerate() {
        let (c, i) = (k / 8, k % 8);
        let x = -1.0 + i as f32 * 2.0 / 7.0;
        point.copy_from_slice(&[x, -0.9 + c as f32 * 0.028 + 0.08 * (3.0 * x + t + c as f32 * 0.2).sin()]);
    }
}

/// 64 strands of 8 points at time 0.
fn strands() -> CurveBatch {
    let mut coords = vec![0.0; 64 * 8 * 2];
    wave(0.0, &mut coords);
    let offsets = (0..=64).map(|c| c * 8).collect();
    CurveBatch::from_flat(Dims::D2, coords, offsets, Ends::Reflect).expect("valid strands")
}

fn main() -> Result<(), cardinal_tess::Error> {
    // The renderer's own device and queue (here from the crate's helper; any wgpu device works).
    let context = GpuContext::new()?;
    let (device, queue) = (context.device(), context.queue());
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("frame"),
        size: wgpu::Extent3d { width: 640, height: 480, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());

    // Once.
    let options = TessellateOptions::DEFAULT.with_samples(24);
    let tessellator = Tessellator::new(device)?;
    let batch = strands();
    let output = GpuPoints::new(device, batch.dims(), batch.uniform_point_count(options.samples) as u32)?;
    let mut prepared = tessellator.prepare_points(device, queue, &batch, &options, &output)?;
    let lines = LineRenderer::new(device, Dims::D2, format)?;
    lines.set_view(queue, [-1.0, -1.0], [1.0, 1.0], [0.1, 0.3, 0.8, 1.0]);
    let buffers_after_setup = prepared.buffers_created();

    let frames = 120;
    let mut coords = batch.coords().to_vec();
    let start = std::time::Instant::now();
    for frame in 0..frames {
        wave(frame as f32 / 30.0, &mut coords);
        prepared.update_points(queue, &coords)?;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        prepared.record(&mut encoder)?;
        {
            // Any render pass of the renderer's; this one clears the frame to white.
            let mut pass = begin_clear_pass(&mut encoder, &view);
            lines.draw(&mut pass, &prepared)?;
        }
        queue.submit([encoder.finish()]);
    }
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| cardinal_tess::Error::DeviceLost(e.to_string()))?;
    let elapsed = start.elapsed();
    println!(
        "{frames} frames of {} curves / {} points on {}: {:.2} ms per frame (update_points + record + draw + submit)",
        batch.len(),
        prepared.point_count(),
        context.adapter_info().name,
        elapsed.as_secs_f64() * 1e3 / frames as f64
    );
    println!(
        "GPU buffers created: {buffers_after_setup} at setup, {} after {frames} frames",
        prepared.buffers_created()
    );
    Ok(())
}
