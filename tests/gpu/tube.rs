//! The GPU tube mesh (Tessellator::prepare_tube) against the CPU's (tube::tessellate): the same
//! vertex and index counts and indices, positions, normals and texture coordinates within f32
//! noise; checks measured on the GPU mesh itself against an f64 curve of the test's own; the
//! capacity contract; degenerate curves reported by index.

use std::sync::OnceLock;

use crate::common::tube::{angle, check_watertight, closed_loop, dot, f64s, helix, len, rings, straight_then_s, sub};
use cardinal_tess::gpu::{GpuTubeMesh, PreparedTube, Status, Tessellator};
use cardinal_tess::tube::{self, Along, TubeCap, TubeMesh, TubeOptions};
use cardinal_tess::{CurveBatch, Ends, Error, TessellateOptions};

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
) -> (TubeMesh, Status) {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let cpu = tube::tessellate(batch, options, tube).unwrap_or_default();
    let (v, i) = capacity.unwrap_or((cpu.vertex_count() as u32, cpu.indices.len() as u32));
    let output = GpuTubeMesh::new(device, v, i).unwrap();
    let prepared = tessellator(device).prepare_tube(device, queue, batch, options, tube, &output).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    output.read(device, queue).unwrap()
}

/// Asserts the GPU mesh is the CPU's: counts and indices equal, the rest within f32 noise of
/// the coordinates' scale (`scale`: the largest |coordinate| plus the radius).
fn assert_same_mesh(gpu: &TubeMesh, cpu: &TubeMesh, scale: f64, what: &str) {
    assert_eq!(gpu.vertex_count(), cpu.vertex_count(), "{what}: vertex count");
    assert_eq!(gpu.indices, cpu.indices, "{what}: indices");
    let worst = |a: &[[f32; 3]], b: &[[f32; 3]]| {
        a.iter()
            .zip(b)
            .enumerate()
            .map(|(i, (p, q))| (len(sub(f64s(*p), f64s(*q))), i))
            .fold((0.0, 0), |m, e| if e.0 > m.0 { e } else { m })
    };
    let (position, at) = worst(&gpu.positions, &cpu.positions);
    assert!(position <= 2e-5 * scale, "{what}: vertex {at} is {position} off the CPU's (scale {scale})");
    let (normal, at) = worst(&gpu.normals, &cpu.normals);
    assert!(normal <= 2e-4, "{what}: normal {at} is {normal} off the CPU's");
    for (i, (a, b)) in gpu.texcoords.iter().zip(&cpu.texcoords).enumerate() {
        for c in 0..2 {
            let d = f64::from((a[c] - b[c]).abs());
            assert!(d <= 2e-5 * (1.0 + f64::from(b[c].abs())), "{what}: texcoord {i} is {a:?}, the CPU's {b:?}");
        }
    }
}

fn scale(batch: &CurveBatch, tube: &TubeOptions) -> f64 {
    crate::common::extent(batch) + f64::from(tube.radius)
}

