//! The GPU stroke mesh against the CPU's (stroke::tessellate): the engine's
//! (gpu::Tessellator::prepare_stroke, Béziers made on the GPU from the control points) with the
//! same vertex count and indices, positions within f32 noise, on every join, cap, end rule,
//! tension and parameterization; its Béziers against bezier::to_bezier's; moving points and
//! updates (no GPU buffer made on the same topology); caller-supplied Béziers (GpuStroker); the
//! capacity contract; and a drawn check through a caller's own antialiasing pipeline.

use std::sync::OnceLock;

use cardinal_tess::bezier::to_bezier;
use cardinal_tess::gpu::{GpuStrokeMesh, GpuStroker, PreparedStroke, Status, Tessellator};
use cardinal_tess::stroke::{self, LineCap, LineJoin, StrokeMesh, StrokeOptions};
use cardinal_tess::{CurveBatch, Ends, Error, TessellateOptions};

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

/// Open walks (clamped, reflected, phantom ends) and closed ones, a reversal (a cusp at tension
/// 0.5, a join at 0), four equal points (a point segment inside a curve), a dot (points only),
/// repeated points in a closed curve and a tight wiggle.
fn batches() -> Vec<CurveBatch> {
    let mut open = CurveBatch::from_curves((0..6).map(|s| walk(s, 12, 10.0)), Ends::Clamp).unwrap();
    open.push_curve(&[[0.0f32, 0.0], [10.0, 0.0], [5.0, 0.0], [5.0, 8.0]], Ends::Clamp).unwrap();
    open.push_curve(&[[0.0f32, 0.0], [4.0, 4.0], [4.0, 4.0], [4.0, 4.0], [4.0, 4.0], [9.0, 0.0]], Ends::Clamp).unwrap();
    open.push_curve(&[[3.0f32, 3.0], [3.0, 3.0], [3.0, 3.0]], Ends::Clamp).unwrap();
    open.push_curve(&[[0.0f32, 0.0], [0.5, 3.0], [1.0, 0.0], [1.5, 3.0], [2.0, 0.0]], Ends::Reflect).unwrap();
    open.push_curve(&walk(20, 9, 6.0), Ends::Reflect).unwrap();
    open.push_curve(&walk(21, 10, 6.0), Ends::Phantom).unwrap();
    let mut closed = CurveBatch::from_curves((10..14).map(|s| walk(s, 9, 10.0)), Ends::Closed).unwrap();
    closed.push_curve(&[[0.0f32, 0.0], [6.0, 0.0], [6.0, 0.0], [6.0, 5.0], [0.0, 5.0]], Ends::Closed).unwrap();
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

/// Tension 0, 0.5 and 1, each uniform, centripetal and chordal.
fn shapes() -> Vec<TessellateOptions> {
    let mut shapes = Vec::new();
    for k in [0.0, 0.5, 1.0] {
        for alpha in [0.0, 0.5, 1.0] {
            shapes.push(TessellateOptions::DEFAULT.with_tension(k).with_alpha(alpha));
        }
    }
    shapes
}

/// The engine of this test binary, on the shared device.
fn engine(device: &wgpu::Device) -> &'static Tessellator {
    static ENGINE: OnceLock<Tessellator> = OnceLock::new();
    ENGINE.get_or_init(|| Tessellator::new(device).unwrap())
}

/// Records `prepared` into `output` and reads the mesh back.
fn record_and_read(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    prepared: &PreparedStroke,
    output: &GpuStrokeMesh,
) -> (StrokeMesh, Status) {
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    output.read(device, queue).unwrap()
}

/// The engine's mesh of `batch`, with `capacity` (vertices, indices) or the CPU mesh's sizes.
fn gpu_mesh(
    batch: &CurveBatch,
    options: &TessellateOptions,
    stroke: &StrokeOptions,
    capacity: Option<(u32, u32)>,
) -> (StrokeMesh, Status) {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let cpu = stroke::tessellate(batch, options, stroke).unwrap();
    let (v, i) = capacity.unwrap_or((cpu.vertices.len() as u32, cpu.indices.len() as u32));
    let output = GpuStrokeMesh::new(device, v, i).unwrap();
    let prepared = engine(device).prepare_stroke(device, queue, batch, options, stroke, &output).unwrap();
    record_and_read(device, queue, &prepared, &output)
}

