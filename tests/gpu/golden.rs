//! The golden values (docs/GOLDEN.md: f64 from the formulas, checked against SciPy), on CPU and GPU.

use crate::common::{golden_batch, gpu};
use cardinal_tess::{Ends, TessellateOptions, Tessellation, cpu};

/// One row of docs/GOLDEN.md: (ends, tension, segment, u, position, dF/du), to 6 significant digits.
type GoldenRow = (Ends, f32, usize, f32, [f64; 2], [f64; 2]);

const GOLDEN: &[GoldenRow] = &[
    (Ends::Reflect, 0.5, 0, 0.25, [0.25, 1.59375], [1.0, 2.625]),
    (Ends::Reflect, 0.5, 0, 0.5, [0.5, 2.25], [1.0, 2.5]),
    (Ends::Reflect, 0.5, 1, 0.5, [1.5, 2.0], [1.0, -3.0]),
    (Ends::Reflect, 0.5, 2, 0.25, [2.25, 1.21875], [1.0, 1.625]),
    (Ends::Clamp, 0.5, 0, 0.25, [0.179688, 1.45312], [0.90625, 2.4375]),
    (Ends::Clamp, 0.5, 0, 0.5, [0.4375, 2.125], [1.125, 2.75]),
    (Ends::Clamp, 0.5, 2, 0.5, [2.5625, 1.875], [1.125, 2.75]),
    (Ends::Phantom, 0.5, 0, 0.25, [1.25, 2.6875], [1.0, -2.25]),
    (Ends::Phantom, 0.5, 0, 0.5, [1.5, 2.0], [1.0, -3.0]),
    (Ends::Closed, 0.5, 0, 0.25, [-0.03125, 1.3125], [0.625, 2.25]),
    (Ends::Closed, 0.5, 0, 0.5, [0.25, 2.0], [1.5, 3.0]),
    (Ends::Closed, 0.5, 3, 0.25, [2.4375, 2.6875], [-3.25, -2.25]),
    (Ends::Closed, 0.5, 3, 0.5, [1.5, 2.0], [-4.0, -3.0]),
    (Ends::Reflect, 0.2, 0, 0.25, [0.19375, 1.425], [1.075, 2.4]),
    (Ends::Reflect, 0.2, 1, 0.25, [1.19375, 2.6875], [1.075, -2.25]),
    (Ends::Reflect, 0.2, 2, 0.5, [2.5, 1.9], [1.3, 2.8]),
    (Ends::Closed, 0.2, 0, 0.5, [0.4, 2.0], [1.5, 3.0]),
    (Ends::Closed, 0.2, 3, 0.25, [2.49375, 2.6875], [-3.325, -2.25]),
];

/// S = 4 puts u = 0.25 and u = 0.5 on samples 1 and 2 of each segment.
const SAMPLES: u32 = 4;

/// The index of the point at (segment, u) of a one-curve tessellation, through its point info.
fn index_at<T>(t: &Tessellation<T>, segment: usize, u: f32) -> usize {
    (0..t.len())
        .find(|&i| {
            let info = t.point_info(i).unwrap();
            info.segment == segment && info.u == u
        })
        .unwrap_or_else(|| panic!("no point at segment {segment}, u {u}"))
}

/// The point at (segment, u) of a one-curve tessellation.
fn point_at<T: Copy + Into<f64>>(t: &Tessellation<T>, segment: usize, u: f32) -> [f64; 2] {
    let p = t.point(index_at(t, segment, u)).unwrap();
    [p[0].into(), p[1].into()]
}

/// dF/du at (segment, u) of a one-curve tessellation made with tangents.
fn tangent_at<T: Copy + Into<f64>>(t: &Tessellation<T>, segment: usize, u: f32) -> [f64; 2] {
    let d = t.tangent(index_at(t, segment, u)).expect("tangents were asked for");
    [d[0].into(), d[1].into()]
}

/// Checks each golden row against `run` within `tolerance` (6 significant digits in docs/GOLDEN.md).
fn check_golden<T: Copy + Into<f64>>(tolerance: f64, mut run: impl FnMut(Ends, TessellateOptions) -> Tessellation<T>) {
    for &(ends, k, segment, u, position, derivative) in GOLDEN {
        let options = TessellateOptions::DEFAULT.with_tension(k).with_samples(SAMPLES).with_tangents(true);
        let t = run(ends, options);
        for (what, got, expected) in
            [("position", point_at(&t, segment, u), position), ("dF/du", tangent_at(&t, segment, u), derivative)]
        {
            for c in 0..2 {
                assert!(
                    (got[c] - expected[c]).abs() <= tolerance,
                    "{ends} k={k} segment {segment} u={u}: {what} {got:?}, expected {expected:?}"
                );
            }
        }
    }
}

#[test]
fn golden_values_cpu_reference() {
    check_golden(1e-5, |ends, options| cpu::reference(&golden_batch(ends), &options).unwrap());
}

#[test]
fn golden_values_cpu_f32() {
    check_golden(1e-5, |ends, options| cpu::tessellate(&golden_batch(ends), &options).unwrap());
}

#[test]
#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]
fn golden_values_gpu() {
    let mut gpu = gpu();
    check_golden(1e-5, |ends, options| gpu.tessellate(&golden_batch(ends), &options).unwrap());
}

#[test]
fn golden_exact_values_are_exact_in_f64() {
    // Rows whose values are dyadic rationals must come out exactly in the reference.
    let t = cpu::reference(&golden_batch(Ends::Reflect), &TessellateOptions::DEFAULT.with_samples(SAMPLES)).unwrap();
    assert_eq!(point_at(&t, 0, 0.25), [0.25, 1.59375]);
    assert_eq!(point_at(&t, 2, 0.25), [2.25, 1.21875]);
}
