//! The GPU tube mesh (Tessellator::prepare_tube) against the CPU's (tube::tessellate): the same
//! vertex and index counts and indices, positions, normals and texture coordinates within f32
//! noise; checks measured on the GPU mesh itself against an f64 curve of the test's own; the
//! capacity contract; degenerate curves reported by index.

mod common;

use std::sync::OnceLock;

use cardinal_tess::gpu::{GpuTubeMesh, Tessellator, TubeStatus};
use cardinal_tess::tube::{self, Along, TubeCap, TubeMesh, TubeOptions};
use cardinal_tess::{CurveBatch, Ends, Error, TessellateOptions};
use common::tube::{Curve, V, angle, check_watertight, closed_loop, f64s, helix, len, straight_then_s, sub};

fn tessellator(device: &wgpu::Device) -> &'static Tessellator {
    static SHARED: OnceLock<Tessellator> = OnceLock::new();
    SHARED.get_or_init(|| Tessellator::new(device).expect("the tessellator compiles"))
}

/// The GPU mesh of `batch`, with `capacity` (vertices, indices) or the CPU mesh's sizes (or 1
/// when the CPU refuses the batch).
fn gpu_mesh(
    batch: &CurveBatch,
    options: &TessellateOptions,
    tube: &TubeOptions,
    capacity: Option<(u32, u32)>,
) -> (TubeMesh, TubeStatus) {
    let gpu = common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let cpu = tube::tessellate(batch, options, tube).unwrap_or_default();
    let (v, i) = capacity.unwrap_or((cpu.vertex_count() as u32, cpu.indices.len() as u32));
    let output = GpuTubeMesh::new(device, v, i).unwrap();
    let prepared = tessellator(device).prepare_tube(device, queue, batch, options, tube, &output).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder);
    queue.submit([encoder.finish()]);
    output.read(device, queue).unwrap()
}

/// Asserts the GPU mesh is the CPU's: counts and indices equal, the rest within f32 noise of
/// the coordinates' scale (`scale`: the largest |coordinate| plus the radius).
fn assert_same_mesh(gpu: &TubeMesh, cpu: &TubeMesh, scale: f64, what: &str) {
    assert_eq!(gpu.vertex_count(), cpu.vertex_count(), "{what}: vertex count");
    assert_eq!(gpu.indices, cpu.indices, "{what}: indices");
    let worst = |a: &[[f32; 3]], b: &[[f32; 3]]| {
        a.iter().zip(b).enumerate().map(|(i, (p, q))| (len(sub(f64s(*p), f64s(*q))), i)).fold((0.0, 0), |m, e| {
            if e.0 > m.0 { e } else { m }
        })
    };
    let (position, at) = worst(&gpu.positions, &cpu.positions);
    assert!(position <= 2e-5 * scale, "{what}: vertex {at} is {position} off the CPU's (scale {scale})");
    let (normal, at) = worst(&gpu.normals, &cpu.normals);
    eprintln!("{what}: {} vertices, position {position:e}, normal {normal:e}", gpu.vertex_count());
    assert!(normal <= 2e-4, "{what}: normal {at} is {normal} off the CPU's");
    for (i, (a, b)) in gpu.texcoords.iter().zip(&cpu.texcoords).enumerate() {
        for c in 0..2 {
            let d = f64::from((a[c] - b[c]).abs());
            assert!(d <= 2e-5 * (1.0 + f64::from(b[c].abs())), "{what}: texcoord {i} is {a:?}, the CPU's {b:?}");
        }
    }
}

fn scale(batch: &CurveBatch, tube: &TubeOptions) -> f64 {
    common::extent(batch) + f64::from(tube.radius)
}

/// GPU against CPU on `batch` with these options; returns the GPU mesh.
fn check(batch: &CurveBatch, options: &TessellateOptions, tube: &TubeOptions, what: &str) -> TubeMesh {
    let cpu = tube::tessellate(batch, options, tube).unwrap();
    let (gpu, status) = gpu_mesh(batch, options, tube, None);
    assert_eq!(status.curves_drawn as usize, batch.len(), "{what}: every curve drawn");
    assert_eq!(status.first_degenerate, None, "{what}");
    assert_eq!(status.vertices_needed as usize, cpu.vertex_count(), "{what}");
    assert_eq!(status.indices_needed as usize, cpu.indices.len(), "{what}");
    assert_same_mesh(&gpu, &cpu, scale(batch, tube), what);
    gpu
}

/// A seeded random walk of `n` 3D points.
fn walk(seed: u64, n: usize, step: f32) -> Vec<glam::Vec3> {
    let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    };
    let mut p = glam::Vec3::ZERO;
    (0..n)
        .map(|_| {
            p += glam::Vec3::new(next(), next(), next()) * step;
            p
        })
        .collect()
}

fn batches() -> Vec<(&'static str, CurveBatch)> {
    let mut open = CurveBatch::from_curves((0..5).map(|s| walk(s, 9, 1.0)), Ends::Reflect).unwrap();
    open.push_curve(&helix().batch().coords().chunks(3).map(glam::Vec3::from_slice).collect::<Vec<_>>(), Ends::Clamp)
        .unwrap();
    let closed = CurveBatch::from_curves((5..9).map(|s| walk(s, 7, 1.0)), Ends::Closed).unwrap();
    let flat = CurveBatch::from_curves(
        [
            vec![glam::Vec2::new(0.0, 0.0), glam::Vec2::new(1.0, 1.0), glam::Vec2::new(2.0, 0.0), glam::Vec2::new(3.0, 2.0)],
            vec![glam::Vec2::new(0.0, 0.0), glam::Vec2::new(4.0, 0.0), glam::Vec2::new(4.0, 3.0)],
        ],
        Ends::Reflect,
    )
    .unwrap();
    let flat_closed =
        CurveBatch::from_curves([[glam::Vec2::ZERO, glam::Vec2::X, glam::Vec2::ONE, glam::Vec2::Y]], Ends::Closed).unwrap();
    vec![
        ("open 3D walks and a helix", open),
        ("closed 3D walks", closed),
        ("open 2D", flat),
        ("closed 2D square", flat_closed),
        ("straight run then an S", straight_then_s().batch()),
        ("closed twisted loop", closed_loop().batch()),
    ]
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_gpu_mesh_is_the_cpus_for_every_cap_and_texture_mode() {
    drop(common::gpu());
    for (name, batch) in batches() {
        for caps in [TubeCap::None, TubeCap::Flat, TubeCap::Round] {
            for (radial, along) in [(8, Along::ArcLength), (5, Along::SegmentU), (3, Along::ArcLength)] {
                let tube = TubeOptions::DEFAULT.with_radius(0.3).with_radial_segments(radial).with_caps(caps).with_along(along);
                let options = TessellateOptions::DEFAULT.with_samples(12);
                check(&batch, &options, &tube, &format!("{name}, {caps:?}, N {radial}, {along:?}"));
            }
        }
    }
}
