//! The CPU reference and the f32 path: interpolation, continuity, layout, validation.

use crate::common::{golden_batch, sample_batch};
use cardinal_tess::cpu;
use cardinal_tess::internals::layout::{Layout, windows};
use cardinal_tess::internals::{cardinal_basis, weighted};
use cardinal_tess::internals::{plan_chunks, scalar_tessellate};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions};

const TENSIONS: [f32; 6] = [0.0, 0.2, 0.5, 0.7, 0.9, 1.0];

#[test]
fn basis_is_a_partition_of_unity_and_interpolates() {
    for k in TENSIONS.map(f64::from) {
        for i in 0..=64 {
            let u = f64::from(i) / 64.0;
            let w = cardinal_basis(u, k);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12, "k={k} u={u}");
        }
        assert_eq!(cardinal_basis(0.0, k), [0.0, 1.0, 0.0, 0.0]);
        let w1 = cardinal_basis(1.0, k);
        assert!(w1.iter().zip([0.0, 0.0, 1.0, 0.0]).all(|(a, b)| (a - b).abs() < 1e-15), "k={k}: {w1:?}");
    }
}

#[test]
fn tangents_are_k_times_the_chord_of_the_neighbours() {
    // Finite differences of the evaluated basis at the segment's ends.
    let p = [0.3f64, -1.7, 2.9, 0.4];
    let h = 1e-6;
    for k in TENSIONS.map(f64::from) {
        let f = |u: f64| weighted(p, cardinal_basis(u, k));
        let start = (f(h) - f(0.0)) / h;
        let end = (f(1.0) - f(1.0 - h)) / h;
        assert!((start - k * (p[2] - p[0])).abs() < 1e-4, "k={k}: {start}");
        assert!((end - k * (p[3] - p[1])).abs() < 1e-4, "k={k}: {end}");
    }
}

#[test]
fn curves_are_c1_across_segments_in_every_end_mode() {
    // Adjacent segments share a control point and a tangent there.
    let batch = sample_batch(40, 3, 11);
    let w: Vec<f64> = windows(&batch);
    let layout = Layout::new(&batch, &TessellateOptions::DEFAULT).unwrap();
    // One-sided differences: truncation error h |F''| / 2, with |F''| up to ~1e3 here.
    let h = 1e-7;
    for k in TENSIONS.map(f64::from) {
        for c in 0..batch.len() {
            let segments = &layout.segments()[layout.curve_segments()[c]..layout.curve_segments()[c + 1]];
            for pair in segments.windows(2) {
                let eval = |first: u32, u: f64, comp: usize| {
                    let p = std::array::from_fn(|r| w[(first as usize + r) * 3 + comp]);
                    weighted(p, cardinal_basis(u, k))
                };
                for comp in 0..3 {
                    let (a, b) = (pair[0].first_point, pair[1].first_point);
                    assert!((eval(a, 1.0, comp) - eval(b, 0.0, comp)).abs() < 1e-9, "C0 curve {c}");
                    let left = (eval(a, 1.0, comp) - eval(a, 1.0 - h, comp)) / h;
                    let right = (eval(b, h, comp) - eval(b, 0.0, comp)) / h;
                    assert!((left - right).abs() < 1e-3 + 1e-5 * left.abs(), "C1 curve {c}: {left} vs {right}");
                }
            }
        }
    }
}

#[test]
fn tension_zero_keeps_each_segment_on_its_chord() {
    let t = cpu::reference(&golden_batch(Ends::Reflect), &TessellateOptions::DEFAULT.with_tension(0.0)).unwrap();
    for i in 0..t.len() {
        let info = t.point_info(i).unwrap();
        let (a, b) = (crate::common::GOLDEN_POINTS[info.segment], crate::common::GOLDEN_POINTS[info.segment + 1]);
        let p = t.point(i).unwrap();
        // (p - a) x (b - a) = 0: the point is on the line through a and b.
        let cross =
            (p[0] - f64::from(a[0])) * f64::from(b[1] - a[1]) - (p[1] - f64::from(a[1])) * f64::from(b[0] - a[0]);
        assert!(cross.abs() < 1e-12, "point {i} off its chord by {cross}");
    }
}

#[test]
fn point_counts_follow_the_sampling_rule() {
    for ends in Ends::ALL {
        for n in ends.min_points()..ends.min_points() + 4 {
            for s in [1u32, 2, 7, 16] {
                let coords: Vec<f32> = (0..n * 2).map(|i| (i * i % 7) as f32).collect();
                let batch = CurveBatch::from_flat(Dims::D2, coords, vec![0, n], ends).unwrap();
                let t = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_samples(s)).unwrap();
                let segments = ends.segments(n);
                let expected = segments * s as usize + usize::from(ends != Ends::Closed);
                assert_eq!(t.len(), expected, "{ends} n={n} S={s}");
                assert_eq!(t.segment_count(0), Some(segments));
                assert_eq!(t.segment_count(1), None);
                assert_eq!(t.point(t.len()), None);
                assert_eq!(t.point_info(t.len()), None);
                assert_eq!(t.curve_points(1).count(), 0);
                let last = t.point_info(t.len() - 1).unwrap();
                assert_eq!(last.segment, segments - 1);
                let last_u = if ends == Ends::Closed { (s - 1) as f32 / s as f32 } else { 1.0 };
                assert_eq!(last.u, last_u, "{ends} n={n} S={s}");
            }
        }
    }
}

