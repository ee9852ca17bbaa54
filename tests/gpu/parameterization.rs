//! Centripetal and chordal curves, tangents and exact Bézier export: hand-derived values,
//! three.js's and d3's formulas as independent checks, properties, and the GPU against the CPU.

use crate::common::{extent, gpu, sample_batch};
use cardinal_tess::bezier::to_bezier;
use cardinal_tess::cpu;
use cardinal_tess::internals::{hermite_basis, nonuniform_tangents, weighted};
use cardinal_tess::{CurveBatch, Dims, Ends, Error, Parameterization, TessellateOptions, Tessellation};
use proptest::prelude::*;

/// Points spaced very unevenly, so the three parameterizations differ visibly.
const UNEVEN: [[f32; 2]; 5] = [[0.0, 0.0], [3.0, 6.0], [3.5, 6.2], [8.0, 1.0], [8.2, -4.0]];

fn options(alpha: f32) -> TessellateOptions {
    TessellateOptions::DEFAULT.with_alpha(alpha)
}

/// The point of `t` at (curve 0, segment, u), found through its point info.
fn at<T: Copy + Into<f64>>(t: &Tessellation<T>, segment: usize, u: f32) -> Vec<f64> {
    let i = (0..t.len())
        .find(|&i| t.point_info(i).is_some_and(|p| p.segment == segment && p.u == u))
        .unwrap_or_else(|| panic!("no point at segment {segment}, u {u}"));
    t.point(i).unwrap().iter().map(|&v| v.into()).collect()
}

fn tangent_at<T: Copy + Into<f64>>(t: &Tessellation<T>, segment: usize, u: f32) -> Vec<f64> {
    let i = (0..t.len()).find(|&i| t.point_info(i).is_some_and(|p| p.segment == segment && p.u == u)).unwrap();
    t.tangent(i).expect("tangents were asked for").iter().map(|&v| v.into()).collect()
}

#[test]
fn chordal_on_a_line_with_chords_1_2_3_is_linear_in_the_middle() {
    // x = 0, 1, 3, 6 (y = 2x): chordal knots 1, 2, 3 give tangents 2 at x = 1 and x = 3 (by
    // hand from three.js's formula), so the middle segment is exactly F(u) = 1 + 2u.
    let batch = CurveBatch::from_curves([[[0.0f32, 0.0], [1.0, 2.0], [3.0, 6.0], [6.0, 12.0]]], Ends::Phantom).unwrap();
    let chordal = options(1.0).with_samples(4).with_tangents(true);
    let t = cpu::reference(&batch, &chordal).unwrap();
    for (u, x) in [(0.25f32, 1.5f64), (0.5, 2.0), (0.75, 2.5)] {
        let p = at(&t, 0, u);
        assert!((p[0] - x).abs() < 1e-12 && (p[1] - 2.0 * x).abs() < 1e-12, "u={u}: {p:?}");
        let d = tangent_at(&t, 0, u);
        assert!((d[0] - 2.0).abs() < 1e-12 && (d[1] - 4.0).abs() < 1e-12, "u={u}: {d:?}");
    }
    // Uniform, by hand: tangents 1.5 and 2.5, so F(1/2) = 2 + (1.5 - 2.5) / 8 = 1.875.
    let uniform = cpu::reference(&batch, &options(0.0).with_samples(4)).unwrap();
    assert!((at(&uniform, 0, 0.5)[0] - 1.875).abs() < 1e-12);
}

/// three.js's CatmullRomCurve3 for 'centripetal' / 'chordal' on one segment, in f64 (its code,
/// transcribed: CubicPoly.initNonuniformCatmullRom and calc).
fn threejs_point(p: [[f64; 2]; 4], u: f64, curve_type: &str) -> [f64; 2] {
    let pow = if curve_type == "chordal" { 0.5 } else { 0.25 };
    let dist2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    let mut dt0 = dist2(p[0], p[1]).powf(pow);
    let mut dt1 = dist2(p[1], p[2]).powf(pow);
    let mut dt2 = dist2(p[2], p[3]).powf(pow);
    if dt1 < 1e-4 {
        dt1 = 1.0;
    }
    if dt0 < 1e-4 {
        dt0 = dt1;
    }
    if dt2 < 1e-4 {
        dt2 = dt1;
    }
    std::array::from_fn(|c| {
        let (x0, x1, x2, x3) = (p[0][c], p[1][c], p[2][c], p[3][c]);
        let t1 = ((x1 - x0) / dt0 - (x2 - x0) / (dt0 + dt1) + (x2 - x1) / dt1) * dt1;
        let t2 = ((x2 - x1) / dt1 - (x3 - x1) / (dt1 + dt2) + (x3 - x2) / dt2) * dt1;
        let (c0, c1, c2, c3) = (x1, t1, -3.0 * x1 + 3.0 * x2 - 2.0 * t1 - t2, 2.0 * x1 - 2.0 * x2 + t1 + t2);
        c0 + c1 * u + c2 * u * u + c3 * u * u * u
    })
}

