//! Headless rendering: tessellate a batch with the middleware, draw it with a real wgpu render
//! pipeline straight from the output buffer into a texture, read it back and save a PNG.
//!
//! `cargo run --release --example render_png -- out.png`

use std::path::PathBuf;

use cardinal_tess::gpu::preview::{LineRenderer, render_frame};
use cardinal_tess::gpu::{GpuContext, Tessellator};
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions};

/// A rose of closed petals around a spiral of open curves, each petal with a few control points.
fn batch() -> CurveBatch {
    let mut batch = CurveBatch::new(Dims::D2);
    for petal in 0..12 {
        let a = petal as f32 * std::f32::consts::TAU / 12.0;
        let (c, s) = (a.cos(), a.sin());
        let at = |r: f32, t: f32| [r * (a + t).cos(), r * (a + t).sin()];
        batch.push_curve(&[[0.15 * c, 0.15 * s], at(0.6, 0.18), at(0.95, 0.0), at(0.6, -0.18)], Ends::Closed).unwrap();
    }
    for arm in 0..6 {
        let spiral: Vec<[f32; 2]> = (0..9)
            .map(|i| {
                let t = i as f32 * 0.55 + arm as f32 * std::f32::consts::TAU / 6.0;
                let r = 0.05 + i as f32 * 0.012;
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        batch.push_curve(&spiral, Ends::Reflect).unwrap();
    }
    batch
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = PathBuf::from(std::env::args().nth(1).ok_or("usage: render_png OUT.png")?);
    let context = GpuContext::new()?;
    let (device, queue) = (context.device(), context.queue());
    let tessellator = Tessellator::new(device)?;
    let batch = batch();
    let prepared = tessellator.prepare(device, queue, &batch, &TessellateOptions::DEFAULT.with_samples(32))?;
    let output = tessellator.create_output(device, queue, &prepared)?;
    let renderer = LineRenderer::new(device, Dims::D2, wgpu::TextureFormat::Rgba8Unorm)?;
    renderer.set_view(queue, [-1.05, -1.05], [1.05, 1.05], [0.55, 0.1, 0.35, 1.0]);
    let image = render_frame(device, queue, &tessellator, &renderer, &prepared, &output, [512, 512])?;

    let file = std::io::BufWriter::new(std::fs::File::create(&path)?);
    let mut encoder = png::Encoder::new(file, image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&image.rgba)?;
    println!(
        "{}: {} curves, {} points drawn on {} in one indirect draw",
        path.display(),
        batch.len(),
        prepared.point_count(),
        context.adapter_info().name
    );
    Ok(())
}
