//! The accepted coordinate range (`MAX_COORDINATE`): at its edges every parameterization and
//! tension gives finite points and tangents on the CPU and the GPU, close to the f64 reference;
//! just past it a batch is refused. Zero tangents are +0 on both backends.

use crate::common::{assert_control_points_exact, gpu, sample_batch};
use cardinal_tess::internals::scalar_tessellate;
use cardinal_tess::{CurveBatch, Dims, Ends, Error, MAX_COORDINATE, TessellateOptions, Tessellation, cpu};

const M: f32 = MAX_COORDINATE;

/// Curves at the top of the range, `dims` components: ±M zigzags (reflected, the phantom point is
/// 3M and a difference 4M per component), and huge steps beside tiny and repeated ones (knot
/// intervals guarded and not).
fn edge_batch(dims: usize) -> CurveBatch {
    let curves: [(Ends, &[[f32; 4]]); 5] = [
        (Ends::Reflect, &[[M, -M, M, -M], [-M, M, -M, M]]),
        (Ends::Reflect, &[[M, M, -M, M], [-M, -M, M, -M], [M, -M, -M, M], [-M, M, M, -M], [M, M, M, M]]),
        (Ends::Clamp, &[[-M, 0.0, M, 1.0], [-M, 1.0, M, 1.0], [M, 1e-3, -M, 0.0], [M, 1e-3, -M, 0.0], [0.0; 4]]),
        (Ends::Closed, &[[M, 0.0, 0.0, -M], [0.0, -M, M, 0.0], [-M, M, -M, M]]),
        (Ends::Phantom, &[[-M, -M, -M, -M], [M, -M, 1.0, 2.0], [M, M, -M, 3.0], [-M, M, M, -M], [-M, -M, 0.0, M]]),
    ];
    let mut batch = CurveBatch::new(Dims::from_count(dims).unwrap());
    for (ends, points) in curves {
        let coords: Vec<f32> = points.iter().flat_map(|p| p[..dims].to_vec()).collect();
        batch.push_curve_flat(&coords, ends).expect("in range");
    }
    batch
}

/// `sample_batch`'s curves (coordinates within ±100) times `scale`.
fn scaled_batch(dims: usize, scale: f32) -> CurveBatch {
    let batch = sample_batch(30, dims, 300 + dims as u64);
    let coords = batch.coords().iter().map(|v| v * scale).collect();
    CurveBatch::from_flat_per_curve(batch.dims(), coords, batch.offsets().to_vec(), batch.ends().to_vec()).unwrap()
}

/// The batches of the edge tests: the top of the range; steps on both sides of 2^60 and of
/// 2^-60, where the knot interval changes method; steps near 1e-25, where |d|^2 underflows f32.
fn edge_batches(dims: usize) -> [CurveBatch; 4] {
    let step = (1u64 << 60) as f32 / 50.0;
    [edge_batch(dims), scaled_batch(dims, step), scaled_batch(dims, 1.0 / (step * 2500.0)), scaled_batch(dims, 1e-27)]
}

/// The options of the edge tests: every parameterization (and a small alpha, whose knot
/// intervals of tiny steps are not guarded), tension 0, 0.5 and 1, with tangents.
fn edge_options() -> impl Iterator<Item = TessellateOptions> {
    [0.0, 0.1, 0.5, 1.0].into_iter().flat_map(|alpha| {
        [0.0, 0.5, 1.0]
            .map(|k| TessellateOptions::DEFAULT.with_alpha(alpha).with_tension(k).with_samples(7).with_tangents(true))
    })
}

/// Largest |coordinate| of a batch (no floor at 1: the scale of the tiny batches).
fn magnitude(batch: &CurveBatch) -> f64 {
    batch.coords().iter().fold(0.0f64, |m, &v| m.max(f64::from(v.abs())))
}

/// Asserts that `t` is finite, keeps the control points bit for bit, and is within the usual
/// relative error of the f64 reference (positions against the batch's magnitude, tangents
/// against the largest reference tangent).
fn assert_finite_and_accurate(what: &str, t: &Tessellation, batch: &CurveBatch, o: &TessellateOptions) {
    let context = format!("{what}: alpha {} k {}", o.alpha, o.tension);
    let tangents = t.tangents().unwrap();
    assert!(t.positions().iter().chain(tangents).all(|v| v.is_finite()), "{context}: not finite");
    assert_control_points_exact(batch, t);
    let reference = cpu::reference(batch, o).unwrap();
    let scale = magnitude(batch);
    let error = crate::common::max_error(t, &reference);
    assert!(error <= crate::common::RELATIVE_TOLERANCE * scale, "{context}: error {error:e} of {scale:e}");
    let expected = reference.tangents().unwrap();
    let tangent_scale = expected.iter().fold(scale, |m, v| m.max(v.abs()));
    let error = tangents.iter().zip(expected).map(|(&a, &b)| (f64::from(a) - b).abs()).fold(0.0, f64::max);
    assert!(error <= 1e-5 * tangent_scale, "{context}: tangent error {error:e} of {tangent_scale:e}");
}

/// Asserts that two f32 tessellations agree within the usual relative error.
fn assert_agree(what: &str, a: &Tessellation, b: &Tessellation, batch: &CurveBatch) {
    let tolerance = 2.0 * crate::common::RELATIVE_TOLERANCE * magnitude(batch);
    let error = a.positions().iter().zip(b.positions()).map(|(&x, &y)| (f64::from(x) - f64::from(y)).abs());
    let error = error.fold(0.0, f64::max);
    assert!(error <= tolerance, "{what}: the backends differ by {error:e}");
}

