//! Curves in f64 far from the origin (`CurveBatch::push_curve_f64`, `curve_points_f64`),
//! against a cardinal spline evaluated here in f64.

use crate::common::tube::Curve;
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions, cpu};

/// UTM-like points (northing 4.5e6 m, where f32's step is 0.5 m) over 30 m, open and closed:
/// the points come back within 1e-6 of the extent of the f64 curve, the control points exactly.
#[test]
fn curves_far_from_the_origin_keep_f64_precision() {
    let points: Vec<[f64; 3]> = (0..7)
        .map(|i| {
            let a = i as f64 * 0.9;
            [500_000.123 + 10.0 * a.cos(), 4_500_000.456 + 10.0 * a.sin() + i as f64, 120.25 + 0.5 * a]
        })
        .collect();
    let flat: Vec<f64> = points.concat();
    let base = TessellateOptions::DEFAULT;
    let modes = [base.with_samples(8), base.with_tolerance(0.01), base.with_spacing(0.7)];
    for ((ends, closed), options) in
        [(Ends::Reflect, false), (Ends::Closed, true)].into_iter().flat_map(|e| modes.map(|m| (e, m)))
    {
        let mut batch = CurveBatch::new(Dims::D3);
        assert_eq!(batch.push_curve_f64(&flat, ends).unwrap(), 0);
        let t = cpu::tessellate(&batch, &options).unwrap();
        let mut out = Vec::new();
        t.curve_points_f64(0, &flat, ends, &mut out);
        let curve = Curve { points: points.clone(), k: 0.5, closed };
        let extent = 30.0;
        for (k, ((segment, u, _), got)) in t.curve_points(0).zip(out.chunks(3)).enumerate() {
            let want = curve.point(segment, f64::from(u));
            let error = (0..3).map(|c| (got[c] - want[c]).abs()).fold(0.0, f64::max);
            assert!(error <= 1e-6 * extent, "{ends}: point {k} is {error:e} off");
            if u == 0.0 {
                assert_eq!(got, &points[segment][..], "{ends}: control point {segment} exactly");
            }
        }
        if !closed {
            assert_eq!(&out[out.len() - 3..], &points[6][..], "the end point exactly");
        }
        // The same points taken whole in f32 are off by the f32 step there, far past that bound.
        let whole = CurveBatch::from_curves([points.iter().map(|p| p.map(|v| v as f32)).collect::<Vec<_>>()], ends);
        let whole = cpu::tessellate(&whole.unwrap(), &base.with_samples(8)).unwrap();
        let naive = whole.point(1).unwrap();
        let want = curve.point(0, 1.0 / 8.0);
        assert!((f64::from(naive[1]) - want[1]).abs() > 1e-6 * extent, "f32 alone would fail this test");
    }
}