#[test]
fn point_info_recovers_curve_segment_and_u() {
    // Uniform, tolerance (per-segment counts) and spacing (per-point u), open and closed:
    // curve_points walks segment by segment, point_info searches; they agree point for point.
    for ends in [Ends::Reflect, Ends::Closed] {
        let mut batch = CurveBatch::new(Dims::D2);
        for c in sample_batch(30, 2, 5).curves().filter(|c| c.0.len() >= 6) {
            batch.push_curve_flat(c.0, ends).unwrap();
        }
        let base = TessellateOptions::DEFAULT;
        for options in [base.with_samples(5), base.with_tolerance(0.01), base.with_spacing(0.05)] {
            let t = cpu::tessellate(&batch, &options).unwrap();
            let mut i = 0;
            for c in 0..batch.len() {
                assert_eq!(t.curve_offsets()[c], i);
                for (segment, u, p) in t.curve_points(c) {
                    let info = t.point_info(i).unwrap();
                    assert_eq!((info.curve, info.segment, info.u), (c, segment, u), "{ends}, {options:?}");
                    assert_eq!(t.point(i), Some(p));
                    i += 1;
                }
            }
            assert_eq!(i, t.len());
        }
    }
}

#[test]
fn control_points_are_reproduced_bit_for_bit() {
    for dims in 2..=4 {
        let batch = sample_batch(60, dims, 3 + dims as u64);
        for k in TENSIONS {
            let t = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(k).with_samples(7)).unwrap();
            crate::common::assert_control_points_exact(&batch, &t);
        }
    }
}

#[test]
fn f32_path_matches_the_reference() {
    for dims in 2..=4 {
        let batch = sample_batch(100, dims, 17);
        for k in TENSIONS {
            for s in [1, 3, 16, 33] {
                let options = TessellateOptions::DEFAULT.with_tension(k).with_samples(s);
                crate::common::assert_matches_reference(&cpu::tessellate(&batch, &options).unwrap(), &batch, &options);
            }
        }
    }
}

#[test]
fn empty_batch_gives_empty_output() {
    let batch = CurveBatch::new(Dims::D3);
    let t = cpu::tessellate(&batch, &TessellateOptions::DEFAULT).unwrap();
    assert!(t.is_empty());
    assert_eq!(t.curve_count(), 0);
    assert_eq!(t.curve_offsets(), &[0]);
}

#[test]
fn invalid_tension_is_a_typed_error() {
    let batch = golden_batch(Ends::Reflect);
    for k in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.01, 1.01, -1.0, 2.0] {
        let r = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(k));
        assert!(matches!(r, Err(Error::InvalidTension(_))), "k={k}: {r:?}");
    }
    for k in [0.0, 1.0, -0.0] {
        assert!(cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_tension(k)).is_ok(), "k={k}");
    }
}

#[test]
fn invalid_samples_is_a_typed_error() {
    let batch = golden_batch(Ends::Reflect);
    for s in [0, 65537, u32::MAX] {
        assert_eq!(
            cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_samples(s)).unwrap_err(),
            Error::InvalidSamples(s)
        );
    }
    let t = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_samples(65536)).unwrap();
    assert_eq!(t.len(), 3 * 65536 + 1);
}

#[test]
fn non_finite_points_name_curve_and_point() {
    let mut batch = CurveBatch::new(Dims::D2);
    batch.push_curve(&[[0.0f32, 0.0], [1.0, 1.0]], Ends::Reflect).unwrap();
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let err = batch.push_curve(&[[0.0, 0.0], [1.0, 1.0], [2.0, bad]], Ends::Reflect).unwrap_err();
        assert!(matches!(err, Error::NonFinitePoint { curve: 1, point: 2, .. }), "{err:?}");
    }
    assert_eq!(batch.len(), 1, "a failed push adds nothing");
    assert_eq!(batch.point_count(), 2);
    let err =
        CurveBatch::from_flat(Dims::D3, vec![0.0, 0.0, 0.0, 1.0, f32::NAN, 1.0], vec![0, 2], Ends::Clamp).unwrap_err();
    assert!(matches!(err, Error::NonFinitePoint { curve: 0, point: 1, .. }), "{err:?}");
}