#[test]
fn centripetal_and_chordal_match_threejs() {
    let batch = CurveBatch::from_curves([UNEVEN], Ends::Reflect).unwrap();
    let n = UNEVEN.len();
    // three.js extrapolates open ends as our reflect: 2P0 - P1 and 2P_{n-1} - P_{n-2}.
    let point = |i: isize| -> [f64; 2] {
        let f = |q: [f32; 2]| q.map(f64::from);
        match i {
            -1 => std::array::from_fn(|c| 2.0 * f(UNEVEN[0])[c] - f(UNEVEN[1])[c]),
            i if i as usize == n => std::array::from_fn(|c| 2.0 * f(UNEVEN[n - 1])[c] - f(UNEVEN[n - 2])[c]),
            i => f(UNEVEN[i as usize]),
        }
    };
    for (curve_type, param) in [("centripetal", Parameterization::Centripetal), ("chordal", Parameterization::Chordal)]
    {
        let o = TessellateOptions::DEFAULT.with_parameterization(param).with_samples(8);
        let ours = cpu::reference(&batch, &o).unwrap();
        for segment in 0..n - 1 {
            let window = std::array::from_fn(|r| point(segment as isize - 1 + r as isize));
            for j in 1..8 {
                let u = j as f32 / 8.0;
                let expected = threejs_point(window, f64::from(u), curve_type);
                let got = at(&ours, segment, u);
                for c in 0..2 {
                    assert!(
                        (got[c] - expected[c]).abs() < 1e-9,
                        "{curve_type} segment {segment} u {u}: {got:?} vs {expected:?}"
                    );
                }
            }
        }
    }
}

/// d3-shape's curveCatmullRom.alpha Bézier control points of the segment P1 -> P2 (its `point`
/// function, transcribed, for interior segments).
fn d3_bezier(p: [[f64; 2]; 4], alpha: f64) -> [[f64; 2]; 2] {
    let len = |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let (l01, l12, l23) = (len(p[0], p[1]), len(p[1], p[2]), len(p[2], p[3]));
    let (l01_a, l12_a, l23_a) = (l01.powf(alpha), l12.powf(alpha), l23.powf(alpha));
    let (l01_2a, l12_2a, l23_2a) = (l01_a * l01_a, l12_a * l12_a, l23_a * l23_a);
    let a = 2.0 * l01_2a + 3.0 * l01_a * l12_a + l12_2a;
    let n = 3.0 * l01_a * (l01_a + l12_a);
    let b = 2.0 * l23_2a + 3.0 * l23_a * l12_a + l12_2a;
    let m = 3.0 * l23_a * (l23_a + l12_a);
    let b1 = std::array::from_fn(|c| (p[1][c] * a - p[0][c] * l12_2a + p[2][c] * l01_2a) / n);
    let b2 = std::array::from_fn(|c| (p[2][c] * b + p[1][c] * l23_2a - p[3][c] * l12_2a) / m);
    [b1, b2]
}

