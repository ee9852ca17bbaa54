//! Equal arc-length spacing on the CPU (f64 reference and f32 path): every gap is D within
//! 1e-4 D, measured in f64 by adaptive Simpson on the segment cubic built here (not the
//! library's quadrature), on random batches and on a curve of 100 000 spacings; first and end
//! points; f32 against f64; pieces of a cut curve against the whole; bad input.

use crate::common::spacing::{
    LONG_RING_SPACING, Lcg, arc, assert_paths_agree, check_batch, cubic, long_ring, random_batch, window,
};
use cardinal_tess::cpu;
use cardinal_tess::{CurveBatch, Dims, Ends, Error, TessellateOptions};

#[test]
fn every_gap_is_the_spacing_on_random_batches_on_both_paths() {
    let mut rng = Lcg(12);
    let (mut worst32, mut worst64, mut points, mut differ) = (0f64, 0f64, 0, 0);
    for dims in [2, 3, 4] {
        for ends in Ends::ALL {
            for alpha in [0.0, 0.5, 1.0] {
                for tension in [0.0, 0.5, 1.0] {
                    let batch = random_batch(&mut rng, dims, ends);
                    let spacing = (0.2 + rng.next()) as f32;
                    let tangents = rng.next() < 0.3;
                    let options = TessellateOptions::DEFAULT
                        .with_tension(tension)
                        .with_alpha(alpha)
                        .with_spacing(spacing)
                        .with_tangents(tangents);
                    let f64s = cpu::reference(&batch, &options).unwrap();
                    let f32s = cpu::tessellate(&batch, &options).unwrap();
                    worst64 = worst64.max(check_batch(&batch, &options, &f64s).worst_gap);
                    let m = check_batch(&batch, &options, &f32s);
                    worst32 = worst32.max(m.worst_gap);
                    points += m.points;
                    differ += assert_paths_agree(&batch, &f32s, &f64s, f64::from(spacing));
                    // The parallel and scalar f32 entry points give the same bits.
                    assert_eq!(cpu::tessellate_parallel(&batch, &options).unwrap(), f32s);
                }
            }
        }
    }
    eprintln!(
        "{points} points; worst |gap - D| / D: f64 {worst64:e}, f32 {worst32:e}; {differ} curves differ by a point"
    );
}

/// A curve about 100 000 spacings long ([`long_ring`]), open and closed.
#[test]
fn a_curve_of_100000_spacings_keeps_every_gap_on_both_paths() {
    for ends in [Ends::Reflect, Ends::Closed] {
        let (points, spacing) = (long_ring(), LONG_RING_SPACING);
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_spacing(spacing);
        let f64s = cpu::reference(&batch, &options).unwrap();
        let f32s = cpu::tessellate(&batch, &options).unwrap();
        assert!(f32s.len() > 100_000, "{} points", f32s.len());
        let (m64, m32) = (check_batch(&batch, &options, &f64s), check_batch(&batch, &options, &f32s));
        assert_paths_agree(&batch, &f32s, &f64s, f64::from(spacing));
        // What a plain f32 running sum of the (exact) segment lengths would be off by at the end.
        let d = 2;
        let (mut plain, mut exact) = (0f32, 0f64);
        for i in 0..ends.segments(points.len()) {
            let l = arc(&cubic(&window(batch.coords(), d, ends, i), 0.5, 0.0), 0.0, 1.0, 1e-12);
            plain += l as f32;
            exact += l;
        }
        let drift = (f64::from(plain) - exact).abs() / f64::from(spacing);
        eprintln!(
            "{ends}: {} points; worst |gap - D| / D: f64 {:e}, f32 {:e}; a plain f32 sum drifts {drift:e} D",
            f32s.len(),
            m64.worst_gap,
            m32.worst_gap
        );
        assert!(drift > 1e-4, "the two-float sums are needed here");
    }
}

#[test]
fn a_zero_length_curve_gives_only_its_end_point_when_open() {
    let p = [[1.0f32, 2.0]; 3];
    for ends in [Ends::Reflect, Ends::Clamp, Ends::Closed] {
        let batch = CurveBatch::from_curves([&p], ends).unwrap();
        let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(0.5)).unwrap();
        assert_eq!(out.len(), usize::from(ends.is_open()), "{ends}");
    }
}

#[test]
fn each_row_reports_its_segment_and_u() {
    // A straight line of unit segments (reflect ends keep its speed 1): mark m at s = 0.3 m is
    // at u = frac(s) of segment floor(s).
    let line: Vec<[f32; 2]> = (0..5).map(|i| [i as f32, 0.0]).collect();
    let batch = CurveBatch::from_curves([&line], Ends::Reflect).unwrap();
    let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(0.3)).unwrap();
    assert_eq!(out.len(), 14 + 1);
    // 10 D is 3.0000001 (D is the f32 nearest 0.3): in segment 3, as are 3.3, 3.6 and 3.9.
    assert_eq!(out.segment_samples(), Some(&[4, 3, 3, 4][..]));
    for i in 0..14 {
        let (info, s) = (out.point_info(i).unwrap(), i as f64 * f64::from(0.3f32));
        assert_eq!(info.segment, s.floor() as usize, "point {i}");
        assert!((f64::from(info.u) - s.fract()).abs() < 1e-6, "point {i}: u {}", info.u);
        assert!((f64::from(out.point(i).unwrap()[0]) - s).abs() < 1e-6);
    }
    let last = out.point_info(14).unwrap();
    assert_eq!((last.segment, last.u), (3, 1.0));
    assert_eq!(out.point_u().unwrap().len(), out.len());
}

