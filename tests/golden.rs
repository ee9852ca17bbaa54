//! The golden values (GOLDEN.md: f64 from the formulas, checked against SciPy), on CPU and GPU.

mod common;

use cardinal_tess::{Ends, TessellateOptions, Tessellation, cpu};
use common::{golden_batch, gpu};

/// (ends, tension, segment, u, position) from GOLDEN.md, to 6 significant digits.
const GOLDEN: &[(Ends, f32, usize, f32, [f64; 2])] = &[
    (Ends::Reflect, 0.5, 0, 0.25, [0.25, 1.59375]),
    (Ends::Reflect, 0.5, 0, 0.5, [0.5, 2.25]),
    (Ends::Reflect, 0.5, 1, 0.5, [1.5, 2.0]),
    (Ends::Reflect, 0.5, 2, 0.25, [2.25, 1.21875]),
    (Ends::Clamp, 0.5, 0, 0.25, [0.179688, 1.45312]),
    (Ends::Clamp, 0.5, 0, 0.5, [0.4375, 2.125]),
    (Ends::Clamp, 0.5, 2, 0.5, [2.5625, 1.875]),
    (Ends::Phantom, 0.5, 0, 0.25, [1.25, 2.6875]),
    (Ends::Phantom, 0.5, 0, 0.5, [1.5, 2.0]),
    (Ends::Closed, 0.5, 0, 0.25, [-0.03125, 1.3125]),
    (Ends::Closed, 0.5, 0, 0.5, [0.25, 2.0]),
    (Ends::Closed, 0.5, 3, 0.25, [2.4375, 2.6875]),
    (Ends::Closed, 0.5, 3, 0.5, [1.5, 2.0]),
    (Ends::Reflect, 0.2, 0, 0.25, [0.19375, 1.425]),
    (Ends::Reflect, 0.2, 1, 0.25, [1.19375, 2.6875]),
    (Ends::Reflect, 0.2, 2, 0.5, [2.5, 1.9]),
    (Ends::Closed, 0.2, 0, 0.5, [0.4, 2.0]),
    (Ends::Closed, 0.2, 3, 0.25, [2.49375, 2.6875]),
];

/// S = 4 puts u = 0.25 and u = 0.5 on samples 1 and 2 of each segment.
const SAMPLES: u32 = 4;

/// The point at (segment, u) of a one-curve tessellation, found through its point info.
fn point_at<T: Copy + Into<f64>>(t: &Tessellation<T>, segment: usize, u: f32) -> [f64; 2] {
    let i = (0..t.len())
        .find(|&i| {
            let info = t.point_info(i).unwrap();
            info.segment == segment && info.u == u
        })
        .unwrap_or_else(|| panic!("no point at segment {segment}, u {u}"));
    let p = t.point(i).unwrap();
    [p[0].into(), p[1].into()]
}

/// Checks each golden row against `run` within `tolerance` (6 significant digits in GOLDEN.md).
fn check_golden<T: Copy + Into<f64>>(tolerance: f64, mut run: impl FnMut(Ends, TessellateOptions) -> Tessellation<T>) {
    for &(ends, k, segment, u, expected) in GOLDEN {
        let options = TessellateOptions::DEFAULT.with_tension(k).with_samples(SAMPLES);
        let got = point_at(&run(ends, options), segment, u);
        for c in 0..2 {
            assert!(
                (got[c] - expected[c]).abs() <= tolerance,
                "{ends} k={k} segment {segment} u={u}: got {got:?}, expected {expected:?}"
            );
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
fn golden_values_gpu() {
    let Some(mut gpu) = gpu("golden_values_gpu") else { return };
    check_golden(1e-5, |ends, options| gpu.tessellate(&golden_batch(ends), &options).unwrap());
}

#[test]
fn golden_exact_values_are_exact_in_f64() {
    // Rows whose values are dyadic rationals must come out exactly in the reference.
    let t = cpu::reference(&golden_batch(Ends::Reflect), &TessellateOptions::DEFAULT.with_samples(SAMPLES)).unwrap();
    assert_eq!(point_at(&t, 0, 0.25), [0.25, 1.59375]);
    assert_eq!(point_at(&t, 2, 0.25), [2.25, 1.21875]);
}
