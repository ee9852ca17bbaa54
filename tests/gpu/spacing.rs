//! Equal arc-length spacing on the GPU (the headless `GpuTessellator`) against the CPU's f32
//! path: every gap within 1e-4 D measured independently in f64 (tests/common/spacing.rs), counts
//! per curve equal or one apart (L_i may differ by a few ulps: see README, "Equal arc-length
//! spacing"), points within f32 noise; a curve of 100 000 spacings; small chunk caps and pieces
//! of a cut curve give the same bits; what is refused.

use crate::common::spacing::{LONG_RING_SPACING, Lcg, assert_paths_agree, check_batch, long_ring, random_batch};
use cardinal_tess::gpu::{GpuPoints, GpuTessellator, Tessellator};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions, Tessellation, cpu};

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Positions (and tangents, and u) of `a` equal to `b`'s bit for bit.
fn assert_same_bits(a: &Tessellation, b: &Tessellation, what: &str) {
    assert_eq!(a.curve_offsets(), b.curve_offsets(), "{what}");
    assert_eq!(bits(a.positions()), bits(b.positions()), "{what}: positions");
    assert_eq!(a.tangents().map(bits), b.tangents().map(bits), "{what}: tangents");
    assert_eq!(a.point_u().map(bits), b.point_u().map(bits), "{what}: u");
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn every_gap_is_the_spacing_on_the_gpu_and_it_agrees_with_the_cpu() {
    let mut gpu = crate::common::gpu();
    let mut rng = Lcg(21);
    let (mut worst, mut points, mut differ, mut same, mut coords) = (0f64, 0, 0, 0, 0);
    for dims in [2, 3, 4] {
        for ends in Ends::ALL {
            for alpha in [0.0, 0.5] {
                for tension in [0.0, 0.5] {
                    let batch = random_batch(&mut rng, dims, ends);
                    let spacing = (0.2 + rng.next()) as f32;
                    let options = TessellateOptions::DEFAULT
                        .with_tension(tension)
                        .with_alpha(alpha)
                        .with_spacing(spacing)
                        .with_tangents(rng.next() < 0.5);
                    let on_gpu = gpu.tessellate(&batch, &options).unwrap();
                    let on_cpu = cpu::tessellate(&batch, &options).unwrap();
                    let m = check_batch(&batch, &options, &on_gpu);
                    worst = worst.max(m.worst_gap);
                    points += m.points;
                    differ += assert_paths_agree(&batch, &on_gpu, &on_cpu, f64::from(spacing));
                    if on_gpu.len() == on_cpu.len() {
                        let pairs = on_gpu.positions().iter().zip(on_cpu.positions());
                        same += pairs.filter(|(a, b)| a.to_bits() == b.to_bits()).count();
                        coords += on_gpu.positions().len();
                    }
                }
            }
        }
    }
    eprintln!(
        "GPU: {points} points; worst |gap - D| / D {worst:e}; {differ} curves differ from the CPU by a point; \
         {same} of {coords} coordinates equal the CPU's bit for bit"
    );
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn a_curve_of_100000_spacings_keeps_every_gap_on_the_gpu() {
    let mut gpu = crate::common::gpu();
    let points = long_ring();
    for ends in [Ends::Reflect, Ends::Closed] {
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_spacing(LONG_RING_SPACING);
        let started = std::time::Instant::now();
        let on_gpu = gpu.tessellate(&batch, &options).unwrap();
        let gpu_time = started.elapsed();
        let started = std::time::Instant::now();
        let on_cpu = cpu::tessellate(&batch, &options).unwrap();
        let cpu_time = started.elapsed();
        assert!(on_gpu.len() > 100_000, "{} points", on_gpu.len());
        let m = check_batch(&batch, &options, &on_gpu);
        assert_paths_agree(&batch, &on_gpu, &on_cpu, f64::from(LONG_RING_SPACING));
        eprintln!(
            "{ends}: {} points; worst |gap - D| / D on the GPU {:e}; GPU {gpu_time:?}, CPU (one thread) {cpu_time:?}",
            on_gpu.len(),
            m.worst_gap
        );
    }
}

/// A batch whose chunks split curves and segments (one segment holds ~100 marks).
fn chunked_batch() -> CurveBatch {
    let mut batch = crate::common::sample_batch(12, 3, 5);
    batch.push_curve_flat(&[0.0, 0.0, 0.0, 30.0, 0.0, 0.0, 31.0, 1.0, 0.0], Ends::Clamp).unwrap();
    batch
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn small_chunk_caps_give_the_same_points() {
    let gpu = crate::common::gpu();
    let batch = chunked_batch();
    let options = TessellateOptions::DEFAULT.with_alpha(0.5).with_spacing(0.3).with_tangents(true);
    let mut whole = GpuTessellator::new(gpu.context()).unwrap();
    let expected = whole.tessellate(&batch, &options).unwrap();
    assert!(expected.len() > 1000, "{} points", expected.len());
    let golden = crate::common::golden_batch(Ends::Closed);
    let golden_expected = whole.tessellate(&golden, &options).unwrap();
    // One tessellator re-capped (its pipelines kept: compiling them is most of the time here).
    let mut small = GpuTessellator::new(gpu.context()).unwrap();
    for cap in [1u64 << 16, 4096, 400, 1] {
        small = small.with_max_chunk_bytes(cap);
        // The least cap (a point, or a segment, a chunk) on a small batch only: it is slow.
        if cap == 1 {
            assert_same_bits(&small.tessellate(&golden, &options).unwrap(), &golden_expected, "cap 1");
            continue;
        }
        let got = small.tessellate(&batch, &options).unwrap();
        assert_same_bits(&got, &expected, &format!("cap {cap}"));
        // Kept buffers: a second batch through the same tessellator is the same too.
        let again = small.tessellate(&batch, &options.with_tangents(false)).unwrap();
        assert_eq!(bits(again.positions()), bits(expected.positions()), "cap {cap}, again");
    }
}

/// A curve cut into phantom pieces, each started where the previous one ended (as the CLI
/// streams it), gives the whole curve's points bit for bit.
#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn pieces_of_a_curve_give_the_whole_curves_points_on_the_gpu() {
    let mut gpu = crate::common::gpu();
    let mut rng = Lcg(7);
    for ends in Ends::ALL {
        let points: Vec<[f32; 2]> = (0..120).map(|_| [rng.next() as f32 * 10.0, rng.next() as f32 * 10.0]).collect();
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_spacing(0.7).with_tangents(true);
        let whole = gpu.tessellate(&batch, &options).unwrap();
        let windows = batch.window_points(0).unwrap();
        let segments = ends.segments(points.len());
        let (mut positions, mut us, mut start, mut first) = (Vec::new(), Vec::new(), None, 0);
        for size in [1, 7, 50, 3].into_iter().cycle() {
            let last = (first + size).min(segments);
            let mut piece = CurveBatch::new(Dims::D2);
            piece.push_window_piece(&windows[first * 2..(last + 3) * 2]).unwrap();
            let (pending, end) = gpu.start_spacing_piece(&piece, &options, start).unwrap();
            let mut out = gpu.finish(pending).unwrap();
            if last < segments || !ends.is_open() {
                out.drop_last_point();
            }
            positions.extend_from_slice(out.positions());
            us.extend_from_slice(out.point_u().unwrap());
            (start, first) = (Some(end), last);
            if first == segments {
                break;
            }
        }
        assert_eq!(bits(&positions), bits(whole.positions()), "{ends}");
        assert_eq!(bits(&us), bits(whole.point_u().unwrap()), "{ends}");
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn edge_cases_match_the_cpu() {
    let mut gpu = crate::common::gpu();
    let options = TessellateOptions::DEFAULT.with_spacing(0.5);
    // An empty batch, and zero-length curves: an open one gives only its end point.
    let empty = gpu.tessellate(&CurveBatch::new(Dims::D2), &options).unwrap();
    assert_eq!(empty.len(), 0);
    let p = [[1.0f32, 2.0]; 3];
    for ends in [Ends::Reflect, Ends::Clamp, Ends::Closed] {
        let batch = CurveBatch::from_curves([&p], ends).unwrap();
        assert_eq!(gpu.tessellate(&batch, &options).unwrap().len(), usize::from(ends.is_open()), "{ends}");
    }
    // Rows report their segment and u: a straight line of unit segments, as tests/spacing.rs.
    let line: Vec<[f32; 2]> = (0..5).map(|i| [i as f32, 0.0]).collect();
    let batch = CurveBatch::from_curves([&line], Ends::Reflect).unwrap();
    let spaced = TessellateOptions::DEFAULT.with_spacing(0.3);
    let (on_gpu, on_cpu) = (gpu.tessellate(&batch, &spaced).unwrap(), cpu::tessellate(&batch, &spaced).unwrap());
    assert_eq!(on_gpu.segment_samples(), Some(&[4, 3, 3, 4][..]));
    for i in 0..on_gpu.len() {
        let (g, c) = (on_gpu.point_info(i).unwrap(), on_cpu.point_info(i).unwrap());
        assert_eq!(g.segment, c.segment, "point {i}");
        assert!((g.u - c.u).abs() <= 1e-6, "point {i}: u {} vs {}", g.u, c.u);
    }
    // Too many points: refused before anything is made, as on the CPU.
    let far = [[0.0f32, 0.0], [1e6, 0.0], [2e6, 1.0]];
    let batch = CurveBatch::from_curves([&far[..], &crate::common::GOLDEN_POINTS[..]], Ends::Reflect).unwrap();
    let error = gpu.tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(1e-3)).unwrap_err();
    assert!(matches!(error, Error::TooManySpacingPoints { curve: 0, max: 16_777_216, .. }), "{error}");
    assert!(matches!(
        gpu.start_spacing_piece(&batch, &TessellateOptions::DEFAULT, None),
        Err(Error::InvalidSpacing(_))
    ));
    // The tessellator is still fine afterwards.
    let fine = TessellateOptions::DEFAULT.with_spacing(1e3);
    assert_eq!(
        gpu.tessellate(&batch, &fine).unwrap().curve_offsets(),
        cpu::tessellate(&batch, &fine).unwrap().curve_offsets()
    );
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_embedding_engine_prepares_spacing_as_an_adaptive_batch() {
    // Its counts are made on the GPU at each record (tests/gpu/spacing_embedded.rs).
    let gpu = crate::common::gpu();
    let context = gpu.context();
    let engine = Tessellator::new(context.device()).unwrap();
    let batch = CurveBatch::from_curves([&crate::common::GOLDEN_POINTS], Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT.with_spacing(0.5);
    let output = GpuPoints::new(context.device(), batch.dims(), 1).unwrap();
    let prepared = engine.prepare_points(context.device(), context.queue(), &batch, &options, &output).unwrap();
    assert!(prepared.is_adaptive() && prepared.point_count() == 0, "its count is the GPU's");
}

/// Where the counts can differ: lines whose segments are whole multiples of D (and some with a
/// wiggle that lengthens them by about an ulp), so that marks fall within rounding of segment
/// boundaries and curve lengths within rounding of multiples of D, where the GPU's sqrt, fused
/// multiply-adds and division may move L_i by an ulp. The bound holds on both comparisons: the
/// GPU against the CPU's f32, and the CPU's f32 against its f64 reference (per curve at most a
/// point apart, each segment boundary at most a mark, the points within noise where the counts
/// agree).
#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn counts_on_boundaries_differ_by_at_most_one_per_curve() {
    let mut gpu = crate::common::gpu();
    let spacing = 0.25f32;
    let (mut gpu_differ, mut f64_differ, mut curves) = (0, 0, 0);
    for dims in [2usize, 3, 4] {
        let mut batch = CurveBatch::new(Dims::from_count(dims).unwrap());
        for c in 0..120usize {
            let step = (1 + c % 4) as f32 * spacing;
            let wiggle = [0.0, 1e-5, 3e-5, 1e-4, 3e-4][c % 5];
            let origin = (c * 3) as f32;
            let n = 3 + c % 9;
            let coords: Vec<f32> = (0..n)
                .flat_map(|i| {
                    let mut p = vec![0.0f32; dims];
                    p[0] = origin + step * i as f32;
                    p[dims - 1] += wiggle * (i % 2) as f32;
                    p
                })
                .collect();
            batch.push_curve_flat(&coords, [Ends::Reflect, Ends::Clamp][c % 2]).unwrap();
        }
        for tension in [0.5, 0.0] {
            let options = TessellateOptions::DEFAULT.with_tension(tension).with_spacing(spacing);
            let on_gpu = gpu.tessellate(&batch, &options).unwrap();
            let on_cpu = cpu::tessellate(&batch, &options).unwrap();
            let reference = cpu::reference(&batch, &options).unwrap();
            gpu_differ += assert_paths_agree(&batch, &on_gpu, &on_cpu, f64::from(spacing));
            f64_differ += assert_paths_agree(&batch, &on_cpu, &reference, f64::from(spacing));
            curves += batch.len();
        }
    }
    eprintln!(
        "of {curves} curves on boundaries: GPU vs CPU f32 {gpu_differ} differ by a point, f32 vs f64 {f64_differ}"
    );
}
