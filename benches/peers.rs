//! cardinal-tess's CPU path against the crates a user would pick instead, on the same points
//! and sample counts (2D, Catmull-Rom, reflected ends as bevy does):
//! bevy_curve's `CubicCardinalSpline` + `CubicCurve::iter_positions`, and splines' CatmullRom
//! keys + `Spline::sample`. Each produces every point into host memory, from control points.
//!
//! `cargo bench --bench peers`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use cardinal_tess::{CurveBatch, Ends, TessellateOptions, cpu};

const CURVES: usize = 1000;
const POINTS_PER_CURVE: usize = 9;
const SAMPLES: usize = 16;

/// The same wavy control points for everyone.
fn control_points() -> Vec<Vec<[f32; 2]>> {
    (0..CURVES)
        .map(|c| (0..POINTS_PER_CURVE).map(|i| [i as f32 * 1.5, ((c * 7 + i * 3) % 11) as f32 * 0.5]).collect())
        .collect()
}

fn peers(c: &mut Criterion) {
    let curves = control_points();
    let segments = POINTS_PER_CURVE - 1;
    let points = (CURVES * (segments * SAMPLES + 1)) as u64;
    let batch = CurveBatch::from_curves(&curves, Ends::Reflect).unwrap();
    let options = TessellateOptions::DEFAULT.with_tension(0.5).with_samples(SAMPLES as u32);
    assert_eq!(cpu::tessellate(&batch, &options).unwrap().len() as u64, points);

    let mut group = c.benchmark_group("peers_2d");
    group.throughput(Throughput::Elements(points));
    // From control points each time (layout, windows, evaluation) into a reused output, as the
    // peers below fill a reused Vec.
    let mut positions = vec![0.0f32; points as usize * 2];
    group.bench_function("cardinal_tess_cpu_1t", |b| {
        b.iter(|| {
            let prepared = cpu::Prepared::new(&batch, &options).unwrap();
            prepared.evaluate_into(&mut positions, None, false).unwrap();
        })
    });

    use bevy_curve::cubic_splines::{CubicCardinalSpline, CubicGenerator};
    let bevy_points: Vec<Vec<bevy_math::Vec2>> =
        curves.iter().map(|c| c.iter().map(|p| bevy_math::Vec2::new(p[0], p[1])).collect()).collect();
    let mut out = Vec::with_capacity(points as usize);
    group.bench_function("bevy_curve", |b| {
        b.iter(|| {
            out.clear();
            for control in &bevy_points {
                let curve = CubicCardinalSpline::new(0.5, control.iter().copied()).to_curve().unwrap();
                out.extend(curve.iter_positions(segments * SAMPLES));
            }
            assert_eq!(out.len() as u64, points);
        })
    });

    use splines::{Interpolation, Key, Spline};
    // Keys at t = -1..=n with bevy's reflected end points, so every segment has its four keys.
    let splines: Vec<Spline<f32, glam::Vec2>> = curves
        .iter()
        .map(|c| {
            let p: Vec<glam::Vec2> = c.iter().map(|&q| glam::Vec2::from(q)).collect();
            let n = p.len();
            let first = 2.0 * p[0] - p[1];
            let last = 2.0 * p[n - 1] - p[n - 2];
            let keys = std::iter::once(first).chain(p.iter().copied()).chain(std::iter::once(last));
            Spline::from_vec(
                keys.enumerate().map(|(i, v)| Key::new(i as f32 - 1.0, v, Interpolation::CatmullRom)).collect(),
            )
        })
        .collect();
    let mut out = Vec::with_capacity(points as usize);
    group.bench_function("splines", |b| {
        b.iter(|| {
            out.clear();
            for spline in &splines {
                for i in 0..=segments * SAMPLES {
                    // The last point at t = n - 1 exactly: splines samples [k1, k2) per segment.
                    let t = (i as f32 / SAMPLES as f32).min(segments as f32 - 1e-4);
                    out.push(spline.sample(t).expect("inside the keys"));
                }
            }
            assert_eq!(out.len() as u64, points);
        })
    });
    group.finish();
}

criterion_group!(benches, peers);
criterion_main!(benches);