#[test]
fn short_curves_name_the_curve_and_the_end_mode() {
    for ends in Ends::ALL {
        let n = ends.min_points() - 1;
        let mut batch = CurveBatch::new(Dims::D2);
        batch.push_curve(&[[0.0f32, 0.0]; 4], ends).unwrap();
        let err = batch.push_curve(&vec![[1.0f32, 2.0]; n], ends).unwrap_err();
        assert_eq!(err, Error::CurveTooShort { curve: 1, points: n, ends, needed: n + 1 });
        assert!(err.to_string().contains("curve 1"), "{err}");
    }
    let mut batch = golden_batch(Ends::Reflect);
    batch.push_curve(&[[0.0f32, 0.0], [1.0, 0.0]], Ends::Reflect).unwrap();
    assert!(matches!(batch.set_all_ends(Ends::Phantom), Err(Error::CurveTooShort { curve: 1, .. })));
    assert_eq!(batch.ends(), &[Ends::Reflect, Ends::Reflect], "a failed change keeps the old ends");
}

#[test]
fn malformed_flat_batches_are_typed_errors() {
    let coords = vec![0.0f32; 8];
    assert!(matches!(
        CurveBatch::from_flat(Dims::D3, coords.clone(), vec![0, 2], Ends::Reflect),
        Err(Error::RaggedCoordinates { .. })
    ));
    assert!(matches!(
        CurveBatch::from_flat(Dims::D2, coords.clone(), vec![1, 4], Ends::Reflect),
        Err(Error::InvalidOffsets { .. })
    ));
    assert!(matches!(
        CurveBatch::from_flat(Dims::D2, coords.clone(), vec![], Ends::Reflect),
        Err(Error::InvalidOffsets { .. })
    ));
    assert!(matches!(
        CurveBatch::from_flat(Dims::D2, coords.clone(), vec![0, 3, 2, 4], Ends::Reflect),
        Err(Error::InvalidOffsets { curve: 1, .. })
    ));
    assert!(matches!(
        CurveBatch::from_flat(Dims::D2, coords.clone(), vec![0, 2, 9], Ends::Reflect),
        Err(Error::InvalidOffsets { curve: 1, .. })
    ));
    assert!(matches!(
        CurveBatch::from_flat(Dims::D2, coords.clone(), vec![0, 2], Ends::Reflect),
        Err(Error::InvalidOffsets { .. })
    ));
    assert!(matches!(
        CurveBatch::from_flat_per_curve(Dims::D2, coords.clone(), vec![0, 2, 4], vec![Ends::Clamp]),
        Err(Error::EndsCountMismatch { curves: 2, ends: 1 })
    ));
    assert!(matches!(Dims::from_count(5), Err(Error::UnsupportedDimension(5))));
    let mut batch = CurveBatch::new(Dims::D2);
    assert!(matches!(
        batch.push_curve(&[glam::Vec3::ZERO; 3], Ends::Reflect),
        Err(Error::DimensionMismatch { expected: 2, found: 3, .. })
    ));
    assert!(matches!(batch.push_curve_flat(&[1.0; 5], Ends::Reflect), Err(Error::RaggedCoordinates { .. })));
    let ok =
        CurveBatch::from_flat_per_curve(Dims::D2, coords, vec![0, 2, 4], vec![Ends::Clamp, Ends::Reflect]).unwrap();
    assert_eq!(ok.len(), 2);
    assert_eq!(ok.curve(1), Some(&[0.0f32; 4][..]));
    assert_eq!(ok.curve(2), None);
}

#[test]
fn glam_and_array_batches_agree() {
    let from_glam =
        CurveBatch::from_curves([crate::common::GOLDEN_POINTS.map(glam::Vec2::from)], Ends::Closed).unwrap();
    assert_eq!(from_glam, golden_batch(Ends::Closed));
}

#[test]
fn chunks_cover_all_segments_within_the_cap() {
    for (samples, cap) in [(5, 2000u64), (1, 700), (40, 3000)] {
        let batch = sample_batch(300, 3, 9);
        let layout = Layout::new(&batch, &TessellateOptions::DEFAULT.with_samples(samples)).unwrap();
        let chunks = plan_chunks(layout.segments(), 3, samples, cap);
        assert!(chunks.len() > 5, "S = {samples}: {} chunks", chunks.len());
        let mut next = 0;
        for chunk in &chunks {
            assert_eq!(chunk.segments.start, next, "chunks are contiguous");
            next = chunk.segments.end;
            let one = chunk.segments.len() == 1;
            let within = |bytes: usize| bytes as u64 <= cap || one;
            assert!(
                within(chunk.out.len() * 12) && within(chunk.points.len() * 12) && within(chunk.segments.len() * 12)
            );
            // Every segment and block is dispatched: x * z workgroups of 64 segments, y blocks of 16.
            let [x, y, z] = chunk.groups;
            assert!(u64::from(x) * u64::from(z) * 64 >= chunk.segments.len() as u64);
            assert_eq!(y, samples.div_ceil(16));
        }
        assert_eq!(next, layout.segments().len());
        assert_eq!(chunks.last().unwrap().out.end, layout.point_count());
    }
}

