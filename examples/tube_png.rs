//! A lit scene of tubes, drawn headless by a real wgpu render pipeline into a PNG: the meshes of
//! `cardinal_tess::tube::tessellate` (on the CPU) in vertex and index buffers, a perspective
//! camera, a depth buffer, one directional light (examples/tube_lit.wgsl: Lambert, ambient,
//! Blinn-Phong) and 4x MSAA resolved before the read-back. Back faces are culled, so a tube
//! wound inside out would show its far wall (and round caps their insides).
//!
//! `cargo run --release --example tube_png -- out.png`

use std::f32::consts::TAU;
use std::path::PathBuf;

use cardinal_tess::gpu::GpuContext;
use cardinal_tess::tube::{self, TubeCap, TubeOptions};
use cardinal_tess::{CurveBatch, Ends, TessellateOptions};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

const SIZE: [u32; 2] = [1024, 640];
const SAMPLES_MSAA: u32 = 4;
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
const BACKGROUND: wgpu::Color = wgpu::Color { r: 0.93, g: 0.94, b: 0.96, a: 1.0 };

/// One tube of the scene: control points, ends, radius and a linear RGB colour.
struct Tube {
    points: Vec<Vec3>,
    ends: Ends,
    radius: f32,
    color: [f32; 3],
}

/// A trefoil (closed), a figure-eight knot (closed), a helix and three smooth random walks
/// (open, with round caps).
fn scene() -> Vec<Tube> {
    let loop_of = |n: usize, f: &dyn Fn(f32) -> Vec3| (0..n).map(|i| f(TAU * i as f32 / n as f32)).collect::<Vec<_>>();
    let trefoil = loop_of(18, &|t| {
        Vec3::new(t.sin() + 2.0 * (2.0 * t).sin(), t.cos() - 2.0 * (2.0 * t).cos(), -(3.0 * t).sin()) * 0.5
            + Vec3::new(-3.1, 0.2, 0.0)
    });
    let figure_eight = loop_of(30, &|t| {
        let r = 2.0 + (2.0 * t).cos();
        Vec3::new(r * (3.0 * t).cos(), r * (3.0 * t).sin(), (4.0 * t).sin()) * 0.42 + Vec3::new(3.1, 0.2, 0.0)
    });
    let helix = (0..=26)
        .map(|i| {
            let t = i as f32 * TAU / 8.0;
            Vec3::new(0.9 * t.cos(), -1.7 + 0.13 * t, 0.9 * t.sin())
        })
        .collect();
    let mut tubes = vec![
        Tube { points: trefoil, ends: Ends::Closed, radius: 0.2, color: [0.85, 0.25, 0.18] },
        Tube { points: figure_eight, ends: Ends::Closed, radius: 0.16, color: [0.15, 0.45, 0.85] },
        Tube { points: helix, ends: Ends::Reflect, radius: 0.13, color: [0.95, 0.7, 0.15] },
    ];
    // Smooth random walks across the front: sums of sines with random phases (xorshift, fixed
    // seed), sampled at 15 control points.
    let mut state = 0x2545f4914f6cdd1du64;
    let mut phase = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32 * TAU
    };
    let colors = [[0.2, 0.7, 0.35], [0.6, 0.3, 0.8], [0.1, 0.65, 0.7]];
    for (k, color) in colors.into_iter().enumerate() {
        let (y0, z0) = (-1.1 + 0.9 * k as f32, 1.5 - 0.5 * k as f32);
        let p = [phase(), phase(), phase(), phase()];
        let points = (0..15)
            .map(|i| {
                let x = -4.3 + 8.6 * i as f32 / 14.0;
                let y = y0 + 0.55 * (0.9 * x + p[0]).sin() + 0.25 * (2.3 * x + p[1]).sin();
                let z = z0 + 0.7 * (0.7 * x + p[2]).sin() + 0.3 * (1.9 * x + p[3]).sin();
                Vec3::new(x, y, z)
            })
            .collect();
        tubes.push(Tube { points, ends: Ends::Reflect, radius: 0.085, color });
    }
    tubes
}

/// The vertex and index arrays the pipeline draws: the tube meshes one after another, with a
/// colour per vertex. The GPU sweep (`Tessellator::prepare_tube`) writes the same attributes
/// interleaved, one `TubeVertex` stream (`gpu::vertex_layout::tube`), and the same indices.
#[derive(Default)]
struct Geometry {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    colors: Vec<[f32; 3]>,
    indices: Vec<u32>,
}

fn geometry(tubes: &[Tube]) -> Result<Geometry, cardinal_tess::Error> {
    let options = TessellateOptions::DEFAULT.with_samples(24);
    let mut all = Geometry::default();
    for t in tubes {
        let batch = CurveBatch::from_curves([t.points.clone()], t.ends)?;
        let tube_options =
            TubeOptions::DEFAULT.with_radius(t.radius).with_radial_segments(40).with_caps(TubeCap::Round);
        let mesh = tube::tessellate(&batch, &options, &tube_options)?;
        let base = all.positions.len() as u32;
        all.indices.extend(mesh.indices.iter().map(|i| base + i));
        all.colors.extend(std::iter::repeat_n(t.color, mesh.vertex_count()));
        all.positions.extend(mesh.positions);
        all.normals.extend(mesh.normals);
    }
    Ok(all)
}