#[test]
fn the_largest_and_tiny_coordinates_are_finite_and_accurate_on_the_cpu() {
    for dims in 2..=4 {
        for batch in edge_batches(dims) {
            for o in edge_options() {
                let (fast, scalar) = (cpu::tessellate(&batch, &o).unwrap(), scalar_tessellate(&batch, &o).unwrap());
                assert_finite_and_accurate(&format!("CPU {dims}D"), &fast, &batch, &o);
                assert_eq!(fast, scalar, "{dims}D: the SIMD path gives the scalar mirror's bits");
            }
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn the_largest_and_tiny_coordinates_are_finite_and_accurate_on_the_gpu() {
    let mut gpu = gpu();
    for dims in 2..=4 {
        for batch in edge_batches(dims) {
            for o in edge_options() {
                let got = gpu.tessellate(&batch, &o).unwrap();
                assert_finite_and_accurate(&format!("GPU {dims}D"), &got, &batch, &o);
                assert_agree(
                    &format!("{dims}D alpha {} k {}", o.alpha, o.tension),
                    &got,
                    &cpu::tessellate(&batch, &o).unwrap(),
                    &batch,
                );
            }
        }
    }
}

#[test]
fn coordinates_just_past_the_range_are_refused_naming_curve_point_and_value() {
    for bad in [M.next_up(), -M.next_up(), 2e38, f32::MAX, -f32::MAX] {
        let mut batch = CurveBatch::new(Dims::D2);
        batch.push_curve(&[[0.0f32, 0.0], [M, -M]], Ends::Reflect).expect("the edge itself is accepted");
        let err = batch.push_curve(&[[0.0, 0.0], [1.0, 1.0], [2.0, bad]], Ends::Reflect).unwrap_err();
        assert_eq!(err, Error::CoordinateOutOfRange { curve: 1, point: 2, value: bad });
        let err = batch.push_curve_flat(&[bad, 0.0, 1.0, 1.0], Ends::Clamp).unwrap_err();
        assert_eq!(err, Error::CoordinateOutOfRange { curve: 1, point: 0, value: bad });
        assert_eq!((batch.len(), batch.point_count()), (1, 2), "a refused curve adds nothing");
        let err = CurveBatch::from_flat(Dims::D3, vec![0.0, 0.0, 0.0, 1.0, bad, 1.0], vec![0, 2], Ends::Clamp);
        assert_eq!(err.unwrap_err(), Error::CoordinateOutOfRange { curve: 0, point: 1, value: bad });
        let err = CurveBatch::from_curves([[glam::Vec4::ZERO, glam::Vec4::new(0.0, 0.0, 0.0, bad)]], Ends::Reflect);
        assert_eq!(err.unwrap_err(), Error::CoordinateOutOfRange { curve: 0, point: 1, value: bad });
    }
    let message = Error::CoordinateOutOfRange { curve: 1, point: 2, value: 2e38 }.to_string();
    assert_eq!(message, "curve 1, point 2: coordinate 2e38 is outside the accepted range ±1e30");
    let err = CurveBatch::from_flat(Dims::D2, vec![0.0, 0.0, f32::NAN, 2e38], vec![0, 2], Ends::Reflect).unwrap_err();
    assert!(matches!(err, Error::NonFinitePoint { curve: 0, point: 1, .. }), "NaN stays NonFinitePoint: {err:?}");
}

/// Every zero tangent of `t` is +0, and with tension 0 those at u = 0 and u = 1 are zero.
fn assert_zero_tangents_unsigned(what: &str, t: &Tessellation) {
    let tangents = t.tangents().unwrap();
    let d = t.dims().count();
    assert!(tangents.iter().all(|v| v.to_bits() != (-0.0f32).to_bits()), "{what}: a tangent is -0");
    for i in 0..t.len() {
        if [0.0, 1.0].contains(&t.point_info(i).unwrap().u) {
            assert!(tangents[i * d..(i + 1) * d].iter().all(|v| v.to_bits() == 0), "{what}: point {i}");
        }
    }
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn with_tension_0_zero_tangents_are_plus_zero_on_both_backends() {
    let mut gpu = gpu();
    for dims in 2..=4 {
        // Coordinates of both signs: a zero product of a negative coordinate is -0.
        let batch = sample_batch(60, dims, 500 + dims as u64);
        for alpha in [0.0, 0.5, 1.0] {
            let o = TessellateOptions::DEFAULT.with_tension(0.0).with_alpha(alpha).with_samples(5).with_tangents(true);
            let what = format!("{dims}D alpha {alpha}");
            let (g, c) = (gpu.tessellate(&batch, &o).unwrap(), cpu::tessellate(&batch, &o).unwrap());
            assert_zero_tangents_unsigned(&format!("GPU {what}"), &g);
            assert_zero_tangents_unsigned(&format!("CPU {what}"), &c);
            assert_zero_tangents_unsigned(&format!("scalar {what}"), &scalar_tessellate(&batch, &o).unwrap());
            let (gt, ct) = (g.tangents().unwrap(), c.tangents().unwrap());
            let zero_bits = |t: &[f32]| t.iter().map(|v| *v == 0.0).collect::<Vec<_>>();
            assert_eq!(zero_bits(gt), zero_bits(ct), "{what}: the same tangents are zero");
        }
    }
}