#[test]
fn all_cores_give_the_same_bits_as_one_thread() {
    // More segments than one parallel task takes, every end mode, with tangents.
    for dims in 2..=4 {
        let batch = sample_batch(3000, dims, 50 + dims as u64);
        for alpha in [0.0, 0.5] {
            let options = TessellateOptions::DEFAULT.with_alpha(alpha).with_samples(5).with_tangents(true);
            let (one, all) =
                (cpu::tessellate(&batch, &options).unwrap(), cpu::tessellate_parallel(&batch, &options).unwrap());
            assert_eq!(one, all, "dims {dims} alpha {alpha}");
        }
    }
}

#[test]
fn f32_simd_paths_give_the_bits_of_the_scalar_mirror() {
    // The fast loops (four-wide for 2D and 4D) are a private optimisation of the scalar mirror
    // (`cpu::sample_point` / `sample_tangent` at every point): the same bits, positions and
    // tangents, for every dimension, end mode, tension and parameterization.
    for dims in 2..=4 {
        let batch = sample_batch(40, dims, 90 + dims as u64);
        for (k, alpha, samples) in [(0.35, 0.0, 7), (0.5, 0.5, 16), (0.0, 1.0, 3), (1.0, 0.0, 1)] {
            let options =
                TessellateOptions::DEFAULT.with_tension(k).with_alpha(alpha).with_samples(samples).with_tangents(true);
            let (fast, scalar) =
                (cpu::tessellate(&batch, &options).unwrap(), scalar_tessellate(&batch, &options).unwrap());
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(fast.positions()), bits(scalar.positions()), "dims {dims} k {k} alpha {alpha} S {samples}");
            assert_eq!(bits(fast.tangents().unwrap()), bits(scalar.tangents().unwrap()), "tangents, dims {dims}");
            // Tolerance mode: a table of weights per count its segments use, the same bits;
            // on one thread and all cores.
            let adaptive = options.with_tolerance(0.002 * samples as f32);
            let scalar = scalar_tessellate(&batch, &adaptive).unwrap();
            assert!(scalar.len() > batch.point_count(), "segments get samples of their own");
            for fast in
                [cpu::tessellate(&batch, &adaptive).unwrap(), cpu::tessellate_parallel(&batch, &adaptive).unwrap()]
            {
                assert_eq!(
                    bits(fast.positions()),
                    bits(scalar.positions()),
                    "tolerance, dims {dims} k {k} alpha {alpha}"
                );
                assert_eq!(bits(fast.tangents().unwrap()), bits(scalar.tangents().unwrap()), "tolerance tangents");
            }
        }
    }
}

#[test]
fn the_scalar_mirror_is_the_cardinal_basis_over_the_window() {
    // sample_point's uniform branch is `weighted` of its window with `cardinal_basis`, bit for bit.
    let batch = sample_batch(20, 2, 7);
    let options = TessellateOptions::DEFAULT.with_tension(0.35).with_samples(7);
    let t = scalar_tessellate(&batch, &options).unwrap();
    let layout = Layout::new(&batch, &options).unwrap();
    let w: Vec<f32> = windows(&batch);
    for record in layout.segments() {
        for j in 1..options.samples {
            let basis = cardinal_basis(j as f32 / options.samples as f32, options.tension);
            let i = (record.out_offset + j) as usize;
            for c in 0..2 {
                let p = std::array::from_fn(|r| w[(record.first_point as usize + r) * 2 + c]);
                assert_eq!(t.point(i).unwrap()[c].to_bits(), weighted(p, basis).to_bits(), "point {i}");
            }
        }
    }
}

#[test]
fn prepared_cpu_batches_evaluate_into_the_callers_buffers() {
    let batch = sample_batch(50, 3, 4);
    let options = TessellateOptions::DEFAULT.with_samples(9).with_tangents(true);
    let prepared = cpu::Prepared::new(&batch, &options).unwrap();
    let whole = cpu::tessellate(&batch, &options).unwrap();
    let mut positions = vec![0.0; prepared.point_count() * 3];
    let mut tangents = vec![0.0; positions.len()];
    prepared.evaluate_into(&mut positions, Some(&mut tangents), true).unwrap();
    assert_eq!(positions, whole.positions());
    assert_eq!(tangents, whole.tangents().unwrap());
    let short = prepared.evaluate_into(&mut positions[1..], None, false);
    assert!(matches!(short, Err(Error::LengthMismatch { .. })), "{short:?}");
}