/// Same vertex count and indices; per vertex the same distance, segment and curve, u within
/// 1e-6 and the position within f32 noise: 2e-5 of the mesh's extent, plus, for an outline
/// vertex (at F(u) plus or minus h times the unit normal), 2e-3 of h for its direction. A
/// direction is normalize(F'(u)), and where the walk closes in on a cusp F' is a small
/// difference of large terms: there an ulp of the Béziers (the GPU's f32 ones, the CPU's
/// f64 ones rounded) turns it by some 1e-3 radians.
fn assert_same(gpu: &StrokeMesh, cpu: &StrokeMesh, what: &str) {
    assert_eq!(gpu.vertices.len(), cpu.vertices.len(), "{what}: vertex count");
    assert_eq!(gpu.indices, cpu.indices, "{what}: indices");
    let scale = cpu.vertices.iter().flat_map(|v| v.position).fold(1.0f32, |m, x| m.max(x.abs()));
    for (k, (g, c)) in gpu.vertices.iter().zip(&cpu.vertices).enumerate() {
        let near = 2e-5 * scale + 2e-3 * c.distance.abs();
        let close = |a: f32, b: f32| (a - b).abs() <= near;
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

/// The mesh of `prepared` (recorded into `output`) is the CPU's of `batch`, all of it drawn.
fn assert_cpu_mesh(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    prepared: &PreparedStroke,
    output: &GpuStrokeMesh,
    (batch, options, stroke): (&CurveBatch, &TessellateOptions, &StrokeOptions),
    what: &str,
) {
    let cpu = stroke::tessellate(batch, options, stroke).unwrap();
    let (gpu, status) = record_and_read(device, queue, prepared, output);
    assert_same(&gpu, &cpu, what);
    assert_eq!(status.vertices_needed as usize, cpu.vertices.len(), "{what}");
    assert_eq!(status.indices_needed as usize, cpu.indices.len(), "{what}");
    assert_eq!(status.curves_drawn as usize, batch.len(), "{what}");
    assert!(status.is_complete() && status.first_degenerate.is_none(), "{what}: {status:?}");
}

/// An output that holds the CPU mesh of every shape and stroke of `batch`.
fn roomy_output(device: &wgpu::Device, batch: &CurveBatch) -> GpuStrokeMesh {
    let (mut v, mut i) = (0, 0);
    for stroke in strokes() {
        for options in shapes() {
            let cpu = stroke::tessellate(batch, &options, &stroke).unwrap();
            (v, i) = (v.max(cpu.vertices.len()), i.max(cpu.indices.len()));
        }
    }
    GpuStrokeMesh::new(device, v as u32, i as u32).unwrap()
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn engine_mesh_from_control_points_equals_the_cpu_mesh() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let engine = engine(device);
    for (b, batch) in batches().iter().enumerate() {
        let output = roomy_output(device, batch);
        let (first_shape, first_stroke) = (TessellateOptions::DEFAULT, strokes()[0]);
        let mut prepared = engine.prepare_stroke(device, queue, batch, &first_shape, &first_stroke, &output).unwrap();
        assert!(prepared.is_from_control_points());
        let buffers = prepared.buffers_created();
        for stroke in strokes() {
            for options in shapes() {
                // The same curves: only parameters are written.
                prepared.update(device, queue, batch, &options, &stroke, &output).unwrap();
                let what = format!("batch {b}, tension {}, alpha {}, {stroke:?}", options.tension, options.alpha);
                assert_cpu_mesh(device, queue, &prepared, &output, (batch, &options, &stroke), &what);
            }
        }
        assert_eq!(prepared.buffers_created(), buffers, "batch {b}: no GPU buffer made by same-topology updates");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn gpu_beziers_are_to_beziers_within_f32_noise() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let engine = engine(device);
    let stroke = strokes()[0];
    for (b, batch) in batches().iter().enumerate() {
        let output = roomy_output(device, batch);
        let mut prepared =
            engine.prepare_stroke(device, queue, batch, &TessellateOptions::DEFAULT, &stroke, &output).unwrap();
        let scale = crate::common::extent(batch) as f32;
        for options in shapes() {
            prepared.update(device, queue, batch, &options, &stroke, &output).unwrap();
            record_and_read(device, queue, &prepared, &output);
            let found = prepared.read_segments(device, queue).unwrap();
            let expected = to_bezier(batch, &options).unwrap();
            assert_eq!(found.len(), expected.len(), "batch {b}: segments");
            for (s, got) in found.iter().enumerate() {
                let want = expected.segment(s).unwrap();
                let what = format!("batch {b}, tension {}, alpha {}, segment {s}", options.tension, options.alpha);
                // B0 and B3 are control points, bit for bit; B1 and B2 within f32 noise.
                for end in [0, 3] {
                    assert_eq!(got[end].map(f32::to_bits), [want[end][0].to_bits(), want[end][1].to_bits()], "{what}");
                }
                for inner in [1, 2] {
                    for c in 0..2 {
                        let error = (got[inner][c] - want[inner][c]).abs();
                        assert!(
                            error <= 4e-6 * scale,
                            "{what}: B{inner} {:?}, to_bezier's {:?}",
                            got[inner],
                            want[inner]
                        );
                    }
                }
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn update_points_moves_the_mesh_and_makes_no_buffer() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let engine = engine(device);
    let stroke = strokes()[1];
    for (b, batch) in batches().iter().enumerate() {
        let options = TessellateOptions::DEFAULT.with_alpha(0.5);
        let mut moved = batch.clone();
        let coords: Vec<f32> = batch.coords().iter().enumerate().map(|(i, &v)| v * 1.25 + (i % 7) as f32).collect();
        moved.set_coords(&coords).unwrap();
        let output = roomy_output(device, &moved);
        let mut prepared = engine.prepare_stroke(device, queue, batch, &options, &stroke, &output).unwrap();
        assert_cpu_mesh(device, queue, &prepared, &output, (batch, &options, &stroke), &format!("batch {b}"));
        let buffers = prepared.buffers_created();
        prepared.update_points(queue, &coords).unwrap();
        assert_cpu_mesh(device, queue, &prepared, &output, (&moved, &options, &stroke), &format!("batch {b} moved"));
        assert_eq!(prepared.buffers_created(), buffers, "batch {b}: update_points makes no GPU buffer");
        // Back again, and bad coordinates refused before anything is written.
        prepared.update_points(queue, batch.coords()).unwrap();
        let err = prepared.update_points(queue, &coords[1..]).unwrap_err();
        assert!(matches!(err, Error::CoordinateCountChanged { .. }), "{err}");
        let mut bad = batch.coords().to_vec();
        bad[3] = f32::NAN;
        let err = prepared.update_points(queue, &bad).unwrap_err();
        assert!(matches!(err, Error::NonFinitePoint { curve: 0, point: 1, .. }), "{err}");
        assert_cpu_mesh(device, queue, &prepared, &output, (batch, &options, &stroke), &format!("batch {b} back"));
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn update_rebuilds_a_stroke_for_new_curves_and_rebinds_a_new_output() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let engine = engine(device);
    let [open, closed] = <[CurveBatch; 2]>::try_from(batches()).unwrap();
    let (options, stroke) = (TessellateOptions::DEFAULT, strokes()[0]);
    let output = roomy_output(device, &open);
    let mut prepared = engine.prepare_stroke(device, queue, &open, &options, &stroke, &output).unwrap();
    assert_cpu_mesh(device, queue, &prepared, &output, (&open, &options, &stroke), "open");
    // New curves (fewer segments): a rebuild in the buffers it has.
    let buffers = prepared.buffers_created();
    prepared.update(device, queue, &closed, &options, &stroke, &output).unwrap();
    assert_cpu_mesh(device, queue, &prepared, &output, (&closed, &options, &stroke), "closed after open");
    assert_eq!(prepared.buffers_created(), buffers, "a smaller topology fits the buffers it has");
    let mut bigger = open.clone();
    for s in 30..60 {
        bigger.push_curve(&walk(s, 40, 5.0), Ends::Clamp).unwrap();
    }
    // A too-small output tells what it needs; one grown to it is bound with no stroke buffer made.
    prepared.update(device, queue, &bigger, &options, &stroke, &output).unwrap();
    let (_, status) = record_and_read(device, queue, &prepared, &output);
    let cpu = stroke::tessellate(&bigger, &options, &stroke).unwrap();
    assert_eq!(status.vertices_needed as usize, cpu.vertices.len());
    assert!((status.curves_drawn as usize) < bigger.len(), "{status:?}");
    let grown = GpuStrokeMesh::new(device, status.vertices_needed, status.indices_needed).unwrap();
    let buffers = prepared.buffers_created();
    prepared.update(device, queue, &bigger, &options, &stroke, &grown).unwrap();
    assert_eq!(prepared.buffers_created(), buffers, "a new output on the same curves makes no stroke buffer");
    assert_cpu_mesh(device, queue, &prepared, &grown, (&bigger, &options, &stroke), "bigger, grown output");
    // Bad input changes nothing.
    let flat = CurveBatch::from_curves([[[0.0f32, 0.0, 0.0], [1.0, 1.0, 1.0]]], Ends::Clamp).unwrap();
    let err = prepared.update(device, queue, &flat, &options, &stroke, &grown).unwrap_err();
    assert_eq!(err, Error::StrokeNeeds2d(3));
    let bad = StrokeOptions::DEFAULT.with_miter_limit(0.5);
    let err = prepared.update(device, queue, &bigger, &options, &bad, &grown).unwrap_err();
    assert_eq!(err, Error::InvalidMiterLimit(0.5));
    assert_cpu_mesh(device, queue, &prepared, &grown, (&bigger, &options, &stroke), "after refused updates");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn callers_own_beziers_stroke_as_the_cpu_strokes_them() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let stroker = GpuStroker::new(device).unwrap();
    for (b, batch) in batches().iter().enumerate() {
        // Béziers of the caller's: the curves' own, mapped by an affine map (as to pixels).
        let mut beziers = to_bezier(batch, &TessellateOptions::DEFAULT.with_tension(0.3)).unwrap();
        beziers.map_2d(|[x, y]| [3.0 * x + 10.0, 7.0 - 3.0 * y]);
        let closed: Vec<bool> = batch.ends().iter().map(|&e| e == Ends::Closed).collect();
        for stroke in strokes() {
            let mut cpu = StrokeMesh::new();
            stroke::stroke_beziers(&beziers, &closed, &stroke, &mut cpu).unwrap();
            let output = GpuStrokeMesh::new(device, cpu.vertices.len() as u32, cpu.indices.len() as u32).unwrap();
            let mut prepared = stroker.prepare(device, queue, &beziers, &closed, &stroke, &output).unwrap();
            assert!(!prepared.is_from_control_points());
            let (gpu_mesh, status) = record_and_read(device, queue, &prepared, &output);
            assert_same(&gpu_mesh, &cpu, &format!("batch {b}, {stroke:?}"));
            assert_eq!(status.curves_drawn as usize, batch.len());
            let err = prepared.update_points(queue, batch.coords()).unwrap_err();
            assert_eq!(err, Error::StrokeFromBeziers);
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
    assert!(!status.is_complete());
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
    assert_eq!((gpu.vertices.len(), status), (0, Status::default()));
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
        source: wgpu::ShaderSource::Wgsl(include_str!("../../examples/stroke_aa.wgsl").into()),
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
            buffers: &[Some(cardinal_tess::gpu::vertex_layout::stroke())],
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

    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let output = GpuStrokeMesh::new(device, cpu.vertices.len() as u32, cpu.indices.len() as u32).unwrap();
    let prepared = engine(device).prepare_stroke(device, queue, &batch, &options, &stroke, &output).unwrap();
    // Recorded into the caller's encoder, then drawn from the same buffers.
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    let from_gpu = render(device, queue, view, |pass| prepared.draw(pass, 0).unwrap());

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
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let engine = engine(device);
    let output = GpuStrokeMesh::new(device, 16, 16).unwrap();
    let options = TessellateOptions::DEFAULT;
    let flat = CurveBatch::from_curves([[[0.0f32, 0.0, 0.0], [1.0, 1.0, 1.0]]], Ends::Clamp).unwrap();
    let err = engine.prepare_stroke(device, queue, &flat, &options, &strokes()[0], &output).unwrap_err();
    assert_eq!(err, Error::StrokeNeeds2d(3));
    let batch = &batches()[0];
    let zero_width = StrokeOptions::DEFAULT.with_width(0.0);
    let err = engine.prepare_stroke(device, queue, batch, &options, &zero_width, &output).unwrap_err();
    assert_eq!(err, Error::InvalidStrokeWidth(0.0));
    let err = engine.prepare_stroke(device, queue, batch, &options.with_tension(2.0), &strokes()[0], &output);
    assert!(matches!(err, Err(Error::InvalidTension(_))), "{err:?}");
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

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_stroke_into_ranges_of_the_callers_buffers_is_the_same_mesh_and_touches_nothing_else() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let batch = crate::common::sample_batch(6, 2, 31);
    let (options, stroke) = (TessellateOptions::DEFAULT, StrokeOptions::DEFAULT.with_width(0.3));
    let cpu = stroke::tessellate(&batch, &options, &stroke).unwrap();
    let (v, i) = (cpu.vertices.len() as u64, cpu.indices.len() as u64);
    let own = GpuStrokeMesh::new(device, v as u32, i as u32).unwrap();
    let prepared = engine(device).prepare_stroke(device, queue, &batch, &options, &stroke, &own).unwrap();
    let (expected, _) = record_and_read(device, queue, &prepared, &own);
    let align = u64::from(device.limits().min_storage_buffer_offset_alignment);
    use wgpu::BufferUsages as U;
    let usage = U::STORAGE | U::VERTEX | U::INDEX | U::COPY_SRC | U::COPY_DST;
    let make = |size: u64| {
        let buffer =
            device.create_buffer(&wgpu::BufferDescriptor { label: None, size, usage, mapped_at_creation: false });
        queue.write_buffer(&buffer, 0, &vec![0xAB; size as usize]);
        buffer
    };
    let (vertices, indices) = (make(align + v * 24), make(2 * align + i * 4 + 8));
    assert_eq!(
        GpuStrokeMesh::in_buffers(device, (&vertices, 4), (&indices, 0)).unwrap_err(),
        cardinal_tess::Error::OutputMisaligned(4)
    );
    let theirs = GpuStrokeMesh::in_buffers(device, (&vertices, align), (&indices, 2 * align)).unwrap();
    assert_eq!((theirs.vertex_capacity(), theirs.index_capacity()), (v as u32, i as u32 + 2));
    let mut prepared = prepared;
    prepared.update(device, queue, &batch, &options, &stroke, &theirs).unwrap();
    let (got, status) = record_and_read(device, queue, &prepared, &theirs);
    assert!(status.is_complete(), "{status:?}");
    assert_eq!(bytemuck::cast_slice::<_, u8>(&got.vertices), bytemuck::cast_slice::<_, u8>(&expected.vertices));
    assert_eq!(got.indices, expected.indices);
    let all = |b: &wgpu::Buffer| cardinal_tess::internals::read_prefix::<u8>(device, queue, b, b.size()).unwrap();
    let (vertex_bytes, index_bytes) = (all(&vertices), all(&indices));
    assert!(vertex_bytes[..align as usize].iter().all(|&b| b == 0xAB), "nothing before the vertices");
    assert!(index_bytes[..2 * align as usize].iter().all(|&b| b == 0xAB), "nothing before the indices");
    assert!(index_bytes[(2 * align + i * 4) as usize..].iter().all(|&b| b == 0xAB), "nothing past them");
    let parts = prepared.draw_parts().unwrap();
    assert_eq!((parts.vertices.size(), parts.indices.size()), (v * 24, (i + 2) * 4));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_gpu_stroke_is_the_cpus_at_every_scale() {
    // Power-of-two scales near 1e-30, 1e-20, 1, 1e20 and 1e29 (exact).
    let mut batch = CurveBatch::new(cardinal_tess::Dims::D2);
    batch.push_curve(&[[0.0f32, 0.0], [1.0, 1.0], [-1.0, 1.0]], Ends::Clamp).unwrap();
    batch.push_curve(&[[0.0f32, 0.0], [3.0, 0.5], [0.2, 0.1], [2.0, 2.0]], Ends::Closed).unwrap();
    let options = TessellateOptions::DEFAULT;
    for k in [-100, -66, 0, 66, 96] {
        let s = 2f32.powi(k);
        let coords: Vec<f32> = batch.coords().iter().map(|&v| v * s).collect();
        let mut scaled = batch.clone();
        scaled.set_coords(&coords).unwrap();
        let stroke = StrokeOptions::DEFAULT.with_width(0.1 * s).with_tolerance(1e-3 * s).with_join(LineJoin::Round);
        let cpu = stroke::tessellate(&scaled, &options, &stroke).unwrap();
        let (gpu, status) = gpu_mesh(&scaled, &options, &stroke, None);
        assert!(status.is_complete(), "2^{k}: {status:?}");
        assert_eq!(gpu.indices, cpu.indices, "2^{k}: indices");
        assert_same(&gpu, &cpu, &format!("2^{k}"));
    }
}
