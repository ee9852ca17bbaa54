//! The GPU stroke mesh (gpu::GpuStroker) against the CPU's (stroke::tessellate): the same
//! vertex count and indices, positions within f32 noise, on every join, cap and end rule; the
//! capacity contract; and a drawn check through a caller's own antialiasing pipeline.

mod common;

use cardinal_tess::gpu::{GpuStrokeMesh, GpuStroker, StrokeStatus};
use cardinal_tess::stroke::{self, LineCap, LineJoin, StrokeMesh, StrokeOptions};
use cardinal_tess::{CurveBatch, Ends, TessellateOptions};

/// A seeded random walk of `n` points.
fn walk(seed: u64, n: usize, step: f32) -> Vec<[f32; 2]> {
    let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    };
    let mut p = [0.0f32, 0.0];
    (0..n)
        .map(|_| {
            p = [p[0] + step * next(), p[1] + step * next()];
            p
        })
        .collect()
}

/// Open and closed walks, a reversal (a cusp at tension 0.5, a join at 0), four equal points
/// (a point segment inside a curve), a dot (points only) and a tight wiggle.
fn batches() -> Vec<CurveBatch> {
    let mut open = CurveBatch::from_curves((0..6).map(|s| walk(s, 12, 10.0)), Ends::Clamp).unwrap();
    open.push_curve(&[[0.0f32, 0.0], [10.0, 0.0], [5.0, 0.0], [5.0, 8.0]], Ends::Clamp).unwrap();
    open.push_curve(&[[0.0f32, 0.0], [4.0, 4.0], [4.0, 4.0], [4.0, 4.0], [4.0, 4.0], [9.0, 0.0]], Ends::Clamp).unwrap();
    open.push_curve(&[[3.0f32, 3.0], [3.0, 3.0], [3.0, 3.0]], Ends::Clamp).unwrap();
    open.push_curve(&[[0.0f32, 0.0], [0.5, 3.0], [1.0, 0.0], [1.5, 3.0], [2.0, 0.0]], Ends::Reflect).unwrap();
    let closed = CurveBatch::from_curves((10..14).map(|s| walk(s, 9, 10.0)), Ends::Closed).unwrap();
    vec![open, closed]
}

fn strokes() -> Vec<StrokeOptions> {
    let base = StrokeOptions::DEFAULT.with_width(3.0).with_tolerance(0.05);
    vec![
        base.with_join(LineJoin::Round).with_caps(LineCap::Round),
        base.with_join(LineJoin::Miter).with_caps(LineCap::Square),
        base.with_join(LineJoin::Bevel).with_start_cap(LineCap::Butt).with_end_cap(LineCap::Round),
        base.with_width(8.0).with_tolerance(0.2).with_miter_limit(1.5),
    ]
}

/// The GPU mesh of `batch`, with `capacity` (vertices, indices) or the CPU mesh's sizes.
fn gpu_mesh(
    batch: &CurveBatch,
    options: &TessellateOptions,
    stroke: &StrokeOptions,
    capacity: Option<(u32, u32)>,
) -> (StrokeMesh, StrokeStatus) {
    let gpu = common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let cpu = stroke::tessellate(batch, options, stroke).unwrap();
    let (v, i) = capacity.unwrap_or((cpu.vertices.len() as u32, cpu.indices.len() as u32));
    let stroker = GpuStroker::new(device).unwrap();
    let output = GpuStrokeMesh::new(device, v, i).unwrap();
    let prepared = stroker.prepare_batch(device, queue, batch, options, stroke, &output).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder);
    queue.submit([encoder.finish()]);
    output.read(device, queue).unwrap()
}