/// GPU against CPU on `batch` with these options; returns the GPU mesh.
fn check(batch: &CurveBatch, options: &TessellateOptions, tube: &TubeOptions, what: &str) -> TubeMesh {
    let cpu = tube::tessellate(batch, options, tube).unwrap();
    let (gpu, status) = gpu_mesh(batch, options, tube, None);
    assert_eq!(status.curves_drawn as usize, batch.len(), "{what}: every curve drawn");
    assert_eq!(status.first_degenerate, None, "{what}");
    assert!(status.is_complete(), "{what}");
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
            vec![
                glam::Vec2::new(0.0, 0.0),
                glam::Vec2::new(1.0, 1.0),
                glam::Vec2::new(2.0, 0.0),
                glam::Vec2::new(3.0, 2.0),
            ],
            vec![glam::Vec2::new(0.0, 0.0), glam::Vec2::new(4.0, 0.0), glam::Vec2::new(4.0, 3.0)],
        ],
        Ends::Reflect,
    )
    .unwrap();
    let flat_closed =
        CurveBatch::from_curves([[glam::Vec2::ZERO, glam::Vec2::X, glam::Vec2::ONE, glam::Vec2::Y]], Ends::Closed)
            .unwrap();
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
    drop(crate::common::gpu());
    for (name, batch) in batches() {
        for caps in [TubeCap::None, TubeCap::Flat, TubeCap::Round] {
            for (radial, along) in [(8, Along::ArcLength), (5, Along::SegmentU), (3, Along::ArcLength)] {
                let tube = TubeOptions::DEFAULT
                    .with_radius(0.3)
                    .with_radial_segments(radial)
                    .with_caps(caps)
                    .with_along(along);
                let options = TessellateOptions::DEFAULT.with_samples(12);
                check(&batch, &options, &tube, &format!("{name}, {caps:?}, N {radial}, {along:?}"));
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn zero_speed_points_take_the_cpus_bisectors() {
    drop(crate::common::gpu());
    // Tension 0 stops at every control point (a zero tangent at each segment's ends), open and
    // closed (the bisector wraps round the seam); repeated points make whole segments of zero
    // tangents whose neighbours lie segments away. (At tension 0.5 repeated points reverse the
    // tangent exactly, a turn of 180 degrees that has no least rotation: double reflection
    // picks one from rounding there, so f64 and f32 frames part; these curves run at 0 only.)
    let open = straight_then_s().batch();
    let closed = CurveBatch::from_curves((20..23).map(|s| walk(s, 6, 1.0)), Ends::Closed).unwrap();
    let b = glam::Vec3::new(4.0, 4.0, 1.0);
    let mut repeated =
        CurveBatch::from_curves([[glam::Vec3::ZERO, b, b, b, glam::Vec3::new(9.0, 0.0, 2.0)]], Ends::Clamp).unwrap();
    let p = glam::Vec3::new(1.0, 2.0, 3.0);
    repeated.push_curve(&[p, p, p, p + glam::Vec3::X, p + glam::Vec3::X], Ends::Closed).unwrap();
    repeated.push_curve(&[p, p, p + glam::Vec3::Y, p + glam::Vec3::Y, p + glam::Vec3::Z], Ends::Reflect).unwrap();
    for (name, batch, tensions) in
        [("open", open, &[0.0, 0.5][..]), ("closed", closed, &[0.0, 0.5]), ("repeated points", repeated, &[0.0])]
    {
        for &tension in tensions {
            let options = TessellateOptions::DEFAULT.with_tension(tension).with_samples(8);
            for caps in [TubeCap::None, TubeCap::Round] {
                let tube = TubeOptions::DEFAULT.with_radius(0.1).with_radial_segments(7).with_caps(caps);
                let m = check(&batch, &options, &tube, &format!("{name}, tension {tension}, {caps:?}"));
                assert!(m.positions.iter().chain(&m.normals).flatten().all(|v| v.is_finite()));
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn coincident_samples_with_different_tangents_keep_the_frames_a_rotation() {
    drop(crate::common::gpu());
    // One sample a segment over a repeated point: both samples of the segment B -> B lie at B
    // with different tangents, where the step has no chord to reflect in. A single reflection
    // there would turn every later ring by -theta instead of theta on the GPU (its frames are
    // rotated per segment); so would a closed curve whose first point is repeated at its end.
    let (a, b, c, d) = (
        glam::Vec3::ZERO,
        glam::Vec3::new(3.0, 1.0, 0.5),
        glam::Vec3::new(4.0, 5.0, -1.0),
        glam::Vec3::new(8.0, 4.0, 2.0),
    );
    let open = CurveBatch::from_curves([[a, b, b, c, d, c + glam::Vec3::Z]], Ends::Reflect).unwrap();
    let closed = CurveBatch::from_curves([[a, b, c, d, a]], Ends::Closed).unwrap();
    for (name, batch) in [("open", open), ("closed", closed)] {
        for samples in [1, 2] {
            let options = TessellateOptions::DEFAULT.with_tension(0.5).with_samples(samples);
            let tube = TubeOptions::DEFAULT.with_radius(0.1).with_radial_segments(9);
            check(&batch, &options, &tube, &format!("{name}, {samples} samples a segment"));
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn huge_and_tiny_coordinates_stay_finite_and_the_cpus() {
    drop(crate::common::gpu());
    // Chords past 1.8e19 overflow a squared length in f32, and below 4e-23 it underflows: the
    // frames and arc lengths must not (the CPU's are f64).
    for scale in [1e25f32, 1e-25] {
        let curves = (60..63).map(|s| walk(s, 7, 1.0).into_iter().map(|p| p * scale).collect::<Vec<_>>());
        let curves: Vec<Vec<glam::Vec3>> = curves.collect();
        for ends in [Ends::Reflect, Ends::Closed] {
            let batch = CurveBatch::from_curves(curves.clone(), ends).unwrap();
            let tube = TubeOptions::DEFAULT.with_radius(0.05 * scale).with_radial_segments(6);
            let m =
                check(&batch, &TessellateOptions::DEFAULT.with_samples(4), &tube, &format!("scale {scale}, {ends:?}"));
            assert!(
                m.positions
                    .iter()
                    .chain(&m.normals)
                    .flatten()
                    .chain(m.texcoords.iter().flatten())
                    .all(|v| v.is_finite())
            );
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn tolerance_mode_and_non_uniform_knots_are_the_cpus() {
    drop(crate::common::gpu());
    let batch = CurveBatch::from_curves((40..46).map(|s| walk(s, 10, 2.0)), Ends::Reflect).unwrap();
    let closed = CurveBatch::from_curves((46..49).map(|s| walk(s, 8, 2.0)), Ends::Closed).unwrap();
    for batch in [&batch, &closed] {
        for tube in [
            TubeOptions::DEFAULT.with_radius(0.2).with_tolerance(1e-3).with_caps(TubeCap::Round),
            TubeOptions::DEFAULT.with_radius(0.5).with_tolerance(0.02).with_caps(TubeCap::Flat),
        ] {
            check(batch, &TessellateOptions::DEFAULT, &tube, &format!("tolerance {:?}", tube.tolerance));
        }
        let centripetal = TessellateOptions::DEFAULT.with_alpha(0.5).with_samples(10);
        check(batch, &centripetal, &TubeOptions::DEFAULT.with_radius(0.2), "centripetal");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn long_curves_and_long_segments_stay_the_cpus() {
    drop(crate::common::gpu());
    // Frames over 16 000 samples in one curve, and a segment at the largest sample count: one
    // invocation walks it whole, within lavapipe's 65535 loop iterations.
    let long = CurveBatch::from_curves([walk(50, 250, 1.0)], Ends::Closed).unwrap();
    let tube = TubeOptions::DEFAULT.with_radius(0.05).with_radial_segments(6);
    check(&long, &TessellateOptions::DEFAULT.with_samples(64), &tube, "250 segments of 64");
    let short = CurveBatch::from_curves([walk(51, 3, 1.0)], Ends::Reflect).unwrap();
    let largest = cardinal_tess::gpu::MAX_TUBE_SEGMENT_SAMPLES - 1;
    check(
        &short,
        &TessellateOptions::DEFAULT.with_samples(largest),
        &tube.with_caps(TubeCap::Flat),
        "largest segments",
    );
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_degenerate_curve_is_reported_by_index_and_nothing_from_it_on_is_drawn() {
    drop(crate::common::gpu());
    let p = glam::Vec3::new(1.0, 2.0, 3.0);
    let mut batch = CurveBatch::from_curves([walk(60, 5, 1.0), walk(61, 4, 1.0)], Ends::Reflect).unwrap();
    batch.push_curve(&[p, p, p], Ends::Reflect).unwrap();
    batch.push_curve(&walk(62, 5, 1.0), Ends::Reflect).unwrap();
    batch.push_curve(&[p, p, p], Ends::Closed).unwrap();
    let options = TessellateOptions::DEFAULT;
    let tube = TubeOptions::DEFAULT.with_radius(0.1).with_caps(TubeCap::Flat);
    assert_eq!(tube::tessellate(&batch, &options, &tube).unwrap_err(), Error::DegenerateTubeCurve { curve: 2 });
    let (gpu, status) = gpu_mesh(&batch, &options, &tube, Some((1 << 16, 1 << 18)));
    assert_eq!(status.first_degenerate, Some(2));
    assert_eq!(status.degenerate_curves, 2);
    assert_eq!(status.check(), Err(Error::DegenerateTubeCurve { curve: 2 }));
    assert!(!status.is_complete());
    assert_eq!(status.curves_drawn, 2);
    let first_two = CurveBatch::from_curves([walk(60, 5, 1.0), walk(61, 4, 1.0)], Ends::Reflect).unwrap();
    let cpu = tube::tessellate(&first_two, &options, &tube).unwrap();
    assert_same_mesh(&gpu, &cpu, scale(&batch, &tube), "the curves before the degenerate one");
    assert_eq!(status.indices_drawn as usize, cpu.indices.len());
    assert!(gpu.positions.iter().chain(&gpu.normals).flatten().all(|v| v.is_finite()));
}

/// All of `buffer`, read back.
fn read_all(device: &wgpu::Device, queue: &wgpu::Queue, buffer: &wgpu::Buffer) -> Vec<u8> {
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: buffer.size(),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, buffer.size());
    queue.submit([encoder.finish()]);
    staging.slice(..).map_async(wgpu::MapMode::Read, |r| r.unwrap());
    device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    staging.slice(..).get_mapped_range().unwrap().to_vec()
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn an_undersized_output_draws_the_whole_curves_that_fit_and_writes_nothing_past_them() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let batch = CurveBatch::from_curves((70..76).map(|s| walk(s, 6, 1.0)), Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT.with_samples(6);
    let tube = TubeOptions::DEFAULT.with_radius(0.2).with_radial_segments(6).with_caps(TubeCap::Round);
    let cpu = tube::tessellate(&batch, &options, &tube).unwrap();
    let per_curve = cpu.vertex_count() / 6;
    let prefix = |curves: usize| {
        let b = CurveBatch::from_curves((70..70 + curves as u64).map(|s| walk(s, 6, 1.0)), Ends::Reflect).unwrap();
        tube::tessellate(&b, &options, &tube).unwrap()
    };
    // Vertices for 3.5 curves (3 drawn); then indices for 2.5 (2 drawn).
    for (capacity, drawn) in [
        (((3 * per_curve + per_curve / 2) as u32, cpu.indices.len() as u32), 3),
        ((cpu.vertex_count() as u32, (cpu.indices.len() * 5 / 12) as u32), 2),
    ] {
        let output = GpuTubeMesh::new(device, capacity.0, capacity.1).unwrap();
        let prepared = tessellator(device).prepare_tube(device, queue, &batch, &options, &tube, &output).unwrap();
        // Not recorded into yet: nothing drawn, and no curve reported degenerate.
        let blank = prepared.read_status(device, queue).unwrap();
        assert_eq!((blank.first_degenerate, blank.curves_drawn), (None, 0));
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
        queue.submit([encoder.finish()]);
        let (mesh, status) = output.read(device, queue).unwrap();
        assert_eq!(status.curves_drawn, drawn);
        assert!(!status.is_complete() && status.check().is_ok(), "cut short by the capacities, with no bad curve");
        assert_eq!(
            (status.vertices_needed as usize, status.indices_needed as usize),
            (cpu.vertex_count(), cpu.indices.len())
        );
        let expected = prefix(drawn as usize);
        assert_same_mesh(&mesh, &expected, scale(&batch, &tube), &format!("{drawn} curves drawn"));
        // Fresh buffers are zeros: past what was drawn they still are.
        let vertices = read_all(device, queue, output.vertex_buffer());
        assert!(
            vertices[expected.vertex_count() * 32..].iter().all(|&b| b == 0),
            "vertices written past the drawn curves"
        );
        let indices = read_all(device, queue, output.index_buffer());
        assert!(indices[expected.indices.len() * 4..].iter().all(|&b| b == 0), "indices written past the drawn curves");
        // The indirect draw covers them.
        let draw = read_all(device, queue, output.indirect_buffer());
        let args: &[u32] = bytemuck::cast_slice(&draw[..20]);
        assert_eq!(args, [expected.indices.len() as u32, 1, 0, 0, 0]);
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn gpu_rings_lie_at_distance_r_from_an_f64_curve_with_normals_perpendicular_to_it() {
    drop(crate::common::gpu());
    // Measured against the f64 spline of tests/common/tube.rs, not against the CPU mesh.
    for curve in [helix(), straight_then_s(), closed_loop()] {
        let n = 12;
        let r = 0.25f32;
        let tube = TubeOptions::DEFAULT.with_radius(r).with_radial_segments(n).with_along(Along::SegmentU);
        let options = TessellateOptions::DEFAULT.with_samples(10);
        let (m, status) = gpu_mesh(&curve.batch(), &options, &tube, None);
        assert_eq!(status.curves_drawn, 1);
        for ring in rings(&m, n as usize) {
            let (s, u) = curve.param(m.texcoords[ring.start][1]);
            let centre = curve.point(s, u);
            let tangent = curve.derivative(s, u);
            for i in ring.clone() {
                let p = f64s(m.positions[i]);
                let normal = f64s(m.normals[i]);
                let to_centre = len(sub(p, centre));
                assert!((to_centre - f64::from(r)).abs() <= 1e-5, "vertex {i}: {to_centre} from its centre");
                // A chord of the ring strays R (1 - cos(pi / N)) inside the tube at most.
                if !curve.closed && curve.points.len() == 9 {
                    // The helix bends gently (radius of curvature 2.2 against R 0.25): no
                    // other part of it comes nearer than the ring's centre.
                    let d = curve.distance(p);
                    assert!((d - f64::from(r)).abs() <= 1e-4, "vertex {i}: {d} from the curve");
                }
                assert!((len(normal) - 1.0).abs() < 1e-5, "normal {i} has length {}", len(normal));
                assert!(dot(normal, tangent).abs() / len(tangent) < 1e-4, "normal {i} is not perpendicular");
                assert!(angle(sub(p, centre), normal) < 1e-3, "normal {i} does not point out of the centre");
            }
        }
        if curve.closed {
            let all = rings(&m, n as usize);
            let (first, last) = (all[0].clone(), all[all.len() - 1].clone());
            for (i, j) in first.zip(last) {
                assert_eq!(m.positions[i], m.positions[j], "seam vertex {i}");
                assert_eq!(m.normals[i], m.normals[j], "seam normal {i}");
            }
        }
    }
    // As tests/tube.rs checks the CPU's: a closed tube is watertight by position.
    let tube = TubeOptions::DEFAULT.with_radius(0.2).with_radial_segments(10);
    let (m, _) = gpu_mesh(&closed_loop().batch(), &TessellateOptions::DEFAULT.with_samples(8), &tube, None);
    assert!(check_watertight(&m) > 0.0, "a closed tube is watertight by position");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn capped_gpu_tubes_are_watertight_and_wound_outward() {
    drop(crate::common::gpu());
    for caps in [TubeCap::Flat, TubeCap::Round] {
        let tube = TubeOptions::DEFAULT.with_radius(0.3).with_radial_segments(9).with_caps(caps);
        let (m, _) = gpu_mesh(&helix().batch(), &TessellateOptions::DEFAULT, &tube, None);
        assert!(check_watertight(&m) > 0.0, "{caps:?}: positive volume");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn moved_points_give_the_cpus_mesh_of_the_moved_batch() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let mut batch = CurveBatch::from_curves((80..84).map(|s| walk(s, 6, 1.0)), Ends::Closed).unwrap();
    let options = TessellateOptions::DEFAULT.with_samples(9);
    let tube = TubeOptions::DEFAULT.with_radius(0.2).with_radial_segments(7);
    let cpu = tube::tessellate(&batch, &options, &tube).unwrap();
    let output = GpuTubeMesh::new(device, cpu.vertex_count() as u32, cpu.indices.len() as u32).unwrap();
    let mut prepared = tessellator(device).prepare_tube(device, queue, &batch, &options, &tube, &output).unwrap();
    let created = prepared.buffers_created();
    for frame in 0..3 {
        let coords: Vec<f32> =
            batch.coords().iter().enumerate().map(|(i, v)| v + 0.1 * (i as f32 + frame as f32).sin()).collect();
        prepared.update_points(queue, &coords).unwrap();
        batch.set_coords(&coords).unwrap();
        let mut encoder = device.create_command_encoder(&Default::default());
        prepared.record(&mut encoder).unwrap();
        queue.submit([encoder.finish()]);
        let (mesh, _) = output.read(device, queue).unwrap();
        let moved = tube::tessellate(&batch, &options, &tube).unwrap();
        assert_same_mesh(&mesh, &moved, scale(&batch, &tube), &format!("frame {frame}"));
    }
    assert_eq!(prepared.buffers_created(), created, "update_points makes no GPU buffer");
    let wrong = prepared.update_points(queue, &batch.coords()[1..]).unwrap_err();
    assert!(matches!(wrong, Error::CoordinateCountChanged { .. }), "{wrong}");
}

/// Records `prepared` and reads `output` back.
fn record_and_read(
    (device, queue): (&wgpu::Device, &wgpu::Queue),
    prepared: &PreparedTube,
    output: &GpuTubeMesh,
) -> (TubeMesh, Status) {
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    output.read(device, queue).unwrap()
}

/// `batch`'s points scaled about the origin by `factor`.
fn scaled(batch: &CurveBatch, factor: f32) -> CurveBatch {
    let mut moved = batch.clone();
    moved.set_coords(&batch.coords().iter().map(|v| v * factor).collect::<Vec<_>>()).unwrap();
    moved
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn tolerance_mode_points_that_change_the_counts_give_the_cpus_mesh() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let engine = tessellator(device);
    let options = TessellateOptions::DEFAULT;
    let mut open = CurveBatch::from_curves((80..83).map(|s| walk(s, 6, 1.0)), Ends::Reflect).unwrap();
    open.push_curve(&walk(84, 5, 1.0), Ends::Closed).unwrap();
    let tube = TubeOptions::DEFAULT.with_radius(0.2).with_radial_segments(7).with_tolerance(0.01);
    for caps in [TubeCap::None, TubeCap::Flat, TubeCap::Round] {
        let tube = tube.with_caps(caps);
        let output = GpuTubeMesh::new(device, 1 << 16, 1 << 18).unwrap();
        let mut prepared = engine.prepare_tube(device, queue, &open, &options, &tube, &output).unwrap();
        let created = prepared.buffers_created();
        let mut last = tube::tessellate(&open, &options, &tube).unwrap().vertex_count();
        // Smaller curves take fewer samples: update_points lays them out in the buffers it has.
        for factor in [0.6f32, 0.3, 0.8] {
            let moved = scaled(&open, factor);
            let cpu = tube::tessellate(&moved, &options, &tube).unwrap();
            assert_ne!(cpu.vertex_count(), last, "{caps:?} x{factor}: the counts change (else the test is moot)");
            last = cpu.vertex_count();
            prepared.update_points(queue, moved.coords()).unwrap();
            let (mesh, status) = record_and_read((device, queue), &prepared, &output);
            assert_eq!(status.vertices_needed as usize, cpu.vertex_count(), "{caps:?} x{factor}");
            assert_same_mesh(&mesh, &cpu, scale(&moved, &tube), &format!("{caps:?}: update_points x{factor}"));
        }
        assert_eq!(prepared.buffers_created(), created, "{caps:?}: update_points makes no GPU buffer");
        // Larger ones outgrow them: update_points refuses (and changes nothing), update grows them.
        let big = scaled(&open, 4.0);
        let refused = prepared.update_points(queue, big.coords()).unwrap_err();
        assert!(matches!(refused, Error::OutputMismatch(_)), "{caps:?}: {refused}");
        let (mesh, _) = record_and_read((device, queue), &prepared, &output);
        let before = tube::tessellate(&scaled(&open, 0.8), &options, &tube).unwrap();
        assert_same_mesh(&mesh, &before, scale(&open, &tube), &format!("{caps:?}: unchanged by a refused move"));
        prepared.update(device, queue, &big, &options, &tube, &output).unwrap();
        assert!(prepared.buffers_created() > created, "{caps:?}: the buffers grew");
        let (mesh, _) = record_and_read((device, queue), &prepared, &output);
        let cpu = tube::tessellate(&big, &options, &tube).unwrap();
        assert_same_mesh(&mesh, &cpu, scale(&big, &tube), &format!("{caps:?}: update x4"));
        // Back down and up within what the buffers hold: no buffer, either way in.
        let grown = prepared.buffers_created();
        for (factor, by_points) in [(1.0f32, false), (2.5, true), (4.0, false)] {
            let moved = scaled(&open, factor);
            if by_points {
                prepared.update_points(queue, moved.coords()).unwrap();
            } else {
                prepared.update(device, queue, &moved, &options, &tube, &output).unwrap();
            }
            let (mesh, _) = record_and_read((device, queue), &prepared, &output);
            let cpu = tube::tessellate(&moved, &options, &tube).unwrap();
            assert_same_mesh(&mesh, &cpu, scale(&moved, &tube), &format!("{caps:?}: x{factor} in grown buffers"));
        }
        assert_eq!(prepared.buffers_created(), grown, "{caps:?}: a layout the buffers hold makes no GPU buffer");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_tubes_update_takes_new_curves_options_and_outputs() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let engine = tessellator(device);
    let options = TessellateOptions::DEFAULT.with_samples(6);
    let tube = TubeOptions::DEFAULT.with_radius(0.2).with_radial_segments(6).with_caps(TubeCap::Flat);
    let small = CurveBatch::from_curves((90..92).map(|s| walk(s, 6, 1.0)), Ends::Reflect).unwrap();
    let large = CurveBatch::from_curves((92..97).map(|s| walk(s, 9, 1.0)), Ends::Closed).unwrap();
    let output = GpuTubeMesh::new(device, 1 << 14, 1 << 16).unwrap();
    let mut prepared = engine.prepare_tube(device, queue, &large, &options, &tube, &output).unwrap();
    let created = prepared.buffers_created();
    // Fewer curves, other tension and caps, then a new output: the buffers held stay.
    let other = options.with_tension(0.3);
    let round = tube.with_caps(TubeCap::Round).with_along(Along::SegmentU);
    prepared.update(device, queue, &small, &other, &round, &output).unwrap();
    let (mesh, _) = record_and_read((device, queue), &prepared, &output);
    assert_same_mesh(&mesh, &tube::tessellate(&small, &other, &round).unwrap(), scale(&small, &round), "small");
    let cpu = tube::tessellate(&large, &options, &tube).unwrap();
    let exact = GpuTubeMesh::new(device, cpu.vertex_count() as u32, cpu.indices.len() as u32).unwrap();
    prepared.update(device, queue, &large, &options, &tube, &exact).unwrap();
    let (mesh, status) = record_and_read((device, queue), &prepared, &exact);
    assert_eq!(status.curves_drawn as usize, large.len());
    assert_same_mesh(&mesh, &cpu, scale(&large, &tube), "large, into a new output");
    assert_eq!(prepared.buffers_created(), created, "no tube buffer made for layouts the buffers hold");
    // Bad input is refused and leaves the tube as it was.
    let four = CurveBatch::from_curves([[glam::Vec4::ZERO, glam::Vec4::ONE]], Ends::Reflect).unwrap();
    let err = prepared.update(device, queue, &four, &options, &tube, &exact).unwrap_err();
    assert_eq!(err, Error::TubeNeeds3d(4));
    let (mesh, _) = record_and_read((device, queue), &prepared, &exact);
    assert_same_mesh(&mesh, &cpu, scale(&large, &tube), "after a refused update");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn bad_input_is_a_clear_error() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let output = GpuTubeMesh::new(device, 1024, 1024).unwrap();
    let prepare = |batch: &CurveBatch, options: &TessellateOptions, tube: &TubeOptions| {
        tessellator(device).prepare_tube(device, queue, batch, options, tube, &output).map(|_| ())
    };
    let options = TessellateOptions::DEFAULT;
    let tube = TubeOptions::DEFAULT;
    let four = CurveBatch::from_curves([[glam::Vec4::ZERO, glam::Vec4::ONE]], Ends::Reflect).unwrap();
    assert_eq!(prepare(&four, &options, &tube), Err(Error::TubeNeeds3d(4)));
    let batch = helix().batch();
    assert_eq!(prepare(&batch, &options, &tube.with_radial_segments(2)), Err(Error::InvalidRadialSegments(2)));
    assert!(matches!(prepare(&batch, &options, &tube.with_radius(f32::NAN)), Err(Error::InvalidTubeRadius(_))));
    assert!(matches!(prepare(&batch, &options.with_spacing(0.1), &tube), Err(Error::NotOnGpu(_))));
    let too_fine = options.with_samples(cardinal_tess::gpu::MAX_TUBE_SEGMENT_SAMPLES);
    assert!(matches!(prepare(&batch, &too_fine, &tube), Err(Error::GpuTubeLimit { .. })));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn curves_longer_than_a_walk_block_are_the_cpus() {
    drop(crate::common::gpu());
    // The curve walks go in blocks of CURVE_BLOCK segments: frames' rotations, arc lengths and
    // the tangents carried past zero-tangent runs cross block boundaries (a run of equal points
    // over the first boundary, at tension 0 whole segments of zero tangents).
    let block = cardinal_tess::internals::CURVE_BLOCK as usize;
    let mut points = walk(90, 2 * block + 500, 1.0);
    let p = points[block - 6];
    points[block - 6..block + 6].fill(p);
    let open = CurveBatch::from_curves([points.clone()], Ends::Reflect).unwrap();
    let closed = CurveBatch::from_curves([points], Ends::Closed).unwrap();
    let tube = TubeOptions::DEFAULT.with_radius(0.05).with_radial_segments(4).with_caps(TubeCap::Flat);
    for (name, batch) in [("open", &open), ("closed", &closed)] {
        let options = TessellateOptions::DEFAULT.with_samples(2).with_tension(0.0);
        check(batch, &options, &tube, &format!("{name}, three blocks"));
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn an_empty_batch_draws_nothing() {
    drop(crate::common::gpu());
    let (mesh, status) =
        gpu_mesh(&CurveBatch::new(cardinal_tess::Dims::D3), &TessellateOptions::DEFAULT, &TubeOptions::DEFAULT, None);
    assert!(mesh.is_empty() && mesh.indices.is_empty());
    assert_eq!(status, Status::default());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_tube_into_ranges_of_the_callers_buffers_is_the_same_mesh() {
    let gpu = crate::common::gpu();
    let (device, queue) = (gpu.context().device(), gpu.context().queue());
    let batch = crate::common::sample_batch(4, 3, 12);
    let (options, tube) = (TessellateOptions::DEFAULT.with_samples(6), TubeOptions::DEFAULT.with_radius(0.05));
    let cpu = tube::tessellate(&batch, &options, &tube).unwrap();
    let (v, i) = (cpu.vertex_count() as u64, cpu.indices.len() as u64);
    let align = u64::from(device.limits().min_storage_buffer_offset_alignment);
    use wgpu::BufferUsages as U;
    let usage = U::STORAGE | U::VERTEX | U::INDEX | U::COPY_SRC;
    let make = |size: u64| {
        device.create_buffer(&wgpu::BufferDescriptor { label: None, size, usage, mapped_at_creation: false })
    };
    let (vertices, indices) = (make(3 * align + v * 32), make(align + i * 4));
    let theirs = GpuTubeMesh::in_buffers(device, (&vertices, 3 * align), (&indices, align)).unwrap();
    assert_eq!((theirs.vertex_offset(), theirs.index_offset()), (3 * align, align));
    let prepared = tessellator(device).prepare_tube(device, queue, &batch, &options, &tube, &theirs).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    let (got, status) = theirs.read(device, queue).unwrap();
    assert!(status.is_complete(), "{status:?}");
    let own = GpuTubeMesh::new(device, v as u32, i as u32).unwrap();
    let mut prepared = prepared;
    prepared.update(device, queue, &batch, &options, &tube, &own).unwrap();
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    queue.submit([encoder.finish()]);
    let (expected, _) = own.read(device, queue).unwrap();
    assert_eq!((got.positions, got.normals, got.indices), (expected.positions, expected.normals, expected.indices));
    let no_storage = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 1024,
        usage: U::VERTEX,
        mapped_at_creation: false,
    });
    let refused = GpuTubeMesh::in_buffers(device, (&no_storage, 0), (&indices, 0)).unwrap_err();
    assert_eq!(refused, cardinal_tess::Error::OutputUsage("STORAGE"));
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_gpu_tube_is_the_cpus_at_every_scale() {
    // Power-of-two scales near 1e-30, 1e-20, 1, 1e20 and 1e29 (exact).
    let points = [[0.0f32, 0.0, 0.0], [10.0, 0.0, 0.5], [0.0, 0.01, 1.0], [10.0, 0.02, 0.0], [3.0, 4.0, 2.0]];
    let batch = CurveBatch::from_curves([&points], Ends::Clamp).unwrap();
    for k in [-100, -66, 0, 66, 96] {
        let s = 2f32.powi(k);
        let mut scaled = batch.clone();
        scaled.set_coords(&batch.coords().iter().map(|&v| v * s).collect::<Vec<_>>()).unwrap();
        let tube = TubeOptions::DEFAULT.with_radius(0.2 * s).with_caps(TubeCap::Round);
        let options = TessellateOptions::DEFAULT.with_tolerance(1e-2 * s);
        let cpu = tube::tessellate(&scaled, &options, &tube).unwrap();
        let (gpu, status) = gpu_mesh(&scaled, &options, &tube, None);
        assert!(status.is_complete(), "2^{k}: {status:?}");
        assert_same_mesh(&gpu, &cpu, f64::from(10.2 * s), &format!("2^{k}"));
    }
}