#[test]
fn bezier_export_matches_d3_catmull_rom_alpha() {
    let batch = CurveBatch::from_curves([UNEVEN], Ends::Reflect).unwrap();
    let f = |i: usize| UNEVEN[i].map(f64::from);
    for alpha in [0.5f32, 1.0, 0.25] {
        let beziers = to_bezier(&batch, &options(alpha)).unwrap();
        for segment in 1..UNEVEN.len() - 2 {
            let expected = d3_bezier([f(segment - 1), f(segment), f(segment + 1), f(segment + 2)], f64::from(alpha));
            let [b0, b1, b2, b3] = beziers.segment(segment).unwrap();
            assert_eq!(b0, UNEVEN[segment], "B0 is P_i bit for bit");
            assert_eq!(b3, UNEVEN[segment + 1], "B3 is P_i+1 bit for bit");
            for (got, want) in [(b1, expected[0]), (b2, expected[1])] {
                for c in 0..2 {
                    assert!(
                        (f64::from(got[c]) - want[c]).abs() < 1e-5,
                        "alpha {alpha} segment {segment}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn bezier_export_matches_d3s_golden_middle_segment() {
    // docs/GOLDEN.md: d3's curveCardinal (k = 0.5) middle segment is B1 = (1.333333, 3), B2 = (1.666667, 1).
    for ends in [Ends::Reflect, Ends::Clamp, Ends::Closed] {
        let beziers = to_bezier(&crate::common::golden_batch(ends), &TessellateOptions::DEFAULT).unwrap();
        let [b0, b1, b2, b3] = beziers.segment(1).unwrap();
        assert_eq!((b0, b3), (&[1.0f32, 3.0][..], &[2.0f32, 1.0][..]));
        assert!((b1[0] - 4.0 / 3.0).abs() < 1e-6 && b1[1] == 3.0, "{ends}: {b1:?}");
        assert!((b2[0] - 5.0 / 3.0).abs() < 1e-6 && b2[1] == 1.0, "{ends}: {b2:?}");
    }
}

#[test]
fn at_alpha_zero_the_hermite_form_is_the_cardinal_basis() {
    let w = [[0.3f64], [-1.7], [2.9], [0.4]];
    for k in [0.0, 0.2, 0.5, 1.0] {
        let [t1, t2] = nonuniform_tangents(&w, k, 0.0);
        assert!((t1[0] - k * (w[2][0] - w[0][0])).abs() < 1e-12 && (t2[0] - k * (w[3][0] - w[1][0])).abs() < 1e-12);
        for j in 0..=16 {
            let u = f64::from(j) / 16.0;
            let hermite = weighted([w[1][0], t1[0], w[2][0], t2[0]], hermite_basis(u));
            let cardinal =
                weighted([w[0][0], w[1][0], w[2][0], w[3][0]], cardinal_tess::internals::cardinal_basis(u, k));
            assert!((hermite - cardinal).abs() < 1e-12, "k {k} u {u}");
        }
    }
}

#[test]
fn invalid_alpha_is_a_typed_error() {
    let batch = crate::common::golden_batch(Ends::Reflect);
    for alpha in [f32::NAN, -0.1, 1.5, f32::INFINITY] {
        assert!(matches!(cpu::tessellate(&batch, &options(alpha)), Err(Error::InvalidAlpha(_))), "{alpha}");
        assert!(matches!(to_bezier(&batch, &options(alpha)), Err(Error::InvalidAlpha(_))));
    }
}

#[test]
fn repeated_points_follow_threejs_guard() {
    // A repeated point makes a zero knot interval; three.js's guard keeps every value finite.
    let batch = CurveBatch::from_curves([[[0.0f32, 0.0], [1.0, 1.0], [1.0, 1.0], [2.0, 0.0], [2.0, 0.0]]], Ends::Clamp)
        .unwrap();
    for alpha in [0.5, 1.0] {
        let t = cpu::reference(&batch, &options(alpha).with_tangents(true)).unwrap();
        assert!(t.positions().iter().chain(t.tangents().unwrap()).all(|v| v.is_finite()), "alpha {alpha}");
    }
}

/// A random batch of 2, 3 or 4 components, all end modes, with a random extent.
fn arbitrary_batch() -> impl Strategy<Value = CurveBatch> {
    (2usize..=4, 1u64..1000, 1usize..15, 0.01f32..1e3).prop_map(|(dims, seed, curves, scale)| {
        let b = sample_batch(curves, dims, seed);
        let coords = b.coords().iter().map(|v| v / 100.0 * scale).collect();
        CurveBatch::from_flat_per_curve(b.dims(), coords, b.offsets().to_vec(), b.ends().to_vec()).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn tiny_alpha_approaches_the_uniform_curve(batch in arbitrary_batch(), k in 0.0f32..=1.0) {
        let uniform = cpu::reference(&batch, &options(0.0).with_tension(k)).unwrap();
        let near = cpu::reference(&batch, &options(1e-6).with_tension(k)).unwrap();
        let error = uniform.positions().iter().zip(near.positions()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        prop_assert!(error <= 1e-4 * extent(&batch), "error {error}");
    }

    #[test]
    fn tangents_match_finite_differences(batch in arbitrary_batch(), k in 0.0f32..=1.0, alpha in 0.0f32..=1.0) {
        let s = 512u32;
        let t = cpu::reference(&batch, &options(alpha).with_tension(k).with_samples(s).with_tangents(true)).unwrap();
        let d = batch.dims().count();
        let mut worst = 0.0f64;
        let mut scale = extent(&batch);
        for i in 1..t.len() - 1 {
            let (prev, here, next) = (t.point_info(i - 1).unwrap(), t.point_info(i).unwrap(), t.point_info(i + 1).unwrap());
            // Central differences inside one segment only.
            if prev.curve != here.curve || next.curve != here.curve || prev.segment != here.segment || next.segment != here.segment {
                continue;
            }
            for c in 0..d {
                let fd = (t.point(i + 1).unwrap()[c] - t.point(i - 1).unwrap()[c]) * f64::from(s) / 2.0;
                let tangent = t.tangent(i).unwrap()[c];
                scale = scale.max(tangent.abs());
                worst = worst.max((fd - tangent).abs());
            }
        }
        prop_assert!(worst <= 1e-4 * scale, "worst {worst} of {scale}");
    }

    #[test]
    fn bezier_at_u_is_the_tessellated_point(batch in arbitrary_batch(), k in 0.0f32..=1.0, alpha in 0.0f32..=1.0) {
        let o = options(alpha).with_tension(k).with_samples(7);
        let t = cpu::reference(&batch, &o).unwrap();
        let beziers = to_bezier(&batch, &o).unwrap();
        for i in 0..t.len() {
            let info = t.point_info(i).unwrap();
            let s = beziers.curve_segments()[info.curve] + info.segment;
            let b = beziers.segment(s).unwrap();
            let u = f64::from(info.u);
            let bernstein = [(1.0 - u).powi(3), 3.0 * u * (1.0 - u).powi(2), 3.0 * u * u * (1.0 - u), u.powi(3)];
            for (c, &tessellated) in t.point(i).unwrap().iter().enumerate() {
                let on_bezier: f64 = (0..4).map(|j| bernstein[j] * f64::from(b[j][c])).sum();
                let tolerance = 1e-5 * extent(&batch);
                prop_assert!((on_bezier - tessellated).abs() <= tolerance, "point {i}");
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn gpu_matches_the_reference_for_any_alpha_with_tangents() {
    let strategy = (arbitrary_batch(), 0.0f32..=1.0, 0.0f32..=1.0, 1u32..24);
    crate::common::gpu_proptest(file!(), 48, strategy, |gpu, (batch, k, alpha, s)| {
        let o = options(alpha).with_tension(k).with_samples(s).with_tangents(true);
        let got = gpu.tessellate(&batch, &o).unwrap();
        crate::common::assert_matches_reference(&got, &batch, &o);
        crate::common::assert_control_points_exact(&batch, &got);
        let (error, scale) = crate::common::tangent_error(got.tangents().unwrap(), &batch, &o);
        prop_assert!(error <= 1e-5 * scale, "tangent error {error} of {scale}");
        Ok(())
    });
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn every_dimension_and_parameterization_with_tangents_on_gpu() {
    let mut gpu = gpu();
    for dims in 2..=4 {
        let batch = sample_batch(60, dims, 70 + dims as u64);
        for param in [Parameterization::Uniform, Parameterization::Centripetal, Parameterization::Chordal] {
            let o = TessellateOptions::DEFAULT.with_parameterization(param).with_samples(9).with_tangents(true);
            let (g, c) = (gpu.tessellate(&batch, &o).unwrap(), cpu::tessellate(&batch, &o).unwrap());
            crate::common::assert_matches_reference(&g, &batch, &o);
            assert_eq!(g.tangents().unwrap().len(), c.tangents().unwrap().len());
        }
    }
    assert_eq!(Dims::from_count(2).unwrap(), Dims::D2);
}