fn assert_same(gpu: &StrokeMesh, cpu: &StrokeMesh, what: &str) {
    assert_eq!(gpu.vertices.len(), cpu.vertices.len(), "{what}: vertex count");
    assert_eq!(gpu.indices, cpu.indices, "{what}: indices");
    let scale = cpu.vertices.iter().flat_map(|v| v.position).fold(1.0f32, |m, x| m.max(x.abs()));
    for (k, (g, c)) in gpu.vertices.iter().zip(&cpu.vertices).enumerate() {
        let close = |a: f32, b: f32| (a - b).abs() <= 2e-5 * scale;
        assert!(
            close(g.position[0], c.position[0]) && close(g.position[1], c.position[1]),
            "{what}: vertex {k} at {:?}, the CPU's at {:?}",
            g.position,
            c.position
        );
        assert_eq!((g.distance, g.segment, g.curve), (c.distance, c.segment, c.curve), "{what}: vertex {k}");
        assert!((g.u - c.u).abs() <= 1e-6, "{what}: vertex {k} u {} vs {}", g.u, c.u);
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn gpu_mesh_equals_the_cpu_mesh() {
    let tensions = [0.5, 0.0, 1.0];
    for (b, batch) in batches().iter().enumerate() {
        for stroke in strokes() {
            for (t, &k) in tensions.iter().enumerate() {
                let mut options = TessellateOptions::DEFAULT.with_tension(k);
                if t == 2 {
                    options = options.with_alpha(0.5);
                }
                let cpu = stroke::tessellate(batch, &options, &stroke).unwrap();
                let (gpu, status) = gpu_mesh(batch, &options, &stroke, None);
                let what = format!("batch {b}, tension {k}, {stroke:?}");
                assert_same(&gpu, &cpu, &what);
                assert_eq!(status.vertices_needed as usize, cpu.vertices.len(), "{what}");
                assert_eq!(status.indices_needed as usize, cpu.indices.len(), "{what}");
                assert_eq!(status.curves_drawn as usize, batch.len(), "{what}");
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_small_output_holds_whole_curves_and_reports_the_need() {
    let batch = &batches()[0];
    let options = TessellateOptions::DEFAULT;
    let stroke = strokes()[0];
    let cpu = stroke::tessellate(batch, &options, &stroke).unwrap();
    let half = (cpu.vertices.len() / 2) as u32;
    let (gpu, status) = gpu_mesh(batch, &options, &stroke, Some((half, cpu.indices.len() as u32)));
    assert_eq!(status.vertices_needed as usize, cpu.vertices.len());
    assert_eq!(status.indices_needed as usize, cpu.indices.len());
    assert!(status.curves_drawn > 0 && (status.curves_drawn as usize) < batch.len(), "{status:?}");
    // The drawn part is the CPU mesh of the first curves_drawn curves, whole.
    let drawn = cpu.vertices.iter().take_while(|v| v.curve < status.curves_drawn).count();
    assert_eq!(status.vertices_drawn as usize, drawn);
    assert!(drawn as u32 <= half);
    let prefix = StrokeMesh {
        vertices: cpu.vertices[..drawn].to_vec(),
        indices: cpu.indices[..status.indices_drawn as usize].to_vec(),
    };
    assert!(prefix.indices.iter().all(|&i| (i as usize) < drawn));
    assert_same(&gpu, &prefix, "the drawn curves");
    // No room for the first curve: nothing drawn, the need still told.
    let (gpu, status) = gpu_mesh(batch, &options, &stroke, Some((4, 6)));
    assert_eq!((status.curves_drawn, status.indices_drawn, gpu.vertices.len()), (0, 0, 0));
    assert_eq!(status.vertices_needed as usize, cpu.vertices.len());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn an_empty_batch_draws_nothing() {
    let batch = CurveBatch::new(cardinal_tess::Dims::D2);
    let (gpu, status) = gpu_mesh(&batch, &TessellateOptions::DEFAULT, &strokes()[0], Some((16, 16)));
    assert_eq!((gpu.vertices.len(), status), (0, StrokeStatus::default()));
}

const SIZE: u32 = 256;

/// The caller's pipeline of examples/stroke_aa.wgsl drawing `draw` into a SIZE x SIZE target;
/// the red channel's coverage per pixel.
fn render(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    view: [f32; 12],
    draw: impl FnOnce(&mut wgpu::RenderPass<'_>),
) -> Vec<u8> {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: None,
        source: wgpu::ShaderSource::Wgsl(include_str!("../examples/stroke_aa.wgsl").into()),
    });
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let max = wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Max,
    };
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: None,
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(cardinal_tess::gpu::stroke_vertex_buffer_layout())],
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
    });
    use wgpu::util::DeviceExt;
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: bytemuck::cast_slice(&view),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() }],
    });
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d { width: SIZE, height: SIZE, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let target = texture.create_view(&Default::default());
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(SIZE * SIZE * 4),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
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
        draw(&mut pass);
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
    slice.map_async(wgpu::MapMode::Read, |r| r.unwrap());
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    let data = slice.get_mapped_range().unwrap();
    data.chunks_exact(4).map(|p| p[0]).collect()
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn drawn_with_a_callers_pipeline_it_covers_what_the_cpu_mesh_does() {
    let batch = CurveBatch::from_curves((0..4).map(|s| walk(s, 10, 8.0)), Ends::Clamp).unwrap();
    let options = TessellateOptions::DEFAULT;
    // The view: data [-40, 40]^2 onto SIZE pixels; a 3-pixel pen stroked 1 pixel wider.
    let pixels = SIZE as f32 / 80.0;
    let pen = 3.0 / pixels;
    let stroke = strokes()[0].with_width(pen + 1.0 / pixels).with_tolerance(0.1 / pixels);
    let view = [1.0 / 40.0, 1.0 / 40.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, pen * 0.5, pixels, 0.0, 0.0];
    let cpu = stroke::tessellate(&batch, &options, &stroke).unwrap();

    let gpu = common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let stroker = GpuStroker::new(device).unwrap();
    let output = GpuStrokeMesh::new(device, cpu.vertices.len() as u32, cpu.indices.len() as u32).unwrap();
    let prepared = stroker.prepare_batch(device, queue, &batch, &options, &stroke, &output).unwrap();
    // Recorded into the caller's encoder, then drawn from the same buffers.
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder);
    queue.submit([encoder.finish()]);
    let from_gpu = render(device, queue, view, |pass| output.draw(pass, 0));

    use wgpu::util::DeviceExt;
    let init = |contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents, usage })
    };
    let vertices = init(bytemuck::cast_slice(&cpu.vertices), wgpu::BufferUsages::VERTEX);
    let indices = init(bytemuck::cast_slice(&cpu.indices), wgpu::BufferUsages::INDEX);
    let from_cpu = render(device, queue, view, |pass| {
        pass.set_vertex_buffer(0, vertices.slice(..));
        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..cpu.indices.len() as u32, 0, 0..1);
    });

    let total = |image: &[u8]| image.iter().map(|&c| f64::from(c) / 255.0).sum::<f64>();
    let (g, c) = (total(&from_gpu), total(&from_cpu));
    assert!(c > 1000.0, "the CPU mesh covers {c} pixels");
    assert!((g - c).abs() <= 0.002 * c, "coverage: GPU mesh {g} pixels, CPU mesh {c}");
    let worst = from_gpu.iter().zip(&from_cpu).map(|(&a, &b)| a.abs_diff(b)).max().unwrap();
    assert!(worst <= 8, "a pixel differs by {worst}/255");
    // Antialiased: edge pixels are partly covered.
    let partial = from_gpu.iter().filter(|&&c| c > 20 && c < 235).count();
    assert!(partial > 200, "{partial} partly covered pixels");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn bad_input_is_a_clear_error() {
    let gpu = common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let stroker = GpuStroker::new(device).unwrap();
    let output = GpuStrokeMesh::new(device, 16, 16).unwrap();
    let options = TessellateOptions::DEFAULT;
    let flat = CurveBatch::from_curves([[[0.0f32, 0.0, 0.0], [1.0, 1.0, 1.0]]], Ends::Clamp).unwrap();
    let err = stroker.prepare_batch(device, queue, &flat, &options, &strokes()[0], &output).unwrap_err();
    assert_eq!(err, cardinal_tess::Error::StrokeNeeds2d(3));
    let batch = &batches()[0];
    let zero_width = StrokeOptions::DEFAULT.with_width(0.0);
    let err = stroker.prepare_batch(device, queue, batch, &options, &zero_width, &output).unwrap_err();
    assert_eq!(err, cardinal_tess::Error::InvalidStrokeWidth(0.0));
    let err = GpuStrokeMesh::new(device, u32::MAX, 16).unwrap_err();
    assert!(err.to_string().contains("storage binding limit"), "{err}");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_walk_too_long_for_the_device_is_told_never_silently_short() {
    // A large curve at a tolerance of 1e-5: its segments take some 80 000 vertices each, past
    // lavapipe's 65535 loop iterations an invocation. The mesh is the CPU's where the device
    // finishes the walk, else the status says u32::MAX and only the whole curves before are drawn.
    let mut batch = CurveBatch::from_curves([walk(1, 4, 10.0)], Ends::Clamp).unwrap();
    batch.push_curve(&[[0.0f32, 0.0], [1e4, 1e4], [2e4, 0.0], [0.0, 5e3]], Ends::Clamp).unwrap();
    let options = TessellateOptions::DEFAULT;
    let stroke = StrokeOptions::DEFAULT.with_width(1.0).with_tolerance(1e-5);
    let cpu = stroke::tessellate(&batch, &options, &stroke).unwrap();
    assert!(cpu.vertices.len() > 100_000, "{} vertices", cpu.vertices.len());
    let (gpu, status) = gpu_mesh(&batch, &options, &stroke, None);
    if status.vertices_needed == u32::MAX {
        eprintln!("this device cut the walk short: {status:?}");
        assert!(status.curves_drawn < 2, "{status:?}");
        let drawn = cpu.vertices.iter().take_while(|v| v.curve < status.curves_drawn).count();
        assert_eq!(gpu.vertices.len(), drawn);
    } else {
        assert_same(&gpu, &cpu, "a long walk");
    }
}