#[test]
fn prepared_batches_evaluate_the_same_points() {
    let batch = random_batch(&mut Lcg(3), 3, Ends::Closed);
    let options = TessellateOptions::DEFAULT.with_spacing(0.5).with_tangents(true);
    let expected = cpu::tessellate(&batch, &options).unwrap();
    let prepared = cpu::Prepared::new(&batch, &options).unwrap();
    let mut positions = vec![0.0; prepared.point_count() * 3];
    let mut tangents = positions.clone();
    prepared.evaluate_into(&mut positions, Some(&mut tangents), true).unwrap();
    assert_eq!(positions, expected.positions());
    assert_eq!(Some(&tangents[..]), expected.tangents());
}

/// The window points of a whole curve cut into phantom pieces of about `size` segments, each
/// tessellated from where the previous one ended, give the whole curve's output bit for bit.
#[test]
fn pieces_of_a_curve_give_the_whole_curves_points() {
    let mut rng = Lcg(99);
    for ends in Ends::ALL {
        let points: Vec<[f32; 3]> =
            (0..300).map(|_| [rng.next() as f32 * 10.0, rng.next() as f32 * 10.0, rng.next() as f32]).collect();
        let batch = CurveBatch::from_curves([&points], ends).unwrap();
        let options = TessellateOptions::DEFAULT.with_alpha(0.5).with_spacing(0.7).with_tangents(true);
        let whole = cpu::tessellate(&batch, &options).unwrap();
        let windows = batch.window_points(0).unwrap();
        let segments = ends.segments(points.len());
        let (mut positions, mut tangents, mut us, mut start) = (Vec::new(), Vec::new(), Vec::new(), None);
        let mut first = 0;
        for size in [1, 7, 50, 1, 3].into_iter().cycle() {
            let last = (first + size).min(segments);
            let mut piece = CurveBatch::new(Dims::D3);
            piece.push_window_piece(&windows[first * 3..(last + 3) * 3]).unwrap();
            let (mut out, end) = cpu::tessellate_spacing_piece(&piece, &options, start).unwrap();
            // A piece's end point is the next one's first; a closed curve's last is P0 again.
            if last < segments || !ends.is_open() {
                out.drop_last_point();
            }
            positions.extend_from_slice(out.positions());
            tangents.extend_from_slice(out.tangents().unwrap());
            us.extend_from_slice(out.point_u().unwrap());
            start = Some(end);
            first = last;
            if first == segments {
                break;
            }
        }
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&positions), bits(whole.positions()), "{ends}");
        assert_eq!(bits(&tangents), bits(whole.tangents().unwrap()), "{ends}");
        assert_eq!(bits(&us), bits(whole.point_u().unwrap()), "{ends}");
    }
}

#[test]
fn bad_spacings_are_errors() {
    let batch = CurveBatch::from_curves([&crate::common::GOLDEN_POINTS], Ends::Reflect).unwrap();
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY, -0.0] {
        let options = TessellateOptions::DEFAULT.with_spacing(bad);
        assert!(matches!(options.validate(), Err(Error::InvalidSpacing(_))), "{bad}");
        assert!(matches!(cpu::tessellate(&batch, &options), Err(Error::InvalidSpacing(_))), "{bad}");
        assert!(matches!(cpu::reference(&batch, &options), Err(Error::InvalidSpacing(_))), "{bad}");
        assert!(cpu::Prepared::new(&batch, &options).is_err());
    }
    let both = TessellateOptions::DEFAULT.with_spacing(0.1).with_tolerance(0.1);
    assert_eq!(cpu::tessellate(&batch, &both), Err(Error::ToleranceWithSpacing));
}

#[test]
fn too_many_points_are_refused_before_anything_is_made() {
    let far = [[0.0f32, 0.0], [1e6, 0.0], [2e6, 1.0]];
    let batch = CurveBatch::from_curves([&far[..], &crate::common::GOLDEN_POINTS[..]], Ends::Reflect).unwrap();
    for spacing in [1e-3, f32::MIN_POSITIVE, 1e-45] {
        let options = TessellateOptions::DEFAULT.with_spacing(spacing);
        let error = cpu::tessellate(&batch, &options).unwrap_err();
        assert!(matches!(error, Error::TooManySpacingPoints { curve: 0, max: 16_777_216, .. }), "{error}");
        assert!(matches!(cpu::reference(&batch, &options), Err(Error::TooManySpacingPoints { .. })));
    }
    // A spacing the cap allows is fine: about 2e6 long at 1e3 is some 2000 points.
    let out = cpu::tessellate(&batch, &TessellateOptions::DEFAULT.with_spacing(1e3)).unwrap();
    assert!((2000..2100).contains(&out.curve_offsets()[1]));
}

#[test]
fn the_embedding_layout_refuses_spacing() {
    let batch = CurveBatch::from_curves([&crate::common::GOLDEN_POINTS], Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT.with_spacing(0.5);
    let layout = cardinal_tess::internals::layout::Layout::new(&batch, &options);
    assert_eq!(layout.unwrap_err(), Error::NotOnGpu("equal arc-length spacing"));
    // The Bézier form is the same in every mode.
    assert_eq!(
        cardinal_tess::bezier::to_bezier(&batch, &options).unwrap(),
        cardinal_tess::bezier::to_bezier(&batch, &TessellateOptions::DEFAULT).unwrap()
    );
}
