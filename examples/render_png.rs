//! Strokes drawn by the caller's own pipeline (the embedding pattern): the GPU stroke pass
//! writes a triangle mesh into buffers in the caller's encoder, and a render pipeline of the
//! caller's (examples/stroke_aa.wgsl) antialiases it from the signed distance across the stroke,
//! with no MSAA; the PNG is read back and saved.
//!
//! `cargo run --release --example render_png -- out.png`

use std::path::PathBuf;

use cardinal_tess::gpu::{GpuContext, GpuStrokeMesh, Tessellator, vertex_layout};
use cardinal_tess::stroke::{LineCap, LineJoin, StrokeOptions};
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions};
use wgpu::util::DeviceExt;

const SIZE: u32 = 512;
/// Data [-EXTENT, EXTENT]^2 fills the image.
const EXTENT: f32 = 1.05;
const PEN_PIXELS: f32 = 3.0;
const COLOR: [f32; 3] = [0.55, 0.1, 0.35];

/// A rose of closed petals around a spiral of open curves (as examples/render_png.rs).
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

/// The caller's render pipeline: stroke_aa.wgsl, blending with Max (overlaps never darken).
fn pipeline(device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("stroke_aa"),
        source: wgpu::ShaderSource::Wgsl(include_str!("stroke_aa.wgsl").into()),
    });
    let max = wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Max,
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("stroke_aa"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(vertex_layout::stroke())],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState { color: max, alpha: max }),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = PathBuf::from(std::env::args().nth(1).ok_or("usage: render_png OUT.png")?);
    let context = GpuContext::new()?;
    let (device, queue) = (context.device(), context.queue());
    let batch = batch();

    // Stroked one pixel wider than the pen: the antialiasing ramp's outer half lies in it.
    let pixels = SIZE as f32 / (2.0 * EXTENT);
    let pen = PEN_PIXELS / pixels;
    let stroke = StrokeOptions::DEFAULT
        .with_width(pen + 1.0 / pixels)
        .with_join(LineJoin::Round)
        .with_caps(LineCap::Round)
        .with_tolerance(0.1 / pixels);
    // The engine: the Béziers and the mesh made on the GPU from the control points.
    let tessellator = Tessellator::new(device)?;
    let mesh = GpuStrokeMesh::new(device, 1 << 16, 1 << 18)?;
    let prepared = tessellator.prepare_stroke(device, queue, &batch, &TessellateOptions::DEFAULT, &stroke, &mesh)?;

    let format = wgpu::TextureFormat::Rgba8Unorm;
    let pipeline = pipeline(device, format);
    let view: [f32; 12] =
        [1.0 / EXTENT, 1.0 / EXTENT, 0.0, 0.0, COLOR[0], COLOR[1], COLOR[2], 1.0, pen * 0.5, pixels, 0.0, 0.0];
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("stroke_aa view"),
        contents: bytemuck::cast_slice(&view),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() }],
    });
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("render_png target"),
        size: wgpu::Extent3d { width: SIZE, height: SIZE, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("render_png readback"),
        size: u64::from(SIZE * SIZE * 4),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });

    // One encoder, one submit: the stroke's compute pass, then the caller's render pass.
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder)?;
    {
        let target = texture.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("render_png"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        prepared.draw(&mut pass, 0)?;
    }
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(SIZE * 4), rows_per_image: None },
        },
        texture.size(),
    );
    queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| drop(sender.send(r)));
    device.poll(wgpu::PollType::wait_indefinitely())?;
    receiver.recv()??;
    // Premultiplied coverage over a white background.
    let rgba: Vec<u8> = slice
        .get_mapped_range()?
        .chunks_exact(4)
        .flat_map(|p| {
            let a = f32::from(p[3]) / 255.0;
            let over = |c: u8| (f32::from(c) + 255.0 * (1.0 - a)).round().min(255.0) as u8;
            [over(p[0]), over(p[1]), over(p[2]), 255]
        })
        .collect();

    let file = std::io::BufWriter::new(std::fs::File::create(&path)?);
    let mut encoder = png::Encoder::new(file, SIZE, SIZE);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&rgba)?;
    let status = prepared.read_status(device, queue)?;
    if status.curves_drawn as usize != batch.len() {
        return Err(format!(
            "the mesh needs {} vertices and {} indices: make it larger",
            status.vertices_needed, status.indices_needed
        )
        .into());
    }
    println!(
        "{}: {} curves stroked on the GPU ({} vertices, {} triangles) and drawn by the caller's pipeline on {}",
        path.display(),
        status.curves_drawn,
        status.vertices_drawn,
        status.indices_drawn / 3,
        context.adapter_info().name
    );
    Ok(())
}
