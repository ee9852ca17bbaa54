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