fn pipeline(device: &wgpu::Device) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("tube_lit"),
        source: wgpu::ShaderSource::Wgsl(include_str!("tube_lit.wgsl").into()),
    });
    // Three vec3<f32> streams, one buffer each (locations 0, 1, 2).
    let attributes: [[wgpu::VertexAttribute; 1]; 3] = std::array::from_fn(|location| {
        [wgpu::VertexAttribute { format: wgpu::VertexFormat::Float32x3, offset: 0, shader_location: location as u32 }]
    });
    let buffers = attributes.each_ref().map(|a| {
        Some(wgpu::VertexBufferLayout { array_stride: 12, step_mode: wgpu::VertexStepMode::Vertex, attributes: a })
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("tube_lit"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        // The tube's triangles are counter-clockwise seen from outside.
        primitive: wgpu::PrimitiveState {
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState { count: SAMPLES_MSAA, ..Default::default() },
        multiview_mask: None,
        cache: None,
    })
}

fn target(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    samples: u32,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("tube_png target"),
        size: wgpu::Extent3d { width: SIZE[0], height: SIZE[1], depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// The scene's uniform: view-projection, eye and light direction (tube_lit.wgsl's `Scene`).
fn camera() -> [f32; 24] {
    let eye = Vec3::new(0.0, 2.6, 10.5);
    let view = Mat4::look_at_rh(eye, Vec3::new(0.0, -0.1, 0.0), Vec3::Y);
    // Depth in [0, 1], as wgpu's clip space has it (the GL backend remaps).
    let projection = Mat4::perspective_rh(35f32.to_radians(), SIZE[0] as f32 / SIZE[1] as f32, 2.0, 30.0);
    let light = Vec3::new(-0.45, 0.8, 0.55).normalize();
    let mut uniform = [0.0; 24];
    uniform[..16].copy_from_slice(&(projection * view).to_cols_array());
    uniform[16..19].copy_from_slice(&eye.to_array());
    uniform[20..23].copy_from_slice(&light.to_array());
    uniform
}

/// Maps a MAP_READ buffer and waits for it (blocking: one image, not a frame).
fn read_back(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |mapped| {
        let _ = sender.send(mapped);
    });
    device.poll(wgpu::PollType::wait_indefinitely())?;
    receiver.recv()??;
    let bytes = slice.get_mapped_range()?.to_vec();
    buffer.unmap();
    Ok(bytes)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = PathBuf::from(std::env::args().nth(1).ok_or("usage: tube_png OUT.png")?);
    let context = GpuContext::new()?;
    let (device, queue) = (context.device(), context.queue());
    let geometry = geometry(&scene())?;

    let vertex = |label, data: &[[f32; 3]]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::VERTEX,
        })
    };
    let streams = [
        vertex("tube positions", &geometry.positions),
        vertex("tube normals", &geometry.normals),
        vertex("tube colours", &geometry.colors),
    ];
    let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("tube indices"),
        contents: bytemuck::cast_slice(&geometry.indices),
        usage: wgpu::BufferUsages::INDEX,
    });
    let pipeline = pipeline(device);
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("tube scene"),
        contents: bytemuck::cast_slice(&camera()),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() }],
    });

    let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
    let msaa = target(device, COLOR_FORMAT, SAMPLES_MSAA, attachment);
    let depth = target(device, DEPTH_FORMAT, SAMPLES_MSAA, attachment);
    let resolved = target(device, COLOR_FORMAT, 1, attachment | wgpu::TextureUsages::COPY_SRC);
    // Rows of a texture copy are padded to 256 bytes.
    let row = (SIZE[0] * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("tube_png readback"),
        size: u64::from(row * SIZE[1]),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });

    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let (msaa_view, depth_view) = (msaa.create_view(&Default::default()), depth.create_view(&Default::default()));
        let resolved_view = resolved.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("tube_png"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &msaa_view,
                depth_slice: None,
                resolve_target: Some(&resolved_view),
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(BACKGROUND), store: wgpu::StoreOp::Discard },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        for (slot, buffer) in streams.iter().enumerate() {
            pass.set_vertex_buffer(slot as u32, buffer.slice(..));
        }
        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..geometry.indices.len() as u32, 0, 0..1);
    }
    encoder.copy_texture_to_buffer(
        resolved.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: None },
        },
        resolved.size(),
    );
    queue.submit([encoder.finish()]);
    // Opaque: RGB only, the row padding dropped.
    let rgb: Vec<u8> = read_back(device, &readback)?
        .chunks_exact(row as usize)
        .flat_map(|r| r[..SIZE[0] as usize * 4].chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect::<Vec<_>>())
        .collect();

    let file = std::io::BufWriter::new(std::fs::File::create(&path)?);
    let mut encoder = png::Encoder::new(file, SIZE[0], SIZE[1]);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Best);
    encoder.write_header()?.write_image_data(&rgb)?;
    println!(
        "{}: {} vertices, {} triangles (CPU tube mesh) drawn with 4x MSAA on {} ({:?})",
        path.display(),
        geometry.positions.len(),
        geometry.indices.len() / 3,
        context.adapter_info().name,
        context.adapter_info().backend
    );
    Ok(())
}
